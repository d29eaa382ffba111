//! The vessel's picture as the shore post keeps it, and its words for
//! people: degrees and minutes, knots, cables and metres.

use crate::link::Link;
use std::collections::VecDeque;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::usv::{
    Alert, AlertList, CgState, CommandResult, ControlStatus, CurrentEstimate, HeadingOrder, Rudder, RudderOrder,
    Trajectory,
};

/// One cable [m] (0.1 nautical mile).
pub const CABLE_M: f64 = 185.2;
pub const KNOT_MPS: f64 = 1852.0 / 3600.0;
/// Track made good: one point every this many seconds, at most this many.
const TRACK_PERIOD_S: f64 = 5.0;
const TRACK_POINTS: usize = 4000;
const RESULTS_KEPT: usize = 50;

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
