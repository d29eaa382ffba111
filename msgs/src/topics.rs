//! The one table of the stack's topics: name, message type and QoS.
//!
//! Publishers and subscriptions are built from these constants (see
//! `usv_node::NodeHandle::publisher` / `subscription`), so a topic name is
//! typed once, and both ends of a topic always ask for the same QoS — with
//! RustDDS a mismatch delivers nothing and only logs a warning.
//!
//! Names without a leading `/` are relative to the vessel namespace
//! (default `/usv`), so `nav/cg` is `/usv/nav/cg` on the wire (`rt/usv/nav/cg`).

use crate::RosMessage;
use crate::diagnostic_msgs::DiagnosticArray;
use crate::rosgraph_msgs::Clock;
use crate::sensor_msgs::NavSatFix;
use crate::usv::*;
use std::marker::PhantomData;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reliability {
    BestEffort,
    Reliable,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Durability {
    Volatile,
    TransientLocal,
}

/// The QoS of a topic. History is always keep-last with `depth`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Qos {
    pub reliability: Reliability,
    pub durability: Durability,
    pub depth: usize,
}

impl Qos {
    /// High-rate measurements where only the newest sample matters: a late
    /// sample is worse than a lost one (ROS 2 `SensorDataQoS`).
    pub const SENSOR_STREAM: Qos =
        Qos { reliability: Reliability::BestEffort, durability: Durability::Volatile, depth: 10 };
    /// Events every one of which matters (raw sentences for the bag, AIS messages).
    pub const EVENTS: Qos = Qos { reliability: Reliability::Reliable, durability: Durability::Volatile, depth: 200 };
    /// Low-rate state that a late joiner must receive (plan, alert list, health).
    /// Kept to depth 1: RustDDS re-sends history to late joiners.
    pub const LATCHED_STATE: Qos =
        Qos { reliability: Reliability::Reliable, durability: Durability::TransientLocal, depth: 1 };
    /// Steering orders sent every control period: every one is wanted in
    /// order (a lost rudder order is not replaced by the next for a whole
    /// period), and only the newest matters, so reliable with depth 1.
    pub const CONTROL_ORDERS: Qos =
        Qos { reliability: Reliability::Reliable, durability: Durability::Volatile, depth: 1 };
    /// `/diagnostics` as ROS 2's diagnostic_updater publishes it.
    pub const DIAGNOSTICS: Qos =
        Qos { reliability: Reliability::Reliable, durability: Durability::Volatile, depth: 10 };
    /// `/clock` as rclcpp's `ClockQoS` and `ros2 bag play --clock` have it:
    /// only the newest time matters.
    pub const CLOCK: Qos = Qos { reliability: Reliability::BestEffort, durability: Durability::Volatile, depth: 1 };
}

/// A topic of message type `M`.
pub struct Topic<M> {
    pub name: &'static str,
    pub qos: Qos,
    pub description: &'static str,
    _type: PhantomData<fn() -> M>,
}

impl<M> Clone for Topic<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for Topic<M> {}

impl<M: RosMessage> Topic<M> {
    pub const fn new(name: &'static str, qos: Qos, description: &'static str) -> Topic<M> {
        Topic { name, qos, description, _type: PhantomData }
    }

    pub fn info(&self) -> TopicInfo {
        TopicInfo { name: self.name, qos: self.qos, description: self.description, message: M::type_info() }
    }
}

/// A topic with its type erased, for tables, the bag recorder and the README.
#[derive(Debug, Clone, Copy)]
pub struct TopicInfo {
    pub name: &'static str,
    pub qos: Qos,
    pub description: &'static str,
    pub message: crate::TypeInfo,
}

pub const SENSORS_NMEA: Topic<NmeaSentence> =
    Topic::new("sensors/nmea", Qos::EVENTS, "every raw line with receive time, source and what became of it");
pub const SENSORS_GNSS_FIX: Topic<NavSatFix> =
    Topic::new("sensors/gnss/fix", Qos::SENSOR_STREAM, "antenna position (GGA/GNS/RMC/GLL); covariance from GST");
pub const SENSORS_GNSS_VELOCITY: Topic<GnssVelocity> =
    Topic::new("sensors/gnss/velocity", Qos::SENSOR_STREAM, "antenna course and speed over ground (RMC/VTG)");
pub const SENSORS_HEADING: Topic<Heading> =
    Topic::new("sensors/heading", Qos::SENSOR_STREAM, "true heading and rate of turn (HDT/THS/HDG/HDM + ROT)");
pub const SENSORS_WATER_SPEED: Topic<WaterSpeed> =
    Topic::new("sensors/water_speed", Qos::SENSOR_STREAM, "speed through water and distance run (VHW/VBW/VLW)");
