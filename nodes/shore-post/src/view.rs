//! The vessel's picture as the shore post keeps it, and its words for
//! people: degrees and minutes, knots, cables and metres.

use crate::link::Link;
use std::collections::VecDeque;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::usv::{
    Alert, AlertList, CgState, CommandResult, ControlStatus, CurrentEstimate, HeadingOrder, Rudder, RudderOrder,
    TrafficPicture, TrafficTarget, Trajectory,
};

/// One cable [m] (0.1 nautical mile).
pub const CABLE_M: f64 = 185.2;
pub const KNOT_MPS: f64 = 1852.0 / 3600.0;
/// Track made good: one point every this many seconds, at most this many.
const TRACK_PERIOD_S: f64 = 5.0;
const TRACK_POINTS: usize = 4000;
const RESULTS_KEPT: usize = 50;
/// One nautical mile [m].
pub const NMI_M: f64 = 1852.0;
/// A target is shown as near (besides the dangerous and lost ones) within
/// this many D_min of range, or with a CPA under this many D_min within this
/// many T_min: the operator sees it coming before it is dangerous.
const NEAR_FACTOR: f64 = 2.0;
/// The traffic picture comes every second; older than this it is said to be old [s].
const TRAFFIC_STALE_S: f64 = 5.0;
/// Targets listed in the plain view.
const PLAIN_TARGETS: usize = 8;

#[derive(Debug, Clone, Default)]
pub struct VesselView {
    pub cg: Option<CgState>,
    pub cg_at: Option<Time>,
    pub status: Option<ControlStatus>,
    pub drift: Option<CurrentEstimate>,
    pub plan: Option<Trajectory>,
    pub alerts: Option<AlertList>,
    /// When the last alert list arrived (on the post's clock).
    pub alerts_at: Option<Time>,
    pub rudder: Option<Rudder>,
    pub rudder_order: Option<RudderOrder>,
    pub heading_order: Option<HeadingOrder>,
    /// Positions of the CG [rad]: (time, latitude, longitude).
    pub track: VecDeque<(Time, f64, f64)>,
    /// The vessel's answers to this post, newest last.
    pub results: VecDeque<CommandResult>,
    /// The traffic monitor's last picture (traffic/targets), and when it
    /// arrived (on the post's clock).
    pub traffic: Option<TrafficPicture>,
    pub traffic_at: Option<Time>,
}

pub fn mode_name(m: u8) -> &'static str {
    match m {
        ControlStatus::MODE_STOP => "stop",
        ControlStatus::MODE_MANUAL => "manual rudder",
        ControlStatus::MODE_HEADING => "heading hold",
        ControlStatus::MODE_TRACK => "track",
        _ => "unknown",
    }
}

pub fn state_name(s: u8) -> &'static str {
    match s {
        Alert::STATE_ACTIVE_UNACKNOWLEDGED => "active, unacknowledged",
        Alert::STATE_ACTIVE_SILENCED => "active, silenced",
        Alert::STATE_ACTIVE_ACKNOWLEDGED => "active, acknowledged",
        Alert::STATE_RECTIFIED_UNACKNOWLEDGED => "rectified, unacknowledged",
        Alert::STATE_NORMAL => "normal",
        _ => "unknown",
    }
}

pub fn priority_name(p: u8) -> &'static str {
    match p {
        Alert::PRIORITY_ALARM => "ALARM",
        Alert::PRIORITY_WARNING => "WARNING",
        Alert::PRIORITY_CAUTION => "CAUTION",
        _ => "?",
    }
}

fn degrees_minutes(rad: f64, pos: char, neg: char, width: usize) -> String {
    if !rad.is_finite() {
        return "—".into();
    }
    let deg = rad.to_degrees();
    let hemi = if deg < 0.0 { neg } else { pos };
    let a = deg.abs();
    let mut d = a.floor();
    let mut m = (a - d) * 60.0;
    // 59.9995' rounds to 60.000': carry it into the degrees.
    if m >= 59.9995 {
        d += 1.0;
        m = 0.0;
    }
    format!("{:0width$}°{:06.3}'{hemi}", d as u32, m)
}

/// Latitude as 46°29.123'N.
pub fn latitude(rad: f64) -> String {
    degrees_minutes(rad, 'N', 'S', 2)
}

