//! The traffic monitor, as an engine: `step(input, now) -> outputs`.
//!
//! Issue "Safety monitors", traffic part: seed 004 names D_CPA and T_CPA
//! against the limits D_min and T_min; seed 001 asks for automatic
//! monitoring of the approach to other ships with a choice of manoeuvre.
//!
//! - **Targets** come from `sensors/ais` ([`Input::Ais`]): position reports
//!   (types 1–3, 18, 19) keyed by MMSI, joined with static and voyage data
//!   (5, 19, 24). Garbage never enters the table and is counted
//!   ([`Rejection`], [`table`]). Own-ship messages (`own_ship`, !AIVDO, and
//!   the configured or learnt own MMSI) are not targets.
//! - **Age.** A target is *lost* when it has not reported for the time its
//!   nominal reporting interval calls for (`lost_after_*`: IEC 62388 and
//!   IMO MSC.192(79) 5.29.5 tie the lost-target alarm to the reporting rate)
//!   and *aged out* — dropped — later (`age_out_s` for class A underway,
//!   `age_out_slow_s` for class B and for class A at anchor or moored).
//!   Reporting intervals are ITU-R M.1371-5 Annex 1 Table 1: class A every
//!   2–10 s underway (3.3–2 s when turning), 3 min at anchor or moored at
//!   ≤ 3 kn; class B "CS" every 30 s above 2 kn and 3 min at or below.
//! - **Dead reckoning.** Between reports a target moves on its last course
//!   and speed over ground (heading when it sends no COG, stationary at
//!   ≤ 0.5 kn without COG), to `now`, lost or not.
//! - **Own ship** from `nav/cg` ([`Input::OwnShip`], `CgState`): position,
//!   course and speed over ground. When its velocity is invalid, the
//!   velocity through the water is used instead: the true heading of the
//!   `CgState` and the log's longitudinal speed ([`Input::WaterSpeed`],
//!   plus the transverse speed when a dual-axis log gives it), no older
//!   than `own_ship_timeout_s`. That ignores the current (and the leeway
//!   without a transverse log): CPAs against targets moving over ground are
//!   then off by the current times the time to CPA; the picture says which
//!   velocity was used ([`VelocitySource`]). Neither: no CPA (the targets
//!   are still tracked and the conditions keep their state).
//! - **CPA/TCPA** ([`cpa`]) of every target by relative motion in the own
//!   ship's local tangent plane (NED at the own ship's dead-reckoned
//!   position). Positions enter it exactly (ECEF difference,
//!   `usv_navmath::geodetic::ned_between`) and each target's velocity is
//!   rotated from its own NED frame into the own ship's (the meridians
//!   converge by Δλ·sin φ: 0.1° at 5 nm east at 54° N, ~10 m on a CPA).
//!   What is flat: (1) the range is the horizontal part of the chord, short
//!   of the distance on the ellipsoid by ≈ (d/R)²/8 — 4·10⁻⁶, 0.15 m, at
//!   20 nm (`tests/geodesy.rs` checks < 0.01 % at 20 nm); (2) both ships are
//!   extrapolated on straight lines in the plane, while a ship holding its
//!   COG sails a rhumb line, which parts from the straight line by
//!   s²·|sin C|·tan φ/(2R) after a run s: over the 4 nm a 20 kn ship runs in
//!   T_min = 12 min, 3.7 m at 45° and 7.5 m at 60° of latitude (0.1 % of the
//!   run; `tests/geodesy.rs`: 4.6 m against rhumb-line motion on the
//!   ellipsoid at 60° N). Both are far below the AIS position and COG
//!   errors; the table is re-evaluated from fresh reports every tick.
//! - **Dangerous target**: D_CPA < D_min and 0 ≤ T_CPA < T_min raises an
//!   alarm condition `cpa/<mmsi>`; it clears when D_CPA ≥ D_min +
//!   `cpa_hysteresis_m`, or T_CPA ≥ T_min + `tcpa_hysteresis_s` or below
//!   −`tcpa_hysteresis_s` (passed and opening), or there is no relative
//!   motion, or the target is dropped. No relative motion is never
//!   dangerous (T_CPA undefined), even at a range below D_min: that is
//!   close quarters, not an approach.
//! - **Lost target**: a warning condition `lost_target/<mmsi>` while a
//!   target is lost, if it passes the lost-target filter (within
//!   `lost_filter_range_m` of the own ship and at least
//!   `lost_filter_min_speed_mps` at its last report); cleared when it
//!   reports again or is dropped.
//! - Conditions go out on `alarms/conditions` ([`Output::Condition`]) when
//!   they change, and the active ones again every `condition_refresh_s`,
//!   as vessel-link does; the alert list (deviation alarm) owns their BAM
//!   states, with kinds `Alert.KIND_DANGEROUS_TARGET` and `KIND_LOST_TARGET`.
//! - **Advice** ([`advice`]) for every dangerous target: the smallest course
//!   alteration to starboard and to port, and the smallest speed reduction,
//!   that open its CPA to D_min, with the own ship's turn by seed 003's
//!   model. It is a proposal for the shore operator ([`Output::Advice`]); it
//!   never steers.
//!
//! The engine evaluates on [`Input::Tick`] (the node: 1 Hz): it ages the
//! table, computes every CPA, updates and sends the conditions, the advice
//! and the picture ([`Output::Picture`]). AIS and own-ship inputs only
//! update the table.

