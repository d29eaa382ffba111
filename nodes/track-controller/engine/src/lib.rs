//! Track controller engine (issue 4): keeps the ship's centre of gravity on
//! the plan of `plan/trajectory`.
//!
//! `Engine::step(input, now) -> Vec<Output>`: no DDS, no async, no clock
//! reads. The node converts messages to [`Input`], calls `step` with its one
//! clock (a [`Input::Tick`] every control period) and publishes the outputs.
//!
//! # Track mode, on a leg (methods.md §3, §4, §9)
//!
//! ```text
//! ψ_d = χ + ff + dc + xc + I          (all corrections + = to starboard of the track course χ)
//! ff  = ψ_ff − χ                      feed-forward: course to steer for the nav/drift current and leeway
//!                                     (seed 000 eq. 2–3: H = PU − β − α, drift_estimator_engine::course_to_steer)
//! dc  = −(γ_k − γ̄_ff,k)               seed 001 drift-angle correction: γ_k = course made good over the
//!                                     last observation interval (rhumb line, CG at its start to CG now)
//!                                     minus the mean heading, less what the feed-forward predicted (−ff)
//! xc  = −atan(XTE / Δ), Δ = max(U·Δt_obs, min_lookahead)   back to the line in one interval
//! İ   = −k_i·XTE                      integral action, |XTE| < integral_zone, clamped
//! ```
//!
//! Without a feed-forward (no log, current not observable) this is the seed's
//! two-interval correction: after one interval with drift γ the CG is
//! U·Δt·tan γ off the line, so the order is χ − γ − γ = χ − 2γ ("returns the
//! CG to the line in one interval"), and once back on the line χ − γ ("holds
//! it there"). The seed prints +2γ and +γ; with its own definition of γ
//! (course made good − planned course) that doubles the error — the sign
//! here closes the gap, and the closed-loop tests show it.
//!
//! # Track mode, on an arc (seed 001)
//!
//! From the planned wheel-over point (the first point of the arc segment) the
//! rudder is the planned rudder of the arc point abeam (rudder phase, then
//! counter-rudder), corrected once per arc observation: CG inside the turn by
//! more than the dead band → 5° less rudder, outside → 5° more (as a turn
//! more/less, also in the counter-rudder phase). The heading order on an arc
//! is the planned course abeam with the planned rate of turn, for ships that
//! steer with their own autopilot.
//!
//! # Heading loop
//!
//! The heading and rate of turn it steers on come through the wave filter
//! ([`wave_filter`], `wave_filter.enabled`): an observer with the Nomoto
//! model and a wave oscillator whose encounter frequency is learnt online,
//! so that the rudder does not chase the wave-frequency yaw (seed 004).
//! It runs in every mode whenever the heading is valid, so it has converged
//! when the heading loop takes over; heading holds and orders start from
//! its low-frequency heading, not from the yaw of the moment.
//!
//! A PID on heading tuned from the first-order Nomoto model
//! ([`Params::heading_gains`]), derivative on the (filtered) rate of turn,
//! anti-windup, then the rudder order's angle and rate limits. The PID is
//! aligned to the rudder in force whenever it takes over (from manual, from an
//! arc), so a change of mode never makes the rudder order jump; the rate limit
//! holds for every change.
//!
//! # Modes and losses
//!
//! Stop (rudder amidships, no heading order), manual rudder, heading hold,
//! track; commanded by [`Input::Command`]. Track is entered only when the
//! approach is safe (MSC.74(69) Annex 2): a plan in force (the one the
//! operator approved), a fresh GNSS position, a valid heading, the CG abeam a
//! leg (not an arc) within `approach_max_xte_m`, the heading within
//! `approach_max_heading_difference_rad` of the track, the next wheel-over
//! point at least `approach_min_distance_to_wheel_over_m` ahead. Position
//! lost: dead reckoning on heading + log + the last current for
//! `dead_reckoning_limit_s` (default 120 s), then heading hold. Heading lost
//! in heading or track mode: manual rudder, held at the last order or
//! amidships per parameter, and an alarm event. Past the end of the plan:
//! heading hold on the last course.

pub mod params;
pub mod steering;
pub mod wave_filter;

pub use params::{ArcControl, HeadingGains, OnHeadingLost, Params, ParamsError};
pub use wave_filter::{WaveEstimate, WaveFilterParams};

use drift_estimator_engine::leeway::LeewayModel;
use drift_estimator_engine::steer::{SteeringWind, course_to_steer};
use nalgebra::Vector3;
use steering::{HeadingError, HeadingPid, RudderLimiter, slew_heading};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{
    CgState, ControlCommand, ControlStatus, CurrentEstimate, Heading, HeadingOrder, Rudder, RudderOrder, Trajectory,
    TrajectorySegment, WaterSpeed,
};
use usv_navmath::GeoPoint;
use usv_navmath::angle::{ssa, wrap_2pi};
use usv_navmath::geodetic::offset_ned;
use usv_navmath::rhumb::rhumb_inverse;
use usv_plan::{Abeam, Plan};
use wave_filter::{Measurement, Note, WaveFilter};

/// How far behind and ahead of the last abeam point the track is searched
/// each period [m]: far more than a ship runs in a period or a DR drift moves
/// the abeam point, and it keeps a looping route from matching the wrong leg.
const SEARCH_BACK_M: f64 = 300.0;
const SEARCH_AHEAD_M: f64 = 1500.0;

/// What the engine is given.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// The plan in force (plan/trajectory).
    Plan(Box<Trajectory>),
    /// CG position, heading, velocity (nav/cg).
    Cg(Box<CgState>),
    /// Gyro heading and rate of turn (sensors/heading): keeps the heading when
    /// the GNSS (and with it nav/cg) is lost.
    Heading(Heading),
    /// Log (sensors/water_speed), for dead reckoning and the feed-forward.
    WaterSpeed(WaterSpeed),
    /// Current and leeway estimate (nav/drift).
    Drift(Box<CurrentEstimate>),
    /// Rudder angle feedback (sensors/rudder): where the rudder order starts.
    Rudder(Rudder),
    /// A steering command (control/command): a shore post's, checked and
    /// passed on by vessel-link, or vessel-link's own minimal risk command.
    Command(ControlCommand),
    /// One control period: compute and publish the orders.
    Tick,
}

