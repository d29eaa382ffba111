//! Deviation alarm engine (issue 4, `alarms/state`): checks the ship's CG
//! against the plan in force and keeps the alert list under the IMO
//! MSC.302(87) bridge alert management model.
//!
//! `Engine::step(input, now) -> Vec<Output>`: no DDS, no async, no clock
//! reads. The node converts messages to [`Input`], calls `step` with its one
//! clock, and publishes the [`Output`]s.
//!
//! Checks (alert id — priority — condition):
//!
//! | id | priority | raised when |
//! |---|---|---|
//! | `deviation` | alarm | seed 001 eq. 14–19 distance of the CG from the plan point for the CG's fix time > `allowed_deviation_m` |
//! | `xte` | alarm | XTE (`usv_navmath::track`, + = starboard) beyond the leg's starboard / port limit |
//! | `course_difference` | warning | \|COG − planned course abeam\| > limit (SOG ≥ `min_speed_for_course_mps`) |
//! | `time_lag` | caution | \|time ahead/behind the plan\| > `time_lag_limit_s` |
//! | `early_course_change/<WP>` | warning | abeam plan time within `early_course_change_lead_s` before the wheel-over point |
//! | `wheel_over/<WP>` | warning | abeam plan time between wheel-over and end of turn |
//! | `end_of_track` | warning | abeam plan time within `end_of_track_lead_s` of the last point |
//! | `position_lost` | alarm | no valid CG for `position_stale_s` |
//! | `heading_lost` | alarm | `sensors/heading` stale in sensors/health, or the CG's heading invalid / older than `heading_age_limit_s` |
//! | `log_lost` | warning | `sensors/water_speed` stale or missing in sensors/health, or no health report for `health_stale_s` |
//! | `stale_plan` | warning | no valid plan (after `startup_grace_s`), or plan time past the last point + `stale_plan_after_end_s` |
//! | `track_control` | alarm | control/status: the controller is not in the mode last commanded and says why (a fallback, not a refused command) |
//! | `dead_reckoning` | warning | control/status: the controller steers on dead reckoning |
//!
//! Choices made here, for the controller and the shore to know:
//! - The displacement (seed 001) is computed for the CG's own fix time
//!   (`header.stamp`; `now` when the stamp is zero), so transport latency is
//!   not counted as a deviation. Direction and distance are the ellipsoidal
//!   rhumb line ([`usv_navmath::rhumb::rhumb_inverse`]: meridional parts for
//!   the course, meridian arc · sec C for the distance), as methods.md §2 says.
//! - XTE is measured against the planned CG track (the polyline of the
//!   trajectory points, legs and arcs), with the limits of the route leg the
//!   points belong to; on an arc, the tighter of the two legs' limits.
//! - "Time ahead" is the plan time of the point abeam the CG minus the plan
//!   time now; positive = ahead of plan. The early course change, wheel-over
//!   and end-of-track indications use the abeam plan time (where the ship
//!   is), falling back to the plan time now when the position is lost.
//! - While the position is lost, the position-based alerts keep their state
//!   (the loss itself is alarmed); with no plan in force they clear.
//!
//! Conditions of other monitors (`Input::Condition`, alarms/conditions:
//! vessel-link's `link_lost`, later the safety monitors) are alerts of the
//! same list, under the same BAM rules (acknowledgement, silence, re-alarm,
//! escalation of a warning); the engine does not evaluate them, their source
//! raises and clears them:
//! - A condition is refused (`Output::Rejected`) with an empty or over-long
//!   id, an id of the alarm's own alerts (the table above; they would fight
//!   over one BAM record), a priority that is no Alert.PRIORITY_*, a value or
//!   limit not finite, or from another source than the one whose active
//!   alert it names (a monitor clears only its own alarm). An unknown kind is
//!   kept ([`AlertKind::External`]), not refused. A clear of an id not in the
//!   list is no change (a source announces its clear conditions at start).
//! - The source's text, value, limit, priority and kind are taken at every
//!   message. A change of priority (or kind) changes the list and so its
//!   stamp; a new text, value or limit alone does not, as for the alarm's own
//!   alerts — vessel-link counts the seconds without heartbeat in its text,
//!   which would otherwise restamp the list at every re-send — and goes out
//!   with the next change. A raise of a priority above the one acknowledged
//!   asks for acknowledgement again.
//! - Sources re-send their active conditions every few seconds. An active
//!   condition not heard of for `condition_timeout_s` stays active — a
//!   monitor that went silent must not clear its alarm by going silent — and
//!   its text gets, once, the suffix "(source <name> silent for N s)"
//!   (`Output::SourceSilent`); the next message of the source takes it off
//!   (`Output::SourceBack`). Both are changes of the list: the operator is
//!   to see them.
//!
//! The list (`Output::Alerts`) is given out when it changes — an alert's
//! state or priority, a silent mark, the plan in force — with `stamp` = that time,
//! and again unchanged, same stamp, every `republish_period_s`: the stamp is
//! the time of the last change of the list, never of sending, so that a
//! shore post back from a link loss can compare it with the one the vessel
//! heartbeat declares.

