//! What a recorded voyage was like, from the stack's own topics in a bag:
//! cross-track error and deviation from the plan, alerts raised and cleared,
//! controller modes, rudder activity, the plan followed (`vessel-bag summary`,
//! and the data behind `vessel-bag plot`).
//!
//! Every time is a message header stamp (simulated time when the graph ran on
//! `/clock`, so a bag of a fast-run simulation still gives ship seconds), in
//! seconds from the first stamp of the voyage. Messages that do not decode
//! are counted per topic and left out; so are samples with a non-finite
//! number in a field the summary uses: nothing here writes NaN into JSON.

use crate::{BagError, BagReader, format_utc};
use byteorder::{BigEndian, LittleEndian};
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::collections::{BTreeMap, HashMap};
use usv_msgs::topics;
use usv_msgs::usv::{
    Alert, AlertList, CgState, ControlStatus, RudderOrder, TrackDeviation, Trajectory, TrajectorySegment,
};

/// The vessel namespace the stack runs under unless told otherwise.
pub const DEFAULT_NAMESPACE: &str = "/usv";

/// The absolute ROS name of a topic of the table under `namespace`, as it is
/// on the wire and in a bag (`nav/cg` → `/usv/nav/cg`; `/diagnostics` stays).
pub fn absolute_name(namespace: &str, name: &str) -> String {
    if name.starts_with('/') {
        return name.to_owned();
    }
    let ns = namespace.trim_end_matches('/');
    if ns.is_empty() {
        format!("/{name}")
    } else if ns.starts_with('/') {
        format!("{ns}/{name}")
    } else {
        format!("/{ns}/{name}")
    }
}

/// The topics a voyage is read from, as absolute names under one namespace.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VoyageTopics {
    pub cg: String,
    pub deviation: String,
    pub alerts: String,
    pub status: String,
    pub rudder: String,
    pub plan: String,
}

impl VoyageTopics {
    pub fn under(namespace: &str) -> VoyageTopics {
        VoyageTopics {
            cg: absolute_name(namespace, topics::NAV_CG.name),
            deviation: absolute_name(namespace, topics::ALARMS_DEVIATION.name),
            alerts: absolute_name(namespace, topics::ALARMS_STATE.name),
            status: absolute_name(namespace, topics::CONTROL_STATUS.name),
            rudder: absolute_name(namespace, topics::CONTROL_RUDDER_ORDER.name),
            plan: absolute_name(namespace, topics::PLAN_TRAJECTORY.name),
        }
    }

    fn is_analysed(&self, topic: &str) -> bool {
        [&self.cg, &self.deviation, &self.alerts, &self.status, &self.rudder, &self.plan].iter().any(|t| *t == topic)
    }
}

/// Decodes one recorded message: the 4-byte encapsulation header (classic
/// CDR only: `00 01` little endian, `00 00` big endian), then the body.
pub fn decode_cdr<M: DeserializeOwned>(data: &[u8]) -> Result<M, String> {
    let Some((header, body)) = data.split_at_checked(4) else {
        return Err(format!("{} bytes, shorter than the 4-byte CDR encapsulation header", data.len()));
    };
    let decoded = match header {
        [0x00, 0x01, _, _] => cdr_encoding::from_bytes::<M, LittleEndian>(body),
        [0x00, 0x00, _, _] => cdr_encoding::from_bytes::<M, BigEndian>(body),
        [a, b, _, _] => return Err(format!("encapsulation {a:02x} {b:02x} is not classic CDR")),
        _ => return Err("no CDR encapsulation header".to_owned()),
    };
    decoded.map(|(message, _used)| message).map_err(|e| format!("CDR: {e}"))
}

/// A CG position of `nav/cg`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CgFix {
    pub t_s: f64,
    pub latitude_rad: f64,
    pub longitude_rad: f64,
}

/// Which plan and which of its segments a sample lies abeam.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct SegmentKey {
    pub plan_id: String,
    pub plan_revision: u32,
    pub segment_index: u32,
}

/// One cross-track sample: from `alarms/deviation` (with the seed 001
/// deviation and the limits in force) or, in a bag without it, from
/// `control/status`.
#[derive(Debug, Clone, PartialEq)]
pub struct XteSample {
    pub t_s: f64,
    /// Positive to starboard of the planned track.
    pub xte_m: f64,
    pub deviation_m: Option<f64>,
    pub port_limit_m: Option<f64>,
    pub starboard_limit_m: Option<f64>,
    pub segment: SegmentKey,
}

/// Where the controller was on the plan, for a status with `track_valid`
/// and a finite XTE.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackPlace {
    pub segment: SegmentKey,
    pub segment_kind: u8,
    pub xte_m: f64,
}