/// Longitude as 030°45.678'E.
pub fn longitude(rad: f64) -> String {
    degrees_minutes(rad, 'E', 'W', 3)
}

/// A true direction as 045.3°.
pub fn bearing(rad: f64) -> String {
    if !rad.is_finite() {
        return "—".into();
    }
    format!("{:05.1}°", rad.to_degrees().rem_euclid(360.0))
}

pub fn knots(mps: f64) -> String {
    if !mps.is_finite() {
        return "—".into();
    }
    format!("{:.1} kn", mps / KNOT_MPS)
}

/// A distance in metres, and in cables from a cable up.
pub fn distance(m: f64) -> String {
    if !m.is_finite() {
        return "—".into();
    }
    if m.abs() >= CABLE_M { format!("{:.1} cb", m / CABLE_M) } else { format!("{m:.0} m") }
}

/// Cross-track error with its side: 3.2 m stbd / 0.5 cb port.
pub fn xte(m: f64) -> String {
    if !m.is_finite() {
        return "—".into();
    }
    let side = if m >= 0.0 { "stbd" } else { "port" };
    format!("{} {side}", distance(m.abs()))
}

/// A time ahead of (+) or behind (−) the plan, in minutes and seconds.
pub fn lag(s: f64) -> String {
    if !s.is_finite() {
        return "—".into();
    }
    let sign = if s >= 0.0 { "ahead" } else { "behind" };
    let a = s.abs().round() as u64;
    format!("{}:{:02} {sign}", a / 60, a % 60)
}

/// A distance in nautical miles: 0.35 nm.
pub fn nautical_miles(m: f64) -> String {
    if !m.is_finite() {
        return "—".into();
    }
    format!("{:.2} nm", m / NMI_M)
}

/// A time from now in minutes and seconds: "in 11:15", or "passed 0:40 ago".
pub fn time_to_go(s: f64) -> String {
    if !s.is_finite() {
        return "—".into();
    }
    let a = s.abs().round() as u64;
    let ms = format!("{}:{:02}", a / 60, a % 60);
    if s >= 0.0 { format!("in {ms}") } else { format!("passed {ms} ago") }
}

/// The target's name for people: `CROSSER (272000001)`, or the MMSI alone.
/// The name comes off the air (AIS type 5, 19, 24): a control character in
/// it is shown as `?`, never passed to the operator's terminal.
pub fn target_name(t: &TrafficTarget) -> String {
    let name: String = t.name.trim().chars().map(|c| if c.is_control() { '?' } else { c }).collect();
    if name.is_empty() { t.mmsi.to_string() } else { format!("{name} ({})", t.mmsi) }
}

/// Dangerous, lost-warning or near (see [`NEAR_FACTOR`]).
fn worth_showing(t: &TrafficTarget, p: &TrafficPicture) -> bool {
    let near = t.relative_valid
        && (t.range_m < NEAR_FACTOR * p.cpa_limit_m
            || (t.cpa_valid
                && t.cpa_m < NEAR_FACTOR * p.cpa_limit_m
                && (0.0..NEAR_FACTOR * p.tcpa_limit_s).contains(&t.tcpa_s)));
    t.dangerous || t.lost_warning || near
}

/// The targets the operator is shown: the dangerous ones first (soonest
/// CPA first), then the lost ones, then the near ones by range.
pub fn shown_targets(p: &TrafficPicture) -> Vec<&TrafficTarget> {
    let mut v: Vec<&TrafficTarget> = p.targets.iter().filter(|t| worth_showing(t, p)).collect();
    let rank = |t: &TrafficTarget| {
        if t.dangerous {
            0
        } else if t.lost_warning {
            1
        } else {
            2
        }
    };
    let key = |t: &TrafficTarget| if t.dangerous && t.cpa_valid { t.tcpa_s } else { t.range_m };
    v.sort_by(|a, b| rank(a).cmp(&rank(b)).then(key(a).total_cmp(&key(b))).then(a.mmsi.cmp(&b.mmsi)));
    v
}