pub mod advice;
pub mod cpa;
pub mod params;
pub mod table;

pub use advice::{Advice, CourseAlteration, SpeedReduction};
pub use cpa::Cpa;
pub use params::{AdviceParams, Params, ParamsError, TurningParams};
pub use table::{AisClass, CourseSource, Rejection, StaticData};

use advice::{Other, Situation, Turns};
use nalgebra::{Vector2, Vector3};
use std::collections::BTreeMap;
use table::{Accepted, Report};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{AisTarget, Alert, AlertCondition, CgState, WaterSpeed};
use usv_navmath::angle::wrap_2pi;
use usv_navmath::frames::{course_speed_from_ne, ne_from_course_speed};
use usv_navmath::geodetic::{ned_between, ned_to_ecef_rotation, offset_ned};
use usv_navmath::units::{m_to_nmi, mps_to_knots};
use usv_navmath::{Ellipsoid, GeoPoint};

/// The alert kinds of this monitor's conditions.
pub const KIND_DANGEROUS_TARGET: u8 = usv_msgs::usv::Alert::KIND_DANGEROUS_TARGET;
pub const KIND_LOST_TARGET: u8 = usv_msgs::usv::Alert::KIND_LOST_TARGET;
/// `AlertCondition.source` of this node.
pub const SOURCE: &str = "traffic_monitor";
/// Alert condition ids: `cpa/<mmsi>`, `lost_target/<mmsi>`.
pub fn cpa_id(mmsi: u32) -> String {
    format!("cpa/{mmsi}")
}
pub fn lost_id(mmsi: u32) -> String {
    format!("lost_target/{mmsi}")
}

/// AIS positions are WGS 84 (ITU-R M.1371), as is `nav/cg`.
const WGS84: Ellipsoid = Ellipsoid::WGS84;
/// A log speed beyond this is not a ship's \[m/s\].
const MAX_LOG_SPEED_MPS: f64 = 40.0;

/// What the engine is given.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// One decoded AIS message (`sensors/ais`).
    Ais(Box<AisTarget>),
    /// The own ship (`nav/cg`).
    OwnShip(Box<CgState>),
    /// The log (`sensors/water_speed`): the fallback for an invalid velocity.
    WaterSpeed(WaterSpeed),
    /// Evaluate now (the node: 1 Hz).
    Tick,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    Info,
    Warning,
    Alarm,
}

/// What the engine returns.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// The table as evaluated at a tick.
    Picture(Box<Picture>),
    /// Proposals for one dangerous target, at every tick while it is dangerous.
    Advice(Box<Advice>),
    /// To the alert list (`alarms/conditions`).
    Condition(AlertCondition),
    /// For the log.
    Event { level: Level, text: String },
}

/// Which velocity of the own ship the CPAs are computed with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VelocitySource {
    /// `CgState` course and speed over ground.
    OverGround,
    /// `CgState` heading and the log's speed through the water (velocity invalid).
    ThroughWater,
}