/// One `control/status`.
#[derive(Debug, Clone, PartialEq)]
pub struct StatusSample {
    pub t_s: f64,
    pub mode: u8,
    pub mode_reason: String,
    pub position_source: u8,
    pub track: Option<TrackPlace>,
}

/// What the bag holds on one topic.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TopicSummary {
    #[serde(rename = "type")]
    pub type_name: String,
    pub messages: u64,
    /// False for topics the summary does not decode (their counts below stay 0).
    pub analysed: bool,
    pub undecodable: u64,
    /// Samples left out for a NaN or infinite number in a field used.
    pub non_finite: u64,
    /// Why the first undecodable message did not decode.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub decode_error: Option<String>,
}

/// A voyage as read from a bag: the decoded time series, in stamp order,
/// with times in seconds from [`Voyage::start_stamp_ns`].
#[derive(Debug, Clone, Default)]
pub struct Voyage {
    /// The bag directory's (or file's) name.
    pub bag_name: String,
    pub namespace: String,
    pub topics_read: Option<VoyageTopics>,
    /// The stamp `t_s = 0` stands for [ns since the epoch of the clock the
    /// graph ran on]: the first `nav/cg` stamp, else the first stamp of the
    /// other time series, else the bag's first receive time.
    pub start_stamp_ns: Option<i64>,
    /// First and last `nav/cg` stamp [s].
    pub cg_span_s: Option<(f64, f64)>,
    /// First and last receive time of the bag [ns since the epoch].
    pub log_span_ns: Option<(u64, u64)>,
    pub cg: Vec<CgFix>,
    /// Decoded `alarms/deviation` messages, with or without `track_valid`.
    pub deviation_messages: u64,
    /// The `alarms/deviation` samples with `track_valid` and finite numbers.
    pub deviations: Vec<XteSample>,
    pub statuses: Vec<StatusSample>,
    pub alert_lists: Vec<(f64, AlertList)>,
    /// `(t_s, rudder_rad)`, finite orders only.
    pub rudder_orders: Vec<(f64, f64)>,
    /// The last `plan/trajectory` received.
    pub plan: Option<Trajectory>,
    pub plans_received: u64,
    /// Segment kinds of every plan received, by (plan id, revision).
    pub plan_segment_kinds: HashMap<(String, u32), Vec<u8>>,
    pub topics: BTreeMap<String, TopicSummary>,
    /// Parts of the bag that could not be read (e.g. the end of a file whose
    /// recorder was killed); the rest is summarised.
    pub read_errors: Vec<String>,
}

/// The decoded messages of one topic with their stamps, before the voyage's
/// start is known.
struct Stamped<M> {
    stamp_ns: i64,
    message: M,
}

fn stamp_order<M>(list: &mut [Stamped<M>]) {
    // Stable: messages with the same stamp keep the order they were received in.
    list.sort_by_key(|m| m.stamp_ns);
}

#[derive(Default)]
struct Decoded {
    cg: Vec<Stamped<CgState>>,
    deviation: Vec<Stamped<TrackDeviation>>,
    alerts: Vec<Stamped<AlertList>>,
    status: Vec<Stamped<ControlStatus>>,
    rudder: Vec<Stamped<RudderOrder>>,
    plans: Vec<Trajectory>,
}

fn decode_into<M: DeserializeOwned>(
    data: &[u8],
    entry: &mut TopicSummary,
    stamp_of: impl Fn(&M) -> i64,
    list: &mut Vec<Stamped<M>>,
) {
    match decode_cdr::<M>(data) {
        Ok(message) => list.push(Stamped { stamp_ns: stamp_of(&message), message }),
        Err(e) => note_undecodable(entry, e),
    }
}

fn note_undecodable(entry: &mut TopicSummary, error: String) {
    entry.undecodable += 1;
    entry.decode_error.get_or_insert(error);
}

fn add_non_finite(topics: &mut BTreeMap<String, TopicSummary>, topic: &str, skipped: u64) {
    if let Some(entry) = topics.get_mut(topic) {
        entry.non_finite += skipped;
    }
}

fn finite(value: f64) -> Option<f64> {
    value.is_finite().then_some(value)
}

fn positive_finite(value: f64) -> Option<f64> {
    finite(value).filter(|v| *v > 0.0)
}

