//! Wind leeway by Matusevich (seed 000 eq. 1, methods.md §4).
//!
//! The seed, in degrees:
//!
//! ```text
//! α° = Kw · (W / (V_L·K_L))² · sin q,   Kw = 57.3 · (0.1·δ − 0.5·d/L) · sqrt(Q / (L·d))
//! ```
//!
//! 57.3 is degrees per radian (the original also prints 57.03, a misprint), so in
//! radians `α = kw_rad · (W/V)² · sin q` with `kw_rad = (0.1·δ − 0.5·d/L)·sqrt(Q/(L·d))`.
//!
//! **Sign convention of this crate (one for the whole stack):** the leeway angle
//! α is positive when the ship is set to **starboard** of her heading, so the
//! water track is `heading + α` — the same sign as the drift angle γ = COG −
//! heading of `usv_msgs/CgState`. The wind's relative bearing `q` is the
//! direction the apparent wind blows FROM, clockwise from the bow
//! (`usv_msgs/Wind.direction_rad` with `REFERENCE_APPARENT`), so a wind from
//! starboard has `sin q > 0` and sets the ship to port: `α = −kw·(W/V)²·sin q`.
//! Wind from starboard → α < 0; wind from port → α > 0.

use serde::{Deserialize, Serialize};

/// Errors building a [`LeewayModel`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LeewayError {
    #[error("{name} = {value} is out of range ({range})")]
    OutOfRange { name: &'static str, value: f64, range: &'static str },
    #[error(
        "the Matusevich coefficient 0.1·δ − 0.5·d/L = {value} is not positive for these particulars \
         (a fine, deep hull); give leeway_coefficient_deg from trials instead"
    )]
    NegativeCoefficient { value: f64 },
}

/// Ship particulars that determine the Matusevich coefficient Kw.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShipParticulars {
    /// Block coefficient δ [-], (0.3, 1.0).
    pub block_coefficient: f64,
    /// Mean draught d [m], > 0.
    pub draught_m: f64,
    /// Waterline length L [m], > draught.
    pub waterline_length_m: f64,
    /// Windage (lateral above-water) area Q [m²], > 0.
    pub windage_area_m2: f64,
}

impl ShipParticulars {
    /// `kw_rad = (0.1·δ − 0.5·d/L)·sqrt(Q/(L·d))` [rad] (the seed's Kw divided by 57.3).
    pub fn kw_rad(&self) -> Result<f64, LeewayError> {
        let ShipParticulars { block_coefficient: cb, draught_m: d, waterline_length_m: l, windage_area_m2: q } = *self;
        check("block_coefficient", cb, cb.is_finite() && cb > 0.3 && cb < 1.0, "(0.3, 1.0)")?;
        check("draught_m", d, d.is_finite() && d > 0.0, "> 0")?;
        check("waterline_length_m", l, l.is_finite() && l > d, "> draught_m")?;
        check("windage_area_m2", q, q.is_finite() && q > 0.0, "> 0")?;
        let hull = 0.1 * cb - 0.5 * d / l;
        if hull <= 0.0 {
            return Err(LeewayError::NegativeCoefficient { value: hull });
        }
        Ok(hull * (q / (l * d)).sqrt())
    }
}

fn check(name: &'static str, value: f64, ok: bool, range: &'static str) -> Result<(), LeewayError> {
    if ok { Ok(()) } else { Err(LeewayError::OutOfRange { name, value, range }) }
}

/// The Matusevich leeway model with its limits of use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeewayModel {
    /// Coefficient [rad]: |α| = kw_rad·(W/V)² at a beam wind. 0 = no leeway.
    pub kw_rad: f64,
    /// |α| is clamped to this [rad], in [0, 0.5]: the formula grows as (W/V)²
    /// and means nothing at low speed through water.
    pub max_leeway_rad: f64,
    /// Below this speed through water [m/s] (> 0) the leeway is not modelled
    /// ([`LeewayModel::leeway_rad`] returns `None`).
    pub min_water_speed_mps: f64,
}

impl LeewayModel {
    /// Upper bound of `max_leeway_rad` (≈ 28.6°): keeps `cos α` well away from 0.
    pub const MAX_LEEWAY_LIMIT_RAD: f64 = 0.5;

    /// A model without leeway (calm, or a caller that does not want it).
    pub fn none() -> LeewayModel {
        LeewayModel { kw_rad: 0.0, max_leeway_rad: 0.0, min_water_speed_mps: 1.0 }
    }

    /// From the coefficient in radians, checked.
    pub fn new(kw_rad: f64, max_leeway_rad: f64, min_water_speed_mps: f64) -> Result<LeewayModel, LeewayError> {
        check("kw_rad", kw_rad, (0.0..1.0).contains(&kw_rad), "[0, 1)")?;
        check(
            "max_leeway_rad",
            max_leeway_rad,
            max_leeway_rad.is_finite() && (0.0..=Self::MAX_LEEWAY_LIMIT_RAD).contains(&max_leeway_rad),
            "[0, 0.5]",
        )?;
        check(
            "min_water_speed_mps",
            min_water_speed_mps,
            min_water_speed_mps.is_finite() && min_water_speed_mps > 0.0,
            "> 0",
        )?;
        Ok(LeewayModel { kw_rad, max_leeway_rad, min_water_speed_mps })
    }

    /// From the seed's Kw in degrees (α° = Kw·(W/V)²·sin q).
    pub fn from_kw_deg(kw_deg: f64, max_leeway_rad: f64, min_water_speed_mps: f64) -> Result<LeewayModel, LeewayError> {
        LeewayModel::new(kw_deg.to_radians(), max_leeway_rad, min_water_speed_mps)
    }

    /// From the ship's particulars (Matusevich's Kw).
    pub fn from_ship(
        ship: &ShipParticulars,
        max_leeway_rad: f64,
        min_water_speed_mps: f64,
    ) -> Result<LeewayModel, LeewayError> {
        LeewayModel::new(ship.kw_rad()?, max_leeway_rad, min_water_speed_mps)
    }

    /// Leeway angle α [rad], positive = set to starboard (see the module doc):
    /// `α = −kw·(W/V)²·sin q`, clamped to ±`max_leeway_rad`.
    ///
    /// - `apparent_from_relative_rad`: apparent wind FROM, clockwise from the bow;
    /// - `apparent_speed_mps`: apparent wind speed W ≥ 0;
    /// - `water_speed_mps`: speed through water V_L·K_L.
    ///
    /// `None` when an input is not finite, W < 0, or V is below
    /// `min_water_speed_mps` (including astern): the model does not apply there.
    pub fn leeway_rad(
        &self,
        apparent_from_relative_rad: f64,
        apparent_speed_mps: f64,
        water_speed_mps: f64,
    ) -> Option<f64> {
        if !(apparent_from_relative_rad.is_finite() && apparent_speed_mps.is_finite() && water_speed_mps.is_finite())
            || apparent_speed_mps < 0.0
            || water_speed_mps < self.min_water_speed_mps
        {
            return None;
        }
        let ratio = apparent_speed_mps / water_speed_mps;
        let alpha = -self.kw_rad * ratio * ratio * apparent_from_relative_rad.sin();
        let alpha = alpha.clamp(-self.max_leeway_rad, self.max_leeway_rad);
        alpha.is_finite().then_some(alpha)
    }
}
