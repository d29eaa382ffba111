//! QoS profiles as rosbag2 stores them (`offered_qos_profiles`).
//!
//! rosbag2 keeps the QoS each recorded publisher offered, twice: in
//! `metadata.yaml` (a YAML list since metadata version 9) and in each MCAP
//! channel's metadata (the same list as a YAML string). rosbags compares the
//! two parsed lists and silently reads nothing from a channel whose profiles
//! differ from the metadata's, so both are produced here from one value.

use serde::{Deserialize, Serialize};
use serde_yaml::Value;
use usv_msgs::topics::{self, Qos};

/// `sec`/`nsec` as rosbag2 writes durations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct QosTime {
    pub sec: i64,
    pub nsec: i64,
}

impl QosTime {
    /// `RMW_DURATION_INFINITE`, what a publisher without a deadline, lifespan
    /// or lease offers, as ROS 2 Jazzy reports (and rosbag2 records) it.
    pub const INFINITE: QosTime = QosTime { sec: 9_223_372_036, nsec: 854_775_807 };
    /// `RMW_DURATION_UNSPECIFIED`: the RMW's default.
    pub const UNSPECIFIED: QosTime = QosTime { sec: 0, nsec: 0 };

    /// Whether the duration means "no limit" (infinite or left to the default).
    pub fn is_unlimited(&self) -> bool {
        *self == Self::UNSPECIFIED || (self.sec, self.nsec) >= (Self::INFINITE.sec, Self::INFINITE.nsec)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum History {
    SystemDefault,
    KeepLast,
    KeepAll,
    Unknown,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reliability {
    SystemDefault,
    Reliable,
    BestEffort,
    Unknown,
    BestAvailable,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Durability {
    SystemDefault,
    TransientLocal,
    Volatile,
    Unknown,
    BestAvailable,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Liveliness {
    SystemDefault,
    Automatic,
    ManualByNode,
    ManualByTopic,
    Unknown,
    BestAvailable,
}

// The names (v9) and numbers (v8 and older) of the enums, in the order of
// rmw's enums, which is what both encodings index.
const HISTORY: [(History, &str); 4] = [
    (History::SystemDefault, "system_default"),
    (History::KeepLast, "keep_last"),
    (History::KeepAll, "keep_all"),
    (History::Unknown, "unknown"),
];
const RELIABILITY: [(Reliability, &str); 5] = [
    (Reliability::SystemDefault, "system_default"),
    (Reliability::Reliable, "reliable"),
    (Reliability::BestEffort, "best_effort"),
    (Reliability::Unknown, "unknown"),
    (Reliability::BestAvailable, "best_available"),
];
const DURABILITY: [(Durability, &str); 5] = [
    (Durability::SystemDefault, "system_default"),
    (Durability::TransientLocal, "transient_local"),
    (Durability::Volatile, "volatile"),
    (Durability::Unknown, "unknown"),
    (Durability::BestAvailable, "best_available"),
];
const LIVELINESS: [(Liveliness, &str); 6] = [
    (Liveliness::SystemDefault, "system_default"),
    (Liveliness::Automatic, "automatic"),
    (Liveliness::ManualByNode, "manual_by_node"),
    (Liveliness::ManualByTopic, "manual_by_topic"),
    (Liveliness::Unknown, "unknown"),
    (Liveliness::BestAvailable, "best_available"),
];

fn name_of<T: PartialEq + Copy>(table: &[(T, &'static str)], v: T) -> &'static str {
    table.iter().find(|(t, _)| *t == v).map(|(_, n)| *n).unwrap_or("unknown")
}

/// Reads an enum written either as its v9 name or as its older number.
fn parse_enum<T: Copy>(table: &[(T, &'static str)], v: Option<&Value>, unknown: T) -> T {
    match v {
        Some(Value::String(s)) => {
            let s = s.to_ascii_lowercase();
            table.iter().find(|(_, n)| *n == s).map(|(t, _)| *t).unwrap_or(unknown)
        }
        Some(Value::Number(n)) => n.as_u64().and_then(|i| table.get(i as usize)).map(|(t, _)| *t).unwrap_or(unknown),
        _ => unknown,
    }
}

/// One offered QoS profile (rmw_qos_profile_t as rosbag2 serializes it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct QosProfile {
    pub history: History,
    pub depth: u64,
    pub reliability: Reliability,
    pub durability: Durability,
    pub deadline: QosTime,
    pub lifespan: QosTime,
    pub liveliness: Liveliness,
    pub liveliness_lease_duration: QosTime,
    pub avoid_ros_namespace_conventions: bool,
}

impl QosProfile {
    /// The profile a publisher of the stack offers for a topic of the table
    /// (`usv_node::dds::qos_profile`: keep-last, no deadline, lifespan or lease).
    pub fn from_table(qos: &Qos) -> QosProfile {
        QosProfile {
            history: History::KeepLast,
            depth: qos.depth as u64,
            reliability: match qos.reliability {
                topics::Reliability::Reliable => Reliability::Reliable,
                topics::Reliability::BestEffort => Reliability::BestEffort,
            },
            durability: match qos.durability {
                topics::Durability::Volatile => Durability::Volatile,
                topics::Durability::TransientLocal => Durability::TransientLocal,
            },
            deadline: QosTime::INFINITE,
            lifespan: QosTime::INFINITE,
            liveliness: Liveliness::Automatic,
            liveliness_lease_duration: QosTime::INFINITE,
            avoid_ros_namespace_conventions: false,
        }
    }

    /// The v9 YAML mapping (names in lower case), as rosbag2 Jazzy writes it.
    pub fn to_yaml(&self) -> Value {
        let time = |t: &QosTime| {
            let mut m = serde_yaml::Mapping::new();
            m.insert("sec".into(), t.sec.into());
            m.insert("nsec".into(), t.nsec.into());
            Value::Mapping(m)
        };
        let mut m = serde_yaml::Mapping::new();
        m.insert("history".into(), name_of(&HISTORY, self.history).into());
        m.insert("depth".into(), self.depth.into());
        m.insert("reliability".into(), name_of(&RELIABILITY, self.reliability).into());
        m.insert("durability".into(), name_of(&DURABILITY, self.durability).into());
        m.insert("deadline".into(), time(&self.deadline));
        m.insert("lifespan".into(), time(&self.lifespan));
        m.insert("liveliness".into(), name_of(&LIVELINESS, self.liveliness).into());
        m.insert("liveliness_lease_duration".into(), time(&self.liveliness_lease_duration));
        m.insert("avoid_ros_namespace_conventions".into(), self.avoid_ros_namespace_conventions.into());
        Value::Mapping(m)
    }

    fn from_yaml(v: &Value) -> Result<QosProfile, String> {
        let m = v.as_mapping().ok_or_else(|| format!("a QoS profile is not a mapping: {v:?}"))?;
        let time = |key: &str| -> QosTime {
            let t = m.get(key);
            let part = |k: &str| t.and_then(|t| t.get(k)).and_then(Value::as_i64).unwrap_or(0);
            QosTime { sec: part("sec"), nsec: part("nsec") }
        };
        Ok(QosProfile {
            history: parse_enum(&HISTORY, m.get("history"), History::Unknown),
            depth: m.get("depth").and_then(Value::as_u64).unwrap_or(0),
            reliability: parse_enum(&RELIABILITY, m.get("reliability"), Reliability::Unknown),
            durability: parse_enum(&DURABILITY, m.get("durability"), Durability::Unknown),
            deadline: time("deadline"),
            lifespan: time("lifespan"),
            liveliness: parse_enum(&LIVELINESS, m.get("liveliness"), Liveliness::Unknown),
            liveliness_lease_duration: time("liveliness_lease_duration"),
            avoid_ros_namespace_conventions: m
                .get("avoid_ros_namespace_conventions")
                .and_then(Value::as_bool)
                .unwrap_or(false),
        })
    }

    /// `reliable, transient_local, keep_last 1`, for `info`.
    pub fn short(&self) -> String {
        let history = match self.history {
            History::KeepLast => format!("keep_last {}", self.depth),
            h => name_of(&HISTORY, h).to_owned(),
        };
        format!("{}, {}, {history}", name_of(&RELIABILITY, self.reliability), name_of(&DURABILITY, self.durability))
    }
}

/// The profiles as the YAML list of metadata.yaml (version 9).
pub fn profiles_to_yaml(profiles: &[QosProfile]) -> Value {
    Value::Sequence(profiles.iter().map(QosProfile::to_yaml).collect())
}

/// The profiles as the YAML text of the MCAP channel metadata
/// `offered_qos_profiles` (rosbag2: the same list, serialized; empty text for
/// no profile).
pub fn profiles_to_string(profiles: &[QosProfile]) -> String {
    if profiles.is_empty() {
        return String::new();
    }
    serde_yaml::to_string(&profiles_to_yaml(profiles)).map(|s| s.trim_end().to_owned()).unwrap_or_default()
}

/// Reads `offered_qos_profiles` in any rosbag2 form: a YAML list (v9), a
/// string holding a YAML list (v4–v8 and MCAP channel metadata), empty.
pub fn parse_profiles(v: &Value) -> Result<Vec<QosProfile>, String> {
    match v {
        Value::Null => Ok(Vec::new()),
        Value::String(s) => parse_profiles_str(s),
        Value::Sequence(items) => items.iter().map(QosProfile::from_yaml).collect(),
        other => Err(format!("offered_qos_profiles is neither a list nor a string: {other:?}")),
    }
}

/// As [`parse_profiles`], for the text of an MCAP channel's metadata.
pub fn parse_profiles_str(s: &str) -> Result<Vec<QosProfile>, String> {
    if s.trim().is_empty() {
        return Ok(Vec::new());
    }
    let v: Value = serde_yaml::from_str(s).map_err(|e| format!("offered_qos_profiles is not YAML: {e}"))?;
    match v {
        Value::String(_) => Err("offered_qos_profiles is a string inside a string".to_owned()),
        v => parse_profiles(&v),
    }
}

/// The QoS to play a topic back with, from the profiles its publishers
/// offered, as rosbag2's player adapts them: reliable / transient local
/// only when every publisher offered it (otherwise a subscriber asking for
/// best effort or volatile might get nothing from some of them), and the
/// largest depth. `None` when the bag recorded no profile.
pub fn playback_qos(profiles: &[QosProfile]) -> Option<Qos> {
    if profiles.is_empty() {
        return None;
    }
    let all_reliable = profiles.iter().all(|p| p.reliability == Reliability::Reliable);
    let all_latched = profiles.iter().all(|p| p.durability == Durability::TransientLocal);
    // keep_all and unknown depths: a generous keep-last, so the writer does not
    // keep the whole bag in memory.
    let depth =
        profiles.iter().map(|p| if p.history == History::KeepLast { p.depth } else { 1000 }).max().unwrap_or(10);
    Some(Qos {
        reliability: if all_reliable { topics::Reliability::Reliable } else { topics::Reliability::BestEffort },
        durability: if all_latched { topics::Durability::TransientLocal } else { topics::Durability::Volatile },
        depth: depth.clamp(1, 10_000) as usize,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_string_and_the_list_read_back_the_same() {
        let p = vec![QosProfile::from_table(&Qos::LATCHED_STATE), QosProfile::from_table(&Qos::SENSOR_STREAM)];
        let from_list = parse_profiles(&profiles_to_yaml(&p)).expect("list");
        let from_text = parse_profiles_str(&profiles_to_string(&p)).expect("text");
        assert_eq!(from_list, p);
        assert_eq!(from_text, p);
    }

    #[test]
    fn version_8_numbers_are_read() {
        // As rosbag2 Humble writes it: a string with the enums as numbers.
        let v8 = "- history: 1\n  depth: 5\n  reliability: 2\n  durability: 1\n  deadline:\n    sec: 0\n    nsec: 0\n  lifespan:\n    sec: 0\n    nsec: 0\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n  avoid_ros_namespace_conventions: false";
        let p = parse_profiles(&Value::String(v8.into())).expect("v8");
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].history, History::KeepLast);
        assert_eq!(p[0].reliability, Reliability::BestEffort);
        assert_eq!(p[0].durability, Durability::TransientLocal);
        assert_eq!(p[0].depth, 5);
        assert!(p[0].deadline.is_unlimited());
    }

    #[test]
    fn playback_takes_the_weakest_promise() {
        let reliable = QosProfile::from_table(&Qos::LATCHED_STATE);
        let best_effort = QosProfile::from_table(&Qos::SENSOR_STREAM);
        let q = playback_qos(&[reliable, best_effort]).expect("qos");
        assert_eq!(q.reliability, topics::Reliability::BestEffort);
        assert_eq!(q.durability, topics::Durability::Volatile);
        assert_eq!(q.depth, 10);
        assert_eq!(playback_qos(&[reliable]), Some(Qos::LATCHED_STATE));
        assert_eq!(playback_qos(&[]), None);
    }
}