/// Reads a voyage from the stack's topics under `namespace` (streaming: only
/// the decoded messages of the analysed topics are kept in memory).
pub fn load(bag: &BagReader, namespace: &str) -> Result<Voyage, BagError> {
    let names = VoyageTopics::under(namespace);
    let mut voyage = Voyage {
        bag_name: bag
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| bag.path.display().to_string()),
        namespace: namespace.to_owned(),
        ..Voyage::default()
    };
    let mut decoded = Decoded::default();
    let mut first_error = None;
    let mut any_message = false;
    for message in bag.messages() {
        let message = match message {
            Ok(m) => m,
            Err(e) => {
                voyage.read_errors.push(e.to_string());
                first_error.get_or_insert(e);
                continue;
            }
        };
        any_message = true;
        voyage.log_span_ns = Some(match voyage.log_span_ns {
            None => (message.log_time_ns, message.log_time_ns),
            Some((first, last)) => (first.min(message.log_time_ns), last.max(message.log_time_ns)),
        });
        let topic = &message.channel.topic;
        let entry = voyage.topics.entry(topic.clone()).or_insert_with(|| TopicSummary {
            type_name: message.channel.type_name.clone(),
            analysed: names.is_analysed(topic),
            ..TopicSummary::default()
        });
        entry.messages += 1;
        let data = &message.data;
        if *topic == names.cg {
            decode_into(data, entry, |m: &CgState| m.header.stamp.to_nanos(), &mut decoded.cg);
        } else if *topic == names.deviation {
            decode_into(data, entry, |m: &TrackDeviation| m.header.stamp.to_nanos(), &mut decoded.deviation);
        } else if *topic == names.alerts {
            decode_into(data, entry, |m: &AlertList| m.header.stamp.to_nanos(), &mut decoded.alerts);
        } else if *topic == names.status {
            decode_into(data, entry, |m: &ControlStatus| m.header.stamp.to_nanos(), &mut decoded.status);
        } else if *topic == names.rudder {
            decode_into(data, entry, |m: &RudderOrder| m.header.stamp.to_nanos(), &mut decoded.rudder);
        } else if *topic == names.plan {
            match decode_cdr::<Trajectory>(data) {
                Ok(plan) => decoded.plans.push(plan),
                Err(e) => note_undecodable(entry, e),
            }
        }
    }
    if !any_message && let Some(e) = first_error {
        return Err(e);
    }
    stamp_order(&mut decoded.cg);
    stamp_order(&mut decoded.deviation);
    stamp_order(&mut decoded.alerts);
    stamp_order(&mut decoded.status);
    stamp_order(&mut decoded.rudder);

    let other_series_start = [
        decoded.deviation.first().map(|m| m.stamp_ns),
        decoded.status.first().map(|m| m.stamp_ns),
        decoded.rudder.first().map(|m| m.stamp_ns),
        decoded.alerts.first().map(|m| m.stamp_ns),
    ]
    .into_iter()
    .flatten()
    .min();
    let log_start = voyage.log_span_ns.and_then(|(first, _)| i64::try_from(first).ok());
    let start = decoded.cg.first().map(|m| m.stamp_ns).or(other_series_start).or(log_start);
    voyage.start_stamp_ns = start;
    let origin = start.unwrap_or(0);
    let t_s = |stamp_ns: i64| stamp_ns.saturating_sub(origin) as f64 / 1e9;

    if let (Some(first), Some(last)) = (decoded.cg.first(), decoded.cg.last()) {
        voyage.cg_span_s = Some((t_s(first.stamp_ns), t_s(last.stamp_ns)));
    }
    let mut skipped = 0;
    for m in &decoded.cg {
        let (lat, lon) = (m.message.latitude_rad, m.message.longitude_rad);
        if lat.is_finite() && lon.is_finite() {
            voyage.cg.push(CgFix { t_s: t_s(m.stamp_ns), latitude_rad: lat, longitude_rad: lon });
        } else {
            skipped += 1;
        }
    }
    add_non_finite(&mut voyage.topics, &names.cg, skipped);

    voyage.deviation_messages = decoded.deviation.len() as u64;
    let mut skipped = 0;
    for m in decoded.deviation.iter().filter(|m| m.message.track_valid) {
        let d = &m.message;
        if !(d.xte_m.is_finite() && d.distance_m.is_finite()) {
            skipped += 1;
            continue;
        }
        voyage.deviations.push(XteSample {
            t_s: t_s(m.stamp_ns),
            xte_m: d.xte_m,
            deviation_m: Some(d.distance_m),
            // A limit that is not a positive number is not drawn, but the XTE
            // itself is still a good sample.
            port_limit_m: positive_finite(d.port_limit_m),
            starboard_limit_m: positive_finite(d.starboard_limit_m),
            segment: SegmentKey {
                plan_id: d.plan_id.clone(),
                plan_revision: d.plan_revision,
                segment_index: d.segment_index,
            },
        });
    }
    add_non_finite(&mut voyage.topics, &names.deviation, skipped);

    let mut skipped = 0;
    for m in &decoded.status {
        let s = &m.message;
        let track = if !s.track_valid {
            None
        } else if s.xte_m.is_finite() {
            Some(TrackPlace {
                segment: SegmentKey {
                    plan_id: s.plan_id.clone(),
                    plan_revision: s.plan_revision,
                    segment_index: s.segment_index,
                },
                segment_kind: s.segment_kind,
                xte_m: s.xte_m,
            })
        } else {
            skipped += 1;
            None
        };
        voyage.statuses.push(StatusSample {
            t_s: t_s(m.stamp_ns),
            mode: s.mode,
            mode_reason: s.mode_reason.clone(),
            position_source: s.position_source,
            track,
        });
    }
    add_non_finite(&mut voyage.topics, &names.status, skipped);

    let mut skipped = 0;
    for m in &decoded.rudder {
        match finite(m.message.rudder_rad) {
            Some(rudder) => voyage.rudder_orders.push((t_s(m.stamp_ns), rudder)),
            None => skipped += 1,
        }
    }
    add_non_finite(&mut voyage.topics, &names.rudder, skipped);

    let mut skipped = 0;
    for plan in &decoded.plans {
        voyage
            .plan_segment_kinds
            .insert((plan.plan_id.clone(), plan.revision), plan.segments.iter().map(|s| s.kind).collect());
    }
    voyage.plans_received = decoded.plans.len() as u64;
    voyage.plan = decoded.plans.pop();
    if let Some(plan) = &voyage.plan {
        skipped += plan
            .segments
            .iter()
            .flat_map(|s| &s.points)
            .filter(|p| !(p.latitude_rad.is_finite() && p.longitude_rad.is_finite()))
            .count() as u64;
    }
    add_non_finite(&mut voyage.topics, &names.plan, skipped);

    voyage.alert_lists = decoded.alerts.into_iter().map(|m| (t_s(m.stamp_ns), m.message)).collect();
    voyage.topics_read = Some(names);
    Ok(voyage)
}

