//! Course to steer for a desired track in wind and current, and the speed over
//! ground (seed 000 eq. 2, 3/5, 7–9/11; methods.md §4), for the controller's
//! feed-forward.
//!
//! The velocity triangle, from vectors (north, east) [m/s]:
//!
//! ```text
//! ground = water + current
//! water  = u·f(H) + u·tan α·s(H) = (u / cos α)·e(H + α)     (u: speed through water along the hull)
//! ```
//!
//! with `f`, `s` the forward and starboard unit vectors at heading H and `e(θ)`
//! the unit vector at course θ. The water track is `H + α` (α positive to
//! starboard, [`crate::leeway`]). Requiring the ground velocity to lie along the
//! desired track PU (no cross-track component) gives eq. 2 and eq. 3:
//!
//! ```text
//! sin β = V_T · sin(HT − PU) / V_ow,   V_ow = u / cos α
//! H     = PU − β − α(H)
//! ```
//!
//! and the along-track speed is the speed over ground (eq. 7–9):
//! `V_g² = V_ow² + V_T² + 2·V_ow·V_T·cos(HT − (H + α))` — the angle is between
//! the current's set and the **water track** (the seed writes the heading IK,
//! which is the same only without leeway), with a plus sign (vector sum).
//!
//! Headings here are true; gyro error ΔGK is applied once where the heading is
//! measured (methods.md §3), so it does not appear.

use std::f64::consts::PI;

use usv_navmath::angle::{angle_diff, wrap_2pi};

use crate::leeway::LeewayModel;

/// The wind as the course-to-steer solver sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SteeringWind {
    /// No wind (or leeway not wanted): α = 0.
    Calm,
    /// Apparent wind held fixed relative to the bow (FROM, clockwise from the
    /// bow [rad], speed [m/s]): α does not depend on the heading.
    ApparentHeld { relative_from_rad: f64, speed_mps: f64 },
    /// True wind over ground (FROM, clockwise from true north [rad], speed
    /// [m/s]): the apparent wind, hence α, depends on the heading and the
    /// ground velocity of the solution, and the solver iterates on it.
    TrueOverGround { from_rad: f64, speed_mps: f64 },
}

/// Solution of [`course_to_steer`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CourseToSteer {
    /// True heading to steer [rad], [0, 2π).
    pub heading_rad: f64,
    /// Current drift angle β [rad] (eq. 2): positive when the current sets the
    /// ship to starboard of her water track (ground track = water track + β).
    pub current_angle_rad: f64,
    /// Leeway angle α [rad] at the solution, positive = set to starboard.
    pub leeway_rad: f64,
    /// Water track H + α [rad], [0, 2π).
    pub water_track_rad: f64,
    /// Speed over ground along the desired track [m/s], > 0.
    pub speed_over_ground_mps: f64,
    /// Fixed-point iterations used (1 without heading-dependent leeway).
    pub iterations: u32,
}

/// Why there is no course to steer.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SteerError {
    #[error("input {0} is not finite or out of range")]
    InvalidInput(&'static str),
    #[error(
        "no solution: the current across the track ({cross_current_mps} m/s) exceeds the speed through water ({water_speed_mps} m/s)"
    )]
    CurrentExceedsSpeed { cross_current_mps: f64, water_speed_mps: f64 },
    #[error(
        "no solution: the speed made good along the track would be {along_track_mps} m/s (head current too strong)"
    )]
    NoHeadway { along_track_mps: f64 },
    #[error(
        "the heading/leeway iteration did not converge in {iterations} iterations (last change {last_change_rad} rad)"
    )]
    NotConverged { iterations: u32, last_change_rad: f64 },
}

/// Fixed-point tolerance on the heading [rad] (≈ 6e-9°).
const TOLERANCE_RAD: f64 = 1e-10;
/// Iterations before giving up.
const MAX_ITERATIONS: u32 = 200;
/// Undamped iterations before switching to a relaxation factor of 0.5.
const UNDAMPED_ITERATIONS: u32 = 30;
/// Minimum along-track speed over ground [m/s] that counts as headway.
const MIN_HEADWAY_MPS: f64 = 1e-3;

