//! `usv_msgs`: the vessel types of this stack. Units, frames and signs of every
//! field are documented in the `.msg` files (`msgs/msg/`), which are the
//! source of truth; the structs below follow them field for field.

use crate::builtin_interfaces::Time;
use crate::std_msgs::Header;
use serde::{Deserialize, Serialize};

/// `usv_msgs/msg/NmeaSentence`: one raw line as received (`sensors/nmea`).
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct NmeaSentence {
    pub header: Header,
    pub source: String,
    pub seq: u32,
    pub sentence: String,
    pub disposition: u8,
    pub reason: String,
}
crate::ros_message!(NmeaSentence, "usv_msgs", "NmeaSentence", "../msg/NmeaSentence.msg", [Header]);
impl NmeaSentence {
    pub const DISPOSITION_DECODED: u8 = 0;
    pub const DISPOSITION_IGNORED: u8 = 1;
    pub const DISPOSITION_REJECTED: u8 = 2;
    pub const DISPOSITION_PENDING: u8 = 3;
}

/// `usv_msgs/msg/GnssVelocity`: antenna velocity over ground (`sensors/gnss/velocity`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct GnssVelocity {
    pub header: Header,
    pub seq: u32,
    pub course_over_ground_rad: f64,
    pub speed_over_ground_mps: f64,
    pub velocity_north_mps: f64,
    pub velocity_east_mps: f64,
    pub mode: u8,
}
crate::ros_message!(GnssVelocity, "usv_msgs", "GnssVelocity", "../msg/GnssVelocity.msg", [Header]);
impl GnssVelocity {
    pub const MODE_UNKNOWN: u8 = 0;
    pub const MODE_AUTONOMOUS: u8 = 1;
    pub const MODE_DIFFERENTIAL: u8 = 2;
    pub const MODE_ESTIMATED: u8 = 3;
    pub const MODE_RTK_FIXED: u8 = 4;
    pub const MODE_RTK_FLOAT: u8 = 5;
    pub const MODE_PRECISE: u8 = 6;
    pub const MODE_MANUAL: u8 = 7;
    pub const MODE_SIMULATOR: u8 = 8;
}

/// `usv_msgs/msg/Heading`: true heading and rate of turn (`sensors/heading`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Heading {
    pub header: Header,
    pub seq: u32,
    pub heading_rad: f64,
    pub raw_heading_rad: f64,
    pub correction_rad: f64,
    pub reference: u8,
    pub source_sentence: u8,
    pub rate_of_turn_radps: f64,
    pub rate_of_turn_valid: bool,
}
crate::ros_message!(Heading, "usv_msgs", "Heading", "../msg/Heading.msg", [Header]);
impl Heading {
    pub const REFERENCE_TRUE: u8 = 0;
    pub const REFERENCE_MAGNETIC: u8 = 1;
    pub const SOURCE_HDT: u8 = 0;
    pub const SOURCE_THS: u8 = 1;
    pub const SOURCE_HDG: u8 = 2;
    pub const SOURCE_HDM: u8 = 3;
}

/// `usv_msgs/msg/WaterSpeed`: log speed and distance (`sensors/water_speed`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct WaterSpeed {
    pub header: Header,
    pub seq: u32,
    pub longitudinal_mps: f64,
    pub transverse_mps: f64,
    pub transverse_valid: bool,
    pub source_sentence: u8,
    pub total_distance_m: f64,
    pub trip_distance_m: f64,
    pub distance_valid: bool,
}
crate::ros_message!(WaterSpeed, "usv_msgs", "WaterSpeed", "../msg/WaterSpeed.msg", [Header]);
impl WaterSpeed {
    pub const SOURCE_VHW: u8 = 0;
    pub const SOURCE_VBW: u8 = 1;
}

/// `usv_msgs/msg/Wind` (`sensors/wind`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Wind {
    pub header: Header,
    pub seq: u32,
    pub direction_rad: f64,
    pub speed_mps: f64,
    pub reference: u8,
}
crate::ros_message!(Wind, "usv_msgs", "Wind", "../msg/Wind.msg", [Header]);
impl Wind {
    pub const REFERENCE_APPARENT: u8 = 0;
    pub const REFERENCE_THEORETICAL: u8 = 1;
    pub const REFERENCE_TRUE_NORTH: u8 = 2;
}

