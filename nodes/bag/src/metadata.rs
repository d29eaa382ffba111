//! `metadata.yaml` of a rosbag2 bag directory (format version 9, as ROS 2
//! Jazzy writes it), and a lenient reader for versions 4–9.

use crate::qos::{self, QosProfile};
use serde::{Deserialize, Serialize};
use serde_yaml::Value;
use std::collections::BTreeMap;

/// The version this crate writes: Jazzy's (QoS as a YAML list with names).
pub const VERSION: u32 = 9;

/// One topic of the bag as metadata.yaml lists it.
#[derive(Debug, Clone, PartialEq)]
pub struct TopicMetadata {
    /// Absolute ROS name, e.g. `/usv/nav/cg`.
    pub name: String,
    /// `pkg/msg/Type`.
    pub type_name: String,
    /// Always `cdr` for bags of this crate; rosbags refuses anything else.
    pub serialization_format: String,
    pub offered_qos_profiles: Vec<QosProfile>,
    /// RIHS01 hash of the type description; empty when not known (this crate
    /// does not compute it; readers then skip the check).
    pub type_description_hash: String,
    pub message_count: u64,
}

/// One storage file of the bag.
#[derive(Debug, Clone, PartialEq)]
pub struct FileInfo {
    pub path: String,
    pub starting_time_ns: u64,
    pub duration_ns: u64,
    pub message_count: u64,
}

/// The bag as metadata.yaml describes it.
#[derive(Debug, Clone, PartialEq)]
pub struct BagMetadata {
    pub version: u32,
    pub storage_identifier: String,
    pub relative_file_paths: Vec<String>,
    pub starting_time_ns: u64,
    pub duration_ns: u64,
    pub message_count: u64,
    pub topics: Vec<TopicMetadata>,
    pub compression_format: String,
    pub compression_mode: String,
    pub files: Vec<FileInfo>,
    pub custom_data: BTreeMap<String, String>,
    pub ros_distro: String,
}

// The file's own shape, for serde. Kept apart from the model above so that
// the model has plain numbers and parsed QoS, whatever version was read.
#[derive(Serialize, Deserialize)]
struct File {
    rosbag2_bagfile_information: Info,
}

#[derive(Serialize, Deserialize)]
struct Info {
    version: u32,
    storage_identifier: String,
    #[serde(default)]
    relative_file_paths: Vec<String>,
    #[serde(default)]
    duration: Nanos,
    #[serde(default)]
    starting_time: SinceEpoch,
    #[serde(default)]
    message_count: u64,
    #[serde(default)]
    topics_with_message_count: Vec<TopicWithCount>,
    #[serde(default)]
    compression_format: String,
    #[serde(default)]
    compression_mode: String,
    #[serde(default)]
    files: Vec<FileEntry>,
    // `null` in bags written by rosbags; absent before version 6.
    #[serde(default)]
    custom_data: Option<BTreeMap<String, String>>,
    #[serde(default)]
    ros_distro: String,
}

#[derive(Serialize, Deserialize, Default)]
struct Nanos {
    nanoseconds: u64,
}

#[derive(Serialize, Deserialize, Default)]
struct SinceEpoch {
    nanoseconds_since_epoch: u64,
}

#[derive(Serialize, Deserialize)]
struct TopicWithCount {
    topic_metadata: TopicEntry,
    #[serde(default)]
    message_count: u64,
}

#[derive(Serialize, Deserialize)]
struct TopicEntry {
    name: String,
    #[serde(rename = "type")]
    type_name: String,
    serialization_format: String,
    // A list (v9) or a string holding YAML (older); parsed by qos::parse_profiles.
    #[serde(default)]
    offered_qos_profiles: Value,
    #[serde(default)]
    type_description_hash: String,
}

#[derive(Serialize, Deserialize)]
struct FileEntry {
    path: String,
    #[serde(default)]
    starting_time: SinceEpoch,
    #[serde(default)]
    duration: Nanos,
    #[serde(default)]
    message_count: u64,
}

impl BagMetadata {
    /// The text of metadata.yaml.
    pub fn to_yaml(&self) -> Result<String, serde_yaml::Error> {
        let info = Info {
            version: self.version,
            storage_identifier: self.storage_identifier.clone(),
            relative_file_paths: self.relative_file_paths.clone(),
            duration: Nanos { nanoseconds: self.duration_ns },
            starting_time: SinceEpoch { nanoseconds_since_epoch: self.starting_time_ns },
            message_count: self.message_count,
            topics_with_message_count: self
                .topics
                .iter()
                .map(|t| TopicWithCount {
                    topic_metadata: TopicEntry {
                        name: t.name.clone(),
                        type_name: t.type_name.clone(),
                        serialization_format: t.serialization_format.clone(),
                        offered_qos_profiles: qos::profiles_to_yaml(&t.offered_qos_profiles),
                        type_description_hash: t.type_description_hash.clone(),
                    },
                    message_count: t.message_count,
                })
                .collect(),
            compression_format: self.compression_format.clone(),
            compression_mode: self.compression_mode.clone(),
            files: self
                .files
                .iter()
                .map(|f| FileEntry {
                    path: f.path.clone(),
                    starting_time: SinceEpoch { nanoseconds_since_epoch: f.starting_time_ns },
                    duration: Nanos { nanoseconds: f.duration_ns },
                    message_count: f.message_count,
                })
                .collect(),
            // `{}` rather than null: rosbag2's C++ reader converts the node to a
            // map and would refuse a null.
            custom_data: Some(self.custom_data.clone()),
            ros_distro: self.ros_distro.clone(),
        };
        serde_yaml::to_string(&File { rosbag2_bagfile_information: info })
    }