/// The own ship as the CPAs use it.
#[derive(Debug, Clone, PartialEq)]
pub struct OwnShip {
    /// Dead-reckoned to the tick from the `CgState`.
    pub position: GeoPoint,
    pub course_rad: f64,
    pub speed_mps: f64,
    pub heading_rad: f64,
    pub velocity_source: VelocitySource,
    /// Age of the `CgState` \[s\].
    pub age_s: f64,
}

/// A target relative to the own ship.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relative {
    pub range_m: f64,
    /// True bearing from the own ship \[rad\], [0, 2π).
    pub bearing_rad: f64,
    pub cpa: Cpa,
    /// Relative course and speed (of the target as seen from the own ship).
    pub relative_course_rad: f64,
    pub relative_speed_mps: f64,
}

/// One target of the picture.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetReport {
    pub mmsi: u32,
    pub class: AisClass,
    /// Static and voyage data, when any has come (default otherwise).
    pub static_data: Option<StaticData>,
    /// Dead-reckoned to the tick.
    pub position: GeoPoint,
    pub course_rad: f64,
    pub speed_mps: f64,
    pub course_source: CourseSource,
    pub heading_rad: Option<f64>,
    pub navigation_status: u8,
    /// Since its last position report \[s\].
    pub age_s: f64,
    pub lost: bool,
    /// `None` while the own ship is unknown.
    pub relative: Option<Relative>,
    /// The dangerous-target condition is active.
    pub dangerous: bool,
    /// The lost-target condition is active.
    pub lost_warning: bool,
}

/// The picture at one tick.
#[derive(Debug, Clone, PartialEq)]
pub struct Picture {
    pub stamp: Time,
    pub own: Option<OwnShip>,
    /// By range when the own ship is known, else by MMSI.
    pub targets: Vec<TargetReport>,
}

/// What became of the inputs since start.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Counters {
    /// Position reports accepted.
    pub position_reports: u64,
    /// Static reports accepted (5, 24, and the static part of 19).
    pub static_reports: u64,
    /// Own-ship messages (not targets).
    pub own_ship: u64,
    /// AIS messages refused, by reason.
    pub rejected: BTreeMap<Rejection, u64>,
    /// `CgState` / `WaterSpeed` refused (not finite, out of range, no fix).
    pub own_rejected: u64,
    /// Targets dropped for a new one with the table full.
    pub evicted: u64,
    /// Targets aged out.
    pub aged_out: u64,
}

impl Counters {
    pub fn rejected_total(&self) -> u64 {
        self.rejected.values().sum()
    }
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Condition {
    active: bool,
    sent: Option<Time>,
}

#[derive(Debug, Clone, PartialEq)]
struct Track {
    report: Report,
    cpa: Condition,
    lost: Condition,
}

#[derive(Debug, Clone, PartialEq)]
struct OwnFix {
    time: Time,
    position: GeoPoint,
    heading_rad: f64,
    /// (course, speed) over ground when valid.
    over_ground: Option<(f64, f64)>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Log {
    time: Time,
    longitudinal_mps: f64,
    transverse_mps: Option<f64>,
}

/// One target evaluated at a tick.
struct Evaluated {
    mmsi: u32,
    position: GeoPoint,
    age_s: f64,
    lost: bool,
    /// Relative position and velocity in the own ship's plane.
    rv: Option<(Vector2<f64>, Vector2<f64>)>,
    relative: Option<Relative>,
}

/// The traffic monitor.
#[derive(Debug, Clone)]
pub struct Engine {
    params: Params,
    turns: Turns,
    tracks: BTreeMap<u32, Track>,
    statics: BTreeMap<u32, StaticData>,
    own: Option<OwnFix>,
    log: Option<Log>,
    learnt_own_mmsi: Option<u32>,
    own_known: bool,
    counters: Counters,
}

/// `now − then` \[s\], by integer nanoseconds and one division (exact for
/// whole seconds, so that an age on a limit compares as it should; the
/// product `Time::seconds_since` uses is off by an ulp).
fn secs(now: Time, then: Time) -> f64 {
    (now.to_nanos() - then.to_nanos()) as f64 / 1e9
}

/// The receive time of a message: its stamp, unless it has none, is
/// malformed, or is later than now (a clock ahead must not make a report
/// last longer).
fn receive_time(stamp: Time, now: Time) -> Time {
    if stamp.is_zero() || stamp.nanosec >= 1_000_000_000 || stamp.to_nanos() > now.to_nanos() { now } else { stamp }
}

impl Engine {
    pub fn new(params: Params) -> Result<Engine, ParamsError> {
        params.validate()?;
        let t = &params.advice.turning;
        let model = t.model().map_err(|e| ParamsError(vec![e]))?;
        let turns = Turns::new(model, t.rudder_rad, t.reference_speed_mps, params.advice.max_alteration_rad);
        Ok(Engine {
            params,
            turns,
            tracks: BTreeMap::new(),
            statics: BTreeMap::new(),
            own: None,
            log: None,
            learnt_own_mmsi: None,
            own_known: false,
            counters: Counters::default(),
        })
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn counters(&self) -> &Counters {
        &self.counters
    }

    /// MMSIs in the table.
    pub fn mmsis(&self) -> impl Iterator<Item = u32> + '_ {
        self.tracks.keys().copied()
    }