/// `usv_msgs/msg/Depth` (`sensors/depth`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Depth {
    pub header: Header,
    pub seq: u32,
    pub below_transducer_m: f64,
    pub below_surface_m: f64,
    pub below_surface_valid: bool,
    pub below_keel_m: f64,
    pub below_keel_valid: bool,
    pub source_sentence: u8,
}
crate::ros_message!(Depth, "usv_msgs", "Depth", "../msg/Depth.msg", [Header]);
impl Depth {
    pub const SOURCE_DPT: u8 = 0;
    pub const SOURCE_DBT: u8 = 1;
}

/// `usv_msgs/msg/Rudder`: rudder angle feedback (`sensors/rudder`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Rudder {
    pub header: Header,
    pub seq: u32,
    pub starboard_rad: f64,
    pub starboard_valid: bool,
    pub port_rad: f64,
    pub port_valid: bool,
}
crate::ros_message!(Rudder, "usv_msgs", "Rudder", "../msg/Rudder.msg", [Header]);

/// `usv_msgs/msg/WaterCurrent`: set and drift from an instrument (`sensors/current`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct WaterCurrent {
    pub header: Header,
    pub seq: u32,
    pub set_rad: f64,
    pub drift_mps: f64,
}
crate::ros_message!(WaterCurrent, "usv_msgs", "WaterCurrent", "../msg/WaterCurrent.msg", [Header]);

/// `usv_msgs/msg/AisTarget`: one decoded AIS message (`sensors/ais`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AisTarget {
    pub header: Header,
    pub seq: u32,
    pub message_type: u8,
    pub mmsi: u32,
    pub own_ship: bool,
    pub channel: String,
    pub position_valid: bool,
    pub latitude_rad: f64,
    pub longitude_rad: f64,
    pub position_accuracy_high: bool,
    pub speed_over_ground_valid: bool,
    pub speed_over_ground_mps: f64,
    pub course_over_ground_valid: bool,
    pub course_over_ground_rad: f64,
    pub heading_valid: bool,
    pub heading_rad: f64,
    pub rate_of_turn_valid: bool,
    pub rate_of_turn_radps: f64,
    pub navigation_status: u8,
    pub static_valid: bool,
    pub name: String,
    pub call_sign: String,
    pub imo_number: u32,
    pub ship_type: u8,
    pub to_bow_m: u16,
    pub to_stern_m: u16,
    pub to_port_m: u16,
    pub to_starboard_m: u16,
    pub draught_m: f64,
    pub destination: String,
}
crate::ros_message!(AisTarget, "usv_msgs", "AisTarget", "../msg/AisTarget.msg", [Header]);

/// `usv_msgs/msg/SensorStream`: health of one input or stream.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SensorStream {
    pub name: String,
    pub last_received: Time,
    pub age_s: f64,
    pub stale: bool,
    pub received_count: u64,
    pub rejected_count: u64,
}
crate::ros_message!(SensorStream, "usv_msgs", "SensorStream", "../msg/SensorStream.msg", [Time]);

/// `usv_msgs/msg/SensorHealth` (`sensors/health`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SensorHealth {
    pub header: Header,
    pub inputs: Vec<SensorStream>,
    pub streams: Vec<SensorStream>,
}
crate::ros_message!(SensorHealth, "usv_msgs", "SensorHealth", "../msg/SensorHealth.msg", [Header, SensorStream]);

/// `usv_msgs/msg/HullPoint`: a named hull point reduced like the CG.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct HullPoint {
    pub name: String,
    pub offset_body_m: [f64; 3],
    pub latitude_rad: f64,
    pub longitude_rad: f64,
    pub altitude_m: f64,
}
crate::ros_message!(HullPoint, "usv_msgs", "HullPoint", "../msg/HullPoint.msg", []);

/// `usv_msgs/msg/CgState`: the ship's centre of gravity (`nav/cg`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CgState {
    pub header: Header,
    pub seq: u32,
    pub latitude_rad: f64,
    pub longitude_rad: f64,
    pub altitude_m: f64,
    pub position_covariance: [f64; 9],
    pub position_covariance_type: u8,
    pub fix_status: i8,
    pub heading_rad: f64,
    pub heading_age_s: f64,
    pub rate_of_turn_radps: f64,
    pub rate_of_turn_valid: bool,
    pub course_over_ground_rad: f64,
    pub speed_over_ground_mps: f64,
    pub velocity_valid: bool,
    pub drift_angle_rad: f64,
    pub hull_points: Vec<HullPoint>,
}
crate::ros_message!(CgState, "usv_msgs", "CgState", "../msg/CgState.msg", [Header, HullPoint]);