/// The controller's modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Stop,
    Manual,
    Heading,
    Track,
}

impl Mode {
    pub fn to_msg(self) -> u8 {
        match self {
            Mode::Stop => ControlStatus::MODE_STOP,
            Mode::Manual => ControlStatus::MODE_MANUAL,
            Mode::Heading => ControlStatus::MODE_HEADING,
            Mode::Track => ControlStatus::MODE_TRACK,
        }
    }

    pub fn from_msg(m: u8) -> Option<Mode> {
        match m {
            ControlStatus::MODE_STOP => Some(Mode::Stop),
            ControlStatus::MODE_MANUAL => Some(Mode::Manual),
            ControlStatus::MODE_HEADING => Some(Mode::Heading),
            ControlStatus::MODE_TRACK => Some(Mode::Track),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Mode::Stop => "stop",
            Mode::Manual => "manual rudder",
            Mode::Heading => "heading hold",
            Mode::Track => "track",
        }
    }
}

/// How much an event matters to the operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    Info,
    Warning,
    Alarm,
}

/// What the engine returns.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    HeadingOrder(HeadingOrder),
    RudderOrder(RudderOrder),
    Status(Box<ControlStatus>),
    /// A mode change, a refused command, a fallback.
    Event {
        level: Level,
        text: String,
    },
    /// An input not used, and why.
    Rejected {
        what: String,
        reason: String,
    },
}

/// Where the position came from this period.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Source {
    Gnss,
    DeadReckoning { since_fix_s: f64 },
}

#[derive(Debug, Clone, Copy)]
struct Position {
    pos: GeoPoint,
    source: Source,
}

#[derive(Debug, Clone, Copy)]
struct Fix {
    pos: GeoPoint,
    at: Time,
    /// (COG, SOG) when valid.
    velocity: Option<(f64, f64)>,
}

#[derive(Debug, Clone, Copy)]
struct HeadingSample {
    heading_rad: f64,
    rate_radps: Option<f64>,
    at: Time,
}

#[derive(Debug, Clone, Copy)]
struct LogSample {
    longitudinal_mps: f64,
    transverse_mps: Option<f64>,
    at: Time,
}

#[derive(Debug, Clone, Copy)]
struct DriftSample {
    north_mps: f64,
    east_mps: f64,
    leeway_rad: f64,
    observable: bool,
    at: Time,
}

#[derive(Debug, Clone, Copy)]
struct DeadReckoning {
    pos: GeoPoint,
    last: Time,
}

/// One seed 001 observation interval in progress.
#[derive(Debug, Clone, Copy)]
struct Observation {
    start_pos: GeoPoint,
    start_at: Time,
    segment: usize,
    sin_sum: f64,
    cos_sum: f64,
    predicted_sum: f64,
    samples: u32,
}

/// The heading order's parts, for the status.
#[derive(Debug, Clone, Copy, Default)]
struct Parts {
    feed_forward_rad: f64,
    drift_correction_rad: f64,
    cross_track_correction_rad: f64,
    integral_rad: f64,
}

#[derive(Debug, Clone, Default)]
struct TrackState {
    along_hint_m: f64,
    observation: Option<Observation>,
    /// Drift angle the feed-forward missed, from the last observation [rad].
    residual_rad: f64,
    /// Drift angle γ measured over the last observation [rad].
    gamma_rad: f64,
    integral_rad: f64,
    arc_correction_rad: f64,
    last_arc_observation: Option<Time>,
    on_arc: bool,
    parts: Parts,
    abeam: Option<Abeam>,
}

/// What the guidance asks for this period.
struct Guide {
    heading_order_rad: f64,
    order_rate_radps: f64,
    /// On an arc under the seed's rule: the rudder to put, bypassing the heading loop.
    rudder_rad: Option<f64>,
    /// Rudder added to the heading loop's output (the planned rudder on an
    /// arc under feedback control) [rad].
    rudder_feed_forward_rad: f64,
}

/// The track controller.
#[derive(Debug, Clone)]
pub struct Engine {
    params: Params,
    mode: Mode,
    reason: String,
    commanded_by: String,
    plan: Option<Plan>,
    fix: Option<Fix>,
    heading: Option<HeadingSample>,
    log: Option<LogSample>,
    drift: Option<DriftSample>,
    /// The last estimate that was observable: what dead reckoning steers by
    /// while the estimator, without fixes, reports the current unobservable.
    last_observable_drift: Option<DriftSample>,
    rudder_feedback: Option<f64>,
    dr: Option<DeadReckoning>,
    /// Heading hold: where the order is slewing to.
    heading_target_rad: f64,
    /// The heading order in force (heading and track modes).
    heading_order_rad: Option<f64>,
    heading_order_rate_radps: f64,
    manual_rudder_rad: f64,
    pid: HeadingPid,
    pid_in_charge: bool,
    limiter: RudderLimiter,
    /// Separates the wave yaw from the heading the loops steer on.
    wave_filter: WaveFilter,
    track: TrackState,
    last_tick: Option<Time>,
    last_status: Option<Time>,
    status_due: bool,
    last_source: Option<Source>,
    heading_was_valid: bool,
    seq_heading: u32,
    seq_rudder: u32,
    seq_status: u32,
}

/// An input that `ingest` refused becomes an [`Output::Rejected`] naming it.
fn refuse_on_err(out: &mut Vec<Output>, what: impl FnOnce() -> String, ingest: Result<(), String>) {
    if let Err(reason) = ingest {
        out.push(Output::Rejected { what: what(), reason });
    }
}

fn header(now: Time) -> Header {
    Header { stamp: now, frame_id: String::new() }
}

fn stamp_or(now: Time, h: &Header) -> Time {
    if h.stamp.is_zero() { now } else { h.stamp }
}