pub mod alert;
pub mod params;

pub use alert::{Alert, AlertKind, AlertState, Priority, Refusal};
pub use params::{Params, ParamsError};

use alert::{Condition, Slot, Source, hysteresis};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::usv::{AlertCondition, CgState, ControlStatus, SensorHealth, Trajectory};
use usv_navmath::GeoPoint;
use usv_navmath::angle::angle_diff;
use usv_navmath::rhumb::rhumb_inverse;
use usv_plan::Plan;

/// Stream names in sensors/health.
pub const HEADING_STREAM: &str = "sensors/heading";
pub const WATER_SPEED_STREAM: &str = "sensors/water_speed";

/// Ids of the alarm's own alerts and the prefixes of its per-waypoint ones
/// (the table of the crate comment), which no other monitor may take.
const OWN_IDS: [&str; 11] = [
    "deviation",
    "xte",
    "course_difference",
    "time_lag",
    "end_of_track",
    "position_lost",
    "heading_lost",
    "log_lost",
    "stale_plan",
    "track_control",
    "dead_reckoning",
];
const OWN_PREFIXES: [&str; 2] = ["early_course_change/", "wheel_over/"];

/// True for an id of one of the alarm's own alerts.
pub fn is_own_alert_id(id: &str) -> bool {
    OWN_IDS.contains(&id) || OWN_PREFIXES.iter().any(|p| id.starts_with(p))
}

/// Bounds on what another monitor may put in the list: ids as long as the
/// alarm's own, a text for one line of a display, and a cap on the number of
/// external alerts so that a source inventing ids cannot grow the list
/// (and every alarms/state sample) without end.
pub const MAX_CONDITION_ID_BYTES: usize = 64;
pub const MAX_CONDITION_TEXT_CHARS: usize = 200;
pub const MAX_EXTERNAL_ALERTS: usize = 64;

/// What the engine is given.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// The plan in force (plan/trajectory); replaces the previous one.
    Plan(Box<Trajectory>),
    /// A CG state (nav/cg).
    Cg(Box<CgState>),
    /// Sensor freshness (sensors/health).
    SensorHealth(SensorHealth),
    /// The track controller's state (control/status).
    ControlStatus(Box<ControlStatus>),
    /// A condition of another monitor (alarms/conditions).
    Condition(Box<AlertCondition>),
    /// Acknowledge an alert (alarms/ack: the post in command's, passed on by vessel-link).
    Ack { alert_id: String, by: String },
    /// Silence an alert for `realarm_period_s`.
    Silence { alert_id: String },
    /// Time passes.
    Tick,
}

/// The alert list: every alert not in the normal state, by id.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AlertList {
    /// Time of the last change of the list (not of sending: a re-sent list keeps it).
    pub stamp: Time,
    /// The plan in force the alerts were checked against (empty / 0 when none).
    pub plan_id: String,
    pub plan_revision: u32,
    pub alerts: Vec<Alert>,
}

/// Periodic summary of the alert list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AlertSummary {
    pub stamp: Time,
    /// Plan in force (empty / 0 when none).
    pub plan_id: String,
    pub plan_revision: u32,
    /// Active alerts by present priority.
    pub active_alarms: u32,
    pub active_warnings: u32,
    pub active_cautions: u32,
    /// Alerts still waiting for an acknowledgement (active or rectified).
    pub unacknowledged: u32,
    /// Highest priority among active alerts.
    pub highest: Option<Priority>,
    /// Alerts of other monitors in the list, and how many of them have a
    /// silent source.
    pub external: u32,
    pub silent_sources: u32,
}

/// One CG checked against the plan (for the controller and the shore).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Deviation {
    /// Fix time of the CG the record is for.
    pub stamp: Time,
    pub plan_id: String,
    pub plan_revision: u32,
    /// Plan time of `stamp` \[s\] from the plan's start_time.
    pub plan_time_s: f64,
    /// Plan point for `stamp` \[rad\], its course \[rad\] and speed \[m/s\].
    pub planned_latitude_rad: f64,
    pub planned_longitude_rad: f64,
    pub planned_course_rad: f64,
    pub planned_speed_mps: f64,
    /// Observed CG \[rad\].
    pub observed_latitude_rad: f64,
    pub observed_longitude_rad: f64,
    /// Seed 001 eq. 14–19 on the ellipsoid: distance \[m\] and direction
    /// \[rad, clockwise from north\] from the planned point to the CG, and the
    /// allowed deviation \[m\].
    pub distance_m: f64,
    pub direction_rad: f64,
    pub allowed_m: f64,
    /// False when no plan track is near the CG (the fields below are 0).
    pub track_valid: bool,
    /// Cross-track error \[m\], + to STARBOARD of the planned track, and the
    /// port / starboard limits in force \[m\].
    pub xte_m: f64,
    pub port_limit_m: f64,
    pub starboard_limit_m: f64,
    /// Distance along the plan from its first point to the point abeam the CG,
    /// and to the plan point for `stamp` \[m\].
    pub along_track_m: f64,
    pub planned_along_track_m: f64,
    /// Plan time abeam the CG − plan time of `stamp` \[s\]: + ahead of plan.
    pub time_ahead_s: f64,
    /// COG − planned course abeam, (−π, π] \[rad\]; valid with `course_valid`.
    pub course_difference_rad: f64,
    pub course_valid: bool,
    /// Segment of the plan abeam the CG and the waypoint it belongs to.
    pub segment_index: u32,
    pub waypoint_index: u32,
}