/// `usv_msgs/msg/RouteWaypoint`: a waypoint with the leg arriving at it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RouteWaypoint {
    pub id: String,
    pub name: String,
    pub latitude_rad: f64,
    pub longitude_rad: f64,
    pub speed_mps: f64,
    pub turn_radius_m: f64,
    pub port_xtd_m: f64,
    pub starboard_xtd_m: f64,
    pub leg_geometry: u8,
}
crate::ros_message!(RouteWaypoint, "usv_msgs", "RouteWaypoint", "../msg/RouteWaypoint.msg", []);
impl RouteWaypoint {
    pub const GEOMETRY_LOXODROME: u8 = 0;
    pub const GEOMETRY_ORTHODROME: u8 = 1;
}

/// `usv_msgs/msg/Route` (`plan/route`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Route {
    pub header: Header,
    pub route_name: String,
    pub source: String,
    pub seq: u32,
    pub waypoints: Vec<RouteWaypoint>,
}
crate::ros_message!(Route, "usv_msgs", "Route", "../msg/Route.msg", [Header, RouteWaypoint]);

/// `usv_msgs/msg/TrajectoryPoint`: a row of a trajectory matrix.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TrajectoryPoint {
    pub latitude_rad: f64,
    pub longitude_rad: f64,
    pub course_rad: f64,
    pub speed_mps: f64,
    pub time_s: f64,
    pub rudder_rad: f64,
    pub kind: u8,
}
crate::ros_message!(TrajectoryPoint, "usv_msgs", "TrajectoryPoint", "../msg/TrajectoryPoint.msg", []);
impl TrajectoryPoint {
    pub const KIND_LEG: u8 = 0;
    pub const KIND_WHEEL_OVER: u8 = 1;
    pub const KIND_ARC: u8 = 2;
    pub const KIND_END_OF_TURN: u8 = 3;
    pub const KIND_BRAKING_START: u8 = 4;
    pub const KIND_STOP: u8 = 5;
}

/// `usv_msgs/msg/TrajectorySegment`: one trajectory matrix (leg or arc).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TrajectorySegment {
    pub kind: u8,
    pub waypoint_index: u32,
    pub points: Vec<TrajectoryPoint>,
}
crate::ros_message!(
    TrajectorySegment,
    "usv_msgs",
    "TrajectorySegment",
    "../msg/TrajectorySegment.msg",
    [TrajectoryPoint]
);
impl TrajectorySegment {
    pub const KIND_LEG: u8 = 0;
    pub const KIND_ARC: u8 = 1;
}

/// `usv_msgs/msg/TurnPlan`: the planned turn at one waypoint.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TurnPlan {
    pub waypoint_index: u32,
    pub turn_rad: f64,
    pub rudder_rad: f64,
    pub wheel_over_latitude_rad: f64,
    pub wheel_over_longitude_rad: f64,
    pub end_of_turn_latitude_rad: f64,
    pub end_of_turn_longitude_rad: f64,
    pub dt1_s: f64,
    pub dt2_s: f64,
    pub tau_s: f64,
    pub dk1_rad: f64,
    pub dk2_rad: f64,
    pub advance_m: f64,
    pub transfer_m: f64,
    pub wheel_over_distance_m: f64,
}
crate::ros_message!(TurnPlan, "usv_msgs", "TurnPlan", "../msg/TurnPlan.msg", []);

/// `usv_msgs/msg/Trajectory` (`plan/trajectory`): the plan.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Trajectory {
    pub header: Header,
    pub plan_id: String,
    pub revision: u32,
    pub start_time: Time,
    pub route_name: String,
    pub waypoints: Vec<RouteWaypoint>,
    pub segments: Vec<TrajectorySegment>,
    pub turns: Vec<TurnPlan>,
    pub draught_m: f64,
    pub passage_time_s: f64,
    pub cost_m: f64,
}
crate::ros_message!(
    Trajectory,
    "usv_msgs",
    "Trajectory",
    "../msg/Trajectory.msg",
    [Header, Time, RouteWaypoint, TrajectorySegment, TurnPlan]
);