/// One target in a line: what, where, and its CPA.
pub fn target_line(t: &TrafficTarget) -> String {
    let tag = if t.dangerous {
        "DANGER"
    } else if t.lost_warning {
        "LOST"
    } else {
        "near"
    };
    let mut line = format!("{tag:<6} {}", target_name(t));
    if t.relative_valid {
        line.push_str(&format!("  {} {}", nautical_miles(t.range_m), bearing(t.bearing_rad)));
        if t.cpa_valid {
            line.push_str(&format!(
                "  CPA {} ({:.1} cb) {}",
                nautical_miles(t.cpa_m),
                t.cpa_m / CABLE_M,
                time_to_go(t.tcpa_s)
            ));
        } else {
            line.push_str("  no relative motion");
        }
    }
    if t.lost {
        line.push_str(&format!("  (no AIS report for {:.0} s)", t.age_s));
    }
    line
}

fn brings(conflicts: &[u32]) -> String {
    if conflicts.is_empty() {
        String::new()
    } else {
        let list: Vec<String> = conflicts.iter().map(u32::to_string).collect();
        format!(" (brings {} within D_min)", list.join(", "))
    }
}

/// A course alteration in whole degrees, rounded up (the engine gives the
/// smallest that opens the CPA; less would not): "alter 25° to starboard →
/// 095°", the new course moved by the same rounding.
fn alteration(side: &str, alteration_rad: f64, new_course_rad: f64) -> String {
    let (whole, course) = whole_degree_alteration(alteration_rad, new_course_rad);
    format!("alter {whole:.0}° to {side} → {course:03.0}°")
}

/// The alteration rounded up to whole degrees, and the new course in whole
/// degrees rounded away from the old course (to starboard up, to port down),
/// so that the course steered alters by at least the proposal: what the
/// operator is shown, and what `proposal` steers.
pub fn whole_degree_alteration(alteration_rad: f64, new_course_rad: f64) -> (f64, f64) {
    let exact = alteration_rad.abs().to_degrees();
    let whole = (exact - 1e-9).ceil().max(1.0);
    let course = new_course_rad.to_degrees();
    let course = if alteration_rad >= 0.0 { (course - 1e-9).ceil() } else { (course + 1e-9).floor() };
    (whole, course.rem_euclid(360.0))
}

/// Side of a proposed course alteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Starboard,
    Port,
}

impl Side {
    pub fn name(self) -> &'static str {
        match self {
            Side::Starboard => "starboard",
            Side::Port => "port",
        }
    }
}

/// Longest a traffic picture may be old for its proposal to be steered [s]:
/// the traffic monitor sends one a second.
pub const PROPOSAL_MAX_AGE_S: f64 = 5.0;

impl VesselView {
    /// The heading [rad] that carries out the traffic monitor's proposal
    /// for this target on this side, with its description; or why not.
    pub fn proposed_heading(&self, mmsi: u32, side: Side, now: Time) -> Result<(f64, String), String> {
        let p = self.traffic.as_ref().ok_or("no traffic picture from the vessel")?;
        let age = self.traffic_age_s(now);
        if age > PROPOSAL_MAX_AGE_S {
            return Err(format!("the traffic picture is {age:.0} s old"));
        }
        let t = p.targets.iter().find(|t| t.mmsi == mmsi).ok_or_else(|| format!("no target {mmsi} in the picture"))?;
        if !t.dangerous || !t.advice_valid {
            return Err(format!("target {mmsi} is not dangerous: no proposal"));
        }
        if !t.manoeuvre_needed {
            return Err(format!("target {mmsi}: standing on already passes clear"));
        }
        let (valid, alteration, course) = match side {
            Side::Starboard => (t.starboard_valid, t.starboard_alteration_rad, t.starboard_course_rad),
            Side::Port => (t.port_valid, t.port_alteration_rad, t.port_course_rad),
        };
        if !valid || !alteration.is_finite() || !course.is_finite() {
            return Err(format!("no alteration to {} opens the CPA of {mmsi}", side.name()));
        }
        let (whole, course_deg) = whole_degree_alteration(alteration, course);
        let name = if t.name.trim().is_empty() { mmsi.to_string() } else { format!("{} ({mmsi})", t.name.trim()) };
        Ok((course_deg.to_radians(), format!("alter {whole:.0}° to {} → {course_deg:03.0}° for {name}", side.name())))
    }
}

