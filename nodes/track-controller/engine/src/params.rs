//! Parameters of the track controller: one typed struct, SI units and
//! radians, every field with its range, unknown keys rejected, checked by
//! [`Params::validate`] (all problems at once).

use crate::wave_filter::WaveFilterParams;
use serde::{Deserialize, Serialize};
use usv_navmath::Ellipsoid;

/// What to do with the rudder when the heading is lost (type-approved pilots
/// freeze it; amidships is the choice for a ship that should not keep turning).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OnHeadingLost {
    /// Hold the last rudder order.
    HoldLast,
    /// Bring the rudder amidships (at the rate limit).
    Amidships,
}

/// How the rudder is worked on a turn arc.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ArcControl {
    /// Seed 001: the planned rudder, corrected once per arc observation by
    /// ±`arc_rudder_correction_rad` when the CG (predicted `arc_lead_s`
    /// ahead) is outside the dead band, inside or outside the turn.
    Seed001,
    /// The planned rudder as feed-forward plus the heading loop on the
    /// planned course abeam at the planned rate of turn, with the current's
    /// crab angle and the cross-track term: what closes the loop when the
    /// ship or the sea is not the plan's.
    Feedback,
    /// Plain line-of-sight path following on the arc: the heading loop on
    /// the planned course abeam and the cross-track term only, no planned
    /// rudder and no crab angle — the textbook baseline (Fossen 2011, §10.3)
    /// the others are measured against.
    Los,
}