pub const SENSORS_WIND: Topic<Wind> =
    Topic::new("sensors/wind", Qos::SENSOR_STREAM, "apparent wind (MWV), true wind (MWD)");
pub const SENSORS_DEPTH: Topic<Depth> =
    Topic::new("sensors/depth", Qos::SENSOR_STREAM, "depth below transducer, surface and keel (DPT/DBT)");
pub const SENSORS_RUDDER: Topic<Rudder> =
    Topic::new("sensors/rudder", Qos::SENSOR_STREAM, "rudder angle feedback (RSA)");
pub const SENSORS_CURRENT: Topic<WaterCurrent> =
    Topic::new("sensors/current", Qos::SENSOR_STREAM, "set and drift reported by an instrument (VDR)");
pub const SENSORS_AIS: Topic<AisTarget> =
    Topic::new("sensors/ais", Qos::EVENTS, "decoded AIS messages (!AIVDM/!AIVDO)");
pub const SENSORS_HEALTH: Topic<SensorHealth> =
    Topic::new("sensors/health", Qos::LATCHED_STATE, "freshness of every input and sensor stream, 1 Hz");
pub const NAV_CG: Topic<CgState> =
    Topic::new("nav/cg", Qos::SENSOR_STREAM, "centre of gravity: position, heading, COG/SOG, drift angle, hull points");
pub const NAV_CG_FIX: Topic<NavSatFix> =
    Topic::new("nav/cg/fix", Qos::SENSOR_STREAM, "centre of gravity as NavSatFix, for standard map tools");
pub const NAV_DRIFT: Topic<CurrentEstimate> = Topic::new(
    "nav/drift",
    Qos::SENSOR_STREAM,
    "estimated set and drift of the current with covariance, leeway, drift angle",
);
pub const PLAN_ROUTE: Topic<Route> =
    Topic::new("plan/route", Qos::LATCHED_STATE, "route to plan: the command holder's, passed on by vessel-link");
pub const PLAN_TRAJECTORY: Topic<Trajectory> = Topic::new(
    "plan/trajectory",
    Qos::LATCHED_STATE,
    "the plan: trajectory matrices of the CG, turns, passage time; id and revision",
);
pub const ALARMS_STATE: Topic<AlertList> = Topic::new(
    "alarms/state",
    Qos::LATCHED_STATE,
    "every alert with its BAM state (deviation, XTE, wheel-over, sensors lost, ...)",
);
pub const SHORE_ALARM_ACK: Topic<AlarmAck> = Topic::new(
    "shore/alarm_ack",
    Qos::EVENTS,
    "an operator's acknowledgement or silencing of an alert, to vessel-link",
);
pub const ALARMS_ACK: Topic<AlarmAck> = Topic::new(
    "alarms/ack",
    Qos::EVENTS,
    "acknowledgement or silencing of the post in command, passed on by vessel-link to the alert list",
);
pub const ALARMS_CONDITIONS: Topic<AlertCondition> = Topic::new(
    "alarms/conditions",
    Qos::EVENTS,
    "alert conditions of other monitors (link loss, ...) for the alert list of the deviation alarm",
);
pub const TRAFFIC_TARGETS: Topic<TrafficPicture> = Topic::new(
    "traffic/targets",
    Qos::LATCHED_STATE,
    "the traffic monitor's AIS targets, 1 Hz: range, bearing, CPA/TCPA against D_min/T_min, dangerous and lost, and \
     the avoidance proposals for a dangerous one (advice for the operator, never an order)",
);
pub const ALARMS_DEVIATION: Topic<TrackDeviation> = Topic::new(
    "alarms/deviation",
    Qos::SENSOR_STREAM,
    "every CG fix against the plan: seed 001 displacement, XTE and limits, lag, course difference",
);
pub const SHORE_COMMAND: Topic<ControlCommand> = Topic::new(
    "shore/command",
    Qos::EVENTS,
    "an operator's steering command (stop, manual rudder, heading hold, track), to vessel-link",
);
pub const SHORE_AUTHORITY: Topic<CommandAuthority> =
    Topic::new("shore/authority", Qos::EVENTS, "a shore post takes, releases, hands over or accepts command");
pub const SHORE_ROUTE: Topic<Route> =
    Topic::new("shore/route", Qos::EVENTS, "a route from a shore post, to vessel-link (then plan/route)");