    /// Parses metadata.yaml text (versions 4–9).
    pub fn from_yaml(text: &str) -> Result<BagMetadata, String> {
        let file: File = serde_yaml::from_str(text).map_err(|e| format!("not rosbag2 metadata: {e}"))?;
        let i = file.rosbag2_bagfile_information;
        if i.version > VERSION {
            return Err(format!("metadata version {} is newer than the {VERSION} this tool knows", i.version));
        }
        let mut topics = Vec::new();
        for t in i.topics_with_message_count {
            let profiles = qos::parse_profiles(&t.topic_metadata.offered_qos_profiles)
                .map_err(|e| format!("topic {}: {e}", t.topic_metadata.name))?;
            topics.push(TopicMetadata {
                name: t.topic_metadata.name,
                type_name: t.topic_metadata.type_name,
                serialization_format: t.topic_metadata.serialization_format,
                offered_qos_profiles: profiles,
                type_description_hash: t.topic_metadata.type_description_hash,
                message_count: t.message_count,
            });
        }
        Ok(BagMetadata {
            version: i.version,
            storage_identifier: i.storage_identifier,
            relative_file_paths: i.relative_file_paths,
            starting_time_ns: i.starting_time.nanoseconds_since_epoch,
            duration_ns: i.duration.nanoseconds,
            message_count: i.message_count,
            topics,
            compression_format: i.compression_format,
            compression_mode: i.compression_mode,
            files: i
                .files
                .into_iter()
                .map(|f| FileInfo {
                    path: f.path,
                    starting_time_ns: f.starting_time.nanoseconds_since_epoch,
                    duration_ns: f.duration.nanoseconds,
                    message_count: f.message_count,
                })
                .collect(),
            custom_data: i.custom_data.unwrap_or_default(),
            ros_distro: i.ros_distro,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use usv_msgs::topics::Qos;

    #[test]
    fn round_trip() {
        let m = BagMetadata {
            version: VERSION,
            storage_identifier: "mcap".into(),
            relative_file_paths: vec!["b_0.mcap".into()],
            starting_time_ns: 1_700_000_000_123_456_789,
            duration_ns: 5_000_000_001,
            message_count: 3,
            topics: vec![TopicMetadata {
                name: "/usv/nav/cg".into(),
                type_name: "usv_msgs/msg/CgState".into(),
                serialization_format: "cdr".into(),
                offered_qos_profiles: vec![QosProfile::from_table(&Qos::SENSOR_STREAM)],
                type_description_hash: String::new(),
                message_count: 3,
            }],
            compression_format: String::new(),
            compression_mode: String::new(),
            files: vec![FileInfo {
                path: "b_0.mcap".into(),
                starting_time_ns: 1_700_000_000_123_456_789,
                duration_ns: 5_000_000_001,
                message_count: 3,
            }],
            custom_data: BTreeMap::new(),
            ros_distro: "jazzy".into(),
        };
        let text = m.to_yaml().expect("yaml");
        assert!(text.contains("offered_qos_profiles:\n      - history: keep_last"), "{text}");
        assert_eq!(BagMetadata::from_yaml(&text).expect("parse"), m);
    }

    #[test]
    fn rosbags_metadata_is_read() {
        // As rosbags 0.11.9 writes it (custom_data null, QoS empty list).
        let text = "rosbag2_bagfile_information:\n  compression_format: ''\n  compression_mode: ''\n  custom_data: null\n  duration:\n    nanoseconds: 200000000\n  files:\n  - duration:\n      nanoseconds: 200000000\n    message_count: 2\n    path: x.mcap\n    starting_time:\n      nanoseconds_since_epoch: 1000\n  message_count: 2\n  relative_file_paths:\n  - x.mcap\n  ros_distro: rosbags\n  starting_time:\n    nanoseconds_since_epoch: 1000\n  storage_identifier: mcap\n  topics_with_message_count:\n  - message_count: 2\n    topic_metadata:\n      name: /usv/nav/cg\n      offered_qos_profiles: []\n      serialization_format: cdr\n      type: usv_msgs/msg/CgState\n      type_description_hash: RIHS01_00\n  version: 9\n";
        let m = BagMetadata::from_yaml(text).expect("parse");
        assert_eq!(m.topics[0].offered_qos_profiles, vec![]);
        assert_eq!(m.topics[0].message_count, 2);
        assert_eq!(m.starting_time_ns, 1000);
        assert!(m.custom_data.is_empty());
    }
}