/// [`summarize_with`] under the default namespace `/usv`.
pub fn summarize(bag: &BagReader) -> Result<VoyageSummary, BagError> {
    summarize_with(bag, DEFAULT_NAMESPACE)
}

/// The summary of the voyage in `bag`, reading the topics under `namespace`.
pub fn summarize_with(bag: &BagReader, namespace: &str) -> Result<VoyageSummary, BagError> {
    Ok(load(bag, namespace)?.summary())
}

/// The JSON of `vessel-bag summary` (README: every key, its unit and meaning).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VoyageSummary {
    pub bag: String,
    pub namespace: String,
    /// The stamp `t_s = 0` stands for, as UTC text (simulated time when the
    /// graph ran on `/clock`).
    pub start_utc: Option<String>,
    /// The same, in seconds since the epoch.
    pub start_stamp_s: Option<f64>,
    pub duration_s: f64,
    /// `nav/cg stamps` or `bag receive times` (when there is no `nav/cg`).
    pub duration_source: &'static str,
    /// The topic the XTE samples come from; None without any.
    pub xte_source: Option<String>,
    /// XTE samples used.
    pub samples: u64,
    pub xte_rms_m: Option<f64>,
    /// Largest |XTE|.
    pub xte_max_m: Option<f64>,
    /// Largest seed 001 displacement of the CG from the plan point for the
    /// present time (`alarms/deviation` only).
    pub max_deviation_m: Option<f64>,
    /// Largest |XTE| on legs and on arcs.
    pub xte_legs_max_m: Option<f64>,
    pub xte_arcs_max_m: Option<f64>,
    pub non_finite_samples: u64,
    pub segments: Vec<SegmentSummary>,
    pub modes: Vec<ModeChange>,
    pub alerts: Vec<AlertOccurrence>,
    pub rudder: RudderSummary,
    pub plan: Option<PlanSummary>,
    pub topics: BTreeMap<String, TopicSummary>,
    pub read_errors: Vec<String>,
}

/// One segment of the plan as the controller followed it in track mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentSummary {
    pub index: u32,
    /// `leg` or `arc`.
    pub kind: String,
    pub plan_id: String,
    pub plan_revision: u32,
    pub samples: u64,
    pub xte_rms_m: Option<f64>,
    /// The XTE of largest magnitude, with its sign (+ starboard).
    pub xte_max_m: Option<f64>,
    pub start_s: f64,
    pub end_s: f64,
}

/// A change of the controller's mode or position source (the first status too).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeChange {
    pub t_s: f64,
    pub mode: String,
    pub reason: String,
    pub position_source: String,
}