/// Current drift angle β [rad] (eq. 2): `sin β = V_T·sin(HT − PU)/V_ow`.
///
/// `water_speed_mps` is the speed along the water track V_ow (> 0). Errors when
/// the cross-track current exceeds it.
pub fn current_drift_angle(
    desired_track_rad: f64,
    water_speed_mps: f64,
    current_set_rad: f64,
    current_drift_mps: f64,
) -> Result<f64, SteerError> {
    let cross = current_drift_mps * (current_set_rad - desired_track_rad).sin();
    let s = cross / water_speed_mps;
    if !s.is_finite() {
        return Err(SteerError::InvalidInput("water_speed_mps"));
    }
    if s.abs() > 1.0 {
        return Err(SteerError::CurrentExceedsSpeed { cross_current_mps: cross, water_speed_mps });
    }
    Ok(s.asin())
}

/// Speed over ground [m/s] (eq. 7–9): `sqrt(V_ow² + V_T² + 2·V_ow·V_T·cos(HT − water track))`,
/// the magnitude of the vector sum of the water velocity (speed `water_speed_mps`
/// along `water_track_rad`) and the current. Not finite only for non-finite input.
pub fn speed_over_ground(
    water_speed_mps: f64,
    water_track_rad: f64,
    current_set_rad: f64,
    current_drift_mps: f64,
) -> f64 {
    let (w, t) = (water_speed_mps, current_drift_mps);
    (w * w + t * t + 2.0 * w * t * (current_set_rad - water_track_rad).cos()).max(0.0).sqrt()
}

/// True wind over ground (FROM, clockwise from north [rad], speed [m/s]) from
/// the apparent wind (FROM, clockwise from the bow) measured at `heading_rad`
/// on a ship moving over ground at (`cog_rad`, `sog_mps`). Use it to hand
/// [`SteeringWind::TrueOverGround`] to [`course_to_steer`] from an anemometer.
pub fn true_wind_from_apparent(
    heading_rad: f64,
    apparent_from_relative_rad: f64,
    apparent_speed_mps: f64,
    cog_rad: f64,
    sog_mps: f64,
) -> (f64, f64) {
    // Air velocity relative to the ship, blowing TOWARDS from + π.
    let to = heading_rad + apparent_from_relative_rad + PI;
    let (n, e) = (
        apparent_speed_mps * to.cos() + sog_mps * cog_rad.cos(),
        apparent_speed_mps * to.sin() + sog_mps * cog_rad.sin(),
    );
    let speed = n.hypot(e);
    (wrap_2pi(e.atan2(n) + PI), speed)
}

/// Apparent wind (FROM relative to the bow [rad], speed [m/s]) on a ship at
/// `heading_rad` moving over ground at (`cog_rad`, `sog_mps`) in the true wind.
fn apparent_from_true(heading_rad: f64, from_rad: f64, speed_mps: f64, cog_rad: f64, sog_mps: f64) -> (f64, f64) {
    let to = from_rad + PI;
    let (n, e) = (speed_mps * to.cos() - sog_mps * cog_rad.cos(), speed_mps * to.sin() - sog_mps * cog_rad.sin());
    let speed = n.hypot(e);
    let from_true = e.atan2(n) + PI;
    (wrap_2pi(from_true - heading_rad), speed)
}