/// The proposals for a dangerous target, for people, one option each;
/// empty when it has none. A proposal is shown, never sent: the operator
/// decides.
pub fn proposals(t: &TrafficTarget) -> Vec<String> {
    if !t.advice_valid {
        return Vec::new();
    }
    if !t.manoeuvre_needed {
        return vec![format!("standing on passes at {}: no manoeuvre needed", nautical_miles(t.cpa_m))];
    }
    let mut options = Vec::new();
    if t.starboard_valid {
        options.push(format!(
            "{} opens CPA to {}{}",
            alteration("starboard", t.starboard_alteration_rad, t.starboard_course_rad),
            nautical_miles(t.starboard_cpa_m),
            brings(&t.starboard_conflicts)
        ));
    }
    if t.port_valid {
        options.push(format!(
            "{} opens CPA to {}{}",
            alteration("port", t.port_alteration_rad, t.port_course_rad),
            nautical_miles(t.port_cpa_m),
            brings(&t.port_conflicts)
        ));
    }
    if t.reduced_speed_valid {
        // Rounded down to 0.1 kn: a faster speed than the proposal may not open it.
        let kn = (t.reduced_speed_mps / KNOT_MPS * 10.0 + 1e-9).floor() / 10.0;
        let what = if kn <= 0.0 { "stop".to_owned() } else { format!("reduce to {kn:.1} kn") };
        options.push(format!(
            "{what} opens CPA to {}{}",
            nautical_miles(t.reduced_speed_cpa_m),
            brings(&t.reduced_speed_conflicts)
        ));
    }
    if options.is_empty() {
        options.push("no course alteration or speed reduction found that opens the CPA".into());
    }
    options
}

/// [`proposals`] in one line.
pub fn proposal_text(t: &TrafficTarget) -> String {
    proposals(t).join("; ")
}

impl VesselView {
    pub fn on_cg(&mut self, c: CgState, now: Time) {
        if c.latitude_rad.is_finite() && c.longitude_rad.is_finite() {
            let due = self.track.back().is_none_or(|(t, _, _)| c.header.stamp.seconds_since(*t) >= TRACK_PERIOD_S);
            if due {
                self.track.push_back((c.header.stamp, c.latitude_rad, c.longitude_rad));
                while self.track.len() > TRACK_POINTS {
                    self.track.pop_front();
                }
            }
        }
        self.cg = Some(c);
        self.cg_at = Some(now);
    }

    pub fn on_traffic(&mut self, p: TrafficPicture, now: Time) {
        self.traffic = Some(p);
        self.traffic_at = Some(now);
    }

    /// How long ago the last traffic picture arrived [s] (infinite before the first).
    pub fn traffic_age_s(&self, now: Time) -> f64 {
        self.traffic_at.map_or(f64::INFINITY, |t| now.seconds_since(t))
    }

    /// The traffic title: how many targets, how many dangerous, the limits,
    /// and when the picture is old or has no own ship.
    pub fn traffic_title(&self, now: Time) -> Option<String> {
        let p = self.traffic.as_ref()?;
        let dangerous = p.targets.iter().filter(|t| t.dangerous).count();
        let mut title = format!(
            "{} targets, {dangerous} dangerous (D_min {}, T_min {:.0} min)",
            p.tracked_count,
            nautical_miles(p.cpa_limit_m),
            p.tcpa_limit_s / 60.0
        );
        if !p.own_valid {
            title.push_str("; OWN SHIP UNKNOWN: no CPA");
        } else if p.velocity_source == TrafficPicture::VELOCITY_THROUGH_WATER {
            title.push_str("; own velocity through the water: CPAs ignore the current");
        }
        let age = self.traffic_age_s(now);
        if age > TRAFFIC_STALE_S {
            title.push_str(&format!("; picture {age:.0} s old"));
        }
        Some(title)
    }

    /// The traffic for the plain view: a title, and a line per dangerous,
    /// lost or near target, a dangerous one's with its proposals.
    pub fn traffic_lines(&self, now: Time) -> Vec<String> {
        let (Some(p), Some(title)) = (&self.traffic, self.traffic_title(now)) else { return Vec::new() };
        let mut lines = vec![format!("traffic: {title}; proposals are advice, nothing is sent")];
        let shown = shown_targets(p);
        for t in shown.iter().take(PLAIN_TARGETS) {
            let proposal = proposal_text(t);
            if proposal.is_empty() {
                lines.push(format!("  {}", target_line(t)));
            } else {
                lines.push(format!("  {} — proposal: {proposal}", target_line(t)));
            }
        }
        if shown.len() > PLAIN_TARGETS {
            lines.push(format!("  … and {} more", shown.len() - PLAIN_TARGETS));
        }
        lines
    }