impl Engine {
    pub fn new(params: Params) -> Result<Engine, ParamsError> {
        params.validate()?;
        let gains = params.heading_gains();
        let rate = params.rudder_rate_limit_radps;
        let wave_filter =
            WaveFilter::new(params.wave_filter.clone(), params.nomoto_gain_per_s, params.nomoto_time_constant_s);
        Ok(Engine {
            params,
            mode: Mode::Stop,
            reason: String::new(),
            commanded_by: String::new(),
            plan: None,
            fix: None,
            heading: None,
            log: None,
            drift: None,
            last_observable_drift: None,
            rudder_feedback: None,
            dr: None,
            heading_target_rad: 0.0,
            heading_order_rad: None,
            heading_order_rate_radps: 0.0,
            manual_rudder_rad: 0.0,
            pid: HeadingPid::new(gains),
            pid_in_charge: false,
            limiter: RudderLimiter::new(rate),
            wave_filter,
            track: TrackState::default(),
            last_tick: None,
            last_status: None,
            status_due: true,
            last_source: None,
            heading_was_valid: false,
            seq_heading: 0,
            seq_rudder: 0,
            seq_status: 0,
        })
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Why the controller is in its mode (empty when as commanded).
    pub fn mode_reason(&self) -> &str {
        &self.reason
    }

    /// The wave filter's last estimate: low-frequency heading and rate, wave
    /// yaw, encounter frequency (`None` when it is off or has no heading).
    pub fn wave_estimate(&self) -> Option<WaveEstimate> {
        self.wave_filter.estimate().filter(|_| self.params.wave_filter.enabled)
    }

    /// Readings the wave filter did not use, and its restarts.
    pub fn wave_filter_counts(&self) -> (u64, u64) {
        (self.wave_filter.refused(), self.wave_filter.restarts())
    }

    /// Applies one input at `now` and returns what to publish.
    pub fn step(&mut self, input: Input, now: Time) -> Vec<Output> {
        let mut out = Vec::new();
        match input {
            Input::Plan(t) => self.ingest_plan(&t, now, &mut out),
            Input::Cg(cg) => {
                let r = self.ingest_cg(&cg, now);
                refuse_on_err(&mut out, || format!("nav/cg seq {}", cg.seq), r);
            }
            Input::Heading(h) => {
                let r = self.ingest_heading(&h, now);
                refuse_on_err(&mut out, || format!("sensors/heading seq {}", h.seq), r);
            }
            Input::WaterSpeed(w) => {
                let r = self.ingest_log(&w, now);
                refuse_on_err(&mut out, || format!("sensors/water_speed seq {}", w.seq), r);
            }
            Input::Drift(d) => {
                let r = self.ingest_drift(&d, now);
                refuse_on_err(&mut out, || format!("nav/drift seq {}", d.seq), r);
            }
            Input::Rudder(r) => {
                let angle = if r.starboard_valid { r.starboard_rad } else { r.port_rad };
                if (r.starboard_valid || r.port_valid) && angle.is_finite() && angle.abs() <= 1.0 {
                    self.rudder_feedback = Some(angle);
                } else {
                    out.push(Output::Rejected {
                        what: format!("sensors/rudder seq {}", r.seq),
                        reason: "no valid finite angle".into(),
                    });
                }
            }
            Input::Command(c) => self.command(&c, now, &mut out),
            Input::Tick => self.tick(now, &mut out),
        }
        out
    }

    fn check_stamp(&self, at: Time, now: Time) -> Result<(), String> {
        let ahead = at.seconds_since(now);
        if ahead > self.params.max_future_s {
            return Err(format!("stamp {ahead:.1} s in the future"));
        }
        Ok(())
    }

    fn ingest_plan(&mut self, t: &Trajectory, now: Time, out: &mut Vec<Output>) {
        match Plan::from_msg(&self.params.ellipsoid, t) {
            Err(reason) => out.push(Output::Rejected { what: format!("plan revision {}", t.revision), reason }),
            Ok(plan) => {
                let was = self.plan.replace(plan);
                let changed = was.as_ref().is_none_or(|p| p.plan_id != t.plan_id || p.revision != t.revision);
                if self.mode == Mode::Track && changed {
                    match self.approach(now) {
                        Ok(ab) => {
                            self.start_track(&ab);
                            out.push(Output::Event {
                                level: Level::Info,
                                text: format!("track control continues on plan {} revision {}", t.plan_id, t.revision),
                            });
                        }
                        Err(why) => {
                            let text =
                                format!("new plan {} revision {} not safe to join ({why})", t.plan_id, t.revision);
                            self.fall_back_to_heading(&text, Level::Warning, out);
                        }
                    }
                }
                self.status_due = true;
            }
        }
    }

    fn ingest_cg(&mut self, cg: &CgState, now: Time) -> Result<(), String> {
        let pos = GeoPoint::new(cg.latitude_rad, cg.longitude_rad, 0.0);
        if !pos.is_valid() {
            return Err("position not finite or out of range".into());
        }
        if cg.fix_status < 0 {
            return Err(format!("no fix (status {})", cg.fix_status));
        }
        let at = stamp_or(now, &cg.header);
        self.check_stamp(at, now)?;
        let velocity = (cg.velocity_valid
            && cg.course_over_ground_rad.is_finite()
            && cg.speed_over_ground_mps.is_finite()
            && cg.speed_over_ground_mps >= 0.0)
            .then_some((cg.course_over_ground_rad, cg.speed_over_ground_mps));
        if self.fix.is_none_or(|f| f.at <= at) {
            self.fix = Some(Fix { pos, at, velocity });
        }
        if cg.heading_rad.is_finite() && cg.heading_age_s.is_finite() && cg.heading_age_s >= 0.0 {
            let h_at = Time::from_secs_f64(at.as_secs_f64() - cg.heading_age_s);
            let rate = (cg.rate_of_turn_valid && cg.rate_of_turn_radps.is_finite()).then_some(cg.rate_of_turn_radps);
            if self.heading.is_none_or(|h| h.at < h_at) {
                self.heading =
                    Some(HeadingSample { heading_rad: wrap_2pi(cg.heading_rad), rate_radps: rate, at: h_at });
            }
        }
        Ok(())
    }

    fn ingest_heading(&mut self, h: &Heading, now: Time) -> Result<(), String> {
        if !h.heading_rad.is_finite() {
            return Err("heading not finite".into());
        }
        let at = stamp_or(now, &h.header);
        self.check_stamp(at, now)?;
        let rate = (h.rate_of_turn_valid && h.rate_of_turn_radps.is_finite()).then_some(h.rate_of_turn_radps);
        if self.heading.is_none_or(|s| s.at <= at) {
            self.heading = Some(HeadingSample { heading_rad: wrap_2pi(h.heading_rad), rate_radps: rate, at });
        }
        Ok(())
    }

    fn ingest_log(&mut self, w: &WaterSpeed, now: Time) -> Result<(), String> {
        if !(w.longitudinal_mps.is_finite() && w.longitudinal_mps.abs() < 50.0) {
            return Err("longitudinal speed not finite or out of range".into());
        }
        let at = stamp_or(now, &w.header);
        self.check_stamp(at, now)?;
        let transverse = (w.transverse_valid && w.transverse_mps.is_finite() && w.transverse_mps.abs() < 50.0)
            .then_some(w.transverse_mps);
        self.log = Some(LogSample { longitudinal_mps: w.longitudinal_mps, transverse_mps: transverse, at });
        Ok(())
    }

    fn ingest_drift(&mut self, d: &CurrentEstimate, now: Time) -> Result<(), String> {
        if !d.initialised {
            // Not bad input: the estimator has had no ground and water velocity
            // yet (or restarted). There is simply no estimate to steer by.
            self.drift = None;
            return Ok(());
        }
        let leeway = if d.leeway_valid && d.leeway_rad.is_finite() { d.leeway_rad } else { 0.0 };
        if !(d.current_north_mps.is_finite() && d.current_east_mps.is_finite()) || leeway.abs() > 0.5 {
            return Err("current or leeway not finite or out of range".into());
        }
        let at = stamp_or(now, &d.header);
        self.check_stamp(at, now)?;
        let sample = DriftSample {
            north_mps: d.current_north_mps,
            east_mps: d.current_east_mps,
            leeway_rad: leeway,
            observable: d.observable,
            at,
        };
        if d.observable {
            self.last_observable_drift = Some(sample);
        }
        self.drift = Some(sample);
        Ok(())
    }

    fn fresh<T>(&self, sample: Option<T>, at: impl Fn(&T) -> Time, now: Time, timeout_s: f64) -> Option<T> {
        sample.filter(|s| {
            let age = now.seconds_since(at(s));
            age <= timeout_s && age >= -self.params.max_future_s
        })
    }

    fn heading_now(&self, now: Time) -> Option<HeadingSample> {
        self.fresh(self.heading, |h| h.at, now, self.params.heading_timeout_s)
    }

    /// The heading to hold or to start an order from: the wave filter's
    /// low-frequency heading when it has one, else the gyro's — not the
    /// wave's yaw of the moment.
    fn steady_heading_rad(&self, h: &HeadingSample) -> f64 {
        self.wave_estimate().map_or(h.heading_rad, |e| e.heading_rad)
    }

    /// The heading sample the loops steer on this period: through the wave
    /// filter when it is on (its low-frequency heading and rate), else as read.
    fn filter_heading(&mut self, raw: Option<HeadingSample>, dt: f64, out: &mut Vec<Output>) -> Option<HeadingSample> {
        if !self.params.wave_filter.enabled {
            return raw;
        }
        let Some(h) = raw else {
            self.wave_filter.lose();
            return None;
        };
        let m = Measurement { heading_rad: h.heading_rad, rate_radps: h.rate_radps, time_s: h.at.as_secs_f64() };
        let (estimate, notes) = self.wave_filter.step(m, self.limiter.last_rad(), dt);
        for n in notes {
            match n {
                Note::Refused(reason) => {
                    out.push(Output::Rejected { what: "sensors/heading (wave filter)".into(), reason })
                }
                Note::Restarted(why) => {
                    out.push(Output::Event { level: Level::Warning, text: format!("wave filter restarted: {why}") })
                }
            }
        }
        match estimate {
            Some(e) if e.heading_rad.is_finite() && e.rate_radps.is_finite() => {
                Some(HeadingSample { heading_rad: e.heading_rad, rate_radps: Some(e.rate_radps), at: h.at })
            }
            _ => Some(h),
        }
    }

    fn log_now(&self, now: Time) -> Option<LogSample> {
        self.fresh(self.log, |l| l.at, now, self.params.log_timeout_s)
    }

    fn fix_now(&self, now: Time) -> Option<Fix> {
        self.fresh(self.fix, |f| f.at, now, self.params.position_timeout_s)
    }

    /// The position this period: the fix, or dead reckoning from it.
    fn position_now(&mut self, now: Time, heading: Option<HeadingSample>) -> Option<Position> {
        if let Some(f) = self.fix_now(now) {
            self.dr = None;
            return Some(Position { pos: f.pos, source: Source::Gnss });
        }
        let fix = self.fix?;
        let since_fix_s = now.seconds_since(fix.at);
        let (Some(h), Some(log)) = (heading, self.log_now(now)) else {
            self.dr = None;
            return None;
        };
        if since_fix_s > self.params.dead_reckoning_limit_s {
            self.dr = None;
            return None;
        }
        let dr = self.dr.get_or_insert(DeadReckoning { pos: fix.pos, last: fix.at });
        let dt = now.seconds_since(dr.last);
        if dt > 0.0 {
            let (s, c) = h.heading_rad.sin_cos();
            let u = log.longitudinal_mps;
            let v = log.transverse_mps.unwrap_or(0.0);
            // "Last current": the estimate when the position was lost, if it was observable.
            let (cn, ce) = self.last_observable_drift.map_or((0.0, 0.0), |d| (d.north_mps, d.east_mps));
            let ned = Vector3::new((u * c - v * s + cn) * dt, (u * s + v * c + ce) * dt, 0.0);
            let mut p = offset_ned(&self.params.ellipsoid, &dr.pos, &ned);
            p.alt_m = 0.0;
            dr.pos = p;
            dr.last = now;
        }
        Some(Position { pos: dr.pos, source: Source::DeadReckoning { since_fix_s } })
    }

    fn command(&mut self, c: &ControlCommand, now: Time, out: &mut Vec<Output>) {
        let by: String = c.post_id.chars().take(64).collect();
        let Some(mode) = Mode::from_msg(c.mode) else {
            out.push(Output::Rejected {
                what: format!("command from {by}"),
                reason: format!("unknown mode {}", c.mode),
            });
            return;
        };
        let refuse = |this: &mut Engine, out: &mut Vec<Output>, why: String| {
            this.reason = format!("{} refused: {why}", mode.name());
            this.status_due = true;
            out.push(Output::Event { level: Level::Warning, text: format!("command from {by}: {}", this.reason) });
        };
        let heading = self.heading_now(now);
        match mode {
            Mode::Stop => {}
            Mode::Manual => {
                if !c.rudder_rad.is_finite() {
                    return refuse(self, out, "rudder angle not finite".into());
                }
                self.manual_rudder_rad = c.rudder_rad.clamp(-self.params.hard_over_rad, self.params.hard_over_rad);
            }
            Mode::Heading => {
                let Some(h) = heading else {
                    return refuse(self, out, "no valid heading".into());
                };
                let steady = self.steady_heading_rad(&h);
                let target = if c.heading_rad.is_finite() { wrap_2pi(c.heading_rad) } else { steady };
                self.heading_target_rad = target;
                if self.mode != Mode::Heading && self.mode != Mode::Track {
                    self.heading_order_rad = Some(steady);
                }
            }
            Mode::Track => {
                if let Some(p) = &self.plan
                    && !c.plan_id.is_empty()
                    && (p.plan_id != c.plan_id || (c.plan_revision != 0 && p.revision != c.plan_revision))
                {
                    let why = format!(
                        "the plan in force is {} revision {}, not the approved {} revision {}",
                        p.plan_id, p.revision, c.plan_id, c.plan_revision
                    );
                    return refuse(self, out, why);
                }
                match self.approach(now) {
                    Ok(ab) => {
                        self.start_track(&ab);
                        if self.mode != Mode::Heading && self.mode != Mode::Track {
                            let steady = heading.map(|h| self.steady_heading_rad(&h));
                            self.heading_order_rad = steady;
                        }
                    }
                    Err(why) => return refuse(self, out, why),
                }
            }
        }
        let before = self.mode;
        self.mode = mode;
        self.reason.clear();
        self.commanded_by = by.clone();
        self.status_due = true;
        out.push(Output::Event {
            level: Level::Info,
            text: format!("{} → {} commanded by {by}", before.name(), mode.name()),
        });
    }

    /// MSC.74(69): may track control start (or continue on a new plan) here?
    fn approach(&self, now: Time) -> Result<Abeam, String> {
        let plan = self.plan.as_ref().ok_or("no plan in force")?;
        let fix = self.fix_now(now).ok_or("no fresh GNSS position")?;
        let h = self.heading_now(now).ok_or("no valid heading")?;
        let p = &self.params;
        let ab = plan.abeam_along(&p.ellipsoid, &fix.pos, f64::NEG_INFINITY, f64::INFINITY).ok_or("no plan track")?;
        if ab.segment_kind != TrajectorySegment::KIND_LEG {
            return Err("the CG is abeam a turn arc; engage on a leg".into());
        }
        if ab.along_m >= plan.length_m() - 1.0 || ab.track.along_track_m > ab.track.leg_length_m {
            return Err("the CG is past the end of the plan".into());
        }
        if ab.track.xte_m.abs() > p.approach_max_xte_m {
            return Err(format!("XTE {:.0} m exceeds {:.0} m", ab.track.xte_m, p.approach_max_xte_m));
        }
        let dh = ssa(self.steady_heading_rad(&h) - ab.track.course_rad);
        if dh.abs() > p.approach_max_heading_difference_rad {
            return Err(format!(
                "heading {:.1}° off the track course (limit {:.1}°)",
                dh.to_degrees(),
                p.approach_max_heading_difference_rad.to_degrees()
            ));
        }
        if let Some(t) = plan.next_turn(ab.along_m) {
            let d = t.wheel_over_along_m - ab.along_m;
            if d < p.approach_min_distance_to_wheel_over_m {
                return Err(format!("wheel-over for {} only {d:.0} m ahead", t.name));
            }
        }
        Ok(ab)
    }

    fn start_track(&mut self, ab: &Abeam) {
        self.track = TrackState { along_hint_m: ab.along_m, ..TrackState::default() };
    }

    fn fall_back_to_heading(&mut self, why: &str, level: Level, out: &mut Vec<Output>) {
        let hold = self.heading_order_rad.or(self.heading.map(|h| self.steady_heading_rad(&h)));
        match hold {
            Some(hd) => {
                self.heading_target_rad = hd;
                self.heading_order_rad = Some(hd);
                self.mode = Mode::Heading;
                self.reason = format!("{why}: heading hold on {:.1}°", hd.to_degrees());
            }
            None => {
                self.manual_rudder_rad = self.limiter.last_rad();
                self.mode = Mode::Manual;
                self.reason = format!("{why}: rudder held");
            }
        }
        self.status_due = true;
        out.push(Output::Event { level, text: self.reason.clone() });
    }

    fn tick(&mut self, now: Time, out: &mut Vec<Output>) {
        let dt = match self.last_tick {
            Some(t) => now.seconds_since(t).clamp(0.0, 1.0),
            None => {
                if let Some(r) = self.rudder_feedback {
                    self.limiter.reset_to(r);
                }
                0.0
            }
        };
        self.last_tick = Some(now);
        let raw = self.heading_now(now);
        let heading = self.filter_heading(raw, dt, out);
        let position = self.position_now(now, heading);
        self.report_transitions(heading.is_some(), position.map(|p| p.source), out);

        if heading.is_none() && matches!(self.mode, Mode::Heading | Mode::Track) {
            self.manual_rudder_rad = match self.params.on_heading_lost {
                OnHeadingLost::HoldLast => self.limiter.last_rad(),
                OnHeadingLost::Amidships => 0.0,
            };
            self.mode = Mode::Manual;
            self.reason = format!(
                "heading lost in {}: rudder {} at {:.1}°",
                if self.pid_in_charge { "heading control" } else { "track control" },
                match self.params.on_heading_lost {
                    OnHeadingLost::HoldLast => "held",
                    OnHeadingLost::Amidships => "amidships",
                },
                self.manual_rudder_rad.to_degrees()
            );
            self.status_due = true;
            out.push(Output::Event { level: Level::Alarm, text: self.reason.clone() });
        }
        if self.mode == Mode::Track && position.is_none() {
            let why = if self.fix.is_some_and(|f| now.seconds_since(f.at) > self.params.dead_reckoning_limit_s) {
                format!("position lost for more than {:.0} s of dead reckoning", self.params.dead_reckoning_limit_s)
            } else {
                "position lost and no dead reckoning (log or heading missing)".to_owned()
            };
            self.fall_back_to_heading(&why, Level::Alarm, out);
        }

        let limit = match self.mode {
            Mode::Manual => self.params.hard_over_rad,
            _ => self.params.rudder_limit_rad,
        };
        let mut target = 0.0;
        let mut pid_now = false;
        match self.mode {
            Mode::Stop => self.heading_order_rad = None,
            Mode::Manual => {
                self.heading_order_rad = None;
                target = self.manual_rudder_rad;
            }
            Mode::Heading => {
                if let Some(h) = heading {
                    let order = self.heading_order_rad.unwrap_or(h.heading_rad);
                    let (o, rate) =
                        slew_heading(order, self.heading_target_rad, self.params.heading_order_rate_limit_radps, dt);
                    self.heading_order_rad = Some(o);
                    self.heading_order_rate_radps = rate;
                    target = self.heading_loop(o, rate, h, dt, limit, 0.0);
                    pid_now = true;
                }
            }
            Mode::Track => {
                if let (Some(h), Some(p)) = (heading, position) {
                    match self.guide(now, &p, h, dt) {
                        Ok(g) => {
                            self.heading_order_rad = Some(g.heading_order_rad);
                            self.heading_order_rate_radps = g.order_rate_radps;
                            if let Some(r) = g.rudder_rad {
                                target = r;
                            } else {
                                target = self.heading_loop(
                                    g.heading_order_rad,
                                    g.order_rate_radps,
                                    h,
                                    dt,
                                    limit,
                                    g.rudder_feed_forward_rad,
                                );
                                pid_now = true;
                            }
                        }
                        Err(why) => {
                            self.fall_back_to_heading(&why, Level::Warning, out);
                            let hd = self.heading_order_rad.unwrap_or(h.heading_rad);
                            target = self.heading_loop(hd, 0.0, h, dt, limit, 0.0);
                            pid_now = true;
                        }
                    }
                }
            }
        }
        self.pid_in_charge = pid_now;
        let rudder = self.limiter.apply(target, limit, dt);
        self.emit(now, rudder, limit, heading.is_some(), position, out);
    }

    /// Runs the heading PID (plus a rudder feed-forward); aligns it first
    /// when it takes over the rudder, so the hand-over is bumpless.
    fn heading_loop(&mut self, order: f64, order_rate: f64, h: HeadingSample, dt: f64, limit: f64, ff: f64) -> f64 {
        let rate = h.rate_radps.unwrap_or(0.0);
        let e = HeadingError::new(order, h.heading_rad, rate, order_rate);
        if !self.pid_in_charge {
            self.pid.align(e, self.limiter.last_rad() - ff, limit);
        }
        ff + self.pid.update(e, dt, limit)
    }

    fn report_transitions(&mut self, heading_valid: bool, source: Option<Source>, out: &mut Vec<Output>) {
        let kind = |s: Option<Source>| match s {
            None => 0,
            Some(Source::Gnss) => 1,
            Some(Source::DeadReckoning { .. }) => 2,
        };
        if kind(source) != kind(self.last_source) {
            let (level, text) = match source {
                Some(Source::Gnss) if self.last_source.is_some() => {
                    (Level::Info, "position regained (GNSS)".to_owned())
                }
                Some(Source::Gnss) => (Level::Info, "position available (GNSS)".to_owned()),
                Some(Source::DeadReckoning { .. }) => (
                    Level::Warning,
                    format!(
                        "position lost: dead reckoning on heading, log and last current for up to {:.0} s",
                        self.params.dead_reckoning_limit_s
                    ),
                ),
                None => (Level::Alarm, "no position (GNSS lost, no dead reckoning)".to_owned()),
            };
            if !(source.is_none() && self.last_source.is_none()) {
                out.push(Output::Event { level, text });
            }
            self.status_due = true;
        }
        if heading_valid != self.heading_was_valid {
            self.status_due = true;
        }
        self.heading_was_valid = heading_valid;
        self.last_source = source;
    }

    /// Speed for the look-ahead: SOG when known and moving, else the plan's.
    fn speed(&self, now: Time, plan: &Plan, t_plan: f64) -> f64 {
        let sog = self.fix_now(now).and_then(|f| f.velocity).map(|(_, s)| s);
        let planned = plan.at(&self.params.ellipsoid, t_plan).map(|s| s.speed_mps);
        sog.filter(|s| *s >= self.params.min_speed_mps)
            .or(planned.filter(|s| *s >= self.params.min_speed_mps))
            .unwrap_or(self.params.min_speed_mps)
    }

    /// The feed-forward heading correction ψ_ff − χ [rad], when nav/drift and
    /// the log are fresh — or, on dead reckoning, from the last observable
    /// current, the one the dead reckoning itself uses (the estimator has no
    /// fix to go on then, and dropping the correction would turn the ship
    /// with the current just when her position is least known).
    fn feed_forward(&self, now: Time, course_rad: f64, dead_reckoning: bool) -> Option<f64> {
        if !self.params.use_drift_feed_forward {
            return None;
        }
        let d = if dead_reckoning {
            self.last_observable_drift?
        } else {
            self.fresh(self.drift, |d| d.at, now, self.params.drift_timeout_s).filter(|d| d.observable)?
        };
        let log = self.log_now(now)?;
        let u = log.longitudinal_mps;
        if u < self.params.min_speed_mps {
            return None;
        }
        // Constant leeway α: solve for the water track W = H + α with the
        // water speed u / cos α, then H = W − α (exact for a given α).
        let set = d.east_mps.atan2(d.north_mps);
        let drift = d.north_mps.hypot(d.east_mps);
        let water_speed = u / d.leeway_rad.cos();
        let cts =
            course_to_steer(course_rad, water_speed, wrap_2pi(set), drift, &LeewayModel::none(), SteeringWind::Calm)
                .ok()?;
        Some(ssa(cts.heading_rad - d.leeway_rad - course_rad))
    }

    fn guide(&mut self, now: Time, p: &Position, h: HeadingSample, dt: f64) -> Result<Guide, String> {
        let prm = self.params.clone();
        let ell = prm.ellipsoid;
        let plan = self.plan.as_ref().ok_or("plan withdrawn")?;
        let t_plan = now.seconds_since(plan.start_time);
        let hint = self.track.along_hint_m;
        let ab = plan
            .abeam_along(&ell, &p.pos, hint - SEARCH_BACK_M, hint + SEARCH_AHEAD_M)
            .ok_or("no plan track near the CG")?;
        if ab.point_index + 2 >= plan.points.len() && ab.track.along_track_m >= ab.track.leg_length_m {
            return Err("end of track".into());
        }
        let speed = self.speed(now, plan, t_plan);
        let turn_sign = plan.turn_at(ab.along_m).map_or(ab.rudder_rad.signum(), |t| t.turn_rad.signum());
        let arc_rate = match (plan.points.get(ab.point_index), plan.points.get(ab.point_index + 1)) {
            (Some(a), Some(b)) if b.time_s > a.time_s => ssa(b.course_rad - a.course_rad) / (b.time_s - a.time_s),
            _ => 0.0,
        };
        let gnss = p.source == Source::Gnss;
        let cog =
            self.fix_now(now).and_then(|f| f.velocity).filter(|(_, sog)| *sog >= prm.min_speed_mps).map(|(c, _)| c);
        let ff = self.feed_forward(now, ab.track.course_rad, !gnss);
        let tr = &mut self.track;
        tr.along_hint_m = ab.along_m;
        tr.abeam = Some(ab);

        if ab.segment_kind == TrajectorySegment::KIND_ARC {
            tr.observation = None;
            if !tr.on_arc {
                tr.on_arc = true;
                tr.arc_correction_rad = 0.0;
                tr.last_arc_observation = Some(now);
            }
            if prm.arc_control == ArcControl::Los {
                let lookahead = (speed * prm.observation_interval_s).max(prm.min_lookahead_m);
                let xc = (-(ab.track.xte_m / lookahead).atan())
                    .clamp(-prm.max_intercept_angle_rad, prm.max_intercept_angle_rad);
                tr.parts = Parts { cross_track_correction_rad: xc, integral_rad: tr.integral_rad, ..Parts::default() };
                return Ok(Guide {
                    heading_order_rad: wrap_2pi(ab.course_rad + xc),
                    order_rate_radps: arc_rate,
                    rudder_rad: None,
                    rudder_feed_forward_rad: 0.0,
                });
            }
            if prm.arc_control == ArcControl::Feedback {
                // The planned rudder as feed-forward, the heading loop on the
                // planned course abeam (with the crab angle of the current
                // and the cross-track term) at the planned rate of turn.
                let lookahead = (speed * prm.observation_interval_s).max(prm.min_lookahead_m);
                let xc = (-(ab.track.xte_m / lookahead).atan())
                    .clamp(-prm.max_intercept_angle_rad, prm.max_intercept_angle_rad);
                let ff_rad = ff.unwrap_or(0.0);
                tr.parts = Parts {
                    feed_forward_rad: ff_rad,
                    cross_track_correction_rad: xc,
                    integral_rad: tr.integral_rad,
                    ..Parts::default()
                };
                return Ok(Guide {
                    heading_order_rad: wrap_2pi(ab.course_rad + ff_rad + xc),
                    order_rate_radps: arc_rate,
                    rudder_rad: None,
                    rudder_feed_forward_rad: ab.rudder_rad,
                });
            }
            let due = tr.last_arc_observation.is_none_or(|t| now.seconds_since(t) >= prm.arc_observation_interval_s);
            if due {
                // "Drift to the inside": where the CG will be `arc_lead_s`
                // on, from its course and rate of turn against the plan's —
                // a ship lagging the planned turn already turns fast by the
                // time it is seen outside, and more rudder then overshoots.
                let lead = prm.arc_lead_s;
                let course_diff = cog.map_or(0.0, |c| ssa(c - ab.course_rad));
                let rate_diff = h.rate_radps.map_or(0.0, |r| r - arc_rate);
                tr.last_arc_observation = Some(now);
                let predicted =
                    ab.track.xte_m + speed * lead * course_diff.sin() + 0.5 * speed * lead * lead * rate_diff;
                let inside = predicted * turn_sign;
                tr.arc_correction_rad = if inside > prm.arc_deadband_m {
                    -prm.arc_rudder_correction_rad * turn_sign
                } else if inside < -prm.arc_deadband_m {
                    prm.arc_rudder_correction_rad * turn_sign
                } else {
                    0.0
                };
            }
            tr.parts = Parts { integral_rad: tr.integral_rad, ..Parts::default() };
            let rudder = (ab.rudder_rad + tr.arc_correction_rad).clamp(-prm.rudder_limit_rad, prm.rudder_limit_rad);
            return Ok(Guide {
                heading_order_rad: wrap_2pi(ab.course_rad),
                order_rate_radps: arc_rate,
                rudder_rad: Some(rudder),
                rudder_feed_forward_rad: 0.0,
            });
        }
        tr.on_arc = false;
        let ff_rad = ff.unwrap_or(0.0);

        // Seed 001 observation of the drift angle over Δt_obs.
        if !gnss {
            tr.observation = None;
        } else {
            let restart = tr.observation.is_none_or(|o| o.segment != ab.segment);
            if restart {
                tr.observation = Some(Observation {
                    start_pos: p.pos,
                    start_at: now,
                    segment: ab.segment,
                    sin_sum: 0.0,
                    cos_sum: 0.0,
                    predicted_sum: 0.0,
                    samples: 0,
                });
            }
            if let Some(o) = tr.observation.as_mut() {
                o.sin_sum += h.heading_rad.sin();
                o.cos_sum += h.heading_rad.cos();
                o.predicted_sum += -ff_rad;
                o.samples += 1;
                let elapsed = now.seconds_since(o.start_at);
                if elapsed >= prm.observation_interval_s && o.samples > 0 {
                    let made_good = rhumb_inverse(&ell, &o.start_pos, &p.pos);
                    if made_good.distance_m >= 0.25 * prm.min_speed_mps * elapsed {
                        let mean_heading = o.sin_sum.atan2(o.cos_sum);
                        tr.gamma_rad = ssa(made_good.course_rad - mean_heading);
                        tr.residual_rad = ssa(tr.gamma_rad - o.predicted_sum / f64::from(o.samples));
                    }
                    *o = Observation {
                        start_pos: p.pos,
                        start_at: now,
                        segment: ab.segment,
                        sin_sum: 0.0,
                        cos_sum: 0.0,
                        predicted_sum: 0.0,
                        samples: 0,
                    };
                }
            }
        }
        let xte = ab.track.xte_m;
        let lookahead = (speed * prm.observation_interval_s).max(prm.min_lookahead_m);
        let xc = (-(xte / lookahead).atan()).clamp(-prm.max_intercept_angle_rad, prm.max_intercept_angle_rad);
        let saturated = self.limiter.last_rad().abs() >= prm.rudder_limit_rad - 1e-9;
        if gnss && xte.abs() < prm.integral_zone_m && !saturated {
            tr.integral_rad = (tr.integral_rad - prm.xte_integral_gain_per_m_s * xte * dt)
                .clamp(-prm.max_integral_rad, prm.max_integral_rad);
        }
        let dc = if prm.use_drift_correction { -tr.residual_rad } else { 0.0 };
        let total = (ff_rad + dc + xc + tr.integral_rad).clamp(-prm.max_correction_rad, prm.max_correction_rad);
        tr.parts = Parts {
            feed_forward_rad: ff_rad,
            drift_correction_rad: dc,
            cross_track_correction_rad: xc,
            integral_rad: tr.integral_rad,
        };
        Ok(Guide {
            heading_order_rad: wrap_2pi(ab.track.course_rad + total),
            order_rate_radps: 0.0,
            rudder_rad: None,
            rudder_feed_forward_rad: 0.0,
        })
    }

    fn emit(
        &mut self,
        now: Time,
        rudder: f64,
        limit: f64,
        heading_valid: bool,
        position: Option<Position>,
        out: &mut Vec<Output>,
    ) {
        let heading_valid_order = matches!(self.mode, Mode::Heading | Mode::Track) && heading_valid;
        let heading_order = self.heading_order_rad.filter(|h| h.is_finite() && heading_valid_order);
        out.push(Output::HeadingOrder(HeadingOrder {
            header: header(now),
            seq: self.seq_heading,
            mode: self.mode.to_msg(),
            valid: heading_order.is_some(),
            heading_rad: heading_order.unwrap_or(0.0),
            rate_of_turn_radps: if heading_order.is_some() { self.heading_order_rate_radps } else { 0.0 },
            rudder_limit_rad: limit,
        }));
        self.seq_heading = self.seq_heading.wrapping_add(1);
        out.push(Output::RudderOrder(RudderOrder {
            header: header(now),
            seq: self.seq_rudder,
            mode: self.mode.to_msg(),
            rudder_rad: rudder,
            rudder_limit_rad: limit,
            rudder_rate_limit_radps: self.params.rudder_rate_limit_radps,
        }));
        self.seq_rudder = self.seq_rudder.wrapping_add(1);

        let due =
            self.status_due || self.last_status.is_none_or(|t| now.seconds_since(t) >= self.params.status_period_s);
        if !due {
            return;
        }
        self.status_due = false;
        self.last_status = Some(now);
        let mut s = ControlStatus {
            header: header(now),
            seq: self.seq_status,
            mode: self.mode.to_msg(),
            mode_reason: self.reason.clone(),
            commanded_by: self.commanded_by.clone(),
            position_source: match position.map(|p| p.source) {
                None => ControlStatus::POSITION_NONE,
                Some(Source::Gnss) => ControlStatus::POSITION_GNSS,
                Some(Source::DeadReckoning { .. }) => ControlStatus::POSITION_DEAD_RECKONING,
            },
            dead_reckoning_s: match position.map(|p| p.source) {
                Some(Source::DeadReckoning { since_fix_s }) => since_fix_s,
                _ => 0.0,
            },
            heading_valid,
            heading_order_rad: heading_order.unwrap_or(0.0),
            heading_order_valid: heading_order.is_some(),
            rudder_order_rad: rudder,
            distance_to_wheel_over_m: -1.0,
            time_to_wheel_over_s: -1.0,
            ..ControlStatus::default()
        };
        self.seq_status = self.seq_status.wrapping_add(1);
        if let Some(plan) = &self.plan {
            s.plan_id = plan.plan_id.clone();
            s.plan_revision = plan.revision;
            if let (Some(ab), Some(p)) = (self.track.abeam.as_ref().filter(|_| self.mode == Mode::Track), position) {
                let t_plan = now.seconds_since(plan.start_time);
                let speed = self.speed(now, plan, t_plan);
                s.track_valid = true;
                s.segment_index = u32::try_from(ab.segment).unwrap_or(u32::MAX);
                s.segment_kind = ab.segment_kind;
                s.point_index = u32::try_from(ab.index_in_segment).unwrap_or(u32::MAX);
                s.waypoint_index = u32::try_from(ab.waypoint).unwrap_or(u32::MAX);
                s.xte_m = ab.track.xte_m;
                s.along_track_m = ab.along_m;
                s.time_ahead_s = ab.time_s - t_plan;
                s.track_course_rad = wrap_2pi(ab.course_rad);
                if let Some(t) = plan.next_turn(ab.along_m) {
                    s.distance_to_wheel_over_m = t.wheel_over_along_m - ab.along_m;
                    s.time_to_wheel_over_s = s.distance_to_wheel_over_m / speed;
                }
                let parts = self.track.parts;
                s.feed_forward_rad = parts.feed_forward_rad;
                s.drift_correction_rad = parts.drift_correction_rad;
                s.cross_track_correction_rad = parts.cross_track_correction_rad;
                s.integral_rad = parts.integral_rad;
                s.drift_angle_rad = self.track.gamma_rad;
                let _ = p;
            }
        }
        if status_is_finite(&s) {
            out.push(Output::Status(Box::new(s)));
        }
    }
}

fn status_is_finite(s: &ControlStatus) -> bool {
    [
        s.dead_reckoning_s,
        s.xte_m,
        s.along_track_m,
        s.time_ahead_s,
        s.distance_to_wheel_over_m,
        s.time_to_wheel_over_s,
        s.track_course_rad,
        s.feed_forward_rad,
        s.drift_correction_rad,
        s.cross_track_correction_rad,
        s.integral_rad,
        s.drift_angle_rad,
        s.heading_order_rad,
        s.rudder_order_rad,
    ]
    .iter()
    .all(|v| v.is_finite())
}
