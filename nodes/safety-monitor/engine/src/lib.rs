//! The safety monitor, as an engine: `step(input, now) -> outputs`.
//!
//! Issue "Safety monitors": seed 001 ends with what motion control of an
//! uncrewed ship still needs — automatic warning of grounding, monitoring of
//! the width of the manoeuvring strip; seed 004 names the radial position
//! error against a limit, the channel width B_k and the least distance d_min
//! from the ship's side to the channel edge. No DDS, no async, no clock.
//!
//! | id | kind | priority | raised when | clears when |
//! |---|---|---|---|---|
//! | `shallow_water` | SHALLOW_WATER | alarm | median of the last `median_samples` soundings under the keel < safety depth | ≥ safety depth + `shallow_hysteresis_m` |
//! | `depth_trend` | DEPTH_TREND | warning | the robust line of the last `trend_window_s` falls, significantly (slope + 2σ < 0), and reaches the safety depth within `trend_horizon_s` | not falling, or beyond the horizon + `trend_hysteresis_s` |
//! | `depth_lost` | SHALLOW_WATER | caution | no sounding accepted for `depth_timeout_s` | a sounding |
//! | `position_integrity` | POSITION_INTEGRITY | alarm | 95 % radial error > `radial_error_limit_m`, or the fix has no usable quality (no fix, covariance unknown or invalid), or no fix for `fix_timeout_s` | ≤ limit − hysteresis with a usable fix |
//! | `position_disagreement` | POSITION_DISAGREEMENT | alarm | GNSS − dead reckoning > the limit that grows with the dead-reckoning time | < limit − `hysteresis_m` |
//! | `swept_path` | SWEPT_PATH | warning | live: margin of the swept strip to either channel edge < d_min | ≥ d_min + hysteresis on both sides, or outside any channel |
//! | `swept_path/<WP>` | SWEPT_PATH | warning | predicted in the next turn of the plan (at WP): least margin over its arc < d_min | ≥ d_min + hysteresis, or the turn is passed |
//!
//! The models are in the modules: [`depth`] (depth under the keel, the
//! spike filter, the robust trend), [`integrity`] (the exact 95 % radius of
//! the bivariate normal), [`dead_reckoning`] (log + gyro + current, and the
//! growing limit), [`swept`] (hull outline, straight and turning extents,
//! the [`Channel`] trait).
//!
//! Choices:
//! - Everything is evaluated at [`Input::Tick`] (the node: 1 Hz); the other
//!   inputs update the state. The dead reckoning is integrated at every input.
//! - Conditions go out on `alarms/conditions` ([`Output::Condition`]) when
//!   they change and the active ones again every `condition_refresh_s`, as
//!   vessel-link and the traffic monitor do; the deviation alarm's alert
//!   list owns their BAM states.
//! - A condition whose input has gone stale keeps its state (an active one
//!   is re-sent with "last state held"): a monitor must not clear an alarm
//!   because its sensor fell silent. The staleness is a condition of its own
//!   (`depth_lost`; `position_integrity` for the GNSS) or another monitor's
//!   (the deviation alarm's `position_lost`, `heading_lost`, `log_lost`).
//! - The stale echo sounder is a **caution** condition (`depth_lost`, kind
//!   SHALLOW_WATER: the monitoring it takes away; Alert.msg has no
//!   depth-lost kind), and `Status.depth.sounder_stale` for /diagnostics: in
//!   deep water many sounders lose the bottom for good, which must not be
//!   a warning.
//! - The safety depth is the parameter only: `Trajectory` carries no
//!   per-leg data beyond what `RouteWaypoint` has (speed, turn radius, XTD
//!   limits, geometry) — the RTZ leg's `safetyDepth` the planner's RTZ
//!   reader knows is not on the wire.
//! - Bad input is refused and counted by [`Rejection`]; never a panic.
//!
//! The node around it converts each message to an [`Input`], calls
//! [`Engine::step`] with its one clock, ticks it once a second and
//! publishes what comes out:
//!
//! ```
//! use safety_monitor_engine::{Engine, Input, Output, Params};
//! use usv_msgs::builtin_interfaces::Time;
//! use usv_msgs::usv::Depth;
//!
//! let mut engine = Engine::new(Params::default()).expect("the defaults are valid");
//! let now = Time { sec: 1_765_000_000, nanosec: 0 };
//! let sounding = Depth { below_transducer_m: 9.6, below_keel_m: 1.1, below_keel_valid: true, ..Depth::default() };
//! engine.step(Input::Depth(sounding), now);
//! for out in engine.step(Input::Tick, now) {
//!     match out {
//!         Output::Condition(c) => assert!(!c.active || c.id != "shallow_water"), // to alarms/conditions
//!         Output::Status(s) => assert_eq!(s.depth.under_keel_m, Some(1.1)), // to /diagnostics: s.key_values()
//!         Output::Event { .. } => {}                                          // to the log
//!     }
//! }
//! ```

pub mod dead_reckoning;
pub mod depth;
pub mod integrity;
pub mod params;
pub mod swept;

pub use depth::Trend;
pub use params::{DeadReckoningParams, DepthParams, HullParams, Params, ParamsError, PositionParams, SweptPathParams};
pub use swept::{Channel, CrossSection, Extent, HullOutline};

use dead_reckoning::{CurrentSample, DeadReckoning, HeadingSample, LogSample, Velocity, secs};
use nalgebra::Vector3;
use std::collections::{BTreeMap, VecDeque};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::diagnostic_msgs::{DiagnosticStatus, KeyValue};
use usv_msgs::sensor_msgs::NavSatFix;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{
    Alert, AlertCondition, CgState, CurrentEstimate, Depth, Heading, Trajectory, TrajectorySegment, WaterSpeed,
};
use usv_navmath::angle::{angle_diff, interpolate_angle, wrap_2pi};
use usv_navmath::geodetic::{ned_between, offset_ned};
use usv_navmath::rhumb::rhumb_inverse;
use usv_navmath::{Ellipsoid, GeoPoint};
use usv_plan::Plan;

/// `AlertCondition.source` of this node.
pub const SOURCE: &str = "safety_monitor";
pub const ID_SHALLOW_WATER: &str = "shallow_water";
pub const ID_DEPTH_TREND: &str = "depth_trend";
pub const ID_DEPTH_LOST: &str = "depth_lost";
pub const ID_POSITION_INTEGRITY: &str = "position_integrity";
pub const ID_POSITION_DISAGREEMENT: &str = "position_disagreement";
pub const ID_SWEPT_PATH: &str = "swept_path";

/// The id of the predicted swept-path condition of the turn at waypoint
/// `name` (`swept_path/WP3`), within the alert list's 64 bytes.
pub fn swept_path_turn_id(name: &str, waypoint: usize) -> String {
    if name.is_empty() || name.len() > 48 {
        format!("{ID_SWEPT_PATH}/WP{waypoint}")
    } else {
        format!("{ID_SWEPT_PATH}/{name}")
    }
}

const WGS84: Ellipsoid = Ellipsoid::WGS84;
/// A log or ground speed beyond this is not a ship's \[m/s\].
const MAX_SPEED_MPS: f64 = 40.0;
/// A current beyond this is not one \[m/s\] (about 20 kn).
const MAX_CURRENT_MPS: f64 = 10.0;
/// The soundings kept, at most (a 20 Hz sounder over 10 min).
const MAX_SOUNDINGS: usize = 12_000;
/// Standard errors of the slope by which a trend must be negative (≈ 95 %).
const TREND_SIGNIFICANCE: f64 = 2.0;
/// A hull point farther than this from the CG is not one \[m\].
const MAX_HULL_OFFSET_M: f64 = 500.0;