    /// Takes a new alert list; returns a line for every alert raised or
    /// changed in priority since the last list.
    pub fn on_alerts(&mut self, list: AlertList, now: Time) -> Vec<String> {
        self.alerts_at = Some(now);
        let mut lines = Vec::new();
        for a in &list.alerts {
            let before = self.alerts.as_ref().and_then(|l| l.alerts.iter().find(|b| b.id == a.id));
            let active = |s: u8| {
                matches!(
                    s,
                    Alert::STATE_ACTIVE_UNACKNOWLEDGED
                        | Alert::STATE_ACTIVE_SILENCED
                        | Alert::STATE_ACTIVE_ACKNOWLEDGED
                )
            };
            let raised = active(a.state) && before.is_none_or(|b| !active(b.state) || b.priority < a.priority);
            if raised {
                lines.push(format!("{} {}: {}", priority_name(a.priority), a.id, a.text));
            }
        }
        self.alerts = Some(list);
        lines
    }

    pub fn push_result(&mut self, r: CommandResult) {
        self.results.push_back(r);
        while self.results.len() > RESULTS_KEPT {
            self.results.pop_front();
        }
    }

    pub fn alert(&self, id: &str) -> Option<&Alert> {
        self.alerts.as_ref().and_then(|l| l.alerts.iter().find(|a| a.id == id))
    }

    /// Alerts that are not normal, most urgent first.
    pub fn live_alerts(&self) -> Vec<&Alert> {
        let mut v: Vec<&Alert> =
            self.alerts.iter().flat_map(|l| l.alerts.iter()).filter(|a| a.state != Alert::STATE_NORMAL).collect();
        v.sort_by(|a, b| b.priority.cmp(&a.priority).then(a.state.cmp(&b.state)).then(a.id.cmp(&b.id)));
        v
    }

    /// The mode and, in track, where on the plan.
    pub fn mode_line(&self) -> String {
        let Some(s) = &self.status else { return "no controller status".into() };
        let mut line = mode_name(s.mode).to_owned();
        if !s.commanded_by.is_empty() {
            line.push_str(&format!(" by {}", s.commanded_by));
        }
        if s.mode == ControlStatus::MODE_HEADING && s.heading_order_valid {
            line.push_str(&format!(" {}", bearing(s.heading_order_rad)));
        }
        if s.mode == ControlStatus::MODE_TRACK && s.track_valid {
            line.push_str(&format!(
                ", plan {} rev {} to WP{}, XTE {}, {}",
                s.plan_id,
                s.plan_revision,
                s.waypoint_index,
                xte(s.xte_m),
                lag(s.time_ahead_s)
            ));
        }
        if !s.mode_reason.is_empty() {
            line.push_str(&format!(" ({})", s.mode_reason));
        }
        line
    }