pub const SHORE_HEARTBEAT: Topic<ShoreHeartbeat> = Topic::new(
    "shore/heartbeat",
    Qos::SENSOR_STREAM,
    "a shore post's heartbeat: seq, echo of the vessel's, resynchronised or not",
);
pub const VESSEL_HEARTBEAT: Topic<VesselHeartbeat> = Topic::new(
    "vessel/heartbeat",
    Qos::SENSOR_STREAM,
    "vessel-link's heartbeat: command holder, link to every post, minimal risk condition, state to resynchronise",
);
pub const VESSEL_COMMAND_RESULT: Topic<CommandResult> = Topic::new(
    "vessel/command_result",
    Qos::EVENTS,
    "vessel-link's answer to every shore command: accepted, or refused and why",
);
pub const CONTROL_COMMAND: Topic<ControlCommand> = Topic::new(
    "control/command",
    Qos::EVENTS,
    "steering command checked by vessel-link (the holder's, or its own minimal risk one), to the track controller",
);
pub const CONTROL_HEADING_ORDER: Topic<HeadingOrder> = Topic::new(
    "control/heading_order",
    Qos::CONTROL_ORDERS,
    "heading (and rate of turn) to steer, for a ship with her own autopilot",
);
pub const CONTROL_RUDDER_ORDER: Topic<RudderOrder> = Topic::new(
    "control/rudder_order",
    Qos::CONTROL_ORDERS,
    "rudder angle to put, limited in angle and rate, for a ship without an autopilot",
);
pub const CONTROL_STATUS: Topic<ControlStatus> = Topic::new(
    "control/status",
    Qos::LATCHED_STATE,
    "controller mode and why, position source, place on the plan, XTE, lag, next wheel-over, parts of the order",
);
pub const DIAGNOSTICS: Topic<DiagnosticArray> =
    Topic::new("/diagnostics", Qos::DIAGNOSTICS, "health and counters of every node (absolute name, ROS convention)");
pub const CLOCK: Topic<Clock> = Topic::new(
    "/clock",
    Qos::CLOCK,
    "simulated or replayed time (vessel-sim, vessel-bag play --clock); nodes follow it with use_sim_time",
);

/// Every topic of the stack.
pub fn all() -> Vec<TopicInfo> {
    vec![
        SENSORS_NMEA.info(),
        SENSORS_GNSS_FIX.info(),
        SENSORS_GNSS_VELOCITY.info(),
        SENSORS_HEADING.info(),
        SENSORS_WATER_SPEED.info(),
        SENSORS_WIND.info(),
        SENSORS_DEPTH.info(),
        SENSORS_RUDDER.info(),
        SENSORS_CURRENT.info(),
        SENSORS_AIS.info(),
        SENSORS_HEALTH.info(),
        NAV_CG.info(),
        NAV_CG_FIX.info(),
        NAV_DRIFT.info(),
        PLAN_ROUTE.info(),
        PLAN_TRAJECTORY.info(),
        ALARMS_STATE.info(),
        ALARMS_DEVIATION.info(),
        ALARMS_ACK.info(),
        ALARMS_CONDITIONS.info(),
        TRAFFIC_TARGETS.info(),
        SHORE_ALARM_ACK.info(),
        SHORE_COMMAND.info(),
        SHORE_AUTHORITY.info(),
        SHORE_ROUTE.info(),
        SHORE_HEARTBEAT.info(),
        VESSEL_HEARTBEAT.info(),
        VESSEL_COMMAND_RESULT.info(),
        CONTROL_COMMAND.info(),
        CONTROL_HEADING_ORDER.info(),
        CONTROL_RUDDER_ORDER.info(),
        CONTROL_STATUS.info(),
        DIAGNOSTICS.info(),
        CLOCK.info(),
    ]
}

/// The topic table as Markdown, for the README (a test keeps the README in step).
pub fn markdown_table() -> String {
    let mut out = String::from("| topic | type | QoS | what |\n|---|---|---|---|\n");
    for t in all() {
        let qos = format!(
            "{}, {}, depth {}",
            match t.qos.reliability {
                Reliability::BestEffort => "best effort",
                Reliability::Reliable => "reliable",
            },
            match t.qos.durability {
                Durability::Volatile => "volatile",
                Durability::TransientLocal => "transient local",
            },
            t.qos.depth
        );
        out.push_str(&format!("| `{}` | `{}` | {} | {} |\n", t.name, t.message.ros_name(), qos, t.description));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn topic_names_are_unique_and_valid_ros_names() {
        let all = all();
        for (i, a) in all.iter().enumerate() {
            assert!(all[i + 1..].iter().all(|b| b.name != a.name), "{} twice", a.name);
            let body = a.name.strip_prefix('/').unwrap_or(a.name);
            for token in body.split('/') {
                assert!(!token.is_empty() && !token.contains("__"), "{}", a.name);
                assert!(token.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_'), "{}", a.name);
                assert!(token.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'), "{}", a.name);
            }
        }
    }

    #[test]
    fn only_low_rate_state_is_transient_local() {
        for t in all() {
            if t.qos.durability == Durability::TransientLocal {
                assert_eq!(t.qos.depth, 1, "{}: RustDDS re-sends the whole history to late joiners", t.name);
                assert_eq!(t.qos.reliability, Reliability::Reliable, "{}", t.name);
            }
        }
    }
}