/// One occurrence of an alert: from the first list it is active in, to the
/// first later list where it is normal or missing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AlertOccurrence {
    pub id: String,
    pub kind: String,
    /// The highest priority it had while active.
    pub priority: String,
    pub raised_s: f64,
    /// When the condition went away (first seen rectified, or cleared):
    /// an unacknowledged alarm stays open after it, as BAM has it. None
    /// while the condition lasted to the end of the bag.
    pub rectified_s: Option<f64>,
    /// None while still active at the end of the bag.
    pub cleared_s: Option<f64>,
    pub acknowledged_by: Option<String>,
    /// First seen acknowledged.
    pub acknowledged_s: Option<f64>,
    /// As it first appeared.
    pub text: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RudderSummary {
    pub orders: u64,
    pub max_abs_rad: Option<f64>,
    /// Sum of |change| between consecutive orders: how much the rudder worked.
    pub sum_abs_change_rad: Option<f64>,
}

/// The last plan received.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanSummary {
    pub plan_id: String,
    pub revision: u32,
    pub route_name: String,
    /// Trajectory points over all segments.
    pub points: u64,
    pub segments: u64,
    pub legs: u64,
    pub arcs: u64,
    pub waypoints: u64,
    pub turns: u64,
    /// `plan/trajectory` messages decoded (revisions and re-sends).
    pub plans_received: u64,
}

pub fn mode_name(mode: u8) -> String {
    match mode {
        ControlStatus::MODE_STOP => "stop".to_owned(),
        ControlStatus::MODE_MANUAL => "manual".to_owned(),
        ControlStatus::MODE_HEADING => "heading".to_owned(),
        ControlStatus::MODE_TRACK => "track".to_owned(),
        other => format!("unknown({other})"),
    }
}

pub fn position_source_name(source: u8) -> String {
    match source {
        ControlStatus::POSITION_NONE => "none".to_owned(),
        ControlStatus::POSITION_GNSS => "gnss".to_owned(),
        ControlStatus::POSITION_DEAD_RECKONING => "dead_reckoning".to_owned(),
        other => format!("unknown({other})"),
    }
}

pub fn segment_kind_name(kind: u8) -> String {
    match kind {
        TrajectorySegment::KIND_LEG => "leg".to_owned(),
        TrajectorySegment::KIND_ARC => "arc".to_owned(),
        other => format!("unknown({other})"),
    }
}

/// The name of an `Alert.KIND_*` constant, lower case.
pub fn alert_kind_name(kind: u8) -> String {
    let name = match kind {
        Alert::KIND_DEVIATION => "deviation",
        Alert::KIND_CROSS_TRACK => "cross_track",
        Alert::KIND_COURSE_DIFFERENCE => "course_difference",
        Alert::KIND_TIME_LAG => "time_lag",
        Alert::KIND_EARLY_COURSE_CHANGE => "early_course_change",
        Alert::KIND_WHEEL_OVER => "wheel_over",
        Alert::KIND_END_OF_TRACK => "end_of_track",
        Alert::KIND_POSITION_LOST => "position_lost",
        Alert::KIND_HEADING_LOST => "heading_lost",
        Alert::KIND_LOG_LOST => "log_lost",
        Alert::KIND_STALE_PLAN => "stale_plan",
        Alert::KIND_TRACK_CONTROL => "track_control",
        Alert::KIND_DEAD_RECKONING => "dead_reckoning",
        Alert::KIND_LINK_LOST => "link_lost",
        Alert::KIND_DANGEROUS_TARGET => "dangerous_target",
        Alert::KIND_LOST_TARGET => "lost_target",
        Alert::KIND_SHALLOW_WATER => "shallow_water",
        Alert::KIND_DEPTH_TREND => "depth_trend",
        Alert::KIND_POSITION_INTEGRITY => "position_integrity",
        Alert::KIND_POSITION_DISAGREEMENT => "position_disagreement",
        Alert::KIND_SWEPT_PATH => "swept_path",
        Alert::KIND_PLAN_REFUSED => "plan_refused",
        other => return format!("unknown({other})"),
    };
    name.to_owned()
}

pub fn priority_name(priority: u8) -> String {
    match priority {
        Alert::PRIORITY_CAUTION => "caution".to_owned(),
        Alert::PRIORITY_WARNING => "warning".to_owned(),
        Alert::PRIORITY_ALARM => "alarm".to_owned(),
        other => format!("unknown({other})"),
    }
}

/// RMS and the value of largest magnitude of a series.
#[derive(Debug, Default, Clone, Copy)]
struct XteStats {
    samples: u64,
    sum_of_squares: f64,
    largest: Option<f64>,
}