    pub fn target_count(&self) -> usize {
        self.tracks.len()
    }

    /// Static data held for an MMSI.
    pub fn static_data(&self, mmsi: u32) -> Option<&StaticData> {
        self.statics.get(&mmsi)
    }

    pub fn step(&mut self, input: Input, now: Time) -> Vec<Output> {
        let mut out = Vec::new();
        match input {
            Input::Ais(m) => self.ais(&m, now, &mut out),
            Input::OwnShip(s) => self.own_ship(&s, now),
            Input::WaterSpeed(w) => self.water_speed(&w, now),
            Input::Tick => self.tick(now, &mut out),
        }
        out
    }

    // -- inputs ---------------------------------------------------------------

    fn reject(&mut self, why: Rejection) {
        *self.counters.rejected.entry(why).or_default() += 1;
    }

    fn is_own_mmsi(&self, mmsi: u32) -> bool {
        (self.params.own_mmsi != 0 && mmsi == self.params.own_mmsi) || self.learnt_own_mmsi == Some(mmsi)
    }

    fn ais(&mut self, m: &AisTarget, now: Time, out: &mut Vec<Output>) {
        if m.own_ship {
            self.counters.own_ship += 1;
            if table::valid_mmsi(m.mmsi) && self.learnt_own_mmsi != Some(m.mmsi) {
                self.learnt_own_mmsi = Some(m.mmsi);
                self.drop_target(m.mmsi, now, "it is the own ship (!AIVDO)", out);
            }
            return;
        }
        if self.is_own_mmsi(m.mmsi) {
            self.counters.own_ship += 1;
            return;
        }
        let time = receive_time(m.header.stamp, now);
        let oldest_kept = self.params.age_out_s.max(self.params.age_out_slow_s);
        if secs(now, time) > oldest_kept {
            return self.reject(Rejection::Stale);
        }
        let accepted = match table::check(m, time) {
            Ok(a) => a,
            Err(why) => return self.reject(why),
        };
        match accepted {
            Accepted::Static(s) => {
                self.counters.static_reports += 1;
                self.put_static(m.mmsi, s);
            }
            Accepted::Position(report, stat) => {
                if let Some(t) = self.tracks.get_mut(&m.mmsi) {
                    if time.to_nanos() < t.report.time.to_nanos() {
                        return self.reject(Rejection::Stale);
                    }
                    t.report = report;
                } else {
                    if self.tracks.len() >= self.params.max_targets {
                        let stalest = self.tracks.iter().min_by_key(|(_, t)| t.report.time).map(|(k, _)| *k);
                        if let Some(k) = stalest {
                            self.counters.evicted += 1;
                            self.drop_target(k, now, "the table is full", out);
                        }
                    }
                    let track = Track { report, cpa: Condition::default(), lost: Condition::default() };
                    self.tracks.insert(m.mmsi, track);
                }
                self.counters.position_reports += 1;
                if let Some(s) = stat {
                    self.counters.static_reports += 1;
                    self.put_static(m.mmsi, s);
                }
            }
        }
    }

    fn put_static(&mut self, mmsi: u32, s: StaticData) {
        if !self.statics.contains_key(&mmsi) && self.statics.len() >= self.params.max_targets {
            // Prefer dropping the static data of an MMSI that is not a target.
            let victim = self
                .statics
                .iter()
                .filter(|(k, _)| !self.tracks.contains_key(k))
                .min_by_key(|(_, s)| s.received)
                .or_else(|| self.statics.iter().min_by_key(|(_, s)| s.received))
                .map(|(k, _)| *k);
            if let Some(k) = victim {
                self.statics.remove(&k);
            }
        }
        table::merge_static(&mut self.statics, mmsi, s);
    }

