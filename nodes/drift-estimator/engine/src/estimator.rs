//! The current/drift estimator: a 2-state Kalman filter on the velocity
//! triangle (seed 002, methods.md §5).
//!
//! State: the current velocity `c = (north, east)` [m/s], a random walk with
//! process noise `q` [m/s per √s] per axis (`P += q²·Δt·I`).
//!
//! Measurement, at every accepted CG velocity with a fresh log sample:
//!
//! ```text
//! z = v_ground − v_water,   v_water = K_L·u·f(H) + v·s(H)
//! v = K_L·(VBW transverse)           when the log measures it
//!   = K_L·u·tan α                    else, α = Matusevich leeway (positive to starboard)
//! ```
//!
//! with `f`, `s` the forward and starboard unit vectors at heading H. H = I
//! (the measurement is the state). Measurement noise: GNSS velocity (isotropic),
//! log longitudinal along `f`, transverse (VBW noise, or the leeway's
//! uncertainty) along `s`, and heading noise across the water velocity.
//!
//! Innovations whose squared Mahalanobis distance exceeds `gate_chi2` are
//! rejected and counted (a GNSS velocity jump); after
//! `max_consecutive_rejections` in a row the filter restarts from the
//! measurement. Without a fresh log the current is not observable: the
//! estimate is held, its covariance grows, and `observable = false`.

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::usv::{CgState, WaterSpeed, Wind};
use usv_navmath::angle::{angle_diff, wrap_2pi};

use crate::leeway::LeewayModel;
use crate::params::{DriftEstimatorParams, InvalidParams};

/// Speeds above this [m/s] (≈ 78 kn) are not a ship's: the sample is rejected.
const MAX_PLAUSIBLE_SPEED_MPS: f64 = 40.0;
/// Wind speeds above this [m/s] are rejected.
const MAX_PLAUSIBLE_WIND_MPS: f64 = 100.0;
/// Below this drift [m/s] the set is undefined: reported as 0 with `set_sigma_rad = π`.
const MIN_DRIFT_FOR_SET_MPS: f64 = 1e-6;

/// One input of [`DriftEstimator::step`].
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// `nav/cg`: velocity over ground of the CG and the heading.
    Cg(CgState),
    /// `sensors/water_speed`: the log.
    WaterSpeed(WaterSpeed),
    /// `sensors/wind`: only `REFERENCE_APPARENT` is used (Matusevich's W, q).
    Wind(Wind),
    /// Periodic tick: report the estimate predicted to `now`.
    Tick,
}

/// Diagnostic counters since start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Counters {
    pub cg_received: u64,
    /// Non-finite heading, or velocity fields not finite / implausible.
    pub cg_invalid: u64,
    /// `velocity_valid = false`.
    pub cg_without_velocity: u64,
    /// Older than `max_cg_age_s` or stamped in the future.
    pub cg_stale: u64,
    /// Stamped before the previous measurement (used without prediction).
    pub cg_out_of_order: u64,
    pub log_received: u64,
    pub log_invalid: u64,
    pub wind_received: u64,
    pub wind_invalid: u64,
    /// Wind not `REFERENCE_APPARENT` (ignored: the model needs apparent wind).
    pub wind_unsupported_reference: u64,
    /// Accepted Kalman updates.
    pub updates: u64,
    /// CG velocities without a fresh log: no update, current not observable.
    pub unobservable_fixes: u64,
    /// Measurements rejected by the innovation gate (GNSS jumps).
    pub gnss_jumps_gated: u64,
    /// Restarts after `max_consecutive_rejections` gated measurements in a row.
    pub reinitialisations: u64,
}