impl XteStats {
    fn add(&mut self, xte_m: f64) {
        self.samples += 1;
        self.sum_of_squares += xte_m * xte_m;
        // Strictly larger: of equal magnitudes the first one seen stays.
        if self.largest.is_none_or(|l| xte_m.abs() > l.abs()) {
            self.largest = Some(xte_m);
        }
    }

    fn rms(&self) -> Option<f64> {
        (self.samples > 0).then(|| (self.sum_of_squares / self.samples as f64).sqrt()).and_then(finite)
    }

    fn max_abs(&self) -> Option<f64> {
        self.largest.map(f64::abs)
    }
}

/// An alert occurrence while it is being followed through the lists.
struct OpenAlert {
    occurrence: AlertOccurrence,
    priority: u8,
}

impl OpenAlert {
    fn observe(&mut self, alert: &Alert, t_s: f64) {
        self.priority = self.priority.max(alert.priority);
        if alert.state == Alert::STATE_RECTIFIED_UNACKNOWLEDGED && self.occurrence.rectified_s.is_none() {
            self.occurrence.rectified_s = Some(t_s);
        }
        let acknowledged = alert.state == Alert::STATE_ACTIVE_ACKNOWLEDGED || !alert.acknowledged_by.is_empty();
        if acknowledged && self.occurrence.acknowledged_s.is_none() {
            self.occurrence.acknowledged_s = Some(t_s);
        }
        if !alert.acknowledged_by.is_empty() && self.occurrence.acknowledged_by.is_none() {
            self.occurrence.acknowledged_by = Some(alert.acknowledged_by.clone());
        }
    }

    fn close(mut self, cleared_s: Option<f64>) -> AlertOccurrence {
        self.occurrence.cleared_s = cleared_s;
        if self.occurrence.rectified_s.is_none() {
            self.occurrence.rectified_s = cleared_s;
        }
        self.occurrence.priority = priority_name(self.priority);
        self.occurrence
    }
}

/// Pairs raising and clearing of every alert id over the lists, in stamp
/// order. Any state but NORMAL counts as active (a rectified but
/// unacknowledged alert is still open in BAM).
pub fn alert_occurrences(lists: &[(f64, AlertList)]) -> Vec<AlertOccurrence> {
    let mut open: BTreeMap<String, OpenAlert> = BTreeMap::new();
    let mut done = Vec::new();
    for (t_s, list) in lists {
        let t_s = *t_s;
        for alert in &list.alerts {
            let active = alert.state != Alert::STATE_NORMAL;
            match (open.remove(&alert.id), active) {
                (Some(o), false) => done.push(o.close(Some(t_s))),
                (Some(mut o), true) => {
                    o.observe(alert, t_s);
                    open.insert(alert.id.clone(), o);
                }
                (None, true) => {
                    let mut o = OpenAlert {
                        occurrence: AlertOccurrence {
                            id: alert.id.clone(),
                            kind: alert_kind_name(alert.kind),
                            priority: String::new(),
                            raised_s: t_s,
                            rectified_s: None,
                            cleared_s: None,
                            acknowledged_by: None,
                            acknowledged_s: None,
                            text: alert.text.clone(),
                        },
                        priority: alert.priority,
                    };
                    o.observe(alert, t_s);
                    open.insert(alert.id.clone(), o);
                }
                (None, false) => {}
            }
        }
        let gone: Vec<String> = open.keys().filter(|id| !list.alerts.iter().any(|a| &a.id == *id)).cloned().collect();
        for id in gone {
            if let Some(o) = open.remove(&id) {
                done.push(o.close(Some(t_s)));
            }
        }
    }
    done.extend(open.into_values().map(|o| o.close(None)));
    done.sort_by(|a, b| a.raised_s.total_cmp(&b.raised_s).then_with(|| a.id.cmp(&b.id)));
    done
}

/// Mode and position source at the first status and at every change.
pub fn mode_changes(statuses: &[StatusSample]) -> Vec<ModeChange> {
    let mut changes = Vec::new();
    let mut last: Option<(u8, u8)> = None;
    for s in statuses {
        let now = (s.mode, s.position_source);
        if last != Some(now) {
            changes.push(ModeChange {
                t_s: s.t_s,
                mode: mode_name(s.mode),
                reason: s.mode_reason.clone(),
                position_source: position_source_name(s.position_source),
            });
            last = Some(now);
        }
    }
    changes
}