    fn own_ship(&mut self, s: &CgState, now: Time) {
        let position = GeoPoint::new(s.latitude_rad, s.longitude_rad, 0.0);
        // NavSatStatus STATUS_NO_FIX = −1.
        if !position.is_valid() || s.fix_status < 0 || !(s.heading_rad.is_finite()) {
            self.counters.own_rejected += 1;
            return;
        }
        let over_ground = (s.velocity_valid
            && s.course_over_ground_rad.is_finite()
            && s.speed_over_ground_mps.is_finite()
            && (0.0..MAX_LOG_SPEED_MPS).contains(&s.speed_over_ground_mps))
        .then_some((s.course_over_ground_rad, s.speed_over_ground_mps));
        let time = receive_time(s.header.stamp, now);
        if self.own.as_ref().is_some_and(|o| time.to_nanos() < o.time.to_nanos()) {
            self.counters.own_rejected += 1;
            return;
        }
        self.own = Some(OwnFix { time, position, heading_rad: wrap_2pi(s.heading_rad), over_ground });
    }

    fn water_speed(&mut self, w: &WaterSpeed, now: Time) {
        let ok = |v: f64| v.is_finite() && v.abs() < MAX_LOG_SPEED_MPS;
        if !ok(w.longitudinal_mps) || (w.transverse_valid && !ok(w.transverse_mps)) {
            self.counters.own_rejected += 1;
            return;
        }
        self.log = Some(Log {
            time: receive_time(w.header.stamp, now),
            longitudinal_mps: w.longitudinal_mps,
            transverse_mps: w.transverse_valid.then_some(w.transverse_mps),
        });
    }

    // -- evaluation -----------------------------------------------------------

    /// The own ship at `now`, or `None` when unknown or stale.
    fn own_at(&self, now: Time) -> Option<OwnShip> {
        let fix = self.own.as_ref()?;
        let age = secs(now, fix.time).max(0.0);
        let timeout = self.params.own_ship_timeout_s;
        if age > timeout {
            return None;
        }
        let (vn, ve, source) = match (fix.over_ground, &self.log) {
            (Some((c, v)), _) => {
                let (n, e) = ne_from_course_speed(c, v);
                (n, e, VelocitySource::OverGround)
            }
            (None, Some(log)) if secs(now, log.time).max(0.0) <= timeout => {
                // Body (ahead, starboard) → NED by the true heading.
                let (s, c) = fix.heading_rad.sin_cos();
                let (u, v) = (log.longitudinal_mps, log.transverse_mps.unwrap_or(0.0));
                (u * c - v * s, u * s + v * c, VelocitySource::ThroughWater)
            }
            _ => return None,
        };
        let position = offset_ned(&WGS84, &fix.position, &Vector3::new(vn * age, ve * age, 0.0));
        let (course, speed) = course_speed_from_ne(vn, ve);
        Some(OwnShip {
            position: GeoPoint::new(position.lat_rad, position.lon_rad, 0.0),
            course_rad: course,
            speed_mps: speed,
            heading_rad: fix.heading_rad,
            velocity_source: source,
            age_s: age,
        })
    }

    fn lost_after(&self, r: &Report) -> f64 {
        if r.slow_reporter() {
            self.params.lost_after_slow_s
        } else if r.class == table::AisClass::B {
            self.params.lost_after_class_b_s
        } else {
            self.params.lost_after_s
        }
    }

    fn age_out(&self, r: &Report) -> f64 {
        if r.class == table::AisClass::B || r.anchored_or_moored() {
            self.params.age_out_slow_s
        } else {
            self.params.age_out_s
        }
    }

    fn name_of(&self, mmsi: u32) -> String {
        match self.statics.get(&mmsi) {
            Some(s) if !s.name.is_empty() => format!("{mmsi} \"{}\"", s.name),
            _ => mmsi.to_string(),
        }
    }