/// `usv_msgs/msg/CurrentEstimate` (`nav/drift`): set and drift with covariance, leeway, drift angle.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CurrentEstimate {
    pub header: Header,
    pub seq: u32,
    pub initialised: bool,
    pub observable: bool,
    pub current_north_mps: f64,
    pub current_east_mps: f64,
    pub set_rad: f64,
    pub drift_mps: f64,
    pub current_covariance: [f64; 4],
    pub drift_sigma_mps: f64,
    pub set_sigma_rad: f64,
    pub leeway_rad: f64,
    pub leeway_valid: bool,
    pub drift_angle_rad: f64,
    pub drift_angle_valid: bool,
    pub course_made_good_rad: f64,
    pub speed_made_good_mps: f64,
    pub made_good_valid: bool,
    pub gnss_jumps_gated: u64,
}
crate::ros_message!(CurrentEstimate, "usv_msgs", "CurrentEstimate", "../msg/CurrentEstimate.msg", [Header]);

/// `usv_msgs/msg/Alert`: one BAM alert of the deviation alarm.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Alert {
    pub id: String,
    pub kind: u8,
    pub priority: u8,
    pub base_priority: u8,
    pub state: u8,
    pub escalated: bool,
    pub text: String,
    pub value: f64,
    pub limit: f64,
    pub raised_at: Time,
    pub changed_at: Time,
    pub acknowledged_by: String,
}
crate::ros_message!(Alert, "usv_msgs", "Alert", "../msg/Alert.msg", [Time]);
impl Alert {
    pub const KIND_DEVIATION: u8 = 0;
    pub const KIND_CROSS_TRACK: u8 = 1;
    pub const KIND_COURSE_DIFFERENCE: u8 = 2;
    pub const KIND_TIME_LAG: u8 = 3;
    pub const KIND_EARLY_COURSE_CHANGE: u8 = 4;
    pub const KIND_WHEEL_OVER: u8 = 5;
    pub const KIND_END_OF_TRACK: u8 = 6;
    pub const KIND_POSITION_LOST: u8 = 7;
    pub const KIND_HEADING_LOST: u8 = 8;
    pub const KIND_LOG_LOST: u8 = 9;
    pub const KIND_STALE_PLAN: u8 = 10;
    pub const KIND_TRACK_CONTROL: u8 = 11;
    pub const KIND_DEAD_RECKONING: u8 = 12;
    pub const KIND_LINK_LOST: u8 = 13;
    pub const KIND_DANGEROUS_TARGET: u8 = 14;
    pub const KIND_LOST_TARGET: u8 = 15;
    pub const KIND_SHALLOW_WATER: u8 = 16;
    pub const KIND_DEPTH_TREND: u8 = 17;
    pub const KIND_POSITION_INTEGRITY: u8 = 18;
    pub const KIND_POSITION_DISAGREEMENT: u8 = 19;
    pub const KIND_SWEPT_PATH: u8 = 20;
    pub const KIND_PLAN_REFUSED: u8 = 21;
    pub const PRIORITY_CAUTION: u8 = 0;
    pub const PRIORITY_WARNING: u8 = 1;
    pub const PRIORITY_ALARM: u8 = 2;
    pub const STATE_ACTIVE_UNACKNOWLEDGED: u8 = 0;
    pub const STATE_ACTIVE_SILENCED: u8 = 1;
    pub const STATE_ACTIVE_ACKNOWLEDGED: u8 = 2;
    pub const STATE_RECTIFIED_UNACKNOWLEDGED: u8 = 3;
    pub const STATE_NORMAL: u8 = 4;
}

/// `usv_msgs/msg/AlertList` (`alarms/state`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AlertList {
    pub header: Header,
    pub plan_id: String,
    pub plan_revision: u32,
    pub alerts: Vec<Alert>,
}
crate::ros_message!(AlertList, "usv_msgs", "AlertList", "../msg/AlertList.msg", [Header, Alert]);

/// `usv_msgs/msg/AlarmAck` (`shore/alarm_ack`, `alarms/ack`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AlarmAck {
    pub header: Header,
    pub alert_id: String,
    pub by: String,
    pub seq: u32,
    pub action: u8,
}
crate::ros_message!(AlarmAck, "usv_msgs", "AlarmAck", "../msg/AlarmAck.msg", [Header]);
impl AlarmAck {
    pub const ACTION_ACKNOWLEDGE: u8 = 0;
    pub const ACTION_SILENCE: u8 = 1;
}