/// Parameters of [`crate::Engine`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Ellipsoid of the plan's coordinates.
    pub ellipsoid: Ellipsoid,

    // --- heading loop (MSC.64(67) heading control) -------------------------
    /// First-order Nomoto gain K [1/s] and time constant T [s] of the ship at
    /// her service speed, for small rudder angles (> 0). The heading PID is
    /// tuned from them by pole placement (Fossen 2011, §15.2): Kp = ω²T/K,
    /// Kd = (2ζωT − 1)/K, Ki = ω·Kp/10.
    pub nomoto_gain_per_s: f64,
    pub nomoto_time_constant_s: f64,
    /// Natural frequency ω [rad/s] (> 0) and damping ζ (> 0) of the heading loop.
    pub heading_natural_frequency_radps: f64,
    pub heading_damping_ratio: f64,
    /// Largest rudder the heading and track modes order [rad], (0, hard_over].
    pub rudder_limit_rad: f64,
    /// Hard-over angle [rad], the limit of manual orders, (0, π/4].
    pub hard_over_rad: f64,
    /// Largest rate at which the rudder order changes [rad/s], > 0 (a
    /// SOLAS steering gear does 35° to 30° the other side in 28 s ≈ 2.3°/s).
    pub rudder_rate_limit_radps: f64,
    /// Largest rate of change of the heading order in heading hold [rad/s], > 0
    /// (29°/min for one type-approved pilot).
    pub heading_order_rate_limit_radps: f64,
    /// Wave filtering of the heading the heading loop steers on
    /// ([`crate::wave_filter`]): `wave_filter.enabled`, its frequency range, ...
    pub wave_filter: WaveFilterParams,

    // --- track guidance on legs (seed 001, methods.md §3) -------------------
    /// Observation interval Δt_obs [s], > 0: the drift angle γ is measured
    /// over it (course made good from the CG at its start to the CG at its
    /// end, minus the mean heading), and the CG is brought back to the line
    /// over the distance run in one interval.
    pub observation_interval_s: f64,
    /// Shortest look-ahead of the cross-track correction [m], > 0: the
    /// heading loop cannot turn the ship back within less.
    pub min_lookahead_m: f64,
    /// Largest angle at which the ship is steered towards the track [rad],
    /// (0, π/2): the approach angle of MSC.74(69).
    pub max_intercept_angle_rad: f64,
    /// Largest total correction of the heading order from the track course [rad], (0, π/2].
    pub max_correction_rad: f64,
    /// Integral action on the cross-track error [rad/(m·s)], ≥ 0; its limit
    /// [rad] and the |XTE| [m] below which it integrates (not during an approach).
    pub xte_integral_gain_per_m_s: f64,
    pub max_integral_rad: f64,
    pub integral_zone_m: f64,
    /// Use the current/leeway estimate of nav/drift as feed-forward.
    pub use_drift_feed_forward: bool,
    /// Correct the heading by seed 001's drift angle γ observed over each
    /// Δt_obs. Off (with the feed-forward and the integral off, and
    /// `arc_control: los`) the controller is a plain LOS baseline.
    pub use_drift_correction: bool,

    // --- turn arcs (seed 001) -----------------------------------------------
    /// How the rudder is worked on an arc.
    pub arc_control: ArcControl,
    /// Correction of the planned rudder per observation on an arc [rad], ≥ 0
    /// (the seed: 5°), the interval of those observations [s] and the dead
    /// band of the CG's offset from the arc [m] within which the planned
    /// rudder is kept.
    pub arc_rudder_correction_rad: f64,
    pub arc_observation_interval_s: f64,
    pub arc_deadband_m: f64,
    /// The side of the arc is judged on where the CG will be this far ahead
    /// [s], ≥ 0, at the rate it has been moving across the arc: a ship that
    /// lags the planned turn has a large rate of turn by the time it is seen
    /// to be outside, and more rudder then only makes it overshoot. About
    /// the ship's T1 + T2 (the example container ship: 37 s).
    pub arc_lead_s: f64,

    // --- approach (MSC.74(69) Annex 2) --------------------------------------
    /// Track control is engaged only when |XTE| ≤ this [m], > 0 ...
    pub approach_max_xte_m: f64,
    /// ... the heading is within this of the track course [rad], (0, π] ...
    pub approach_max_heading_difference_rad: f64,
    /// ... and the next wheel-over point is at least this far ahead [m], ≥ 0.
    pub approach_min_distance_to_wheel_over_m: f64,

    // --- inputs and their loss -----------------------------------------------
    /// A CG fix older than this is not used [s], > 0; the position is then lost.
    pub position_timeout_s: f64,
    /// Heading older than this is not used [s], > 0.
    pub heading_timeout_s: f64,
    /// Log older than this is not used [s], > 0.
    pub log_timeout_s: f64,
    /// A nav/drift estimate older than this is not used [s], > 0.
    pub drift_timeout_s: f64,
    /// Dead reckoning on heading, log and the last current after the position
    /// is lost [s], ≥ 0; then heading hold.
    pub dead_reckoning_limit_s: f64,
    /// Rudder when the heading is lost.
    pub on_heading_lost: OnHeadingLost,
    /// Stamps further in the future than this are refused [s], > 0.
    pub max_future_s: f64,
    /// Below this speed over ground [m/s] (> 0) the plan's speed is used for the look-ahead.
    pub min_speed_mps: f64,

    /// Period of control/status between changes [s], > 0.
    pub status_period_s: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            ellipsoid: Ellipsoid::WGS84,
            // S175-size container ship at 8 m/s (the planner's example ship
            // family): K' ≈ 1.9, T' ≈ 2.3 scaled by L/U.
            nomoto_gain_per_s: 0.087,
            nomoto_time_constant_s: 50.0,
            heading_natural_frequency_radps: 0.05,
            heading_damping_ratio: 0.9,
            rudder_limit_rad: 20f64.to_radians(),
            hard_over_rad: 35f64.to_radians(),
            rudder_rate_limit_radps: 2.3f64.to_radians(),
            heading_order_rate_limit_radps: (29f64 / 60.0).to_radians(),
            wave_filter: WaveFilterParams::default(),
            observation_interval_s: 30.0,
            min_lookahead_m: 300.0,
            max_intercept_angle_rad: 30f64.to_radians(),
            max_correction_rad: 45f64.to_radians(),
            xte_integral_gain_per_m_s: 2e-6,
            max_integral_rad: 5f64.to_radians(),
            integral_zone_m: 30.0,
            use_drift_feed_forward: true,
            use_drift_correction: true,
            arc_control: ArcControl::Feedback,
            arc_rudder_correction_rad: 5f64.to_radians(),
            arc_observation_interval_s: 10.0,
            arc_deadband_m: 5.0,
            arc_lead_s: 40.0,
            approach_max_xte_m: 200.0,
            approach_max_heading_difference_rad: 45f64.to_radians(),
            approach_min_distance_to_wheel_over_m: 300.0,
            position_timeout_s: 3.0,
            heading_timeout_s: 2.0,
            log_timeout_s: 5.0,
            drift_timeout_s: 10.0,
            dead_reckoning_limit_s: 120.0,
            on_heading_lost: OnHeadingLost::HoldLast,
            max_future_s: 1.0,
            min_speed_mps: 0.5,
            status_period_s: 1.0,
        }
    }
}

/// Every problem of a parameter set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid track controller parameters: {}", .0.join("; "))]
pub struct ParamsError(pub Vec<String>);

/// PID gains on heading derived from the Nomoto model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingGains {
    /// Rudder per heading error [rad/rad].
    pub kp: f64,
    /// Rudder per integrated heading error [rad/(rad·s)].
    pub ki: f64,
    /// Rudder per rate-of-turn error [rad/(rad/s)] = [s].
    pub kd: f64,
}

