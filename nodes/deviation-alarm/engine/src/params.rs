//! The engine's typed parameters: every field with its unit and range,
//! unknown keys rejected, checked by [`Params::validate`].

use serde::{Deserialize, Serialize};
use usv_navmath::Ellipsoid;

/// Parameters of the deviation alarm. SI units and radians throughout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Ellipsoid of the plan and of the CG positions (WGS 84; the seed's worked
    /// example uses Krasovsky 1940).
    pub ellipsoid: Ellipsoid,
    /// Allowed displacement of the CG from the plan point for the present time
    /// (seed 001 d_allowed) \[m\], > 0. Default 10 m.
    pub allowed_deviation_m: f64,
    /// The deviation alarm clears below `allowed_deviation_m − this` \[m\],
    /// ≥ 0, < allowed_deviation_m. Default 1 m.
    pub deviation_hysteresis_m: f64,
    /// Cross-track limit to port and to starboard for legs whose waypoint gives
    /// none (RouteWaypoint port_xtd_m / starboard_xtd_m = 0) \[m\], > 0. Default 10 m.
    pub default_xtd_m: f64,
    /// The XTE alarm clears when |XTE| is below its limit minus this \[m\], ≥ 0
    /// (at most half the limit is used on legs with small limits). Default 1 m.
    pub xte_hysteresis_m: f64,
    /// Course over ground versus planned course: warning above \[rad\], in
    /// (0, π]. Default 10° (0.1745 rad).
    pub course_difference_limit_rad: f64,
    /// Course-difference hysteresis \[rad\], ≥ 0, < the limit. Default 2°.
    pub course_hysteresis_rad: f64,
    /// Below this speed over ground the course is not compared \[m/s\], ≥ 0.
    /// Default 0.5 m/s (≈ 1 kn).
    pub min_speed_for_course_mps: f64,
    /// Time ahead of or behind the plan (along the track): caution above \[s\],
    /// > 0. Default 60 s.
    pub time_lag_limit_s: f64,
    /// Time-lag hysteresis \[s\], ≥ 0, < the limit. Default 10 s.
    pub time_lag_hysteresis_s: f64,
    /// A silenced, unacknowledged alert sounds again after \[s\], > 0
    /// (MSC.302(87); type-approved pilots: 30 s). Default 30 s.
    pub realarm_period_s: f64,
    /// An unacknowledged warning becomes an alarm after \[s\], ≥ 0; 0 = never
    /// (type-approved pilots: 30 s to the back-up navigator alarm). Default 30 s.
    pub escalation_time_s: f64,
    /// Early course change indication before the wheel-over point \[s\] of
    /// planned sailing, ≥ 0 (MSC.74(69) Annex 2: at least 1 min). Default 60 s.
    pub early_course_change_lead_s: f64,
    /// End-of-track indication before the last waypoint \[s\], ≥ 0. Default 60 s.
    pub end_of_track_lead_s: f64,
    /// Position lost when no valid CG for longer than \[s\], > 0 (type-approved
    /// pilots alert within 30 s). Default 5 s.
    pub position_stale_s: f64,
    /// Heading lost when the CG's heading is older than this at its fix
    /// (CgState.heading_age_s) \[s\], > 0. Default 1 s.
    pub heading_age_limit_s: f64,
    /// The sensor health report (sensors/health, once a second) is itself lost
    /// after \[s\], > 0; the log is then taken as lost. Default 5 s.
    pub health_stale_s: f64,
    /// Stale plan this long after the plan's last point \[s\], ≥ 0. Default 0 s.
    pub stale_plan_after_end_s: f64,
    /// After start, "no plan" / "no CG" / "no health report" alerts wait this
    /// long \[s\], ≥ 0. Default 10 s.
    pub startup_grace_s: f64,
    /// A control/status older than this is not judged [s], > 0.
    pub control_status_stale_s: f64,
    /// Period of the summary output \[s\], > 0. Default 10 s.
    pub summary_period_s: f64,
    /// Plan points within ± this of the present plan time are searched for
    /// the track abeam the CG \[s\], > 0. Default 600 s.
    pub track_search_window_s: f64,
    /// An active condition of another monitor (alarms/conditions) not
    /// re-sent for this long \[s\], > 0, is marked "source silent" and stays
    /// active (sources re-send every few seconds). Default 15 s.
    pub condition_timeout_s: f64,
    /// The unchanged alert list is re-sent this often (same stamp) \[s\], > 0,
    /// so that a post that lost the link, or a lost sample, is made good
    /// without waiting for the next change. Default 5 s.
    pub republish_period_s: f64,
}