/// `usv_msgs/msg/ControlCommand` (`shore/command`, `control/command`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ControlCommand {
    pub header: Header,
    pub post_id: String,
    pub seq: u32,
    pub mode: u8,
    pub heading_rad: f64,
    pub rudder_rad: f64,
    pub plan_id: String,
    pub plan_revision: u32,
}
crate::ros_message!(ControlCommand, "usv_msgs", "ControlCommand", "../msg/ControlCommand.msg", [Header]);
impl ControlCommand {
    pub const MODE_STOP: u8 = 0;
    pub const MODE_MANUAL: u8 = 1;
    pub const MODE_HEADING: u8 = 2;
    pub const MODE_TRACK: u8 = 3;
}

/// `usv_msgs/msg/HeadingOrder` (`control/heading_order`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct HeadingOrder {
    pub header: Header,
    pub seq: u32,
    pub mode: u8,
    pub valid: bool,
    pub heading_rad: f64,
    pub rate_of_turn_radps: f64,
    pub rudder_limit_rad: f64,
}
crate::ros_message!(HeadingOrder, "usv_msgs", "HeadingOrder", "../msg/HeadingOrder.msg", [Header]);

/// `usv_msgs/msg/RudderOrder` (`control/rudder_order`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RudderOrder {
    pub header: Header,
    pub seq: u32,
    pub mode: u8,
    pub rudder_rad: f64,
    pub rudder_limit_rad: f64,
    pub rudder_rate_limit_radps: f64,
}
crate::ros_message!(RudderOrder, "usv_msgs", "RudderOrder", "../msg/RudderOrder.msg", [Header]);

/// `usv_msgs/msg/ControlStatus` (`control/status`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ControlStatus {
    pub header: Header,
    pub seq: u32,
    pub mode: u8,
    pub mode_reason: String,
    pub commanded_by: String,
    pub position_source: u8,
    pub dead_reckoning_s: f64,
    pub heading_valid: bool,
    pub plan_id: String,
    pub plan_revision: u32,
    pub track_valid: bool,
    pub segment_index: u32,
    pub segment_kind: u8,
    pub point_index: u32,
    pub waypoint_index: u32,
    pub xte_m: f64,
    pub along_track_m: f64,
    pub time_ahead_s: f64,
    pub distance_to_wheel_over_m: f64,
    pub time_to_wheel_over_s: f64,
    pub track_course_rad: f64,
    pub feed_forward_rad: f64,
    pub drift_correction_rad: f64,
    pub cross_track_correction_rad: f64,
    pub integral_rad: f64,
    pub drift_angle_rad: f64,
    pub heading_order_rad: f64,
    pub heading_order_valid: bool,
    pub rudder_order_rad: f64,
}
crate::ros_message!(ControlStatus, "usv_msgs", "ControlStatus", "../msg/ControlStatus.msg", [Header]);
impl ControlStatus {
    pub const MODE_STOP: u8 = 0;
    pub const MODE_MANUAL: u8 = 1;
    pub const MODE_HEADING: u8 = 2;
    pub const MODE_TRACK: u8 = 3;
    pub const POSITION_NONE: u8 = 0;
    pub const POSITION_GNSS: u8 = 1;
    pub const POSITION_DEAD_RECKONING: u8 = 2;
}

/// `usv_msgs/msg/TrackDeviation` (`alarms/deviation`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TrackDeviation {
    pub header: Header,
    pub plan_id: String,
    pub plan_revision: u32,
    pub plan_time_s: f64,
    pub planned_latitude_rad: f64,
    pub planned_longitude_rad: f64,
    pub planned_course_rad: f64,
    pub planned_speed_mps: f64,
    pub observed_latitude_rad: f64,
    pub observed_longitude_rad: f64,
    pub distance_m: f64,
    pub direction_rad: f64,
    pub allowed_m: f64,
    pub track_valid: bool,
    pub xte_m: f64,
    pub port_limit_m: f64,
    pub starboard_limit_m: f64,
    pub along_track_m: f64,
    pub planned_along_track_m: f64,
    pub time_ahead_s: f64,
    pub course_difference_rad: f64,
    pub course_valid: bool,
    pub segment_index: u32,
    pub waypoint_index: u32,
}
crate::ros_message!(TrackDeviation, "usv_msgs", "TrackDeviation", "../msg/TrackDeviation.msg", [Header]);