impl Params {
    pub fn validate(&self) -> Result<(), ParamsError> {
        let mut errors = Vec::new();
        let mut check = |name: &str, v: f64, ok: bool, what: &str| {
            if !(v.is_finite() && ok) {
                errors.push(format!("{name} = {v} must be {what}"));
            }
        };
        use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        check("nomoto_gain_per_s", self.nomoto_gain_per_s, self.nomoto_gain_per_s > 0.0, "> 0");
        check("nomoto_time_constant_s", self.nomoto_time_constant_s, self.nomoto_time_constant_s > 0.0, "> 0");
        let w = self.heading_natural_frequency_radps;
        check("heading_natural_frequency_radps", w, w > 0.0 && w < 1.0, "in (0, 1)");
        check("heading_damping_ratio", self.heading_damping_ratio, self.heading_damping_ratio > 0.0, "> 0");
        check(
            "hard_over_rad",
            self.hard_over_rad,
            self.hard_over_rad > 0.0 && self.hard_over_rad <= FRAC_PI_4,
            "in (0, π/4]",
        );
        let rl = self.rudder_limit_rad;
        check("rudder_limit_rad", rl, rl > 0.0 && rl <= self.hard_over_rad, "in (0, hard_over_rad]");
        check("rudder_rate_limit_radps", self.rudder_rate_limit_radps, self.rudder_rate_limit_radps > 0.0, "> 0");
        let hr = self.heading_order_rate_limit_radps;
        check("heading_order_rate_limit_radps", hr, hr > 0.0, "> 0");
        check("observation_interval_s", self.observation_interval_s, self.observation_interval_s > 0.0, "> 0");
        check("min_lookahead_m", self.min_lookahead_m, self.min_lookahead_m > 0.0, "> 0");
        let ia = self.max_intercept_angle_rad;
        check("max_intercept_angle_rad", ia, ia > 0.0 && ia < FRAC_PI_2, "in (0, π/2)");
        let mc = self.max_correction_rad;
        check("max_correction_rad", mc, mc > 0.0 && mc <= FRAC_PI_2, "in (0, π/2]");
        let ki = self.xte_integral_gain_per_m_s;
        check("xte_integral_gain_per_m_s", ki, ki >= 0.0, ">= 0");
        check(
            "max_integral_rad",
            self.max_integral_rad,
            (0.0..=mc).contains(&self.max_integral_rad),
            "in [0, max_correction_rad]",
        );
        check("integral_zone_m", self.integral_zone_m, self.integral_zone_m >= 0.0, ">= 0");
        let ac = self.arc_rudder_correction_rad;
        check("arc_rudder_correction_rad", ac, (0.0..=self.rudder_limit_rad).contains(&ac), "in [0, rudder_limit_rad]");
        let ai = self.arc_observation_interval_s;
        check("arc_observation_interval_s", ai, ai > 0.0, "> 0");
        check("arc_deadband_m", self.arc_deadband_m, self.arc_deadband_m >= 0.0, ">= 0");
        check("arc_lead_s", self.arc_lead_s, self.arc_lead_s >= 0.0, ">= 0");
        check("approach_max_xte_m", self.approach_max_xte_m, self.approach_max_xte_m > 0.0, "> 0");
        let ah = self.approach_max_heading_difference_rad;
        check("approach_max_heading_difference_rad", ah, ah > 0.0 && ah <= PI, "in (0, π]");
        let aw = self.approach_min_distance_to_wheel_over_m;
        check("approach_min_distance_to_wheel_over_m", aw, aw >= 0.0, ">= 0");
        for (name, v) in [
            ("position_timeout_s", self.position_timeout_s),
            ("heading_timeout_s", self.heading_timeout_s),
            ("log_timeout_s", self.log_timeout_s),
            ("drift_timeout_s", self.drift_timeout_s),
            ("max_future_s", self.max_future_s),
            ("min_speed_mps", self.min_speed_mps),
            ("status_period_s", self.status_period_s),
        ] {
            check(name, v, v > 0.0, "> 0");
        }
        let dr = self.dead_reckoning_limit_s;
        check("dead_reckoning_limit_s", dr, dr >= 0.0, ">= 0");
        errors.extend(self.wave_filter.problems(w));
        if let Err(e) = self.ellipsoid.validate() {
            errors.push(format!("ellipsoid: {e}"));
        }
        if errors.is_empty() { Ok(()) } else { Err(ParamsError(errors)) }
    }

    /// The heading PID gains by pole placement on the first-order Nomoto
    /// model; Kd is floored at 0 for ships so quick that ω alone damps them.
    pub fn heading_gains(&self) -> HeadingGains {
        let (k, t) = (self.nomoto_gain_per_s, self.nomoto_time_constant_s);
        let (w, z) = (self.heading_natural_frequency_radps, self.heading_damping_ratio);
        let kp = w * w * t / k;
        HeadingGains { kp, ki: w * kp / 10.0, kd: ((2.0 * z * w * t - 1.0) / k).max(0.0) }
    }
}
