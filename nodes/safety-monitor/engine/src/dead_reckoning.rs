//! Dead reckoning of the CG from the log and the gyro, the second position
//! source that IMO MSC.74(69) Annex 2 asks a track control system to check
//! the position against.
//!
//! Velocity over ground (NED) from the latest samples, held between them:
//!
//! ```text
//! u = K_L·(log longitudinal)      v = K_L·(log transverse)   when the log measures it
//!                                   = u·tan α                 else, α = nav/drift's leeway when valid
//!                                   = 0                       else
//! V_ground = R(ψ)·(u, v) + c      c = nav/drift's current (when used and fresh)
//! ```
//!
//! — the same velocity triangle the drift estimator solves (seed 002,
//! methods.md §5), so that its current is the part of the ground velocity
//! this water velocity misses. The position is integrated at every input
//! (piecewise constant velocity) on the ellipsoid.
//!
//! **Limit** that the GNSS may depart from the dead-reckoned position by:
//!
//! ```text
//! L(t) = base + r95(restart fix) + r95(compared fix) + ∫ rate dt,
//! rate = max(f_log·|u|, e_log,min) + |V_water|·e_ψ + e_c
//! ```
//!
//! with e_c the 95 % radius of the current estimate's covariance when it is
//! used, else the `unknown_current_mps` the dead reckoning cannot know of.
//! The errors are taken as biases (a log's calibration, a gyro's settle
//! point, a current's mean are constant over minutes), so the limit grows
//! linearly — at a constant speed L = base + rate·t — not as the √t of
//! white noise, which would under-state them.

use crate::params::DeadReckoningParams;
use nalgebra::Vector3;
use usv_msgs::builtin_interfaces::Time;
use usv_navmath::frames::lever_arm_ned;
use usv_navmath::geodetic::{ned_between, offset_ned};
use usv_navmath::{Ellipsoid, GeoPoint};

const WGS84: Ellipsoid = Ellipsoid::WGS84;