/// `usv_msgs/msg/ShoreHeartbeat` (`shore/heartbeat`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ShoreHeartbeat {
    pub header: Header,
    pub post_id: String,
    pub seq: u32,
    pub echo_seq: u32,
    pub echo_stamp: Time,
    pub echo_hold_s: f64,
    pub synchronised: bool,
    pub plan_id: String,
    pub plan_revision: u32,
    pub alerts_stamp: Time,
    pub round_trip_s: f64,
    pub loss_ratio: f64,
}
crate::ros_message!(ShoreHeartbeat, "usv_msgs", "ShoreHeartbeat", "../msg/ShoreHeartbeat.msg", [Header, Time]);

/// `usv_msgs/msg/LinkPeer`: one shore post in a vessel heartbeat.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LinkPeer {
    pub post_id: String,
    pub last_seq: u32,
    pub last_stamp: Time,
    pub age_s: f64,
    pub echo_hold_s: f64,
    pub alive: bool,
    pub synchronised: bool,
    pub round_trip_s: f64,
    pub loss_ratio: f64,
}
crate::ros_message!(LinkPeer, "usv_msgs", "LinkPeer", "../msg/LinkPeer.msg", [Time]);

/// `usv_msgs/msg/VesselHeartbeat` (`vessel/heartbeat`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct VesselHeartbeat {
    pub header: Header,
    pub seq: u32,
    pub command_holder: String,
    pub handover_to: String,
    pub link_state: u8,
    pub minimal_risk_condition: u8,
    pub minimal_risk_active: bool,
    pub minimal_risk_text: String,
    pub plan_id: String,
    pub plan_revision: u32,
    pub alerts_stamp: Time,
    pub mode: u8,
    pub status_seq: u32,
    pub peers: Vec<LinkPeer>,
}
crate::ros_message!(
    VesselHeartbeat,
    "usv_msgs",
    "VesselHeartbeat",
    "../msg/VesselHeartbeat.msg",
    [Header, Time, LinkPeer]
);
impl VesselHeartbeat {
    pub const LINK_UP: u8 = 0;
    pub const LINK_LOST: u8 = 1;
    pub const MRC_CONTINUE_TO_WAYPOINT: u8 = 0;
    pub const MRC_HEADING_HOLD: u8 = 1;
    pub const MRC_STOP: u8 = 2;
}

/// `usv_msgs/msg/CommandAuthority` (`shore/authority`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CommandAuthority {
    pub header: Header,
    pub post_id: String,
    pub seq: u32,
    pub action: u8,
    pub to_post_id: String,
}
crate::ros_message!(CommandAuthority, "usv_msgs", "CommandAuthority", "../msg/CommandAuthority.msg", [Header]);
impl CommandAuthority {
    pub const ACTION_TAKE: u8 = 0;
    pub const ACTION_RELEASE: u8 = 1;
    pub const ACTION_HAND_OVER: u8 = 2;
    pub const ACTION_ACCEPT: u8 = 3;
}

/// `usv_msgs/msg/CommandResult` (`vessel/command_result`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CommandResult {
    pub header: Header,
    pub post_id: String,
    pub seq: u32,
    pub topic: u8,
    pub accepted: bool,
    pub reason: String,
}
crate::ros_message!(CommandResult, "usv_msgs", "CommandResult", "../msg/CommandResult.msg", [Header]);
impl CommandResult {
    pub const TOPIC_COMMAND: u8 = 0;
    pub const TOPIC_AUTHORITY: u8 = 1;
    pub const TOPIC_ALARM_ACK: u8 = 2;
    pub const TOPIC_ROUTE: u8 = 3;
}

/// `usv_msgs/msg/AlertCondition` (`alarms/conditions`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AlertCondition {
    pub header: Header,
    pub source: String,
    pub id: String,
    pub kind: u8,
    pub priority: u8,
    pub active: bool,
    pub text: String,
    pub value: f64,
    pub limit: f64,
}
crate::ros_message!(AlertCondition, "usv_msgs", "AlertCondition", "../msg/AlertCondition.msg", [Header]);