/// The estimate reported on a [`Input::Cg`] or [`Input::Tick`]. All fields are
/// finite; a quantity that cannot be computed is 0 with its `*_valid` false.
#[derive(Debug, Clone, PartialEq)]
pub struct DriftEstimate {
    /// `now` of the step.
    pub stamp: Time,
    /// True once a measurement has been accepted (before, the current is 0 with
    /// the initial covariance).
    pub initialised: bool,
    /// The current is being observed now: fresh log, fresh CG velocity and an
    /// initialised filter. False = the estimate is held and its covariance grows.
    pub observable: bool,
    /// Current components [m/s], north and east (the direction it flows TOWARDS).
    pub current_north_mps: f64,
    pub current_east_mps: f64,
    /// Set [rad]: direction the current flows TOWARDS, clockwise from true north, [0, 2π).
    pub set_rad: f64,
    /// Drift [m/s], ≥ 0.
    pub drift_mps: f64,
    /// Covariance of (north, east) [m²/s²], row-major 2×2, predicted to `now`.
    pub covariance_ne: [f64; 4],
    /// 1σ of the drift [m/s] (radial) and of the set [rad] (π when undefined).
    pub drift_sigma_mps: f64,
    pub set_sigma_rad: f64,
    /// Leeway angle α [rad] from the latest fresh log and wind, positive when
    /// the ship is set to STARBOARD (wind from port). Valid when modelled.
    pub leeway_rad: f64,
    pub leeway_valid: bool,
    /// Drift angle γ = COG − heading [rad], (−π, π], positive when set to
    /// starboard, from the latest fresh CG state moving at least
    /// `min_speed_for_drift_angle_mps`.
    pub drift_angle_rad: f64,
    pub drift_angle_valid: bool,
    /// Course and speed made good [rad, m/s]: the filtered ground velocity,
    /// latest water velocity + estimated current. Valid when observable.
    pub course_made_good_rad: f64,
    pub speed_made_good_mps: f64,
    pub made_good_valid: bool,
    /// Normalized innovation squared of the latest measurement (accepted or
    /// gated) [-]; 0 before the first.
    pub last_nis: f64,
    pub counters: Counters,
}

#[derive(Debug, Clone, Copy)]
struct LogSample {
    t: Time,
    longitudinal_mps: f64,
    transverse_mps: Option<f64>,
}

#[derive(Debug, Clone, Copy)]
struct WindSample {
    t: Time,
    from_relative_rad: f64,
    speed_mps: f64,
}

#[derive(Debug, Clone, Copy)]
struct CgSample {
    t: Time,
    heading_rad: f64,
    velocity: Option<(f64, f64)>, // (cog, sog)
}

/// The drift estimator engine. See the module doc.
#[derive(Debug, Clone)]
pub struct DriftEstimator {
    params: DriftEstimatorParams,
    leeway: LeewayModel,
    x: Vector2<f64>,
    p: Matrix2<f64>,
    t_filter: Option<Time>,
    initialised: bool,
    consecutive_rejections: u32,
    last_nis: f64,
    log: Option<LogSample>,
    wind: Option<WindSample>,
    cg: Option<CgSample>,
    counters: Counters,
}

fn stamp_or(stamp: Time, now: Time) -> Time {
    if stamp.is_zero() { now } else { stamp }
}

fn all_finite(m: &Matrix2<f64>) -> bool {
    m.iter().all(|v| v.is_finite())
}

impl DriftEstimator {
    /// Validates the parameters and starts with no current and the initial covariance.
    pub fn new(params: DriftEstimatorParams) -> Result<DriftEstimator, InvalidParams> {
        let leeway = params.validate()?;
        let s0 = params.initial_current_sigma_mps;
        Ok(DriftEstimator {
            leeway,
            x: Vector2::zeros(),
            p: Matrix2::identity() * (s0 * s0),
            t_filter: None,
            initialised: false,
            consecutive_rejections: 0,
            last_nis: 0.0,
            log: None,
            wind: None,
            cg: None,
            counters: Counters::default(),
            params,
        })
    }

    pub fn params(&self) -> &DriftEstimatorParams {
        &self.params
    }

    /// The leeway model the parameters describe.
    pub fn leeway_model(&self) -> &LeewayModel {
        &self.leeway
    }

    pub fn counters(&self) -> &Counters {
        &self.counters
    }