impl Voyage {
    /// The XTE series the statistics and the plot use: `alarms/deviation`
    /// when the bag has it, else `control/status` with `track_valid`.
    pub fn xte_series(&self) -> (Option<String>, Vec<XteSample>) {
        let Some(names) = &self.topics_read else { return (None, Vec::new()) };
        if self.deviation_messages > 0 {
            return (Some(names.deviation.clone()), self.deviations.clone());
        }
        let from_status: Vec<XteSample> = self
            .statuses
            .iter()
            .filter_map(|s| {
                s.track.as_ref().map(|place| XteSample {
                    t_s: s.t_s,
                    xte_m: place.xte_m,
                    deviation_m: None,
                    port_limit_m: None,
                    starboard_limit_m: None,
                    segment: place.segment.clone(),
                })
            })
            .collect();
        let source = (!self.statuses.is_empty()).then(|| names.status.clone());
        (source, from_status)
    }

    /// Duration [s] and where it comes from.
    pub fn duration(&self) -> (f64, &'static str) {
        match (self.cg_span_s, self.log_span_ns) {
            (Some((first, last)), _) => (last - first, "nav/cg stamps"),
            (None, Some((first, last))) => ((last - first) as f64 / 1e9, "bag receive times"),
            (None, None) => (0.0, "empty bag"),
        }
    }

