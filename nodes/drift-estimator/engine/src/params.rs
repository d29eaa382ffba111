//! Parameters of the drift estimator: one typed struct, every field with its
//! unit and range, unknown keys rejected, checked by [`DriftEstimatorParams::validate`].

use serde::{Deserialize, Serialize};

use crate::leeway::{LeewayError, LeewayModel, ShipParticulars};

/// Parameters of [`crate::DriftEstimator`]. Units are SI and radians; the only
/// degree value is the seed's Kw (`leeway_coefficient_deg`), kept in the
/// seed's unit so it can be copied from a ship's documents.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DriftEstimatorParams {
    /// Log factor K_L [-], [0.5, 1.5]: speed through water = K_L × log reading
    /// (applied to the longitudinal and, for VBW, the transverse reading).
    pub log_factor: f64,
    /// Ship particulars for Matusevich's Kw. Exactly one of `ship` and
    /// `leeway_coefficient_deg` may be given; neither = no leeway model.
    pub ship: Option<ShipParticulars>,
    /// Matusevich's Kw [deg] (α° = Kw·(W/V)²·sin q) from trials, > 0, < 57.
    pub leeway_coefficient_deg: Option<f64>,
    /// Clamp of the modelled leeway |α| [rad], [0, 0.5]. Default 0.26 (15°).
    pub max_leeway_rad: f64,
    /// Minimum speed through water for the leeway model [m/s], > 0. Below it
    /// (and astern) α is not modelled and `unmodelled_leeway_sigma_rad` applies.
    pub min_log_speed_for_leeway_mps: f64,
    /// Process noise of the current (random walk) [m/s per √s], > 0, per axis.
    /// Default 0.002: 1σ change of 0.12 m/s (0.23 kn) in an hour.
    pub current_process_noise_mps_per_sqrt_s: f64,
    /// Initial 1σ of each current component [m/s], > 0.
    pub initial_current_sigma_mps: f64,
    /// The covariance stops growing at this 1σ per component [m/s], ≥ initial.
    pub max_current_sigma_mps: f64,
    /// GNSS velocity noise, 1σ per horizontal axis [m/s], > 0.
    pub gnss_velocity_sigma_mps: f64,
    /// Log longitudinal noise 1σ [m/s], > 0 (before K_L).
    pub log_sigma_mps: f64,
    /// Log transverse (VBW) noise 1σ [m/s], > 0 (before K_L).
    pub log_transverse_sigma_mps: f64,
    /// Heading noise 1σ [rad], ≥ 0: rotates the water velocity.
    pub heading_sigma_rad: f64,
    /// Relative 1σ of the modelled leeway [-], ≥ 0 (0.3 = ±30 % of α).
    pub leeway_relative_sigma: f64,
    /// 1σ of the leeway angle when it is not modelled (no fresh wind, low
    /// speed, no model) and the log has no transverse axis [rad], ≥ 0.
    pub unmodelled_leeway_sigma_rad: f64,
    /// Innovation gate: squared Mahalanobis distance (χ², 2 degrees of
    /// freedom) above which a measurement is rejected as a GNSS jump, > 0.
    /// Default 13.8 (99.9 %).
    pub gate_chi2: f64,
    /// After this many consecutive gated measurements the filter restarts
    /// from the measurement (the current really changed, or the filter was
    /// wrong), ≥ 1.
    pub max_consecutive_rejections: u32,
    /// Maximum age of the CG velocity (nav/cg) at use [s], > 0.
    pub max_cg_age_s: f64,
    /// Maximum age of the log sample at use [s], > 0; older = current not observable.
    pub max_log_age_s: f64,
    /// Maximum age of the wind sample at use [s], > 0; older = leeway not modelled.
    pub max_wind_age_s: f64,
    /// A sample stamped more than this in the future of `now` is rejected [s], ≥ 0.
    pub max_future_s: f64,
    /// Drift angle γ is reported only at or above this speed over ground [m/s], ≥ 0.
    pub min_speed_for_drift_angle_mps: f64,
}

impl Default for DriftEstimatorParams {
    fn default() -> Self {
        DriftEstimatorParams {
            log_factor: 1.0,
            ship: None,
            leeway_coefficient_deg: None,
            max_leeway_rad: 15f64.to_radians(),
            min_log_speed_for_leeway_mps: 1.0,
            current_process_noise_mps_per_sqrt_s: 0.002,
            initial_current_sigma_mps: 1.0,
            max_current_sigma_mps: 3.0,
            gnss_velocity_sigma_mps: 0.1,
            log_sigma_mps: 0.1,
            log_transverse_sigma_mps: 0.1,
            heading_sigma_rad: 0.5f64.to_radians(),
            leeway_relative_sigma: 0.3,
            unmodelled_leeway_sigma_rad: 2f64.to_radians(),
            gate_chi2: 13.8,
            max_consecutive_rejections: 10,
            max_cg_age_s: 2.0,
            max_log_age_s: 3.0,
            max_wind_age_s: 5.0,
            max_future_s: 0.5,
            min_speed_for_drift_angle_mps: 0.5,
        }
    }
}