impl Default for Params {
    fn default() -> Params {
        Params {
            ellipsoid: Ellipsoid::WGS84,
            allowed_deviation_m: 10.0,
            deviation_hysteresis_m: 1.0,
            default_xtd_m: 10.0,
            xte_hysteresis_m: 1.0,
            course_difference_limit_rad: 10f64.to_radians(),
            course_hysteresis_rad: 2f64.to_radians(),
            min_speed_for_course_mps: 0.5,
            time_lag_limit_s: 60.0,
            time_lag_hysteresis_s: 10.0,
            realarm_period_s: 30.0,
            escalation_time_s: 30.0,
            early_course_change_lead_s: 60.0,
            end_of_track_lead_s: 60.0,
            position_stale_s: 5.0,
            heading_age_limit_s: 1.0,
            health_stale_s: 5.0,
            stale_plan_after_end_s: 0.0,
            control_status_stale_s: 5.0,
            startup_grace_s: 10.0,
            summary_period_s: 10.0,
            track_search_window_s: 600.0,
            condition_timeout_s: 15.0,
            republish_period_s: 5.0,
        }
    }
}

/// A parameter out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("parameter {field}: {reason}")]
pub struct ParamsError {
    pub field: &'static str,
    pub reason: String,
}

fn check(field: &'static str, v: f64, ok: bool, range: &str) -> Result<(), ParamsError> {
    if v.is_finite() && ok { Ok(()) } else { Err(ParamsError { field, reason: format!("{v} is not {range}") }) }
}

impl Params {
    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), ParamsError> {
        self.ellipsoid.validate().map_err(|e| ParamsError { field: "ellipsoid", reason: format!("{e:?}") })?;
        let p = self;
        check("allowed_deviation_m", p.allowed_deviation_m, p.allowed_deviation_m > 0.0, "> 0")?;
        check(
            "deviation_hysteresis_m",
            p.deviation_hysteresis_m,
            (0.0..p.allowed_deviation_m).contains(&p.deviation_hysteresis_m),
            "in [0, allowed_deviation_m)",
        )?;
        check("default_xtd_m", p.default_xtd_m, p.default_xtd_m > 0.0, "> 0")?;
        check("xte_hysteresis_m", p.xte_hysteresis_m, p.xte_hysteresis_m >= 0.0, ">= 0")?;
        check(
            "course_difference_limit_rad",
            p.course_difference_limit_rad,
            p.course_difference_limit_rad > 0.0 && p.course_difference_limit_rad <= std::f64::consts::PI,
            "in (0, pi]",
        )?;
        check(
            "course_hysteresis_rad",
            p.course_hysteresis_rad,
            (0.0..p.course_difference_limit_rad).contains(&p.course_hysteresis_rad),
            "in [0, course_difference_limit_rad)",
        )?;
        check("min_speed_for_course_mps", p.min_speed_for_course_mps, p.min_speed_for_course_mps >= 0.0, ">= 0")?;
        check("time_lag_limit_s", p.time_lag_limit_s, p.time_lag_limit_s > 0.0, "> 0")?;
        check(
            "time_lag_hysteresis_s",
            p.time_lag_hysteresis_s,
            (0.0..p.time_lag_limit_s).contains(&p.time_lag_hysteresis_s),
            "in [0, time_lag_limit_s)",
        )?;
        for (field, v, positive) in [
            ("realarm_period_s", p.realarm_period_s, true),
            ("escalation_time_s", p.escalation_time_s, false),
            ("early_course_change_lead_s", p.early_course_change_lead_s, false),
            ("end_of_track_lead_s", p.end_of_track_lead_s, false),
            ("position_stale_s", p.position_stale_s, true),
            ("heading_age_limit_s", p.heading_age_limit_s, true),
            ("health_stale_s", p.health_stale_s, true),
            ("stale_plan_after_end_s", p.stale_plan_after_end_s, false),
            ("startup_grace_s", p.startup_grace_s, false),
            ("control_status_stale_s", p.control_status_stale_s, true),
            ("summary_period_s", p.summary_period_s, true),
            ("track_search_window_s", p.track_search_window_s, true),
            ("condition_timeout_s", p.condition_timeout_s, true),
            ("republish_period_s", p.republish_period_s, true),
        ] {
            if positive {
                check(field, v, v > 0.0, "> 0")?;
            } else {
                check(field, v, v >= 0.0, ">= 0")?;
            }
        }
        Ok(())
    }
}