    /// One input at time `now` (the node's clock). Returns the estimate on
    /// [`Input::Cg`] and [`Input::Tick`], `None` on log and wind samples (they
    /// are stored for the next CG velocity).
    pub fn step(&mut self, input: Input, now: Time) -> Option<DriftEstimate> {
        match input {
            Input::Cg(cg) => {
                self.on_cg(&cg, now);
                Some(self.estimate(now))
            }
            Input::WaterSpeed(ws) => {
                self.on_log(&ws, now);
                None
            }
            Input::Wind(w) => {
                self.on_wind(&w, now);
                None
            }
            Input::Tick => Some(self.estimate(now)),
        }
    }

    /// Age of a sample at `now` is acceptable: not older than `max_age`, not
    /// further in the future than `max_future_s`.
    fn fresh(&self, t: Time, now: Time, max_age: f64) -> bool {
        let age = now.seconds_since(t);
        age <= max_age && age >= -self.params.max_future_s
    }

    fn on_log(&mut self, ws: &WaterSpeed, now: Time) {
        self.counters.log_received += 1;
        let u = ws.longitudinal_mps;
        let transverse = ws.transverse_valid.then_some(ws.transverse_mps);
        let ok = u.is_finite()
            && u.abs() <= MAX_PLAUSIBLE_SPEED_MPS
            && transverse.is_none_or(|v| v.is_finite() && v.abs() <= MAX_PLAUSIBLE_SPEED_MPS);
        if !ok {
            self.counters.log_invalid += 1;
            return;
        }
        self.log =
            Some(LogSample { t: stamp_or(ws.header.stamp, now), longitudinal_mps: u, transverse_mps: transverse });
    }

    fn on_wind(&mut self, w: &Wind, now: Time) {
        self.counters.wind_received += 1;
        if w.reference != Wind::REFERENCE_APPARENT {
            self.counters.wind_unsupported_reference += 1;
            return;
        }
        if !(w.direction_rad.is_finite()
            && w.speed_mps.is_finite()
            && (0.0..=MAX_PLAUSIBLE_WIND_MPS).contains(&w.speed_mps))
        {
            self.counters.wind_invalid += 1;
            return;
        }
        self.wind = Some(WindSample {
            t: stamp_or(w.header.stamp, now),
            from_relative_rad: w.direction_rad,
            speed_mps: w.speed_mps,
        });
    }

    /// The log sample usable at time `t` (measurement time) and `now`.
    fn log_at(&self, t: Time, now: Time) -> Option<LogSample> {
        let max = self.params.max_log_age_s;
        self.log.filter(|l| self.fresh(l.t, now, max) && t.seconds_since(l.t).abs() <= max)
    }

    fn wind_at(&self, t: Time, now: Time) -> Option<WindSample> {
        let max = self.params.max_wind_age_s;
        self.wind.filter(|w| self.fresh(w.t, now, max) && t.seconds_since(w.t).abs() <= max)
    }

    /// Leeway α [rad] for a log and wind sample, `None` when not modelled.
    fn leeway_for(&self, log: &LogSample, wind: Option<WindSample>) -> Option<f64> {
        let w = wind?;
        if self.leeway.kw_rad <= 0.0 {
            return None;
        }
        self.leeway.leeway_rad(w.from_relative_rad, w.speed_mps, self.params.log_factor * log.longitudinal_mps)
    }

    /// Water velocity (north, east) [m/s] at `heading` and its covariance.
    fn water_velocity(&self, heading: f64, log: &LogSample, leeway: Option<f64>) -> (Vector2<f64>, Matrix2<f64>) {
        let p = &self.params;
        let kl = p.log_factor;
        let u = kl * log.longitudinal_mps;
        let (v, sigma_v) = match (log.transverse_mps, leeway) {
            (Some(t), _) => (kl * t, kl * p.log_transverse_sigma_mps),
            (None, Some(a)) => {
                let v = u * a.tan();
                (v, (v * p.leeway_relative_sigma).abs())
            }
            (None, None) => (0.0, (u * p.unmodelled_leeway_sigma_rad).abs()),
        };
        let (sh, ch) = heading.sin_cos();
        let f = Vector2::new(ch, sh);
        let s = Vector2::new(-sh, ch);
        let w = f * u + s * v;
        let w_perp = Vector2::new(-w.y, w.x);
        let sigma_u = kl * p.log_sigma_mps;
        let r = f * f.transpose() * (sigma_u * sigma_u)
            + s * s.transpose() * (sigma_v * sigma_v)
            + w_perp * w_perp.transpose() * (p.heading_sigma_rad * p.heading_sigma_rad);
        (w, r)
    }