/// What is wrong with a parameter set (all problems, not just the first).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid drift estimator parameters: {}", .0.join("; "))]
pub struct InvalidParams(pub Vec<String>);

impl DriftEstimatorParams {
    /// Checks every range; returns the leeway model the parameters describe.
    pub fn validate(&self) -> Result<LeewayModel, InvalidParams> {
        let mut errors = Vec::new();
        let mut range = |name: &str, value: f64, ok: bool, what: &str| {
            if !(value.is_finite() && ok) {
                errors.push(format!("{name} = {value} must be {what}"));
            }
        };
        let p = self;
        range("log_factor", p.log_factor, (0.5..=1.5).contains(&p.log_factor), "in [0.5, 1.5]");
        range(
            "max_leeway_rad",
            p.max_leeway_rad,
            (0.0..=LeewayModel::MAX_LEEWAY_LIMIT_RAD).contains(&p.max_leeway_rad),
            "in [0, 0.5]",
        );
        range(
            "min_log_speed_for_leeway_mps",
            p.min_log_speed_for_leeway_mps,
            p.min_log_speed_for_leeway_mps > 0.0,
            "> 0",
        );
        let q = p.current_process_noise_mps_per_sqrt_s;
        range("current_process_noise_mps_per_sqrt_s", q, q > 0.0 && q < 1.0, "in (0, 1)");
        range("initial_current_sigma_mps", p.initial_current_sigma_mps, p.initial_current_sigma_mps > 0.0, "> 0");
        range(
            "max_current_sigma_mps",
            p.max_current_sigma_mps,
            p.max_current_sigma_mps >= p.initial_current_sigma_mps && p.max_current_sigma_mps <= 100.0,
            "in [initial_current_sigma_mps, 100]",
        );
        range("gnss_velocity_sigma_mps", p.gnss_velocity_sigma_mps, p.gnss_velocity_sigma_mps > 0.0, "> 0");
        range("log_sigma_mps", p.log_sigma_mps, p.log_sigma_mps > 0.0, "> 0");
        range("log_transverse_sigma_mps", p.log_transverse_sigma_mps, p.log_transverse_sigma_mps > 0.0, "> 0");
        range("heading_sigma_rad", p.heading_sigma_rad, (0.0..=0.5).contains(&p.heading_sigma_rad), "in [0, 0.5]");
        range(
            "leeway_relative_sigma",
            p.leeway_relative_sigma,
            (0.0..=2.0).contains(&p.leeway_relative_sigma),
            "in [0, 2]",
        );
        range(
            "unmodelled_leeway_sigma_rad",
            p.unmodelled_leeway_sigma_rad,
            (0.0..=0.5).contains(&p.unmodelled_leeway_sigma_rad),
            "in [0, 0.5]",
        );
        range("gate_chi2", p.gate_chi2, p.gate_chi2 > 0.0, "> 0");
        range("max_cg_age_s", p.max_cg_age_s, p.max_cg_age_s > 0.0, "> 0");
        range("max_log_age_s", p.max_log_age_s, p.max_log_age_s > 0.0, "> 0");
        range("max_wind_age_s", p.max_wind_age_s, p.max_wind_age_s > 0.0, "> 0");
        range("max_future_s", p.max_future_s, p.max_future_s >= 0.0, ">= 0");
        range(
            "min_speed_for_drift_angle_mps",
            p.min_speed_for_drift_angle_mps,
            p.min_speed_for_drift_angle_mps >= 0.0,
            ">= 0",
        );
        if p.max_consecutive_rejections == 0 {
            errors.push("max_consecutive_rejections must be >= 1".to_string());
        }
        let kw: Result<f64, LeewayError> = match (&p.ship, p.leeway_coefficient_deg) {
            (Some(_), Some(_)) => {
                errors.push("give either ship or leeway_coefficient_deg, not both".to_string());
                Ok(0.0)
            }
            (Some(ship), None) => ship.kw_rad(),
            (None, Some(kw_deg)) if kw_deg.is_finite() && kw_deg > 0.0 && kw_deg < 57.0 => Ok(kw_deg.to_radians()),
            (None, Some(kw_deg)) => {
                errors.push(format!("leeway_coefficient_deg = {kw_deg} must be in (0, 57)"));
                Ok(0.0)
            }
            (None, None) => Ok(0.0),
        };
        let model = match kw {
            Ok(kw_rad) => {
                LeewayModel::new(kw_rad, p.max_leeway_rad.clamp(0.0, 0.5), p.min_log_speed_for_leeway_mps.max(1e-3))
            }
            Err(e) => Err(e),
        };
        match model {
            Ok(model) if errors.is_empty() => Ok(model),
            Ok(_) => Err(InvalidParams(errors)),
            Err(e) => {
                errors.push(e.to_string());
                Err(InvalidParams(errors))
            }
        }
    }
}