/// What the engine is given.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// The echo sounder (`sensors/depth`).
    Depth(Depth),
    /// A GNSS fix (`nav/cg/fix`, or `sensors/gnss/fix` with
    /// `dead_reckoning.fix_point_body_m` set to the antenna's lever arm).
    Fix(Box<NavSatFix>),
    /// The CG (`nav/cg`): position, COG, drift angle, rate of turn, hull points.
    Cg(Box<CgState>),
    /// The log (`sensors/water_speed`).
    WaterSpeed(WaterSpeed),
    /// The gyro (`sensors/heading`).
    Heading(Heading),
    /// The current estimate (`nav/drift`).
    Current(Box<CurrentEstimate>),
    /// The plan in force (`plan/trajectory`).
    Trajectory(Box<Trajectory>),
    /// Evaluate now (the node: 1 Hz).
    Tick,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    Info,
    Warning,
}

/// What the engine returns.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// To the alert list (`alarms/conditions`).
    Condition(AlertCondition),
    /// At every tick, for /diagnostics.
    Status(Box<Status>),
    /// For the log.
    Event { level: Level, text: String },
}

/// Why an input was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Rejection {
    /// A depth not finite.
    DepthNotFinite,
    /// Below the transducer < 0.
    DepthNegative,
    /// Exactly 0 m below the transducer: the sounder's "no bottom".
    DepthBottomLost,
    /// Deeper than `max_depth_m`, or a keel offset beyond a draught.
    DepthOutOfRange,
    /// No depth under the keel in the sample and no transducer depth and
    /// draught to compute it.
    DepthNoKeelReference,
    /// Stamped before the last accepted sounding.
    DepthOutOfOrder,
    /// Latitude, longitude not finite or out of range.
    FixInvalidPosition,
    /// NavSatStatus without a fix (STATUS_NO_FIX, STATUS_UNKNOWN).
    FixNoFix,
    /// Stamped before the last accepted fix.
    FixOutOfOrder,
    /// COVARIANCE_TYPE_UNKNOWN (or a covariance of zeros): the fix has no
    /// quality; refused for the integrity estimate (its position is still
    /// compared with the dead reckoning, never restarted from).
    CovarianceUnknown,
    /// A covariance not finite, negative, asymmetric, not positive
    /// semi-definite, or of an unknown type code (as unknown otherwise).
    CovarianceInvalid,
    /// A heading not finite.
    HeadingInvalid,
    /// A log speed not finite or beyond 40 m/s.
    LogInvalid,
    /// A current estimate not initialised, not finite or implausible.
    CurrentInvalid,
    /// A CG state without a fix, position out of range, or values not finite.
    CgInvalid,
    /// Hull points of a CG state left out (offsets not finite or beyond 500 m).
    HullPointInvalid,
    /// A trajectory that cannot be followed (`usv_plan::Plan::from_msg`).
    PlanInvalid,
}

impl Rejection {
    pub fn as_str(self) -> &'static str {
        match self {
            Rejection::DepthNotFinite => "depth_not_finite",
            Rejection::DepthNegative => "depth_negative",
            Rejection::DepthBottomLost => "depth_bottom_lost",
            Rejection::DepthOutOfRange => "depth_out_of_range",
            Rejection::DepthNoKeelReference => "depth_no_keel_reference",
            Rejection::DepthOutOfOrder => "depth_out_of_order",
            Rejection::FixInvalidPosition => "fix_invalid_position",
            Rejection::FixNoFix => "fix_no_fix",
            Rejection::FixOutOfOrder => "fix_out_of_order",
            Rejection::CovarianceUnknown => "covariance_unknown",
            Rejection::CovarianceInvalid => "covariance_invalid",
            Rejection::HeadingInvalid => "heading_invalid",
            Rejection::LogInvalid => "log_invalid",
            Rejection::CurrentInvalid => "current_invalid",
            Rejection::CgInvalid => "cg_invalid",
            Rejection::HullPointInvalid => "hull_point_invalid",
            Rejection::PlanInvalid => "plan_invalid",
        }
    }
}

/// What became of the inputs since start.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Counters {
    pub soundings: u64,
    pub fixes: u64,
    pub cg_states: u64,
    pub headings: u64,
    pub logs: u64,
    pub currents: u64,
    pub plans: u64,
    /// Dead-reckoning restarts from an agreeing fix (and starts).
    pub dead_reckoning_restarts: u64,
    /// Refused inputs, by reason.
    pub rejected: BTreeMap<Rejection, u64>,
}

impl Counters {
    pub fn rejected_total(&self) -> u64 {
        self.rejected.values().sum()
    }
}

/// The state of the monitor at a tick, for /diagnostics.
#[derive(Debug, Clone, PartialEq)]
pub struct Status {
    pub stamp: Time,
    pub depth: DepthStatus,
    pub position: PositionStatus,
    pub swept_path: SweptStatus,
    /// Ids of the active conditions.
    pub active: Vec<String>,
    pub counters: Counters,
}

impl Status {
    /// `DiagnosticStatus.level`: ERROR while an alarm is active, WARN while
    /// a warning or caution is, or the sounder, the fix or the dead
    /// reckoning is missing; OK otherwise.
    pub fn level(&self) -> u8 {
        let alarms = [ID_SHALLOW_WATER, ID_POSITION_INTEGRITY, ID_POSITION_DISAGREEMENT];
        if self.active.iter().any(|id| alarms.contains(&id.as_str())) {
            DiagnosticStatus::ERROR
        } else if !self.active.is_empty()
            || self.depth.sounder_stale
            || self.position.fix_age_s.is_none()
            || self.position.dead_reckoning.is_none()
        {
            DiagnosticStatus::WARN
        } else {
            DiagnosticStatus::OK
        }
    }

    /// One line for people.
    pub fn message(&self) -> String {
        if self.active.is_empty() {
            "no condition active".into()
        } else {
            format!("active: {}", self.active.join(", "))
        }
    }

