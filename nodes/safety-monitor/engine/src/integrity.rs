//! The 95 % horizontal radial error of a GNSS fix from its covariance.
//!
//! The measure is the **exact radius of the circle about the fix that holds
//! the true position with probability 0.95** under the bivariate normal
//! error of the 2×2 east–north covariance — not 2DRMS (2·√(σE² + σN²),
//! which holds 95.4–98.2 % depending on the ellipse's shape) and not CEP
//! scaled. With the eigenvalues λ1 ≥ λ2 of the covariance and the error
//! written as (√λ1·u1, √λ2·u2), u standard normal, in polar coordinates
//! u = ρ(cos t, sin t):
//!
//! ```text
//! P(r) = 1/(2π) ∫₀^{2π} [1 − exp(−r² / (2·(λ1 cos²t + λ2 sin²t)))] dt
//! ```
//!
//! The integrand is smooth and periodic, so the trapezoidal rule converges
//! geometrically (64 nodes on the quarter period, which the symmetry of the
//! integrand allows, give 1e-13 m even for a line); r is found by Newton's
//! method kept within the bracket 1.96·√λ1 (all the error on one axis) to
//! 2.45·√λ1 (a circle), the bounds of every shape.
//! For a circular error σ: r = σ·√(−2 ln 0.05) = 2.4477·σ (7.34 m for
//! σ = 3 m); for a line: r = 1.96·σ1.
//!
//! The covariance comes as the sensor bridge fills `NavSatFix`
//! (`nodes/sensor-bridge/engine/src/bridge.rs`, `fn covariance`): KNOWN
//! from a GST error ellipse, DIAGONAL_KNOWN from the GST's σlat/σlon,
//! APPROXIMATED as σE = σN = HDOP × UERE, UNKNOWN (all zeros) without
//! either — then the fix has no usable quality.

use crate::Rejection;
use std::f64::consts::FRAC_PI_2;
use usv_msgs::sensor_msgs::NavSatFix;

/// Quantile of the standard normal for a two-sided 95 %: the radius of a
/// fully degenerate (one-axis) error in units of σ1.
const Z_975: f64 = 1.959_963_984_540_054;
/// Trapezoid nodes on the quarter period.
const NODES: usize = 64;

/// The horizontal covariance of a fix \[m²\]: east variance, north
/// variance, east–north covariance (ENU as `NavSatFix`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Horizontal {
    pub east_m2: f64,
    pub north_m2: f64,
    pub east_north_m2: f64,
}

impl Horizontal {
    /// Eigenvalues (λ1 ≥ λ2 ≥ 0) \[m²\].
    pub fn eigenvalues(&self) -> (f64, f64) {
        let mean = 0.5 * (self.east_m2 + self.north_m2);
        let half_diff = 0.5 * (self.east_m2 - self.north_m2);
        let d = half_diff.hypot(self.east_north_m2);
        (mean + d, (mean - d).max(0.0))
    }

    /// 95 % radial error \[m\].
    pub fn radial_error_95_m(&self) -> f64 {
        let (l1, l2) = self.eigenvalues();
        radius_of_probability(l1, l2, 0.95)
    }
}

/// The horizontal covariance of a fix, or why it is not usable:
/// [`Rejection::CovarianceUnknown`] for COVARIANCE_TYPE_UNKNOWN,
/// [`Rejection::CovarianceInvalid`] for a type code outside the four of
/// `NavSatFix`, a value not finite, a negative variance, an asymmetric or
/// not positive semi-definite matrix.
pub fn horizontal_covariance(fix: &NavSatFix) -> Result<Horizontal, Rejection> {
    match fix.position_covariance_type {
        NavSatFix::COVARIANCE_TYPE_UNKNOWN => return Err(Rejection::CovarianceUnknown),
        NavSatFix::COVARIANCE_TYPE_APPROXIMATED
        | NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN
        | NavSatFix::COVARIANCE_TYPE_KNOWN => {}
        _ => return Err(Rejection::CovarianceInvalid),
    }
    let c = &fix.position_covariance;
    let (ee, en, ne, nn) = (c[0], c[1], c[3], c[4]);
    if ![ee, en, ne, nn].iter().all(|v| v.is_finite()) || ee < 0.0 || nn < 0.0 {
        return Err(Rejection::CovarianceInvalid);
    }
    let scale = ee.max(nn);
    if (en - ne).abs() > 1e-6 * scale + 1e-12 {
        return Err(Rejection::CovarianceInvalid);
    }
    let cross = 0.5 * (en + ne);
    // |ρ| ≤ 1, with room for rounding in the sender's arithmetic.
    if cross * cross > ee * nn * (1.0 + 1e-9) + 1e-18 {
        return Err(Rejection::CovarianceInvalid);
    }
    if ee == 0.0 && nn == 0.0 {
        // A "known" covariance of zeros is an unfilled one.
        return Err(Rejection::CovarianceUnknown);
    }
    Ok(Horizontal { east_m2: ee, north_m2: nn, east_north_m2: cross })
}

/// Probability that a bivariate normal error with principal variances
/// `lambda1`, `lambda2` \[m²\] lies within `r_m` of its mean.
pub fn probability_within(lambda1: f64, lambda2: f64, r_m: f64) -> f64 {
    probability_and_density(lambda1, lambda2, r_m).0
}

/// P(r) and dP/dr.
fn probability_and_density(lambda1: f64, lambda2: f64, r_m: f64) -> (f64, f64) {
    if r_m <= 0.0 {
        return (0.0, 0.0);
    }
    let r2 = r_m * r_m;
    let h = FRAC_PI_2 / NODES as f64;
    // Midpoint nodes of the quarter period: by the integrand's symmetry
    // about 0 and π/2 this is the periodic trapezoidal rule.
    let (mut p, mut d) = (0.0, 0.0);
    for k in 0..NODES {
        let (s, c) = ((k as f64 + 0.5) * h).sin_cos();
        let b = lambda1 * c * c + lambda2 * s * s;
        if b <= 0.0 {
            p += 1.0;
        } else {
            let x = -r2 / (2.0 * b);
            p -= x.exp_m1();
            d += r_m / b * x.exp();
        }
    }
    (p / NODES as f64, d / NODES as f64)
}

/// The radius holding probability `p` (0 < p < 1) of a bivariate normal
/// error with principal variances `lambda1`, `lambda2` ≥ 0 \[m²\] \[m\].
pub fn radius_of_probability(lambda1: f64, lambda2: f64, p: f64) -> f64 {
    let (l1, l2) = if lambda1 >= lambda2 { (lambda1, lambda2) } else { (lambda2, lambda1) };
    if l1.is_nan() || l1 <= 0.0 || !(p > 0.0 && p < 1.0) {
        return 0.0;
    }
    let s1 = l1.sqrt();
    // Every shape lies between the line and the circle of the larger σ;
    // the bracket is widened a little for p other than 0.95.
    let circle = s1 * (-2.0 * (1.0 - p).ln()).sqrt();
    let (mut lo, mut hi) = (0.5 * s1 * Z_975.min(circle / s1), circle * 1.01);
    let mut r = circle;
    for _ in 0..100 {
        let (f, df) = probability_and_density(l1, l2, r);
        let f = f - p;
        if f < 0.0 {
            lo = r;
        } else {
            hi = r;
        }
        let newton = r - f / df;
        let next = if df > 0.0 && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        if (next - r).abs() <= 1e-13 * r || hi - lo <= 1e-13 * hi {
            return next;
        }
        r = next;
    }
    r
}