    /// The whole picture in a few lines, for the plain watch and `status`.
    pub fn summary(&self, link: &Link, now: Time) -> String {
        let mut lines = Vec::new();
        match &self.cg {
            Some(c) => lines.push(format!(
                "CG {} {}  HDG {}  COG {}  SOG {}",
                latitude(c.latitude_rad),
                longitude(c.longitude_rad),
                bearing(c.heading_rad),
                if c.velocity_valid { bearing(c.course_over_ground_rad) } else { "—".into() },
                if c.velocity_valid { knots(c.speed_over_ground_mps) } else { "—".into() },
            )),
            None => lines.push("CG: no position yet".into()),
        }
        lines.push(format!("mode: {}", self.mode_line()));
        let rudder_fb = self
            .rudder
            .as_ref()
            .filter(|r| r.starboard_valid)
            .map_or("—".to_owned(), |r| format!("{:+.1}°", r.starboard_rad.to_degrees()));
        let rudder_order =
            self.rudder_order.as_ref().map_or("—".to_owned(), |r| format!("{:+.1}°", r.rudder_rad.to_degrees()));
        let current = self
            .drift
            .as_ref()
            .filter(|d| d.initialised)
            .map_or("—".to_owned(), |d| format!("{} {}", bearing(d.set_rad), knots(d.drift_mps)));
        lines.push(format!("rudder order {rudder_order} feedback {rudder_fb}  current set/drift {current}"));
        let plan = self
            .plan
            .as_ref()
            .map_or("no plan".to_owned(), |p| format!("plan {} rev {} ({})", p.plan_id, p.revision, p.route_name));
        let link_line = match link.vessel() {
            Some(v) => format!(
                "link {} (RTT {}, loss {:.0} %), command: {}{}{}, {}",
                if link.is_up(now) { "up" } else { "DOWN" },
                if link.round_trip_s().is_finite() {
                    format!("{:.0} ms", link.round_trip_s() * 1e3)
                } else {
                    "—".into()
                },
                link.loss_ratio() * 100.0,
                if v.command_holder.is_empty() { "nobody" } else { v.command_holder.as_str() },
                if v.handover_to.is_empty() { String::new() } else { format!(" (offered to {})", v.handover_to) },
                if v.minimal_risk_active { format!("; MINIMAL RISK: {}", v.minimal_risk_text) } else { String::new() },
                if link.synchronised(now) {
                    "in sync".to_owned()
                } else {
                    format!("resynchronising ({})", link.missing(now).join(", "))
                },
            ),
            None => "link: no vessel heartbeat yet".into(),
        };
        lines.push(format!("{plan}; {link_line}"));
        let live = self.live_alerts();
        lines.extend(self.traffic_lines(now));
        if live.is_empty() {
            lines.push("alerts: none".into());
        } else {
            for a in live {
                lines.push(format!(
                    "  {:<7} {:<26} {} — {}",
                    priority_name(a.priority),
                    state_name(a.state),
                    a.id,
                    a.text
                ));
            }
        }
        lines.join("\n")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_in_degrees_and_minutes() {
        assert_eq!(latitude(46.485_383_f64.to_radians()), "46°29.123'N");
        assert_eq!(longitude((-30.761_3_f64).to_radians()), "030°45.678'W");
        assert_eq!(latitude((-0.999_999_99_f64).to_radians()), "01°00.000'S");
        assert_eq!(latitude(f64::NAN), "—");
    }

    /// CROSSER of tests/traffic_monitor_node.rs at the start: 3.2016 nm on
    /// 051.3°, CPA 0.35355 nm in 675 s, and the proposals the traffic
    /// monitor gave for her (61.16° to starboard, 26.73° to port, 2.25 kn).
    fn crosser() -> TrafficTarget {
        TrafficTarget {
            mmsi: 272_000_001,
            name: "CROSSER".into(),
            relative_valid: true,
            range_m: 5929.4,
            bearing_rad: 51.34f64.to_radians(),
            cpa_valid: true,
            cpa_m: 654.78,
            tcpa_s: 675.0,
            dangerous: true,
            advice_valid: true,
            manoeuvre_needed: true,
            goal_m: 1852.0,
            starboard_valid: true,
            starboard_alteration_rad: 61.16f64.to_radians(),
            starboard_course_rad: 61.16f64.to_radians(),
            starboard_cpa_m: 1852.1,
            port_valid: true,
            port_alteration_rad: (-26.73f64).to_radians(),
            port_course_rad: 333.27f64.to_radians(),
            port_cpa_m: 1852.1,
            port_conflicts: vec![272_000_002],
            reduced_speed_valid: true,
            reduced_speed_mps: 2.25 * KNOT_MPS,
            reduced_speed_cpa_m: 1852.2,
            ..TrafficTarget::default()
        }
    }

    #[test]
    fn a_dangerous_target_in_words_with_its_proposals_rounded_to_the_safe_side() {
        let t = crosser();
        assert_eq!(target_line(&t), "DANGER CROSSER (272000001)  3.20 nm 051.3°  CPA 0.35 nm (3.5 cb) in 11:15");
        // 61.16° up to 62°, the new course up to 062°; 26.73° up to 27°, 333.27° down to 333°;
        // 2.25 kn down to 2.2 kn.
        assert_eq!(
            proposals(&t),
            vec![
                "alter 62° to starboard → 062° opens CPA to 1.00 nm".to_owned(),
                "alter 27° to port → 333° opens CPA to 1.00 nm (brings 272000002 within D_min)".to_owned(),
                "reduce to 2.2 kn opens CPA to 1.00 nm".to_owned(),
            ]
        );
        let standing = TrafficTarget { manoeuvre_needed: false, cpa_m: 1900.0, ..crosser() };
        assert_eq!(proposal_text(&standing), "standing on passes at 1.03 nm: no manoeuvre needed");
        let none = TrafficTarget { starboard_valid: false, port_valid: false, reduced_speed_valid: false, ..crosser() };
        assert_eq!(proposal_text(&none), "no course alteration or speed reduction found that opens the CPA");
        let stop = TrafficTarget { reduced_speed_mps: 0.0, ..crosser() };
        assert!(proposal_text(&stop).ends_with("; stop opens CPA to 1.00 nm"), "{}", proposal_text(&stop));
        assert_eq!(proposal_text(&TrafficTarget { advice_valid: false, ..crosser() }), "");
        let odd = TrafficTarget { name: "EVIL\u{1b}[2J".into(), ..crosser() };
        assert_eq!(target_name(&odd), "EVIL?[2J (272000001)");
        assert_eq!(time_to_go(-40.4), "passed 0:40 ago");
        assert_eq!(time_to_go(f64::NAN), "—");
    }

    #[test]
    fn the_plain_view_lists_the_dangerous_lost_and_near_targets_only() {
        let (d_min, t_min) = (1852.0, 720.0);
        let target = |mmsi: u32, range_m: f64, cpa_m: f64, tcpa_s: f64| TrafficTarget {
            mmsi,
            relative_valid: true,
            range_m,
            bearing_rad: 1.0,
            cpa_valid: true,
            cpa_m,
            tcpa_s,
            ..TrafficTarget::default()
        };
        let lost = TrafficTarget { lost: true, lost_warning: true, age_s: 65.0, ..target(5, 7400.0, 5000.0, 900.0) };
        let picture = TrafficPicture {
            own_valid: true,
            velocity_source: TrafficPicture::VELOCITY_OVER_GROUND,
            cpa_limit_m: d_min,
            tcpa_limit_s: t_min,
            tracked_count: 6,
            targets: vec![
                // Near by range (< 2 D_min), opening.
                target(1, 3000.0, 2900.0, -100.0),
                // Near by CPA (< 2 D_min within 2 T_min).
                target(2, 9000.0, 3000.0, 1000.0),
                // Far: CPA 2 D_min and more, or beyond 2 T_min, or passed.
                target(3, 9000.0, 3704.0, 600.0),
                target(4, 9000.0, 100.0, 1500.0),
                lost,
                crosser(),
            ],
            ..TrafficPicture::default()
        };
        let mut view = VesselView::default();
        view.on_traffic(picture, Time::from_secs_f64(100.0));
        let lines = view.traffic_lines(Time::from_secs_f64(101.0));
        assert_eq!(lines.len(), 5, "{lines:#?}");
        assert_eq!(
            lines[0],
            "traffic: 6 targets, 1 dangerous (D_min 1.00 nm, T_min 12 min); proposals are advice, nothing is sent"
        );
        assert!(
            lines[1].starts_with("  DANGER CROSSER (272000001)  3.20 nm")
                && lines[1].contains(" — proposal: alter 62°")
        );
        assert_eq!(lines[2], "  LOST   5  4.00 nm 057.3°  CPA 2.70 nm (27.0 cb) in 15:00  (no AIS report for 65 s)");
        assert!(lines[3].starts_with("  near   1  1.62 nm") && lines[3].contains("passed 1:40 ago"), "{}", lines[3]);
        assert!(lines[4].starts_with("  near   2  4.86 nm"), "{}", lines[4]);
        // An old picture says so; no own ship: no CPA.
        let mut old = view.clone();
        if let Some(p) = &mut old.traffic {
            p.own_valid = false;
        }
        assert!(
            old.traffic_lines(Time::from_secs_f64(130.0))[0].contains("OWN SHIP UNKNOWN: no CPA; picture 30 s old")
        );
        assert!(VesselView::default().traffic_lines(Time::from_secs_f64(1.0)).is_empty());
    }

    #[test]
    fn human_units() {
        assert_eq!(bearing((-90.0_f64).to_radians()), "270.0°");
        assert_eq!(knots(5.144_444), "10.0 kn");
        assert_eq!(distance(12.4), "12 m");
        assert_eq!(distance(370.4), "2.0 cb");
        assert_eq!(xte(-3.24), "3 m port");
        assert_eq!(lag(-75.0), "1:15 behind");
    }
}