/// What the engine returns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Output {
    /// The full alert list when it changed, and again unchanged (same
    /// stamp) every `republish_period_s`.
    Alerts(AlertList),
    /// Every `summary_period_s`.
    Summary(AlertSummary),
    /// For every CG checked against a plan in force.
    Deviation(Deviation),
    /// An input not used, and why (bad plan, bad CG, bad condition, refused ack/silence).
    Rejected { what: String, reason: String },
    /// The source of an active external condition was not heard of for
    /// `condition_timeout_s`: the alert stays, its text says so.
    SourceSilent { alert_id: String, source: String, silent_s: f64 },
    /// The source of a condition marked silent spoke again after `silent_s`.
    SourceBack { alert_id: String, source: String, silent_s: f64 },
}

impl Output {
    /// True when every number in the output is finite (the engine guarantees it).
    pub fn is_finite(&self) -> bool {
        match self {
            Output::Alerts(l) => l.alerts.iter().all(|a| a.value.is_finite() && a.limit.is_finite()),
            Output::Summary(_) | Output::Rejected { .. } => true,
            Output::SourceSilent { silent_s, .. } | Output::SourceBack { silent_s, .. } => silent_s.is_finite(),
            Output::Deviation(d) => deviation_numbers(d).iter().all(|v| v.is_finite()),
        }
    }
}

fn deviation_numbers(d: &Deviation) -> [f64; 17] {
    [
        d.plan_time_s,
        d.planned_latitude_rad,
        d.planned_longitude_rad,
        d.planned_course_rad,
        d.planned_speed_mps,
        d.observed_latitude_rad,
        d.observed_longitude_rad,
        d.distance_m,
        d.direction_rad,
        d.allowed_m,
        d.xte_m,
        d.port_limit_m,
        d.starboard_limit_m,
        d.along_track_m,
        d.planned_along_track_m,
        d.time_ahead_s,
        d.course_difference_rad,
    ]
}

/// The last valid CG and what was measured from it.
#[derive(Debug, Clone)]
struct Fix {
    stamp: Time,
    heading_ok: bool,
    heading_age_s: f64,
    deviation: Option<Deviation>,
    /// Abeam plan time \[s\], when a track was found.
    abeam_s: Option<f64>,
}

/// The deviation alarm engine.
#[derive(Debug, Clone)]
pub struct Engine {
    params: Params,
    started: Option<Time>,
    plan: Option<Plan>,
    fix: Option<Fix>,
    health: Option<(Time, SensorHealth)>,
    control: Option<(Time, ControlStatus)>,
    slots: BTreeMap<String, Slot>,
    last_summary: Option<Time>,
    /// The list last given out and when it was last sent, for the re-sends.
    last_list: Option<AlertList>,
    last_sent: Time,
}

fn minutes(s: f64) -> f64 {
    s / 60.0
}