    /// The figures and counters as `/diagnostics` key/values (SI units in
    /// the keys; empty for a figure not known).
    pub fn key_values(&self) -> Vec<KeyValue> {
        let opt = |v: Option<f64>| v.map_or_else(String::new, |x| format!("{x:.3}"));
        let d = &self.depth;
        let p = &self.position;
        let dr = p.dead_reckoning.as_ref();
        let live = self.swept_path.live.as_ref();
        let pred = self.swept_path.predicted.as_ref();
        let worst = pred.and_then(|t| t.worst.as_ref());
        let c = &self.counters;
        let mut v = vec![
            KeyValue::new("under_keel_m", opt(d.under_keel_m)),
            KeyValue::new("filtered_under_keel_m", opt(d.filtered_under_keel_m)),
            KeyValue::new("safety_depth_m", format!("{:.3}", d.safety_depth_m)),
            KeyValue::new("depth_slope_mps", opt(d.trend.map(|t| t.slope_mps))),
            KeyValue::new("time_to_safety_depth_s", opt(d.time_to_safety_depth_s)),
            KeyValue::new("sounder_age_s", opt(d.sounder_age_s)),
            KeyValue::new("sounder_stale", d.sounder_stale),
            KeyValue::new("fix_age_s", opt(p.fix_age_s)),
            KeyValue::new("fix_status", p.fix_status),
            KeyValue::new("covariance_type", p.covariance_type),
            KeyValue::new("radial_error_95_m", opt(p.radial_error_95_m)),
            KeyValue::new("radial_error_limit_m", format!("{:.3}", p.radial_error_limit_m)),
            KeyValue::new("dead_reckoning_age_s", opt(dr.map(|r| r.age_s))),
            KeyValue::new("dead_reckoning_current_used", dr.is_some_and(|r| r.current_used)),
            KeyValue::new("gnss_minus_dead_reckoning_m", opt(dr.and_then(|r| r.disagreement_m))),
            KeyValue::new("disagreement_limit_m", opt(dr.and_then(|r| r.limit_m))),
            KeyValue::new("channel_configured", self.swept_path.channel_configured),
            KeyValue::new("swept_port_m", opt(live.map(|l| l.extent.port_m))),
            KeyValue::new("swept_starboard_m", opt(live.map(|l| l.extent.starboard_m))),
            KeyValue::new("port_margin_m", opt(live.and_then(|l| l.port_margin_m))),
            KeyValue::new("starboard_margin_m", opt(live.and_then(|l| l.starboard_margin_m))),
            KeyValue::new("next_turn", pred.map_or("", |t| t.turn.as_str())),
            KeyValue::new("next_turn_min_radius_m", opt(pred.map(|t| t.min_radius_m))),
            KeyValue::new("next_turn_port_margin_m", opt(worst.map(|w| w.port_margin_m))),
            KeyValue::new("next_turn_starboard_margin_m", opt(worst.map(|w| w.starboard_margin_m))),
            KeyValue::new("soundings", c.soundings),
            KeyValue::new("fixes", c.fixes),
            KeyValue::new("cg_states", c.cg_states),
            KeyValue::new("headings", c.headings),
            KeyValue::new("logs", c.logs),
            KeyValue::new("currents", c.currents),
            KeyValue::new("plans", c.plans),
            KeyValue::new("dead_reckoning_restarts", c.dead_reckoning_restarts),
            KeyValue::new("rejected", c.rejected_total()),
        ];
        v.extend(c.rejected.iter().map(|(why, n)| KeyValue::new(format!("rejected_{}", why.as_str()), n)));
        v
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct DepthStatus {
    /// The last accepted sounding under the keel \[m\].
    pub under_keel_m: Option<f64>,
    /// The median the shallow-water test uses \[m\].
    pub filtered_under_keel_m: Option<f64>,
    pub safety_depth_m: f64,
    pub trend: Option<Trend>,
    /// When the trend reaches the safety depth \[s from now\].
    pub time_to_safety_depth_s: Option<f64>,
    /// Since the last accepted sounding \[s\].
    pub sounder_age_s: Option<f64>,
    pub sounder_stale: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct PositionStatus {
    /// Since the last accepted fix \[s\].
    pub fix_age_s: Option<f64>,
    /// Of the last accepted fix: NavSatStatus.status, covariance type.
    pub fix_status: i8,
    pub covariance_type: u8,
    /// 95 % radial error of the last fix \[m\]; `None` without usable quality.
    pub radial_error_95_m: Option<f64>,
    pub radial_error_limit_m: f64,
    pub dead_reckoning: Option<DeadReckoningStatus>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct DeadReckoningStatus {
    /// The CG dead-reckoned to the tick.
    pub position: GeoPoint,
    /// Since the restart \[s\].
    pub age_s: f64,
    pub current_used: bool,
    /// Of the last fix compared: its distance from the dead reckoning and
    /// the limit then \[m\].
    pub disagreement_m: Option<f64>,
    pub limit_m: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SweptStatus {
    pub channel_configured: bool,
    pub live: Option<LiveSwept>,
    pub predicted: Option<PredictedTurn>,
}

/// The strip swept now.
#[derive(Debug, Clone, PartialEq)]
pub struct LiveSwept {
    pub extent: Extent,
    /// The drift angle used \[rad\] (COG − heading, + set to starboard).
    pub drift_angle_rad: f64,
    /// The CG's radius of turn (SOG / rate of turn) when turning \[m\].
    pub turning_radius_m: Option<f64>,
    /// The channel here (`None`: outside, or no channel).
    pub edges: Option<CrossSection>,
    /// Edge distance − extent, each side \[m\].
    pub port_margin_m: Option<f64>,
    pub starboard_margin_m: Option<f64>,
}

/// The strip predicted in the next turn of the plan.
#[derive(Debug, Clone, PartialEq)]
pub struct PredictedTurn {
    /// The waypoint's name ("WP3") and index.
    pub turn: String,
    pub waypoint: usize,
    pub to_starboard: bool,
    /// Least radius of the CG's planned arc \[m\], and the drift angle of
    /// the turn model there \[rad\].
    pub min_radius_m: f64,
    pub drift_angle_rad: f64,
    /// The largest extent each side over the arc.
    pub extent: Extent,
    /// The arc point with the least margin, when a channel is charted there.
    pub worst: Option<ArcMargin>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ArcMargin {
    /// The CG on the plan there, and its plan time \[s\].
    pub position: GeoPoint,
    pub plan_time_s: f64,
    pub extent: Extent,
    pub edges: CrossSection,
    pub port_margin_m: f64,
    pub starboard_margin_m: f64,
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Condition {
    active: bool,
    sent: Option<Time>,
}

/// What a condition is sent with (id, kind, priority, text, value, limit).
type Make = (String, u8, u8, String, f64, f64);

#[derive(Debug, Clone, PartialEq)]
struct FixRecord {
    time: Time,
    status: i8,
    covariance_type: u8,
    /// `None`: no usable quality.
    radial_error_95_m: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Check {
    time: Time,
    distance_m: f64,
    limit_m: f64,
}

#[derive(Debug, Clone, PartialEq)]
struct CgRecord {
    time: Time,
    state: CgState,
}

/// The safety monitor.
pub struct Engine {
    params: Params,
    channel: Option<Box<dyn Channel + Send>>,
    started: Option<Time>,
    soundings: VecDeque<(Time, f64)>,
    plan_draught_m: Option<f64>,
    fix: Option<FixRecord>,
    heading: Option<HeadingSample>,
    log: Option<LogSample>,
    current: Option<CurrentSample>,
    dr: Option<DeadReckoning>,
    check: Option<Check>,
    cg: Option<CgRecord>,
    /// The drift angle last seen on a straight course: wind and current,
    /// carried into the predicted turn.
    straight_drift_rad: f64,
    plan: Option<Plan>,
    shallow: Condition,
    trend: Condition,
    depth_lost: Condition,
    integrity: Condition,
    disagreement: Condition,
    swept_live: Condition,
    swept_turns: BTreeMap<String, Condition>,
    counters: Counters,
}

impl std::fmt::Debug for Engine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Engine")
            .field("params", &self.params)
            .field("channel", &self.channel.is_some())
            .field("counters", &self.counters)
            .finish_non_exhaustive()
    }
}

/// The receive time of a message: its stamp, unless it has none, is
/// malformed, or is later than now.
fn receive_time(stamp: Time, now: Time) -> Time {
    if stamp.is_zero() || stamp.nanosec >= 1_000_000_000 || stamp.to_nanos() > now.to_nanos() { now } else { stamp }
}

fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

impl Engine {
    /// An engine without a channel: the swept path is computed and reported,
    /// never checked.
    pub fn new(params: Params) -> Result<Engine, ParamsError> {
        params.validate()?;
        Ok(Engine {
            params,
            channel: None,
            started: None,
            soundings: VecDeque::new(),
            plan_draught_m: None,
            fix: None,
            heading: None,
            log: None,
            current: None,
            dr: None,
            check: None,
            cg: None,
            straight_drift_rad: 0.0,
            plan: None,
            shallow: Condition::default(),
            trend: Condition::default(),
            depth_lost: Condition::default(),
            integrity: Condition::default(),
            disagreement: Condition::default(),
            swept_live: Condition::default(),
            swept_turns: BTreeMap::new(),
            counters: Counters::default(),
        })
    }

    /// An engine checking the swept path against `channel`.
    pub fn with_channel(params: Params, channel: Box<dyn Channel + Send>) -> Result<Engine, ParamsError> {
        let mut e = Engine::new(params)?;
        e.channel = Some(channel);
        Ok(e)
    }

    /// Replaces the channel (new fairway data), or removes it.
    pub fn set_channel(&mut self, channel: Option<Box<dyn Channel + Send>>) {
        self.channel = channel;
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn counters(&self) -> &Counters {
        &self.counters
    }

    pub fn step(&mut self, input: Input, now: Time) -> Vec<Output> {
        let mut out = Vec::new();
        self.started.get_or_insert(now);
        self.advance_dead_reckoning(now, &mut out);
        match input {
            Input::Depth(d) => self.depth_input(&d, now),
            Input::Fix(f) => self.fix_input(&f, now, &mut out),
            Input::Cg(c) => self.cg_input(*c, now),
            Input::WaterSpeed(w) => self.log_input(&w, now),
            Input::Heading(h) => self.heading_input(&h, now),
            Input::Current(c) => self.current_input(&c, now),
            Input::Trajectory(t) => self.trajectory_input(&t, &mut out),
            Input::Tick => self.tick(now, &mut out),
        }
        out
    }

    fn reject(&mut self, why: Rejection) {
        *self.counters.rejected.entry(why).or_default() += 1;
    }

    // -- inputs ---------------------------------------------------------------

    fn draught_m(&self) -> Option<f64> {
        self.params.depth.draught_m.or(self.plan_draught_m)
    }

    fn depth_input(&mut self, d: &Depth, now: Time) {
        let p = &self.params.depth;
        let ukc = match depth::under_keel_m(d, p.transducer_depth_m, self.draught_m(), p.max_depth_m) {
            Ok(v) => v,
            Err(why) => return self.reject(why),
        };
        let time = receive_time(d.header.stamp, now);
        if self.soundings.back().is_some_and(|(t, _)| time.to_nanos() < t.to_nanos()) {
            return self.reject(Rejection::DepthOutOfOrder);
        }
        if self.soundings.len() >= MAX_SOUNDINGS {
            self.soundings.pop_front();
        }
        self.soundings.push_back((time, ukc));
        self.counters.soundings += 1;
    }

    fn heading_input(&mut self, h: &Heading, now: Time) {
        if !h.heading_rad.is_finite() {
            return self.reject(Rejection::HeadingInvalid);
        }
        self.counters.headings += 1;
        self.heading =
            Some(HeadingSample { time: receive_time(h.header.stamp, now), heading_rad: wrap_2pi(h.heading_rad) });
    }

    fn log_input(&mut self, w: &WaterSpeed, now: Time) {
        let ok = |v: f64| v.is_finite() && v.abs() < MAX_SPEED_MPS;
        if !ok(w.longitudinal_mps) || (w.transverse_valid && !ok(w.transverse_mps)) {
            return self.reject(Rejection::LogInvalid);
        }
        self.counters.logs += 1;
        self.log = Some(LogSample {
            time: receive_time(w.header.stamp, now),
            longitudinal_mps: w.longitudinal_mps,
            transverse_mps: w.transverse_valid.then_some(w.transverse_mps),
        });
    }

    fn current_input(&mut self, c: &CurrentEstimate, now: Time) {
        let cov = c.current_covariance;
        let ok = c.initialised
            && c.current_north_mps.is_finite()
            && c.current_east_mps.is_finite()
            && c.current_north_mps.hypot(c.current_east_mps) < MAX_CURRENT_MPS
            && cov.iter().all(|v| v.is_finite())
            && cov[0] >= 0.0
            && cov[3] >= 0.0
            && (!c.leeway_valid || (c.leeway_rad.is_finite() && c.leeway_rad.abs() < std::f64::consts::FRAC_PI_4));
        if !ok {
            return self.reject(Rejection::CurrentInvalid);
        }
        // An estimate's 95 % radius; a covariance that is not one counts
        // as the unknown current.
        let h = integrity::Horizontal { east_m2: cov[3], north_m2: cov[0], east_north_m2: 0.5 * (cov[1] + cov[2]) };
        let (_, l2) = h.eigenvalues();
        let r95 = if h.east_north_m2.powi(2) <= h.east_m2 * h.north_m2 * (1.0 + 1e-9) + 1e-18 && l2 >= 0.0 {
            h.radial_error_95_m()
        } else {
            self.params.dead_reckoning.unknown_current_mps
        };
        self.counters.currents += 1;
        self.current = Some(CurrentSample {
            time: receive_time(c.header.stamp, now),
            north_mps: c.current_north_mps,
            east_mps: c.current_east_mps,
            r95_mps: r95,
            leeway_rad: c.leeway_valid.then_some(c.leeway_rad),
        });
    }

    fn cg_input(&mut self, mut s: CgState, now: Time) {
        let position = GeoPoint::new(s.latitude_rad, s.longitude_rad, 0.0);
        let velocity_ok = !s.velocity_valid
            || (s.course_over_ground_rad.is_finite()
                && s.speed_over_ground_mps.is_finite()
                && (0.0..MAX_SPEED_MPS).contains(&s.speed_over_ground_mps)
                && s.drift_angle_rad.is_finite());
        // NavSatStatus STATUS_NO_FIX = −1.
        if !position.is_valid() || s.fix_status < 0 || !s.heading_rad.is_finite() || !velocity_ok {
            return self.reject(Rejection::CgInvalid);
        }
        if s.rate_of_turn_valid && !s.rate_of_turn_radps.is_finite() {
            s.rate_of_turn_valid = false;
        }
        let time = receive_time(s.header.stamp, now);
        if self.cg.as_ref().is_some_and(|c| time.to_nanos() < c.time.to_nanos()) {
            return self.reject(Rejection::CgInvalid);
        }
        let before = s.hull_points.len();
        s.hull_points.retain(|h| h.offset_body_m.iter().all(|v| v.is_finite() && v.abs() <= MAX_HULL_OFFSET_M));
        for _ in s.hull_points.len()..before {
            self.reject(Rejection::HullPointInvalid);
        }
        self.counters.cg_states += 1;
        self.cg = Some(CgRecord { time, state: s });
    }

    fn trajectory_input(&mut self, t: &Trajectory, out: &mut Vec<Output>) {
        match Plan::from_msg(&WGS84, t) {
            Ok(plan) => {
                self.counters.plans += 1;
                self.plan_draught_m = (t.draught_m.is_finite() && t.draught_m > 0.0).then_some(t.draught_m);
                out.push(Output::Event {
                    level: Level::Info,
                    text: format!(
                        "plan {} revision {} in force: {} turns",
                        plan.plan_id,
                        plan.revision,
                        plan.turns.len()
                    ),
                });
                self.plan = Some(plan);
            }
            Err(why) => {
                self.reject(Rejection::PlanInvalid);
                self.plan = None;
                out.push(Output::Event {
                    level: Level::Warning,
                    text: format!("plan refused ({why}): no swept-path prediction"),
                });
            }
        }
    }

    // -- dead reckoning -------------------------------------------------------

    /// The dead-reckoning velocity at `now`, when the heading and the log
    /// are fresh.
    fn velocity(&self, now: Time) -> Option<Velocity> {
        let p = &self.params.dead_reckoning;
        let fresh = |t: Time, limit: f64| secs(now, t) <= limit;
        let heading = self.heading.filter(|h| fresh(h.time, p.input_timeout_s))?;
        let log = self.log.filter(|l| fresh(l.time, p.input_timeout_s))?;
        let current = self.current.filter(|c| p.use_current_estimate && fresh(c.time, p.current_timeout_s));
        Some(dead_reckoning::velocity(p, &heading, &log, current.as_ref()))
    }

    fn advance_dead_reckoning(&mut self, now: Time, out: &mut Vec<Output>) {
        if self.dr.is_none() {
            return;
        }
        match self.velocity(now) {
            Some(v) => {
                if let Some(dr) = &mut self.dr {
                    dr.advance(now, &v);
                }
            }
            None => {
                self.dr = None;
                out.push(Output::Event {
                    level: Level::Warning,
                    text: format!(
                        "dead reckoning stopped: heading or log silent for more than {:.0} s; it restarts from the \
                         next usable fix",
                        self.params.dead_reckoning.input_timeout_s
                    ),
                });
            }
        }
    }

    fn fix_input(&mut self, f: &NavSatFix, now: Time, out: &mut Vec<Output>) {
        let point = GeoPoint::from_degrees(f.latitude, f.longitude, 0.0);
        if !point.is_valid() {
            return self.reject(Rejection::FixInvalidPosition);
        }
        let time = receive_time(f.header.stamp, now);
        if self.fix.as_ref().is_some_and(|x| time.to_nanos() < x.time.to_nanos()) {
            return self.reject(Rejection::FixOutOfOrder);
        }
        self.counters.fixes += 1;
        let has_fix = f.status.has_fix();
        let quality = if has_fix {
            integrity::horizontal_covariance(f).map(|h| h.radial_error_95_m())
        } else {
            Err(Rejection::FixNoFix)
        };
        let r95 = match quality {
            Ok(r) => Some(r),
            Err(why) => {
                self.reject(why);
                None
            }
        };
        self.fix = Some(FixRecord {
            time,
            status: f.status.status,
            covariance_type: f.position_covariance_type,
            radial_error_95_m: r95,
        });
        if !has_fix {
            return;
        }

        // Against the dead reckoning.
        let p = self.params.dead_reckoning.clone();
        let limit_now = self.params.position.radial_error_limit_m;
        let Some(v) = self.velocity(now) else { return };
        let Some(heading) = self.heading else { return };
        let agreed = match &self.dr {
            Some(dr) => {
                let (cg, grown) = dr.at(time, &v);
                let predicted = dead_reckoning::fix_point_of(&cg, heading.heading_rad, &p.fix_point_body_m);
                let distance = dead_reckoning::horizontal_distance_m(&predicted, &point);
                let limit = dr.base_m + r95.map_or(limit_now, |r| r.min(limit_now)) + grown;
                self.check = Some(Check { time, distance_m: distance, limit_m: limit });
                Some((distance <= limit, dr.age_s(now)))
            }
            None => None,
        };
        let usable = r95.is_some_and(|r| r <= limit_now);
        let restart = match agreed {
            None => usable,
            Some((ok, age)) => usable && ok && !self.disagreement.active && age >= p.restart_interval_s,
        };
        if restart {
            let cg = dead_reckoning::cg_of(&point, heading.heading_rad, &p.fix_point_body_m);
            let base = p.base_m + r95.unwrap_or(limit_now);
            if self.dr.is_none() {
                out.push(Output::Event {
                    level: Level::Info,
                    text: format!(
                        "dead reckoning started from the fix (95 % radius {:.1} m), current {}",
                        r95.unwrap_or(0.0),
                        if v.current_used { "from nav/drift" } else { "unknown" }
                    ),
                });
            }
            let mut dr = DeadReckoning::start(time, cg, base);
            dr.advance(now, &v);
            self.dr = Some(dr);
            self.check = None;
            self.counters.dead_reckoning_restarts += 1;
        }
    }

    // -- evaluation -----------------------------------------------------------

    fn tick(&mut self, now: Time, out: &mut Vec<Output>) {
        let depth = self.evaluate_depth(now, out);
        let position = self.evaluate_position(now, out);
        let swept_path = self.evaluate_swept_path(now, out);
        let mut active: Vec<String> = [
            (ID_SHALLOW_WATER, self.shallow),
            (ID_DEPTH_TREND, self.trend),
            (ID_DEPTH_LOST, self.depth_lost),
            (ID_POSITION_INTEGRITY, self.integrity),
            (ID_POSITION_DISAGREEMENT, self.disagreement),
            (ID_SWEPT_PATH, self.swept_live),
        ]
        .iter()
        .filter(|(_, c)| c.active)
        .map(|(id, _)| (*id).to_owned())
        .collect();
        active.extend(self.swept_turns.iter().filter(|(_, c)| c.active).map(|(id, _)| id.clone()));
        out.push(Output::Status(Box::new(Status {
            stamp: now,
            depth,
            position,
            swept_path,
            active,
            counters: self.counters.clone(),
        })));
    }

    fn evaluate_depth(&mut self, now: Time, out: &mut Vec<Output>) -> DepthStatus {
        let p = self.params.depth.clone();
        let keep = p.trend_window_s.max(p.depth_timeout_s);
        while self.soundings.front().is_some_and(|(t, _)| secs(now, *t) > keep) {
            self.soundings.pop_front();
        }
        let last = self.soundings.back().copied();
        let age = last.map(|(t, _)| secs(now, t).max(0.0));
        let since_start = self.started.map_or(0.0, |s| secs(now, s));
        let stale = age.map_or(since_start > p.depth_timeout_s, |a| a > p.depth_timeout_s);

        // Stale sounder (caution).
        let text = match age {
            Some(a) if stale => format!("echo sounder: no sounding for {a:.0} s, depth not monitored"),
            None if stale => format!("echo sounder: no sounding since start ({since_start:.0} s)"),
            _ => "echo sounder: soundings again".to_owned(),
        };
        let lost_value = age.unwrap_or(since_start);
        let mut c = self.depth_lost;
        self.send(&mut c, stale, now, out, || {
            (
                ID_DEPTH_LOST.into(),
                Alert::KIND_SHALLOW_WATER,
                Alert::PRIORITY_CAUTION,
                text,
                lost_value,
                p.depth_timeout_s,
            )
        });
        self.depth_lost = c;

        // Shallow water, on the median of the last soundings.
        let recent: Vec<f64> = self
            .soundings
            .iter()
            .rev()
            .take_while(|(t, _)| secs(now, *t) <= p.depth_timeout_s)
            .take(p.median_samples)
            .map(|(_, d)| *d)
            .collect();
        let filtered = (recent.len() >= p.median_samples).then(|| depth::median(&recent)).flatten();
        let mut c = self.shallow;
        match filtered {
            Some(d) => {
                let want = if c.active { d < p.safety_depth_m + p.shallow_hysteresis_m } else { d < p.safety_depth_m };
                let text = if want {
                    format!("shallow water: {d:.1} m under the keel, safety depth {:.1} m", p.safety_depth_m)
                } else {
                    format!("depth under the keel {d:.1} m again, safety depth {:.1} m", p.safety_depth_m)
                };
                self.send(&mut c, want, now, out, || {
                    (
                        ID_SHALLOW_WATER.into(),
                        Alert::KIND_SHALLOW_WATER,
                        Alert::PRIORITY_ALARM,
                        text,
                        d,
                        p.safety_depth_m,
                    )
                });
            }
            None => self.refresh(&mut c, now, out, || {
                (
                    ID_SHALLOW_WATER.into(),
                    Alert::KIND_SHALLOW_WATER,
                    Alert::PRIORITY_ALARM,
                    "shallow water: no recent soundings, last state held".into(),
                    0.0,
                    p.safety_depth_m,
                )
            }),
        }
        self.shallow = c;

        // Trend.
        let samples: Vec<(f64, f64)> = self
            .soundings
            .iter()
            .filter(|(t, _)| secs(now, *t) <= p.trend_window_s)
            .map(|(t, d)| (-secs(now, *t), *d))
            .collect();
        let trend = depth::robust_trend(
            &samples,
            p.outlier_threshold,
            p.depth_noise_floor_m,
            p.trend_min_samples,
            p.trend_min_span_s,
        );
        let time_to = trend.and_then(|t| t.time_to_m(p.safety_depth_m));
        let mut c = self.trend;
        if stale {
            self.refresh(&mut c, now, out, || {
                (
                    ID_DEPTH_TREND.into(),
                    Alert::KIND_DEPTH_TREND,
                    Alert::PRIORITY_WARNING,
                    "depth trend: echo sounder silent, last state held".into(),
                    0.0,
                    p.trend_horizon_s,
                )
            });
        } else {
            let horizon = p.trend_horizon_s + if c.active { p.trend_hysteresis_s } else { 0.0 };
            let significant = trend.is_some_and(|t| t.slope_mps + TREND_SIGNIFICANCE * t.slope_sigma_mps < 0.0);
            let want = significant && time_to.is_some_and(|s| s <= horizon);
            let text = match (trend, time_to) {
                (Some(t), Some(s)) if want => format!(
                    "depth trend: under the keel {:.1} m, falling {:.2} m/min, safety depth {:.1} m in {s:.0} s",
                    t.depth_now_m,
                    -60.0 * t.slope_mps,
                    p.safety_depth_m
                ),
                _ => "depth trend: not falling towards the safety depth".to_owned(),
            };
            let value = time_to.unwrap_or(0.0);
            self.send(&mut c, want, now, out, || {
                (
                    ID_DEPTH_TREND.into(),
                    Alert::KIND_DEPTH_TREND,
                    Alert::PRIORITY_WARNING,
                    text,
                    value,
                    p.trend_horizon_s,
                )
            });
        }
        self.trend = c;

        DepthStatus {
            under_keel_m: last.map(|(_, d)| d),
            filtered_under_keel_m: filtered,
            safety_depth_m: p.safety_depth_m,
            trend,
            time_to_safety_depth_s: time_to,
            sounder_age_s: age,
            sounder_stale: stale,
        }
    }

    fn evaluate_position(&mut self, now: Time, out: &mut Vec<Output>) -> PositionStatus {
        let p = self.params.position.clone();
        let age = self.fix.as_ref().map(|f| secs(now, f.time).max(0.0));
        let since_start = self.started.map_or(0.0, |s| secs(now, s));
        let stale = age.map_or(since_start > p.fix_timeout_s, |a| a > p.fix_timeout_s);

        // Integrity.
        let limit = p.radial_error_limit_m;
        let r95 = self.fix.as_ref().and_then(|f| f.radial_error_95_m);
        let mut c = self.integrity;
        let (want, text) = if stale {
            (true, format!("position integrity: no GNSS fix for {:.0} s", age.unwrap_or(since_start)))
        } else {
            match (&self.fix, r95) {
                (Some(_), Some(r)) => {
                    let want = if c.active { r > limit - p.radial_error_hysteresis_m } else { r > limit };
                    let text = if want {
                        format!("position integrity: 95 % radial error {r:.1} m > limit {limit:.1} m")
                    } else {
                        format!("position integrity: 95 % radial error {r:.1} m, limit {limit:.1} m")
                    };
                    (want, text)
                }
                (Some(f), None) => {
                    let why = if f.status < 0 { "no fix" } else { "fix quality (covariance) unknown or invalid" };
                    (true, format!("position integrity: {why}, accuracy cannot be assessed"))
                }
                (None, _) => (false, "position integrity: waiting for the first fix".into()),
            }
        };
        let value = r95.unwrap_or(0.0);
        self.send(&mut c, want, now, out, || {
            (ID_POSITION_INTEGRITY.into(), Alert::KIND_POSITION_INTEGRITY, Alert::PRIORITY_ALARM, text, value, limit)
        });
        self.integrity = c;

        // Disagreement with the dead reckoning.
        let hyst = self.params.dead_reckoning.hysteresis_m;
        let fresh_check = self.check.filter(|k| secs(now, k.time) <= p.fix_timeout_s);
        let mut c = self.disagreement;
        match (fresh_check, &self.dr) {
            (Some(k), Some(dr)) => {
                let want = if c.active { k.distance_m > k.limit_m - hyst } else { k.distance_m > k.limit_m };
                let dr_age = dr.age_s(now);
                let text = if want {
                    format!(
                        "GNSS {:.0} m from dead reckoning (limit {:.0} m after {:.0} s of DR)",
                        k.distance_m, k.limit_m, dr_age
                    )
                } else {
                    format!("GNSS agrees with dead reckoning: {:.0} m, limit {:.0} m", k.distance_m, k.limit_m)
                };
                self.send(&mut c, want, now, out, || {
                    (
                        ID_POSITION_DISAGREEMENT.into(),
                        Alert::KIND_POSITION_DISAGREEMENT,
                        Alert::PRIORITY_ALARM,
                        text,
                        k.distance_m,
                        k.limit_m,
                    )
                });
            }
            (_, dr) => {
                let text = if dr.is_some() {
                    "GNSS vs dead reckoning: no recent fix, last state held"
                } else {
                    "GNSS vs dead reckoning: no dead reckoning (heading or log), last state held"
                };
                let (value, lim) = self.check.map_or((0.0, 0.0), |k| (k.distance_m, k.limit_m));
                self.refresh(&mut c, now, out, || {
                    (
                        ID_POSITION_DISAGREEMENT.into(),
                        Alert::KIND_POSITION_DISAGREEMENT,
                        Alert::PRIORITY_ALARM,
                        text.into(),
                        value,
                        lim,
                    )
                });
            }
        }
        self.disagreement = c;

        PositionStatus {
            fix_age_s: age,
            fix_status: self.fix.as_ref().map_or(usv_msgs::sensor_msgs::NavSatStatus::STATUS_NO_FIX, |f| f.status),
            covariance_type: self.fix.as_ref().map_or(NavSatFix::COVARIANCE_TYPE_UNKNOWN, |f| f.covariance_type),
            radial_error_95_m: r95,
            radial_error_limit_m: limit,
            dead_reckoning: self.dr.as_ref().map(|dr| DeadReckoningStatus {
                position: dr.position,
                age_s: dr.age_s(now),
                current_used: dr.current_used,
                disagreement_m: self.check.map(|k| k.distance_m),
                limit_m: self.check.map(|k| k.limit_m),
            }),
        }
    }

    /// The outline and the pivot point (forward of the CG) for a CG state.
    fn hull(&self, s: Option<&CgState>) -> (HullOutline, f64) {
        let h = &self.params.swept_path.hull;
        let is_pivot = |name: &str| name.to_ascii_lowercase().contains("pivot");
        let (mut points, mut pivot) = (Vec::new(), None);
        for hp in s.map_or(&[][..], |s| &s.hull_points[..]) {
            if is_pivot(&hp.name) {
                pivot = Some(hp.offset_body_m[0]);
            } else {
                points.push((hp.offset_body_m[0], hp.offset_body_m[1]));
            }
        }
        let stern = h.bow_forward_of_cg_m - h.length_m;
        let outline = HullOutline::from_points(&points, h.beam_m, stern, h.bow_forward_of_cg_m);
        let bow = outline.vertices().iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        let pivot = h.pivot_point_forward_of_cg_m.or(pivot).unwrap_or(bow - outline.length_m() / 3.0);
        (outline, pivot)
    }

    fn evaluate_swept_path(&mut self, now: Time, out: &mut Vec<Output>) -> SweptStatus {
        let sp = self.params.swept_path.clone();
        let d_min = sp.min_edge_distance_m;
        let cg = self.cg.as_ref().filter(|c| secs(now, c.time) <= sp.cg_timeout_s).map(|c| c.state.clone());
        let (outline, pivot) = self.hull(cg.as_ref());

        // Live.
        let mut live = None;
        if let Some(s) = cg.as_ref() {
            let moving = s.velocity_valid && s.speed_over_ground_mps >= sp.min_speed_for_drift_mps;
            let (course, drift) =
                if moving { (s.course_over_ground_rad, s.drift_angle_rad) } else { (s.heading_rad, 0.0) };
            let radius = (moving && s.rate_of_turn_valid && s.rate_of_turn_radps != 0.0)
                .then(|| s.speed_over_ground_mps / s.rate_of_turn_radps.abs())
                .filter(|r| *r < sp.straight_radius_m);
            let extent = match radius {
                Some(r) => outline.turn_extent(r, s.rate_of_turn_radps > 0.0, drift),
                None => {
                    if moving {
                        self.straight_drift_rad = drift;
                    }
                    outline.straight_extent(drift)
                }
            };
            let position = GeoPoint::new(s.latitude_rad, s.longitude_rad, 0.0);
            let edges = self.channel.as_ref().and_then(|ch| ch.edges_across(&position, course));
            live = Some(LiveSwept {
                extent,
                drift_angle_rad: drift,
                turning_radius_m: radius,
                edges,
                port_margin_m: edges.map(|e| e.port_m - extent.port_m),
                starboard_margin_m: edges.map(|e| e.starboard_m - extent.starboard_m),
            });
        }
        let mut c = self.swept_live;
        match &live {
            Some(l) if self.channel.is_some() => {
                let margins = l.port_margin_m.zip(l.starboard_margin_m);
                let worst = margins.map(|(p, s)| p.min(s));
                let want = worst.is_some_and(|m| m < d_min + if c.active { sp.hysteresis_m } else { 0.0 });
                let text = match (margins, l.edges) {
                    (Some((pm, sm)), Some(e)) if want => {
                        let (side, m, ext, edge) = if pm <= sm {
                            ("port", pm, l.extent.port_m, e.port_m)
                        } else {
                            ("starboard", sm, l.extent.starboard_m, e.starboard_m)
                        };
                        format!(
                            "swept path: {side} margin {m:.1} m < d_min {d_min:.1} m (swept {ext:.1} m, edge {edge:.1} \
                             m, drift {:.1}°)",
                            l.drift_angle_rad.to_degrees()
                        )
                    }
                    (Some((pm, sm)), _) => format!("swept path: margins port {pm:.1} m, starboard {sm:.1} m"),
                    _ => "swept path: outside the charted channels".to_owned(),
                };
                let value = worst.unwrap_or(0.0);
                self.send(&mut c, want, now, out, || {
                    (ID_SWEPT_PATH.into(), Alert::KIND_SWEPT_PATH, Alert::PRIORITY_WARNING, text, value, d_min)
                });
            }
            _ => self.refresh(&mut c, now, out, || {
                (
                    ID_SWEPT_PATH.into(),
                    Alert::KIND_SWEPT_PATH,
                    Alert::PRIORITY_WARNING,
                    "swept path: no CG state or channel, last state held".into(),
                    0.0,
                    d_min,
                )
            }),
        }
        self.swept_live = c;

        // Predicted in the next turn.
        let predicted = cg.as_ref().and_then(|s| self.predict_turn(s, now, &outline, pivot));
        let mut turns = std::mem::take(&mut self.swept_turns);
        if cg.is_some() {
            let evaluated = predicted.as_ref().filter(|_| self.channel.is_some());
            if let Some(pt) = evaluated {
                let id = swept_path_turn_id(&pt.turn, pt.waypoint);
                let mut c = turns.get(&id).copied().unwrap_or_default();
                let worst = pt.worst.as_ref().map(|w| (w.port_margin_m.min(w.starboard_margin_m), w));
                let want = worst.is_some_and(|(m, _)| m < d_min + if c.active { sp.hysteresis_m } else { 0.0 });
                let text = match worst {
                    Some((m, w)) if want => {
                        let (side, ext, edge) = if w.port_margin_m <= w.starboard_margin_m {
                            ("port", w.extent.port_m, w.edges.port_m)
                        } else {
                            ("starboard", w.extent.starboard_m, w.edges.starboard_m)
                        };
                        format!(
                            "swept path predicted in the turn at {}: {side} margin {m:.1} m < d_min {d_min:.1} m \
                             (swept {ext:.1} m, edge {edge:.1} m, R {:.0} m)",
                            pt.turn, pt.min_radius_m
                        )
                    }
                    Some((m, _)) => format!("swept path predicted in the turn at {}: least margin {m:.1} m", pt.turn),
                    None => format!("swept path predicted in the turn at {}: outside the charted channels", pt.turn),
                };
                let value = worst.map_or(0.0, |(m, _)| m);
                self.send(&mut c, want, now, out, || {
                    (id.clone(), Alert::KIND_SWEPT_PATH, Alert::PRIORITY_WARNING, text, value, d_min)
                });
                turns.insert(id, c);
            }
            let current_id = evaluated.map(|pt| swept_path_turn_id(&pt.turn, pt.waypoint));
            for (id, c) in turns.iter_mut() {
                if Some(id) != current_id.as_ref() && c.active {
                    let text = format!(
                        "swept path predicted at {}: turn passed or no longer planned",
                        &id[ID_SWEPT_PATH.len() + 1..]
                    );
                    self.send(c, false, now, out, || {
                        (id.clone(), Alert::KIND_SWEPT_PATH, Alert::PRIORITY_WARNING, text, 0.0, d_min)
                    });
                }
            }
            turns.retain(|id, c| c.active || Some(id) == current_id.as_ref());
        } else {
            for (id, c) in turns.iter_mut() {
                let text = "swept path predicted: no CG state, last state held".to_owned();
                self.refresh(c, now, out, || {
                    (id.clone(), Alert::KIND_SWEPT_PATH, Alert::PRIORITY_WARNING, text, 0.0, d_min)
                });
            }
        }
        self.swept_turns = turns;

        SweptStatus { channel_configured: self.channel.is_some(), live, predicted }
    }

    /// The swept strip over the next turn of the plan, from the track abeam
    /// the CG.
    fn predict_turn(&self, s: &CgState, now: Time, outline: &HullOutline, pivot: f64) -> Option<PredictedTurn> {
        let sp = &self.params.swept_path;
        let plan = self.plan.as_ref()?;
        let position = GeoPoint::new(s.latitude_rad, s.longitude_rad, 0.0);
        let t_plan = secs(now, plan.start_time);
        let ab = plan.abeam(&WGS84, &position, t_plan, sp.track_search_window_s)?;
        let pts = &plan.points;
        let first = (ab.point_index..pts.len()).find(|&j| pts[j].segment_kind == TrajectorySegment::KIND_ARC)?;
        if first > ab.point_index && pts[first].time_s - ab.time_s > sp.turn_lookahead_s {
            return None;
        }
        let segment = pts[first].segment;
        let last = (first..pts.len()).take_while(|&j| pts[j].segment == segment).last()?;
        let arc = &pts[first..=last];
        let waypoint = arc[0].waypoint;
        let record = plan.turns.iter().find(|t| t.waypoint == waypoint);
        let name = record.map_or_else(|| format!("WP{waypoint}"), |t| t.name.clone());
        let total = arc.windows(2).map(|w| angle_diff(w[1].course_rad, w[0].course_rad)).sum::<f64>();
        let turn_rad = record.map(|t| t.turn_rad).filter(|t| *t != 0.0).unwrap_or(total);
        let to_starboard = turn_rad > 0.0;

        // The radius of each stretch of the arc, from its chord and the
        // change of course over it.
        let stretch_radius: Vec<Option<f64>> = arc
            .windows(2)
            .map(|w| {
                let chord = rhumb_inverse(&WGS84, &w[0].pos, &w[1].pos).distance_m;
                let turn = angle_diff(w[1].course_rad, w[0].course_rad).abs();
                (chord > 0.01 && turn > 1e-6).then(|| chord / (2.0 * (0.5 * turn).sin()))
            })
            .collect();
        let samples = sample_arc(arc, &stretch_radius, sp.arc_step_m);
        let env = self.straight_drift_rad.abs();
        let mut min_radius = f64::INFINITY;
        let mut extent_max = Extent { port_m: f64::NEG_INFINITY, starboard_m: f64::NEG_INFINITY };
        let mut worst: Option<ArcMargin> = None;
        for sample in &samples {
            let radius = sample.radius_m.filter(|r| *r < sp.straight_radius_m);
            // Wind and current set the ship to either side in the course
            // of a turn: the worse of the two, side by side.
            let extent = match radius {
                Some(r) => {
                    min_radius = min_radius.min(r);
                    let g = swept::turn_drift_angle(pivot, r, to_starboard);
                    outline.turn_extent(r, to_starboard, g + env).max(outline.turn_extent(r, to_starboard, g - env))
                }
                None => outline.straight_extent(env).max(outline.straight_extent(-env)),
            };
            extent_max = extent_max.max(extent);
            let Some(edges) = self.channel.as_ref().and_then(|ch| ch.edges_across(&sample.position, sample.course_rad))
            else {
                continue;
            };
            let margin = ArcMargin {
                position: sample.position,
                plan_time_s: sample.time_s,
                extent,
                edges,
                port_margin_m: edges.port_m - extent.port_m,
                starboard_margin_m: edges.starboard_m - extent.starboard_m,
            };
            let m = margin.port_margin_m.min(margin.starboard_margin_m);
            if worst.as_ref().is_none_or(|w| m < w.port_margin_m.min(w.starboard_margin_m)) {
                worst = Some(margin);
            }
        }
        let drift = if min_radius.is_finite() { swept::turn_drift_angle(pivot, min_radius, to_starboard) } else { 0.0 };
        Some(PredictedTurn {
            turn: name,
            waypoint,
            to_starboard,
            min_radius_m: if min_radius.is_finite() { min_radius } else { 0.0 },
            drift_angle_rad: drift,
            extent: extent_max,
            worst,
        })
    }

    // -- conditions -----------------------------------------------------------

    fn condition(&self, make: Make, active: bool, now: Time) -> AlertCondition {
        let (id, kind, priority, text, value, limit) = make;
        AlertCondition {
            header: Header::new(now, ""),
            source: SOURCE.into(),
            id,
            kind,
            priority,
            active,
            text,
            value: finite_or_zero(value),
            limit: finite_or_zero(limit),
        }
    }

    /// Sends a condition when it changes, and again every
    /// `condition_refresh_s` while active.
    fn send(&self, state: &mut Condition, want: bool, now: Time, out: &mut Vec<Output>, make: impl FnOnce() -> Make) {
        if want != state.active {
            state.active = want;
            out.push(Output::Condition(self.condition(make(), want, now)));
            state.sent = Some(now);
        } else if want {
            self.refresh(state, now, out, make);
        }
    }

    fn refresh(&self, state: &mut Condition, now: Time, out: &mut Vec<Output>, make: impl FnOnce() -> Make) {
        if state.active && state.sent.is_none_or(|t| secs(now, t) >= self.params.condition_refresh_s) {
            out.push(Output::Condition(self.condition(make(), true, now)));
            state.sent = Some(now);
        }
    }
}

/// A point of the planned arc the swept strip is evaluated at.
struct ArcSample {
    position: GeoPoint,
    course_rad: f64,
    time_s: f64,
    /// The radius of the CG's path there (`None`: straight).
    radius_m: Option<f64>,
}

/// The arc's points and, between them, points at most `step_m` apart: the
/// CG between two plan points is on the circular arc tangent to both
/// courses, off the chord by its sagitta (c/2)·tan(Δψ/4), taken as a
/// parabola across the chord (as `usv_plan` measures XTE on arcs). A plan
/// point takes the smaller radius of its two stretches.
fn sample_arc(arc: &[usv_plan::PlanPoint], stretch_radius: &[Option<f64>], step_m: f64) -> Vec<ArcSample> {
    let least = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, y) => x.or(y),
    };
    let mut out = Vec::new();
    for (k, w) in arc.windows(2).enumerate() {
        let (a, b) = (&w[0], &w[1]);
        let here = stretch_radius.get(k).copied().flatten();
        let before = k.checked_sub(1).and_then(|i| stretch_radius.get(i).copied().flatten());
        let d = ned_between(&WGS84, &a.pos, &b.pos);
        let chord = d.x.hypot(d.y);
        let turn = angle_diff(b.course_rad, a.course_rad);
        let n = if chord > 0.0 && step_m > 0.0 { (chord / step_m).ceil().clamp(1.0, 10_000.0) as usize } else { 1 };
        for j in 0..n {
            let f = j as f64 / n as f64;
            let position = if j == 0 || chord <= 0.0 {
                a.pos
            } else {
                // + to starboard of the chord; a starboard turn bulges to port.
                let off = -(0.5 * chord * (0.25 * turn).tan()) * 4.0 * f * (1.0 - f);
                let (un, ue) = (d.x / chord, d.y / chord);
                let p = offset_ned(&WGS84, &a.pos, &Vector3::new(f * d.x - off * ue, f * d.y + off * un, 0.0));
                GeoPoint::new(p.lat_rad, p.lon_rad, 0.0)
            };
            out.push(ArcSample {
                position,
                course_rad: interpolate_angle(a.course_rad, b.course_rad, f),
                time_s: a.time_s + f * (b.time_s - a.time_s),
                radius_m: if j == 0 { least(before, here) } else { here },
            });
        }
    }
    if let Some(last) = arc.last() {
        out.push(ArcSample {
            position: last.pos,
            course_rad: last.course_rad,
            time_s: last.time_s,
            radius_m: stretch_radius.last().copied().flatten(),
        });
    }
    out
}