/// Heading to steer so that the ground track is `desired_track_rad` (PU), with
/// speed through water `water_speed_mps` along the hull (u = V_L·K_L, > 0),
/// current setting towards `current_set_rad` (HT) at `current_drift_mps` (V_T ≥ 0),
/// and leeway from `leeway` in `wind`. Solves `H = PU − β(α) − α(H)` by
/// fixed-point iteration (relaxed after 30 steps) to 1e-10 rad, and reports
/// [`SteerError::NotConverged`] if it does not settle.
///
/// Errors, never NaN: non-finite or negative input, a cross current stronger
/// than the ship ([`SteerError::CurrentExceedsSpeed`]), or no progress along
/// the track ([`SteerError::NoHeadway`]).
pub fn course_to_steer(
    desired_track_rad: f64,
    water_speed_mps: f64,
    current_set_rad: f64,
    current_drift_mps: f64,
    leeway: &LeewayModel,
    wind: SteeringWind,
) -> Result<CourseToSteer, SteerError> {
    let pu = desired_track_rad;
    let u = water_speed_mps;
    if !pu.is_finite() {
        return Err(SteerError::InvalidInput("desired_track_rad"));
    }
    if !(u.is_finite() && u > 0.0) {
        return Err(SteerError::InvalidInput("water_speed_mps"));
    }
    if !current_set_rad.is_finite() {
        return Err(SteerError::InvalidInput("current_set_rad"));
    }
    if !(current_drift_mps.is_finite() && current_drift_mps >= 0.0) {
        return Err(SteerError::InvalidInput("current_drift_mps"));
    }
    match wind {
        SteeringWind::Calm => {}
        SteeringWind::ApparentHeld { relative_from_rad: d, speed_mps: s }
        | SteeringWind::TrueOverGround { from_rad: d, speed_mps: s } => {
            if !(d.is_finite() && s.is_finite() && s >= 0.0) {
                return Err(SteerError::InvalidInput("wind"));
            }
        }
    }
    if !(leeway.kw_rad.is_finite()
        && leeway.max_leeway_rad.is_finite()
        && (0.0..=LeewayModel::MAX_LEEWAY_LIMIT_RAD).contains(&leeway.max_leeway_rad))
    {
        return Err(SteerError::InvalidInput("leeway"));
    }

    let along_current = current_drift_mps * (current_set_rad - pu).cos();
    // One solution of the triangle for a given leeway α.
    let solve = |alpha: f64| -> Result<(f64, f64, f64), SteerError> {
        let v_ow = u / alpha.cos();
        let beta = current_drift_angle(pu, v_ow, current_set_rad, current_drift_mps)?;
        let along = v_ow * beta.cos() + along_current;
        if along.is_nan() || along <= MIN_HEADWAY_MPS {
            return Err(SteerError::NoHeadway { along_track_mps: along });
        }
        Ok((pu - beta - alpha, beta, along))
    };
    let leeway_at = |heading: f64, sog: f64| -> f64 {
        let a = match wind {
            SteeringWind::Calm => None,
            SteeringWind::ApparentHeld { relative_from_rad, speed_mps } => {
                leeway.leeway_rad(relative_from_rad, speed_mps, u)
            }
            SteeringWind::TrueOverGround { from_rad, speed_mps } => {
                let (rel, w) = apparent_from_true(heading, from_rad, speed_mps, pu, sog);
                leeway.leeway_rad(rel, w, u)
            }
        };
        a.unwrap_or(0.0)
    };

    let mut alpha = 0.0;
    let mut last_change = f64::INFINITY;
    for iteration in 1..=MAX_ITERATIONS {
        let (heading, _, sog) = solve(alpha)?;
        let alpha_new = leeway_at(heading, sog);
        let (heading_new, beta_new, sog_new) = solve(alpha_new)?;
        last_change = angle_diff(heading_new, heading).abs();
        if last_change <= TOLERANCE_RAD {
            return Ok(CourseToSteer {
                heading_rad: wrap_2pi(heading_new),
                current_angle_rad: beta_new,
                leeway_rad: alpha_new,
                water_track_rad: wrap_2pi(heading_new + alpha_new),
                speed_over_ground_mps: sog_new,
                iterations: iteration,
            });
        }
        alpha = if iteration <= UNDAMPED_ITERATIONS { alpha_new } else { 0.5 * (alpha + alpha_new) };
    }
    Err(SteerError::NotConverged { iterations: MAX_ITERATIONS, last_change_rad: last_change })
}