impl Engine {
    /// A new engine; the parameters are validated.
    pub fn new(params: Params) -> Result<Engine, ParamsError> {
        params.validate()?;
        Ok(Engine {
            params,
            started: None,
            plan: None,
            fix: None,
            health: None,
            control: None,
            slots: BTreeMap::new(),
            last_summary: None,
            last_list: None,
            last_sent: Time::default(),
        })
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Present alerts (not normal), by id.
    pub fn alerts(&self) -> Vec<Alert> {
        self.slots.values().filter(|s| s.alert.state != AlertState::Normal).map(|s| s.alert.clone()).collect()
    }

    /// One alert by id, also when normal (None when never evaluated).
    pub fn alert(&self, id: &str) -> Option<&Alert> {
        self.slots.get(id).map(|s| &s.alert)
    }

    /// Applies one input at time `now` and returns what to publish.
    pub fn step(&mut self, input: Input, now: Time) -> Vec<Output> {
        self.started.get_or_insert(now);
        let mut out = Vec::new();
        let mut changed = false;
        match input {
            Input::Plan(t) => match Plan::from_msg(&self.params.ellipsoid, &t) {
                Ok(p) => {
                    // The planner re-announces its plan; only another plan or revision starts the search over.
                    let same = self.plan.as_ref().is_some_and(|q| q.plan_id == p.plan_id && q.revision == p.revision);
                    self.plan = Some(p);
                    if !same && let Some(f) = self.fix.as_mut() {
                        f.deviation = None;
                        f.abeam_s = None;
                    }
                }
                Err(reason) => out.push(Output::Rejected { what: format!("plan revision {}", t.revision), reason }),
            },
            Input::Cg(cg) => match self.ingest_cg(&cg, now) {
                Ok(Some(d)) => out.push(Output::Deviation(d)),
                Ok(None) => {}
                Err(reason) => out.push(Output::Rejected { what: format!("cg seq {}", cg.seq), reason }),
            },
            Input::SensorHealth(h) => self.health = Some((now, h)),
            Input::ControlStatus(c) => self.control = Some((now, *c)),
            Input::Ack { alert_id, by } => {
                let by: String = by.chars().take(64).collect();
                match self.slots.get_mut(&alert_id).map(|s| s.acknowledge(&by, now)) {
                    Some(Ok(())) => changed = true,
                    Some(Err(r)) => out.push(refused("ack", &alert_id, r)),
                    None => out.push(refused("ack", &alert_id, Refusal::UnknownAlert)),
                }
            }
            Input::Silence { alert_id } => match self.slots.get_mut(&alert_id).map(|s| s.silence(now)) {
                Some(Ok(())) => changed = true,
                Some(Err(r)) => out.push(refused("silence", &alert_id, r)),
                None => out.push(refused("silence", &alert_id, Refusal::UnknownAlert)),
            },
            Input::Condition(c) => match self.ingest_condition(&c, now, &mut out) {
                Ok(ch) => changed |= ch,
                Err(reason) => out.push(Output::Rejected {
                    what: format!(
                        "condition {} from {}",
                        c.id.chars().take(MAX_CONDITION_ID_BYTES).collect::<String>(),
                        source_name(&c.source)
                    ),
                    reason,
                }),
            },
            Input::Tick => {}
        }
        changed |= self.evaluate(now);
        changed |= self.watch_sources(now, &mut out);
        let (plan_id, plan_revision) =
            self.plan.as_ref().map_or((String::new(), 0), |p| (p.plan_id.clone(), p.revision));
        // The plan is part of the list's content; the first step gives out the (empty) list a late joiner needs.
        changed |= self.last_list.as_ref().is_none_or(|l| l.plan_id != plan_id || l.plan_revision != plan_revision);
        if changed {
            let list = AlertList { stamp: now, plan_id, plan_revision, alerts: self.alerts() };
            self.last_list = Some(list.clone());
            self.last_sent = now;
            out.push(Output::Alerts(list));
        } else if let Some(list) = &self.last_list {
            // Also after the clock went back (replay, simulation restarted): re-send rather than fall silent.
            let since = now.seconds_since(self.last_sent);
            if since >= self.params.republish_period_s || since < 0.0 {
                self.last_sent = now;
                out.push(Output::Alerts(list.clone()));
            }
        }
        let due = self.last_summary.is_none_or(|t| now.seconds_since(t) >= self.params.summary_period_s);
        if due {
            self.last_summary = Some(now);
            out.push(Output::Summary(self.summary(now)));
        }
        out.retain(Output::is_finite);
        out
    }

    fn summary(&self, now: Time) -> AlertSummary {
        let active: Vec<&Alert> = self.slots.values().map(|s| &s.alert).filter(|a| a.state.is_active()).collect();
        let count = |p: Priority| active.iter().filter(|a| a.priority == p).count() as u32;
        AlertSummary {
            stamp: now,
            plan_id: self.plan.as_ref().map(|p| p.plan_id.clone()).unwrap_or_default(),
            plan_revision: self.plan.as_ref().map_or(0, |p| p.revision),
            active_alarms: count(Priority::Alarm),
            active_warnings: count(Priority::Warning),
            active_cautions: count(Priority::Caution),
            unacknowledged: self.slots.values().filter(|s| s.alert.state.is_unacknowledged()).count() as u32,
            highest: active.iter().map(|a| a.priority).max(),
            external: self.slots.values().filter(|s| s.source.is_some() && s.alert.state != AlertState::Normal).count()
                as u32,
            silent_sources: self
                .slots
                .values()
                .filter(|s| s.source.as_ref().is_some_and(|src| src.silent) && s.alert.state != AlertState::Normal)
                .count() as u32,
        }
    }

    /// Applies one condition of another monitor; true when the list changed.
    fn ingest_condition(&mut self, c: &AlertCondition, now: Time, out: &mut Vec<Output>) -> Result<bool, String> {
        let id = c.id.as_str();
        if id.is_empty() {
            return Err("empty id".into());
        }
        if id.len() > MAX_CONDITION_ID_BYTES {
            return Err(format!("id of {} bytes, more than {MAX_CONDITION_ID_BYTES}", id.len()));
        }
        if is_own_alert_id(id) {
            return Err("the id is one of the deviation alarm's own alerts".into());
        }
        let priority =
            Priority::from_code(c.priority).ok_or_else(|| format!("priority {} is no Alert.PRIORITY_*", c.priority))?;
        if !c.value.is_finite() || !c.limit.is_finite() {
            return Err(format!("value {} or limit {} not finite", c.value, c.limit));
        }
        let source = source_name(&c.source);
        let text: String = c.text.chars().take(MAX_CONDITION_TEXT_CHARS).collect();
        let externals = self.slots.values().filter(|s| s.source.is_some()).count();
        let slot = match self.slots.get_mut(id) {
            Some(slot) => slot,
            // Nothing to clear: a source announces its clear conditions too.
            None if !c.active => return Ok(false),
            None if externals >= MAX_EXTERNAL_ALERTS => {
                return Err(format!("already {MAX_EXTERNAL_ALERTS} alerts of other monitors in the list"));
            }
            None => {
                let first = Condition {
                    id: id.to_owned(),
                    kind: AlertKind::from_code(c.kind),
                    priority,
                    active: Some(false),
                    value: c.value,
                    limit: c.limit,
                    text: text.clone(),
                };
                self.slots.entry(id.to_owned()).or_insert_with(|| Slot::new(&first, now))
            }
        };
        let src = slot.source.get_or_insert_with(|| Source {
            name: source.clone(),
            last_seen: now,
            text: text.clone(),
            silent: false,
        });
        if slot.alert.state.is_active() && src.name != source {
            return Err(format!("the alert is raised by {}", src.name));
        }
        let was_silent = std::mem::replace(&mut src.silent, false);
        let silent_s = now.seconds_since(src.last_seen);
        src.name.clone_from(&source);
        src.last_seen = now;
        src.text.clone_from(&text);
        if was_silent {
            out.push(Output::SourceBack { alert_id: id.to_owned(), source, silent_s });
        }
        let kind = AlertKind::from_code(c.kind);
        let mut changed = was_silent || slot.alert.kind != kind;
        slot.alert.kind = kind;
        if c.active {
            changed |= slot.reprioritise(priority, now);
        }
        let cond = Condition {
            id: id.to_owned(),
            kind,
            priority,
            active: Some(c.active),
            value: c.value,
            limit: c.limit,
            text,
        };
        changed |= slot.apply(&cond, now);
        Ok(changed)
    }

    /// Marks, once, the active external conditions whose source fell silent.
    fn watch_sources(&mut self, now: Time, out: &mut Vec<Output>) -> bool {
        let mut changed = false;
        for (id, slot) in self.slots.iter_mut() {
            let Some(src) = slot.source.as_mut() else { continue };
            let silent_s = now.seconds_since(src.last_seen);
            if !slot.condition || src.silent || silent_s <= self.params.condition_timeout_s {
                continue;
            }
            src.silent = true;
            slot.alert.text = format!("{} (source {} silent for {silent_s:.0} s)", src.text, src.name);
            out.push(Output::SourceSilent { alert_id: id.clone(), source: src.name.clone(), silent_s });
            changed = true;
        }
        changed
    }

    /// Stores a valid CG and checks it against the plan.
    fn ingest_cg(&mut self, cg: &CgState, now: Time) -> Result<Option<Deviation>, String> {
        let pos = GeoPoint::new(cg.latitude_rad, cg.longitude_rad, 0.0);
        if !pos.is_valid() {
            return Err("position not finite or out of range".into());
        }
        if cg.fix_status < 0 {
            return Err(format!("no fix (status {})", cg.fix_status));
        }
        let stamp = if cg.header.stamp.is_zero() { now } else { cg.header.stamp };
        if now.seconds_since(stamp).abs() > self.params.position_stale_s {
            return Err(format!("fix time {:.1} s from now", now.seconds_since(stamp)));
        }
        let heading_ok = cg.heading_rad.is_finite()
            && cg.heading_age_s.is_finite()
            && cg.heading_age_s <= self.params.heading_age_limit_s;
        let velocity =
            (cg.velocity_valid && cg.course_over_ground_rad.is_finite() && cg.speed_over_ground_mps.is_finite())
                .then_some((cg.course_over_ground_rad, cg.speed_over_ground_mps));
        let (deviation, abeam_s) = match self.check(stamp, &pos, velocity) {
            Some((d, a)) => (Some(d), a),
            None => (None, None),
        };
        self.fix = Some(Fix {
            stamp,
            heading_ok,
            heading_age_s: if cg.heading_age_s.is_finite() { cg.heading_age_s } else { -1.0 },
            deviation: deviation.clone(),
            abeam_s,
        });
        Ok(deviation.filter(|d| deviation_numbers(d).iter().all(|v| v.is_finite())))
    }

    /// Seed 001 displacement, XTE, lag, course difference for one CG.
    fn check(&self, stamp: Time, pos: &GeoPoint, velocity: Option<(f64, f64)>) -> Option<(Deviation, Option<f64>)> {
        let plan = self.plan.as_ref()?;
        let ell = &self.params.ellipsoid;
        let t = stamp.seconds_since(plan.start_time);
        if t < plan.first_s() || t > plan.end_s {
            return None;
        }
        let planned = plan.at(ell, t)?;
        let leg = rhumb_inverse(ell, &planned.pos, pos);
        let abeam = plan.abeam(ell, pos, t, self.params.track_search_window_s);
        let mut d = Deviation {
            stamp,
            plan_id: plan.plan_id.clone(),
            plan_revision: plan.revision,
            plan_time_s: t,
            planned_latitude_rad: planned.pos.lat_rad,
            planned_longitude_rad: planned.pos.lon_rad,
            planned_course_rad: planned.course_rad,
            planned_speed_mps: planned.speed_mps,
            observed_latitude_rad: pos.lat_rad,
            observed_longitude_rad: pos.lon_rad,
            distance_m: leg.distance_m,
            direction_rad: leg.course_rad,
            allowed_m: self.params.allowed_deviation_m,
            track_valid: false,
            xte_m: 0.0,
            port_limit_m: 0.0,
            starboard_limit_m: 0.0,
            along_track_m: 0.0,
            planned_along_track_m: planned.along_m,
            time_ahead_s: 0.0,
            course_difference_rad: 0.0,
            course_valid: false,
            segment_index: 0,
            waypoint_index: 0,
        };
        let mut abeam_s = None;
        if let Some(ab) = abeam {
            let (port, stbd) = plan.limits(&ab, self.params.default_xtd_m);
            d.track_valid = true;
            d.xte_m = ab.track.xte_m;
            d.port_limit_m = port;
            d.starboard_limit_m = stbd;
            d.along_track_m = ab.along_m;
            d.time_ahead_s = ab.time_s - t;
            d.segment_index = u32::try_from(ab.segment).unwrap_or(u32::MAX);
            d.waypoint_index = u32::try_from(ab.waypoint).unwrap_or(u32::MAX);
            if let Some((cog, sog)) = velocity
                && sog >= self.params.min_speed_for_course_mps
            {
                d.course_difference_rad = angle_diff(cog, ab.course_rad);
                d.course_valid = true;
            }
            abeam_s = Some(ab.time_s);
        }
        if !deviation_numbers(&d).iter().all(|v| v.is_finite()) {
            return None;
        }
        Some((d, abeam_s))
    }

    fn latched(&self, id: &str) -> bool {
        self.slots.get(id).is_some_and(|s| s.condition)
    }

    /// Evaluates every condition at `now` and runs the alert state machines.
    fn evaluate(&mut self, now: Time) -> bool {
        let conds = self.conditions(now);
        let mut changed = false;
        let mut seen: Vec<String> = Vec::with_capacity(conds.len());
        for c in &conds {
            debug_assert!(is_own_alert_id(&c.id), "{} missing from OWN_IDS", c.id);
            seen.push(c.id.clone());
            let slot = self.slots.entry(c.id.clone()).or_insert_with(|| Slot::new(c, now));
            changed |= slot.apply(c, now);
        }
        // Ids no longer evaluated (a turn of a replaced plan) are cleared;
        // other monitors' conditions are theirs to clear.
        for (id, slot) in self.slots.iter_mut() {
            if slot.source.is_none() && !seen.contains(id) {
                let gone = Condition {
                    id: id.clone(),
                    kind: slot.alert.kind,
                    priority: slot.alert.base_priority,
                    active: Some(false),
                    value: slot.alert.value,
                    limit: slot.alert.limit,
                    text: slot.alert.text.clone(),
                };
                changed |= slot.apply(&gone, now);
            }
        }
        // An external condition back to normal is forgotten: its source raises it anew.
        self.slots.retain(|id, s| s.alert.state != AlertState::Normal || (s.source.is_none() && seen.contains(id)));
        for slot in self.slots.values_mut() {
            changed |= slot.tick(now, self.params.realarm_period_s, self.params.escalation_time_s);
        }
        changed
    }

    fn conditions(&self, now: Time) -> Vec<Condition> {
        let p = &self.params;
        let since_start = self.started.map_or(0.0, |s| now.seconds_since(s));
        let mut v = Vec::new();
        let cond = |id: &str, kind, priority, active, value: f64, limit: f64, text: String| Condition {
            id: id.to_owned(),
            kind,
            priority,
            active,
            value,
            limit,
            text,
        };

        // Position lost.
        let fix_age = self.fix.as_ref().map(|f| now.seconds_since(f.stamp));
        let position_lost = match fix_age {
            Some(age) => age > p.position_stale_s || age < -p.position_stale_s,
            None => since_start > p.startup_grace_s,
        };
        let pos_age = fix_age.unwrap_or(since_start);
        v.push(cond(
            "position_lost",
            AlertKind::PositionLost,
            Priority::Alarm,
            Some(position_lost),
            pos_age,
            p.position_stale_s,
            match fix_age {
                Some(a) => format!("Position lost: no valid CG for {:.0} s ({:.1} min)", a, minutes(a)),
                None => "Position lost: no CG received".to_owned(),
            },
        ));

        // Sensor health: heading and log streams.
        let health_age = self.health.as_ref().map(|(t, _)| now.seconds_since(*t));
        let health_lost = match health_age {
            Some(a) => a > p.health_stale_s,
            None => since_start > p.startup_grace_s,
        };
        let stream = |name: &str| {
            self.health
                .as_ref()
                .and_then(|(_, h)| h.streams.iter().find(|s| s.name == name))
                .map(|s| (s.stale, if s.age_s.is_finite() { s.age_s } else { -1.0 }))
        };
        let heading_stream_stale = !health_lost && stream(HEADING_STREAM).is_some_and(|(stale, _)| stale);
        let cg_heading_bad = !position_lost && self.fix.as_ref().is_some_and(|f| !f.heading_ok);
        let heading_age = self.fix.as_ref().map_or(-1.0, |f| f.heading_age_s);
        v.push(cond(
            "heading_lost",
            AlertKind::HeadingLost,
            Priority::Alarm,
            Some(heading_stream_stale || cg_heading_bad),
            heading_age,
            p.heading_age_limit_s,
            if heading_stream_stale {
                format!("Heading lost: {HEADING_STREAM} stale")
            } else {
                format!("Heading lost: heading {:.1} s old at the fix", heading_age)
            },
        ));
        let log = stream(WATER_SPEED_STREAM);
        let (log_lost, log_text, log_age) = if health_lost {
            (true, "Log lost: no sensor health report".to_owned(), health_age.unwrap_or(since_start))
        } else {
            match log {
                Some((stale, age)) => (stale, format!("Log lost: {WATER_SPEED_STREAM} silent for {age:.0} s"), age),
                None if self.health.is_some() => (true, format!("Log lost: {WATER_SPEED_STREAM} not reported"), -1.0),
                None => (false, "Log: waiting for the first health report".to_owned(), 0.0),
            }
        };
        v.push(cond(
            "log_lost",
            AlertKind::LogLost,
            Priority::Warning,
            Some(log_lost),
            log_age,
            p.health_stale_s,
            log_text,
        ));

        // Stale plan.
        let plan_t = self.plan.as_ref().map(|pl| (pl, now.seconds_since(pl.start_time)));
        let (stale, stale_text, stale_v) = match plan_t {
            None => (since_start > p.startup_grace_s, "Stale plan: no plan in force".to_owned(), 0.0),
            Some((pl, t)) => (
                t > pl.end_s + p.stale_plan_after_end_s,
                format!("Stale plan: {} rev {} ended {:.1} min ago", pl.plan_id, pl.revision, minutes(t - pl.end_s)),
                t - pl.end_s,
            ),
        };
        v.push(cond(
            "stale_plan",
            AlertKind::StalePlan,
            Priority::Warning,
            Some(stale),
            stale_v,
            p.stale_plan_after_end_s,
            stale_text,
        ));
        let in_force = plan_t.is_some_and(|(pl, t)| !stale && t >= pl.first_s());

        // The controller's own state: a fallback it made by itself, and dead
        // reckoning. A silent controller is not judged here (its node's
        // /diagnostics say so); a status older than `control_status_stale_s`
        // counts as none.
        let control =
            self.control.as_ref().filter(|(t, _)| now.seconds_since(*t) <= p.control_status_stale_s).map(|(_, c)| c);
        // Neither a refused command nor the end of the track (heading hold past
        // the last waypoint, announced by end_of_track) is a failure of track control.
        let fallback = control.filter(|c| {
            !c.mode_reason.is_empty()
                && !c.mode_reason.contains(" refused: ")
                && !c.mode_reason.starts_with("end of track")
        });
        v.push(cond(
            "track_control",
            AlertKind::TrackControl,
            Priority::Alarm,
            Some(fallback.is_some()),
            f64::from(control.map_or(0, |c| c.mode)),
            f64::from(ControlStatus::MODE_TRACK),
            match fallback {
                Some(c) => format!("Track control: {}", c.mode_reason.chars().take(160).collect::<String>()),
                None => "Track control: as commanded".to_owned(),
            },
        ));
        let dr = control.filter(|c| c.position_source == ControlStatus::POSITION_DEAD_RECKONING);
        v.push(cond(
            "dead_reckoning",
            AlertKind::DeadReckoning,
            Priority::Warning,
            Some(dr.is_some()),
            dr.map_or(0.0, |c| if c.dead_reckoning_s.is_finite() { c.dead_reckoning_s } else { 0.0 }),
            0.0,
            match dr {
                Some(c) => format!(
                    "Dead reckoning for {:.0} s: the controller steers without a position fix",
                    c.dead_reckoning_s
                ),
                None => "Dead reckoning: not in use".to_owned(),
            },
        ));

        // Position-based checks: hold while the position is lost, clear
        // without a plan in force.
        let dev = self.fix.as_ref().and_then(|f| f.deviation.as_ref());
        let state: Option<Option<&Deviation>> = if !in_force {
            Some(None)
        } else if position_lost || dev.is_none() {
            None
        } else {
            Some(dev)
        };
        let active = |f: &dyn Fn(&Deviation) -> bool| state.map(|d| d.is_some_and(f));
        let last = dev.cloned();
        let val = |f: &dyn Fn(&Deviation) -> f64| last.as_ref().map_or(0.0, f);

        let on = self.latched("deviation");
        v.push(cond(
            "deviation",
            AlertKind::Deviation,
            Priority::Alarm,
            active(&|d| hysteresis(on, d.distance_m, d.allowed_m, p.deviation_hysteresis_m)),
            val(&|d| d.distance_m),
            p.allowed_deviation_m,
            format!(
                "Deviation from the planned point {:.1} m at {:.1}° (allowed {:.1} m)",
                val(&|d| d.distance_m),
                val(&|d| d.direction_rad).to_degrees(),
                p.allowed_deviation_m
            ),
        ));

        let on = self.latched("xte");
        let xte = val(&|d| d.xte_m);
        let xte_limit = if xte >= 0.0 { val(&|d| d.starboard_limit_m) } else { val(&|d| d.port_limit_m) };
        v.push(cond(
            "xte",
            AlertKind::CrossTrack,
            Priority::Alarm,
            active(&|d| {
                let lim = if d.xte_m >= 0.0 { d.starboard_limit_m } else { d.port_limit_m };
                d.track_valid && hysteresis(on, d.xte_m.abs(), lim, p.xte_hysteresis_m)
            }),
            xte,
            xte_limit,
            format!(
                "Off track: {:.1} m to {} (limit {:.1} m)",
                xte.abs(),
                if xte >= 0.0 { "starboard" } else { "port" },
                xte_limit
            ),
        ));

        let on = self.latched("course_difference");
        let cd = val(&|d| d.course_difference_rad);
        v.push(cond(
            "course_difference",
            AlertKind::CourseDifference,
            Priority::Warning,
            active(&|d| {
                d.course_valid
                    && hysteresis(
                        on,
                        d.course_difference_rad.abs(),
                        p.course_difference_limit_rad,
                        p.course_hysteresis_rad,
                    )
            }),
            cd,
            p.course_difference_limit_rad,
            format!(
                "Course difference {:+.1}° from the planned course (limit {:.1}°)",
                cd.to_degrees(),
                p.course_difference_limit_rad.to_degrees()
            ),
        ));

        let on = self.latched("time_lag");
        let lag = val(&|d| d.time_ahead_s);
        v.push(cond(
            "time_lag",
            AlertKind::TimeLag,
            Priority::Caution,
            active(&|d| {
                d.track_valid && hysteresis(on, d.time_ahead_s.abs(), p.time_lag_limit_s, p.time_lag_hysteresis_s)
            }),
            lag,
            p.time_lag_limit_s,
            format!(
                "{:.1} min {} the plan (limit {:.1} min)",
                minutes(lag.abs()),
                if lag >= 0.0 { "ahead of" } else { "behind" },
                minutes(p.time_lag_limit_s)
            ),
        ));

        // Where the ship is on the plan (plan time abeam), for the
        // indications; the plan time now when the position is lost.
        if let Some((pl, t_now)) = plan_t.filter(|_| in_force) {
            let t_ship = match self.fix.as_ref().and_then(|f| f.abeam_s) {
                Some(t) if !position_lost => t,
                _ => t_now,
            };
            for turn in &pl.turns {
                let to_wo = turn.wheel_over_s - t_ship;
                v.push(cond(
                    &format!("early_course_change/{}", turn.name),
                    AlertKind::EarlyCourseChange,
                    Priority::Warning,
                    Some(to_wo > 0.0 && to_wo <= p.early_course_change_lead_s),
                    to_wo,
                    p.early_course_change_lead_s,
                    format!("Early course change: wheel-over at {} in {:.1} min", turn.name, minutes(to_wo.max(0.0))),
                ));
                v.push(cond(
                    &format!("wheel_over/{}", turn.name),
                    AlertKind::WheelOver,
                    Priority::Warning,
                    Some(to_wo <= 0.0 && t_ship <= turn.end_of_turn_s.max(turn.wheel_over_s + 1.0)),
                    -to_wo,
                    0.0,
                    format!("Wheel-over at {}: turn now", turn.name),
                ));
            }
            let to_end = pl.end_s - t_ship;
            v.push(cond(
                "end_of_track",
                AlertKind::EndOfTrack,
                Priority::Warning,
                Some(to_end <= p.end_of_track_lead_s),
                to_end,
                p.end_of_track_lead_s,
                format!("End of track in {:.1} min", minutes(to_end.max(0.0))),
            ));
        }
        v
    }
}

fn source_name(name: &str) -> String {
    if name.is_empty() { "unnamed".to_owned() } else { name.chars().take(64).collect() }
}

fn refused(what: &str, id: &str, r: Refusal) -> Output {
    let id: String = id.chars().take(64).collect();
    Output::Rejected { what: format!("{what} {id}"), reason: format!("{r:?}") }
}