    fn on_cg(&mut self, cg: &CgState, now: Time) {
        self.counters.cg_received += 1;
        let heading = cg.heading_rad;
        if !heading.is_finite() {
            self.counters.cg_invalid += 1;
            return;
        }
        let t = stamp_or(cg.header.stamp, now);
        let velocity = if cg.velocity_valid {
            let (cog, sog) = (cg.course_over_ground_rad, cg.speed_over_ground_mps);
            if !(cog.is_finite() && sog.is_finite() && (0.0..=MAX_PLAUSIBLE_SPEED_MPS).contains(&sog)) {
                self.counters.cg_invalid += 1;
                return;
            }
            Some((cog, sog))
        } else {
            None
        };
        if !self.fresh(t, now, self.params.max_cg_age_s) {
            self.counters.cg_stale += 1;
            return;
        }
        self.cg = Some(CgSample { t, heading_rad: heading, velocity });
        let Some((cog, sog)) = velocity else {
            self.counters.cg_without_velocity += 1;
            return;
        };
        let Some(log) = self.log_at(t, now) else {
            self.counters.unobservable_fixes += 1;
            return;
        };
        let leeway = self.leeway_for(&log, self.wind_at(t, now));
        let (w, r_water) = self.water_velocity(heading, &log, leeway);
        let (sc, cc) = cog.sin_cos();
        let ground = Vector2::new(sog * cc, sog * sc);
        let z = ground - w;
        let sg = self.params.gnss_velocity_sigma_mps;
        let r = r_water + Matrix2::identity() * (sg * sg);
        self.update(z, r, t);
    }

    /// Predicts the filter to `t` (never backwards) and applies the measurement.
    fn update(&mut self, z: Vector2<f64>, r: Matrix2<f64>, t: Time) {
        if !(z.iter().all(|v| v.is_finite()) && all_finite(&r)) {
            self.counters.cg_invalid += 1;
            return;
        }
        match self.t_filter {
            Some(tf) if t < tf => self.counters.cg_out_of_order += 1,
            Some(tf) => self.p = self.predicted_covariance(t.seconds_since(tf)),
            None => {}
        }
        let p_prior = self.p;
        let y = z - self.x;
        let s = p_prior + r;
        let Some(s_inv) = s.try_inverse() else {
            self.counters.cg_invalid += 1;
            return;
        };
        let nis = (y.transpose() * s_inv * y)[(0, 0)];
        if !nis.is_finite() {
            self.counters.cg_invalid += 1;
            return;
        }
        self.last_nis = nis;
        if self.t_filter.is_none_or(|tf| t > tf) {
            self.t_filter = Some(t);
        }
        if nis > self.params.gate_chi2 {
            self.counters.gnss_jumps_gated += 1;
            self.consecutive_rejections += 1;
            if self.consecutive_rejections >= self.params.max_consecutive_rejections {
                // The current (or the filter) really changed: restart from the measurement.
                self.counters.reinitialisations += 1;
                self.consecutive_rejections = 0;
                self.x = z;
                self.p = r;
                self.initialised = true;
            }
            return;
        }
        self.consecutive_rejections = 0;
        let k = p_prior * s_inv;
        let i_k = Matrix2::identity() - k;
        let x = self.x + k * y;
        // Joseph form, symmetrised: stays positive definite.
        let p = i_k * p_prior * i_k.transpose() + k * r * k.transpose();
        let p = (p + p.transpose()) * 0.5;
        if x.iter().all(|v| v.is_finite()) && all_finite(&p) {
            self.x = x;
            self.p = p;
            self.initialised = true;
            self.counters.updates += 1;
        } else {
            self.counters.cg_invalid += 1;
        }
    }