/// `usv_msgs/msg/TrafficTarget`: one AIS target of the traffic picture.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TrafficTarget {
    pub mmsi: u32,
    pub name: String,
    pub call_sign: String,
    pub ship_type: u8,
    pub length_m: f64,
    pub beam_m: f64,
    pub ais_class: u8,
    pub navigation_status: u8,
    pub latitude_rad: f64,
    pub longitude_rad: f64,
    pub course_rad: f64,
    pub speed_mps: f64,
    pub course_source: u8,
    pub heading_valid: bool,
    pub heading_rad: f64,
    pub age_s: f64,
    pub lost: bool,
    pub lost_warning: bool,
    pub relative_valid: bool,
    pub range_m: f64,
    pub bearing_rad: f64,
    pub relative_course_rad: f64,
    pub relative_speed_mps: f64,
    pub cpa_valid: bool,
    pub cpa_m: f64,
    pub tcpa_s: f64,
    pub dangerous: bool,
    pub advice_valid: bool,
    pub manoeuvre_needed: bool,
    pub goal_m: f64,
    pub turn_rudder_rad: f64,
    pub starboard_valid: bool,
    pub starboard_alteration_rad: f64,
    pub starboard_course_rad: f64,
    pub starboard_turn_time_s: f64,
    pub starboard_cpa_m: f64,
    pub starboard_tcpa_s: f64,
    pub starboard_conflicts: Vec<u32>,
    pub port_valid: bool,
    pub port_alteration_rad: f64,
    pub port_course_rad: f64,
    pub port_turn_time_s: f64,
    pub port_cpa_m: f64,
    pub port_tcpa_s: f64,
    pub port_conflicts: Vec<u32>,
    pub reduced_speed_valid: bool,
    pub reduced_speed_mps: f64,
    pub reduced_speed_time_constant_s: f64,
    pub reduced_speed_cpa_m: f64,
    pub reduced_speed_tcpa_s: f64,
    pub reduced_speed_conflicts: Vec<u32>,
}
crate::ros_message!(TrafficTarget, "usv_msgs", "TrafficTarget", "../msg/TrafficTarget.msg", []);
impl TrafficTarget {
    pub const CLASS_A: u8 = 0;
    pub const CLASS_B: u8 = 1;
    pub const COURSE_OVER_GROUND: u8 = 0;
    pub const COURSE_HEADING: u8 = 1;
    pub const COURSE_STATIONARY: u8 = 2;
}

/// `usv_msgs/msg/TrafficPicture` (`traffic/targets`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TrafficPicture {
    pub header: Header,
    pub seq: u32,
    pub own_valid: bool,
    pub own_latitude_rad: f64,
    pub own_longitude_rad: f64,
    pub own_course_rad: f64,
    pub own_speed_mps: f64,
    pub velocity_source: u8,
    pub cpa_limit_m: f64,
    pub tcpa_limit_s: f64,
    pub cpa_hysteresis_m: f64,
    pub tcpa_hysteresis_s: f64,
    pub tracked_count: u32,
    pub targets: Vec<TrafficTarget>,
}
crate::ros_message!(TrafficPicture, "usv_msgs", "TrafficPicture", "../msg/TrafficPicture.msg", [Header, TrafficTarget]);
impl TrafficPicture {
    pub const VELOCITY_NONE: u8 = 0;
    pub const VELOCITY_OVER_GROUND: u8 = 1;
    pub const VELOCITY_THROUGH_WATER: u8 = 2;
}

/// Every `usv_msgs` type, for tests that check the `.msg` files and the build list.
pub fn all_types() -> Vec<crate::TypeInfo> {
    use crate::RosMessage;
    vec![
        AisTarget::type_info(),
        AlarmAck::type_info(),
        Alert::type_info(),
        AlertCondition::type_info(),
        AlertList::type_info(),
        CgState::type_info(),
        CommandAuthority::type_info(),
        CommandResult::type_info(),
        ControlCommand::type_info(),
        ControlStatus::type_info(),
        CurrentEstimate::type_info(),
        Depth::type_info(),
        GnssVelocity::type_info(),
        Heading::type_info(),
        HeadingOrder::type_info(),
        HullPoint::type_info(),
        LinkPeer::type_info(),
        NmeaSentence::type_info(),
        Route::type_info(),
        RouteWaypoint::type_info(),
        Rudder::type_info(),
        RudderOrder::type_info(),
        SensorHealth::type_info(),
        SensorStream::type_info(),
        ShoreHeartbeat::type_info(),
        TrackDeviation::type_info(),
        TrafficPicture::type_info(),
        TrafficTarget::type_info(),
        Trajectory::type_info(),
        TrajectoryPoint::type_info(),
        TrajectorySegment::type_info(),
        TurnPlan::type_info(),
        VesselHeartbeat::type_info(),
        WaterCurrent::type_info(),
        WaterSpeed::type_info(),
        Wind::type_info(),
    ]
}