/// `now − then` \[s\] from integer nanoseconds.
pub(crate) fn secs(now: Time, then: Time) -> f64 {
    (now.to_nanos() - then.to_nanos()) as f64 / 1e9
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingSample {
    pub time: Time,
    /// True heading \[rad\], clockwise from north.
    pub heading_rad: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogSample {
    pub time: Time,
    /// As the log gives them (before K_L) \[m/s\], + ahead / + starboard.
    pub longitudinal_mps: f64,
    pub transverse_mps: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentSample {
    pub time: Time,
    /// Towards north and east \[m/s\].
    pub north_mps: f64,
    pub east_mps: f64,
    /// 95 % radius of its covariance \[m/s\].
    pub r95_mps: f64,
    /// Leeway \[rad\], + to starboard, when the estimator had one.
    pub leeway_rad: Option<f64>,
}

/// The dead-reckoning velocity and how fast its error grows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Velocity {
    pub north_mps: f64,
    pub east_mps: f64,
    /// d(limit)/dt \[m/s\].
    pub error_rate_mps: f64,
    /// The current estimate is in it.
    pub current_used: bool,
}

/// The velocity from the samples, with `current` already filtered for age
/// and use (`None`: not used).
pub fn velocity(
    p: &DeadReckoningParams,
    heading: &HeadingSample,
    log: &LogSample,
    current: Option<&CurrentSample>,
) -> Velocity {
    let u = p.log_factor * log.longitudinal_mps;
    let v = match (log.transverse_mps, current.and_then(|c| c.leeway_rad)) {
        (Some(t), _) => p.log_factor * t,
        (None, Some(a)) => u * a.tan(),
        (None, None) => 0.0,
    };
    let water = lever_arm_ned(heading.heading_rad, &Vector3::new(u, v, 0.0));
    let (cn, ce) = current.map_or((0.0, 0.0), |c| (c.north_mps, c.east_mps));
    let e_log = (p.log_error_fraction * u.abs()).max(p.log_error_min_mps);
    let e_heading = u.hypot(v) * p.heading_error_rad;
    let e_current = current.map_or(p.unknown_current_mps, |c| c.r95_mps);
    Velocity {
        north_mps: water.x + cn,
        east_mps: water.y + ce,
        error_rate_mps: e_log + e_heading + e_current,
        current_used: current.is_some(),
    }
}

/// One dead-reckoning run, from the fix it was restarted from.
#[derive(Debug, Clone, PartialEq)]
pub struct DeadReckoning {
    /// When it was restarted.
    pub started: Time,
    /// The time it is integrated to.
    pub time: Time,
    /// The CG's dead-reckoned position at `time`.
    pub position: GeoPoint,
    /// ∫ rate dt since the restart \[m\].
    pub grown_m: f64,
    /// base + the 95 % radius of the fix restarted from \[m\].
    pub base_m: f64,
    /// The current estimate was in the velocity of the last step.
    pub current_used: bool,
}

impl DeadReckoning {
    /// Restarted at `time` with the CG at `cg`.
    pub fn start(time: Time, cg: GeoPoint, base_m: f64) -> DeadReckoning {
        DeadReckoning { started: time, time, position: cg, grown_m: 0.0, base_m, current_used: false }
    }

    /// Integrates to `to` (no-op for an earlier time).
    pub fn advance(&mut self, to: Time, v: &Velocity) {
        let dt = secs(to, self.time);
        if dt <= 0.0 {
            return;
        }
        self.position = offset_ned(&WGS84, &self.position, &Vector3::new(v.north_mps * dt, v.east_mps * dt, 0.0));
        self.position.alt_m = 0.0;
        self.grown_m += v.error_rate_mps * dt;
        self.time = to;
        self.current_used = v.current_used;
    }

    /// The CG and the grown error extrapolated to `t` (before or after
    /// `time`) with `v`.
    pub fn at(&self, t: Time, v: &Velocity) -> (GeoPoint, f64) {
        let dt = secs(t, self.time);
        let p = offset_ned(&WGS84, &self.position, &Vector3::new(v.north_mps * dt, v.east_mps * dt, 0.0));
        (GeoPoint::new(p.lat_rad, p.lon_rad, 0.0), self.grown_m + v.error_rate_mps * dt.max(0.0))
    }

    pub fn age_s(&self, now: Time) -> f64 {
        secs(now, self.started).max(0.0)
    }
}

/// The point a fix refers to, `fix_point_body_m` from the CG at heading
/// `heading_rad`, moved to the CG (and back with [`fix_point_of`]).
pub fn cg_of(fix_point: &GeoPoint, heading_rad: f64, fix_point_body_m: &[f64; 3]) -> GeoPoint {
    let arm = lever_arm_ned(heading_rad, &Vector3::new(fix_point_body_m[0], fix_point_body_m[1], 0.0));
    let p = offset_ned(&WGS84, fix_point, &(-arm));
    GeoPoint::new(p.lat_rad, p.lon_rad, 0.0)
}

pub fn fix_point_of(cg: &GeoPoint, heading_rad: f64, fix_point_body_m: &[f64; 3]) -> GeoPoint {
    let arm = lever_arm_ned(heading_rad, &Vector3::new(fix_point_body_m[0], fix_point_body_m[1], 0.0));
    let p = offset_ned(&WGS84, cg, &arm);
    GeoPoint::new(p.lat_rad, p.lon_rad, 0.0)
}

/// Horizontal distance between two points \[m\].
pub fn horizontal_distance_m(a: &GeoPoint, b: &GeoPoint) -> f64 {
    let a0 = GeoPoint::new(a.lat_rad, a.lon_rad, 0.0);
    let b0 = GeoPoint::new(b.lat_rad, b.lon_rad, 0.0);
    let d = ned_between(&WGS84, &a0, &b0);
    d.x.hypot(d.y)
}