    /// Covariance after `dt` seconds of random walk, capped at `max_current_sigma_mps`.
    fn predicted_covariance(&self, dt: f64) -> Matrix2<f64> {
        let q = self.params.current_process_noise_mps_per_sqrt_s;
        let max_var = self.params.max_current_sigma_mps.powi(2);
        let room = (max_var - self.p[(0, 0)].max(self.p[(1, 1)])).max(0.0);
        let growth = (q * q * dt.max(0.0)).min(room);
        self.p + Matrix2::identity() * growth
    }

    /// The estimate at `now`, without changing the filter.
    pub fn estimate(&self, now: Time) -> DriftEstimate {
        let p = &self.params;
        let cov = match self.t_filter {
            Some(tf) => self.predicted_covariance(now.seconds_since(tf)),
            None => self.p,
        };
        let (cn, ce) = (self.x.x, self.x.y);
        let drift = cn.hypot(ce);
        let (set, drift_sigma, set_sigma) = if drift > MIN_DRIFT_FOR_SET_MPS {
            let radial = Vector2::new(cn, ce) / drift;
            let tangential = Vector2::new(-radial.y, radial.x);
            let var_r = (radial.transpose() * cov * radial)[(0, 0)].max(0.0);
            let var_t = (tangential.transpose() * cov * tangential)[(0, 0)].max(0.0);
            (wrap_2pi(ce.atan2(cn)), var_r.sqrt(), (var_t.sqrt() / drift).min(std::f64::consts::PI))
        } else {
            (0.0, cov[(0, 0)].max(cov[(1, 1)]).max(0.0).sqrt(), std::f64::consts::PI)
        };

        let cg = self.cg.filter(|c| self.fresh(c.t, now, p.max_cg_age_s));
        let log = self.log.filter(|l| self.fresh(l.t, now, p.max_log_age_s));
        let wind = self.wind.filter(|w| self.fresh(w.t, now, p.max_wind_age_s));
        let cg_velocity = cg.and_then(|c| c.velocity.map(|v| (c, v)));
        let observable = self.initialised && log.is_some() && cg_velocity.is_some();

        let leeway = log.and_then(|l| self.leeway_for(&l, wind));
        let (drift_angle, drift_angle_valid) = match cg_velocity {
            Some((c, (cog, sog))) if sog >= p.min_speed_for_drift_angle_mps => (angle_diff(cog, c.heading_rad), true),
            _ => (0.0, false),
        };
        let (cmg, smg, made_good_valid) = match (observable, cg, log) {
            (true, Some(c), Some(l)) => {
                let (w, _) = self.water_velocity(c.heading_rad, &l, leeway);
                let g = w + self.x;
                (wrap_2pi(g.y.atan2(g.x)), g.x.hypot(g.y), true)
            }
            _ => (0.0, 0.0, false),
        };
        let finite_or_zero = |v: f64| if v.is_finite() { v } else { 0.0 };
        DriftEstimate {
            stamp: now,
            initialised: self.initialised,
            observable,
            current_north_mps: finite_or_zero(cn),
            current_east_mps: finite_or_zero(ce),
            set_rad: finite_or_zero(set),
            drift_mps: finite_or_zero(drift),
            covariance_ne: [cov[(0, 0)], cov[(0, 1)], cov[(1, 0)], cov[(1, 1)]].map(finite_or_zero),
            drift_sigma_mps: finite_or_zero(drift_sigma),
            set_sigma_rad: finite_or_zero(set_sigma),
            leeway_rad: leeway.map_or(0.0, finite_or_zero),
            leeway_valid: leeway.is_some_and(f64::is_finite),
            drift_angle_rad: finite_or_zero(drift_angle),
            drift_angle_valid,
            course_made_good_rad: finite_or_zero(cmg),
            speed_made_good_mps: finite_or_zero(smg),
            made_good_valid,
            last_nis: finite_or_zero(self.last_nis),
            counters: self.counters,
        }
    }
}