    pub fn summary(&self) -> VoyageSummary {
        let (xte_source, series) = self.xte_series();
        let mut overall = XteStats::default();
        let mut max_deviation: Option<f64> = None;
        for s in &series {
            overall.add(s.xte_m);
            if let Some(d) = s.deviation_m {
                max_deviation = Some(max_deviation.map_or(d, |m| m.max(d)));
            }
        }

        struct SegmentAcc {
            key: SegmentKey,
            kind: u8,
            stats: XteStats,
            start_s: f64,
            end_s: f64,
        }
        let mut segments: Vec<SegmentAcc> = Vec::new();
        let mut by_key: HashMap<SegmentKey, usize> = HashMap::new();
        for s in self.statuses.iter().filter(|s| s.mode == ControlStatus::MODE_TRACK) {
            let Some(place) = &s.track else { continue };
            let at = *by_key.entry(place.segment.clone()).or_insert_with(|| {
                segments.push(SegmentAcc {
                    key: place.segment.clone(),
                    kind: place.segment_kind,
                    stats: XteStats::default(),
                    start_s: s.t_s,
                    end_s: s.t_s,
                });
                segments.len() - 1
            });
            if let Some(acc) = segments.get_mut(at) {
                acc.stats.add(place.xte_m);
                acc.end_s = s.t_s;
            }
        }
        let mut legs = XteStats::default();
        let mut arcs = XteStats::default();
        let mut add_by_kind = |kind: u8, xte_m: f64| match kind {
            TrajectorySegment::KIND_LEG => legs.add(xte_m),
            TrajectorySegment::KIND_ARC => arcs.add(xte_m),
            _ => {}
        };
        if segments.is_empty() {
            // Without the controller in track mode, the plan tells the kind
            // of the segment each deviation sample lies abeam.
            for s in &self.deviations {
                let kind = self
                    .plan_segment_kinds
                    .get(&(s.segment.plan_id.clone(), s.segment.plan_revision))
                    .and_then(|kinds| kinds.get(s.segment.segment_index as usize));
                if let Some(kind) = kind {
                    add_by_kind(*kind, s.xte_m);
                }
            }
        } else {
            for s in self.statuses.iter().filter(|s| s.mode == ControlStatus::MODE_TRACK) {
                if let Some(place) = &s.track {
                    add_by_kind(place.segment_kind, place.xte_m);
                }
            }
        }

        let mut rudder = RudderSummary { orders: 0, max_abs_rad: None, sum_abs_change_rad: None };
        let mut previous: Option<f64> = None;
        for (_, order) in &self.rudder_orders {
            rudder.orders += 1;
            rudder.max_abs_rad = Some(rudder.max_abs_rad.map_or(order.abs(), |m| m.max(order.abs())));
            let change = previous.map_or(0.0, |p| (order - p).abs());
            rudder.sum_abs_change_rad = Some(rudder.sum_abs_change_rad.unwrap_or(0.0) + change);
            previous = Some(*order);
        }
        rudder.sum_abs_change_rad = rudder.sum_abs_change_rad.and_then(finite);

        let plan = self.plan.as_ref().map(|p| PlanSummary {
            plan_id: p.plan_id.clone(),
            revision: p.revision,
            route_name: p.route_name.clone(),
            points: p.segments.iter().map(|s| s.points.len() as u64).sum(),
            segments: p.segments.len() as u64,
            legs: p.segments.iter().filter(|s| s.kind == TrajectorySegment::KIND_LEG).count() as u64,
            arcs: p.segments.iter().filter(|s| s.kind == TrajectorySegment::KIND_ARC).count() as u64,
            waypoints: p.waypoints.len() as u64,
            turns: p.turns.len() as u64,
            plans_received: self.plans_received,
        });

        let (duration_s, duration_source) = self.duration();
        VoyageSummary {
            bag: self.bag_name.clone(),
            namespace: self.namespace.clone(),
            start_utc: self.start_stamp_ns.and_then(|ns| u64::try_from(ns).ok()).map(format_utc),
            start_stamp_s: self.start_stamp_ns.map(|ns| ns as f64 / 1e9),
            duration_s,
            duration_source,
            xte_source,
            samples: overall.samples,
            xte_rms_m: overall.rms(),
            xte_max_m: overall.max_abs(),
            max_deviation_m: max_deviation,
            xte_legs_max_m: legs.max_abs(),
            xte_arcs_max_m: arcs.max_abs(),
            non_finite_samples: self.topics.values().map(|t| t.non_finite).sum(),
            segments: segments
                .into_iter()
                .map(|acc| SegmentSummary {
                    index: acc.key.segment_index,
                    kind: segment_kind_name(acc.kind),
                    plan_id: acc.key.plan_id,
                    plan_revision: acc.key.plan_revision,
                    samples: acc.stats.samples,
                    xte_rms_m: acc.stats.rms(),
                    xte_max_m: acc.stats.largest,
                    start_s: acc.start_s,
                    end_s: acc.end_s,
                })
                .collect(),
            modes: mode_changes(&self.statuses),
            alerts: alert_occurrences(&self.alert_lists),
            rudder,
            plan,
            topics: self.topics.clone(),
            read_errors: self.read_errors.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use usv_msgs::builtin_interfaces::Time;
    use usv_msgs::std_msgs::Header;

    #[test]
    fn names_under_a_namespace() {
        assert_eq!(absolute_name("/usv", "nav/cg"), "/usv/nav/cg");
        assert_eq!(absolute_name("/usv/", "nav/cg"), "/usv/nav/cg");
        assert_eq!(absolute_name("ship2", "nav/cg"), "/ship2/nav/cg");
        assert_eq!(absolute_name("/", "nav/cg"), "/nav/cg");
        assert_eq!(absolute_name("/usv", "/diagnostics"), "/diagnostics");
        assert_eq!(VoyageTopics::under("/usv").deviation, "/usv/alarms/deviation");
    }

    #[test]
    fn short_and_foreign_payloads_are_errors_not_panics() {
        assert!(decode_cdr::<RudderOrder>(&[]).is_err());
        assert!(decode_cdr::<RudderOrder>(&[0, 1]).is_err());
        let e = decode_cdr::<RudderOrder>(&[0, 7, 0, 0, 1, 2, 3, 4]).expect_err("XCDR2");
        assert!(e.contains("00 07"), "{e}");
        assert!(decode_cdr::<RudderOrder>(&[0, 1, 0, 0, 1, 2]).is_err());
    }

    fn alert(id: &str, state: u8, priority: u8) -> Alert {
        Alert { id: id.into(), kind: Alert::KIND_CROSS_TRACK, state, priority, ..Alert::default() }
    }

    fn list(alerts: Vec<Alert>) -> AlertList {
        AlertList { header: Header { stamp: Time::ZERO, frame_id: String::new() }, alerts, ..AlertList::default() }
    }

    #[test]
    fn an_alert_first_seen_normal_is_no_occurrence_and_one_left_open_has_no_clear_time() {
        let lists = vec![
            (0.0, list(vec![alert("xte", Alert::STATE_NORMAL, Alert::PRIORITY_WARNING)])),
            (5.0, list(vec![alert("xte", Alert::STATE_RECTIFIED_UNACKNOWLEDGED, Alert::PRIORITY_WARNING)])),
            (6.0, list(vec![alert("xte", Alert::STATE_ACTIVE_SILENCED, Alert::PRIORITY_CAUTION)])),
        ];
        let got = alert_occurrences(&lists);
        assert_eq!(got.len(), 1);
        assert_eq!(got[0].raised_s, 5.0);
        assert_eq!(got[0].cleared_s, None);
        assert_eq!(got[0].priority, "warning");
        assert_eq!(got[0].acknowledged_s, None);
    }

    #[test]
    fn equal_magnitudes_keep_the_first_sign() {
        let mut s = XteStats::default();
        for x in [1.0, -3.0, 3.0, 2.0] {
            s.add(x);
        }
        assert_eq!(s.largest, Some(-3.0));
        assert_eq!(s.max_abs(), Some(3.0));
    }
}