    /// Removes a target, clearing its active conditions.
    fn drop_target(&mut self, mmsi: u32, now: Time, why: &str, out: &mut Vec<Output>) {
        let Some(t) = self.tracks.remove(&mmsi) else { return };
        let who = self.name_of(mmsi);
        if t.cpa.active {
            out.push(Output::Condition(self.condition(
                cpa_id(mmsi),
                KIND_DANGEROUS_TARGET,
                Alert::PRIORITY_ALARM,
                false,
                format!("dangerous target {who}: dropped, {why}"),
                0.0,
                self.params.cpa_limit_m,
                now,
            )));
        }
        if t.lost.active {
            out.push(Output::Condition(self.condition(
                lost_id(mmsi),
                KIND_LOST_TARGET,
                Alert::PRIORITY_WARNING,
                false,
                format!("lost target {who}: dropped, {why}"),
                secs(now, t.report.time).max(0.0),
                self.lost_after(&t.report),
                now,
            )));
        }
        if t.cpa.active || t.lost.active {
            out.push(Output::Event { level: Level::Warning, text: format!("target {who} dropped: {why}") });
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn condition(
        &self,
        id: String,
        kind: u8,
        priority: u8,
        active: bool,
        text: String,
        value: f64,
        limit: f64,
        now: Time,
    ) -> AlertCondition {
        AlertCondition {
            header: Header::new(now, ""),
            source: SOURCE.into(),
            id,
            kind,
            priority,
            active,
            text,
            value: if value.is_finite() { value } else { 0.0 },
            limit,
        }
    }

    fn evaluate(&self, mmsi: u32, t: &Track, own: Option<&OwnShip>, now: Time) -> Evaluated {
        let r = &t.report;
        let age = secs(now, r.time).max(0.0);
        // The target's velocity in its own NED frame, and its dead-reckoned position.
        let (vn, ve) = ne_from_course_speed(r.course_rad, r.speed_mps);
        let dr = offset_ned(&WGS84, &r.position, &Vector3::new(vn * age, ve * age, 0.0));
        let position = GeoPoint::new(dr.lat_rad, dr.lon_rad, 0.0);
        let lost = age > self.lost_after(r);
        let rv = own.map(|o| {
            // Exact position difference; velocity rotated from the target's
            // NED frame into the own ship's (meridian convergence).
            let d = ned_between(&WGS84, &o.position, &r.position);
            let v_ecef = ned_to_ecef_rotation(&r.position) * Vector3::new(vn, ve, 0.0);
            let v = ned_to_ecef_rotation(&o.position).inverse() * v_ecef;
            let v = Vector2::new(v.x, v.y);
            (Vector2::new(d.x, d.y) + v * age, v)
        });
        let relative = own.zip(rv).map(|(o, (p, v))| {
            let (on, oe) = ne_from_course_speed(o.course_rad, o.speed_mps);
            let w = v - Vector2::new(on, oe);
            let (rc, rs) = course_speed_from_ne(w.x, w.y);
            Relative {
                range_m: p.norm(),
                bearing_rad: wrap_2pi(p.y.atan2(p.x)),
                cpa: cpa::linear_cpa(p, w),
                relative_course_rad: rc,
                relative_speed_mps: rs,
            }
        });
        Evaluated { mmsi, position, age_s: age, lost, rv, relative }
    }

    fn tick(&mut self, now: Time, out: &mut Vec<Output>) {
        let own = self.own_at(now);
        match (&own, self.own_known) {
            (Some(o), false) => {
                self.own_known = true;
                let how = match o.velocity_source {
                    VelocitySource::OverGround => "over ground",
                    VelocitySource::ThroughWater => "through the water (heading and log: velocity invalid)",
                };
                out.push(Output::Event { level: Level::Info, text: format!("own ship known, velocity {how}") });
            }
            (None, true) => {
                self.own_known = false;
                out.push(Output::Event {
                    level: Level::Warning,
                    text: "own ship unknown or stale (nav/cg, or its velocity and the log): no CPA; the conditions \
                           keep their state"
                        .into(),
                });
            }
            _ => {}
        }

        // Age out.
        let expired: Vec<(u32, f64)> = self
            .tracks
            .iter()
            .filter_map(|(k, t)| {
                let age = secs(now, t.report.time);
                (age > self.age_out(&t.report)).then_some((*k, age))
            })
            .collect();
        for (k, age) in expired {
            self.counters.aged_out += 1;
            self.drop_target(k, now, &format!("aged out, no report for {age:.0} s"), out);
        }
        let keep = self.params.static_keep_s;
        let tracks = &self.tracks;
        self.statics.retain(|k, s| tracks.contains_key(k) || secs(now, s.received) <= keep);

        // Evaluate every target.
        let evaluated: Vec<Evaluated> =
            self.tracks.iter().map(|(k, t)| self.evaluate(*k, t, own.as_ref(), now)).collect();

        // Conditions.
        let p = self.params.clone();
        let mut dangerous: Vec<usize> = Vec::new();
        for (i, e) in evaluated.iter().enumerate() {
            let who = self.name_of(e.mmsi);
            let Some(t) = self.tracks.get(&e.mmsi) else { continue };
            let (mut cpa_state, mut lost_state) = (t.cpa, t.lost);
            let speed = t.report.speed_mps;
            let lost_limit = self.lost_after(&t.report);

            // Dangerous target, with hysteresis; held while the own ship is unknown.
            if let Some(rel) = &e.relative {
                let within = |d_extra: f64, t_lo: f64, t_extra: f64| {
                    rel.cpa.distance_m < p.cpa_limit_m + d_extra
                        && rel.cpa.time_s.is_some_and(|t| t >= t_lo && t < p.tcpa_limit_s + t_extra)
                };
                let want = if cpa_state.active {
                    within(p.cpa_hysteresis_m, -p.tcpa_hysteresis_s, p.tcpa_hysteresis_s)
                } else {
                    within(0.0, 0.0, 0.0)
                };
                let text = || match rel.cpa.time_s {
                    Some(tc) => format!(
                        "{} target {who}: CPA {:.2} nm in {:.1} min (limits {:.2} nm, {:.0} min), bearing {:05.1}°, \
                         range {:.2} nm",
                        if want { "dangerous" } else { "no longer dangerous:" },
                        m_to_nmi(rel.cpa.distance_m),
                        tc / 60.0,
                        m_to_nmi(p.cpa_limit_m),
                        p.tcpa_limit_s / 60.0,
                        rel.bearing_rad.to_degrees(),
                        m_to_nmi(rel.range_m)
                    ),
                    None => format!(
                        "no longer dangerous: target {who}: no relative motion, range {:.2} nm",
                        m_to_nmi(rel.range_m)
                    ),
                };
                self.send(&mut cpa_state, want, now, out, || {
                    (
                        cpa_id(e.mmsi),
                        KIND_DANGEROUS_TARGET,
                        Alert::PRIORITY_ALARM,
                        text(),
                        rel.cpa.distance_m,
                        p.cpa_limit_m,
                    )
                });
            } else if cpa_state.active {
                self.refresh(&mut cpa_state, now, out, || {
                    (
                        cpa_id(e.mmsi),
                        KIND_DANGEROUS_TARGET,
                        Alert::PRIORITY_ALARM,
                        format!("dangerous target {who}: own ship unknown, last state held"),
                        0.0,
                        p.cpa_limit_m,
                    )
                });
            }

            // Lost target, through the filter.
            let in_filter = speed >= p.lost_filter_min_speed_mps
                && e.relative.as_ref().map_or(lost_state.active, |r| r.range_m <= p.lost_filter_range_m);
            let want = e.lost && in_filter;
            let text = || {
                if want {
                    let at = e.relative.map_or(String::new(), |r| {
                        format!(", dead-reckoned at {:05.1}° {:.2} nm", r.bearing_rad.to_degrees(), m_to_nmi(r.range_m))
                    });
                    format!("lost target {who}: no AIS report for {:.0} s{at}", e.age_s)
                } else if e.lost {
                    format!("lost target {who}: outside the lost-target filter")
                } else {
                    format!("lost target {who}: reporting again")
                }
            };
            self.send(&mut lost_state, want, now, out, || {
                (lost_id(e.mmsi), KIND_LOST_TARGET, Alert::PRIORITY_WARNING, text(), e.age_s, lost_limit)
            });

            if let Some(t) = self.tracks.get_mut(&e.mmsi) {
                t.cpa = cpa_state;
                t.lost = lost_state;
            }
            if cpa_state.active && e.relative.is_some() {
                dangerous.push(i);
            }
        }

        // Advice.
        if p.advice.enabled
            && let Some(o) = &own
        {
            let others: Vec<Other> =
                evaluated.iter().filter_map(|e| e.rv.map(|(r, v)| Other { mmsi: e.mmsi, r, v })).collect();
            for &i in &dangerous {
                let e = &evaluated[i];
                let Some((r, v)) = e.rv else { continue };
                let sit = Situation {
                    course_rad: o.course_rad,
                    speed_mps: o.speed_mps,
                    target: Other { mmsi: e.mmsi, r, v },
                    others: &others,
                    cpa_limit_m: p.cpa_limit_m,
                    tcpa_limit_s: p.tcpa_limit_s,
                    goal_m: p.cpa_limit_m + p.advice.margin_m,
                    speed_time_constant_s: p.advice.speed_time_constant_s,
                };
                let name = self.statics.get(&e.mmsi).map(|s| s.name.clone()).unwrap_or_default();
                out.push(Output::Advice(Box::new(advice::advise(&self.turns, &sit, now, &name))));
            }
        }

        // Picture.
        let mut targets: Vec<TargetReport> = evaluated
            .into_iter()
            .filter_map(|e| {
                let t = self.tracks.get(&e.mmsi)?;
                let r = &t.report;
                Some(TargetReport {
                    mmsi: e.mmsi,
                    class: r.class,
                    static_data: self.statics.get(&e.mmsi).cloned(),
                    position: e.position,
                    course_rad: r.course_rad,
                    speed_mps: r.speed_mps,
                    course_source: r.course_source,
                    heading_rad: r.heading_rad,
                    navigation_status: r.navigation_status,
                    age_s: e.age_s,
                    lost: e.lost,
                    relative: e.relative,
                    dangerous: t.cpa.active,
                    lost_warning: t.lost.active,
                })
            })
            .collect();
        if own.is_some() {
            targets.sort_by(|a, b| {
                let range = |t: &TargetReport| t.relative.map_or(f64::INFINITY, |r| r.range_m);
                range(a).total_cmp(&range(b)).then(a.mmsi.cmp(&b.mmsi))
            });
        }
        out.push(Output::Picture(Box::new(Picture { stamp: now, own, targets })));
    }

    /// Sends a condition when it changes, and again every
    /// `condition_refresh_s` while active.
    fn send(
        &self,
        state: &mut Condition,
        want: bool,
        now: Time,
        out: &mut Vec<Output>,
        make: impl FnOnce() -> (String, u8, u8, String, f64, f64),
    ) {
        if want != state.active {
            state.active = want;
            let (id, kind, priority, text, value, limit) = make();
            out.push(Output::Condition(self.condition(id, kind, priority, want, text, value, limit, now)));
            state.sent = Some(now);
        } else if want {
            self.refresh(state, now, out, make);
        }
    }

    fn refresh(
        &self,
        state: &mut Condition,
        now: Time,
        out: &mut Vec<Output>,
        make: impl FnOnce() -> (String, u8, u8, String, f64, f64),
    ) {
        if state.sent.is_none_or(|t| secs(now, t) >= self.params.condition_refresh_s) {
            let (id, kind, priority, text, value, limit) = make();
            out.push(Output::Condition(self.condition(id, kind, priority, true, text, value, limit, now)));
            state.sent = Some(now);
        }
    }
}

/// For the node's log lines: a target in human units.
pub fn describe_target(t: &TargetReport) -> String {
    let name = t.static_data.as_ref().map_or("", |s| s.name.as_str());
    let rel = t.relative.map_or(String::new(), |r| {
        format!(
            " {:05.1}° {:.2} nm CPA {:.2} nm{}",
            r.bearing_rad.to_degrees(),
            m_to_nmi(r.range_m),
            m_to_nmi(r.cpa.distance_m),
            r.cpa.time_s.map_or(" (no relative motion)".to_owned(), |t| format!(" in {:.1} min", t / 60.0))
        )
    });
    format!(
        "{} {name} {:05.1}° {:.1} kn{rel}{}",
        t.mmsi,
        t.course_rad.to_degrees(),
        mps_to_knots(t.speed_mps),
        if t.lost { " LOST" } else { "" }
    )
}
