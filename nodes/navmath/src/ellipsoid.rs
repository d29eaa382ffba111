//! The reference ellipsoid and its latitude functions: radii of curvature,
//! meridian arc, isometric latitude (meridional parts), with their inverses and
//! with divided differences for short legs.
//!
//! Why divided differences: a 1 m leg changes the meridian arc (~10⁷ m) and the
//! isometric latitude (~1) in their 8th significant digit, so subtracting two
//! absolute values loses half of an f64's precision; the course of a 1 m rhumb
//! leg would then carry errors of ~1e-9 rad. [`Ellipsoid::meridian_arc_diff`]
//! and [`Ellipsoid::isometric_latitude_diff`] are rewritten with trigonometric
//! identities so that no large numbers cancel.

use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;

/// An oblate ellipsoid of revolution: equatorial radius `a_m` \[m\] and
/// flattening `f` (dimensionless, `0 ≤ f < 1`; 0 is a sphere).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Ellipsoid {
    /// Equatorial (semi-major) radius \[m\].
    pub a_m: f64,
    /// Flattening (a − b)/a; the inverse flattening is 1/f.
    pub f: f64,
}

impl Default for Ellipsoid {
    fn default() -> Self {
        Ellipsoid::WGS84
    }
}

/// An ellipsoid whose parameters cannot describe an oblate ellipsoid.
#[derive(Debug, Clone, PartialEq)]
pub enum EllipsoidError {
    /// `a_m` not finite or not positive.
    SemiMajorAxis(f64),
    /// `f` not finite or outside `[0, 1)`.
    Flattening(f64),
}

impl fmt::Display for EllipsoidError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EllipsoidError::SemiMajorAxis(a) => write!(f, "a_m = {a}: must be finite and > 0 m"),
            EllipsoidError::Flattening(x) => write!(f, "f = {x}: must be finite and in [0, 1)"),
        }
    }
}

impl std::error::Error for EllipsoidError {}

/// Coefficients (in powers of n, lowest first) of the meridian arc series
///   m(φ) = a/(1+n) · [B₀(n)·φ + Σₖ Bₖ(n)·sin 2kφ],   k = 1..8,
/// from expanding M(φ) = a(1−n)²(1+n)(1 + 2n·cos 2φ + n²)^(−3/2) in n to n⁸ and
/// integrating term by term (derived with sympy; B₀..B₄ to n⁴ are Helmert's
/// 1880 series). The first omitted term is O(n⁹) ≈ 1e-25 for the Earth, so the
/// truncation error is below 1e-18 m: the series is exact in f64.
const ARC_SERIES: [[f64; 9]; 9] = [
    [1.0, 0.0, 1.0 / 4.0, 0.0, 1.0 / 64.0, 0.0, 1.0 / 256.0, 0.0, 25.0 / 16384.0],
    [0.0, -3.0 / 2.0, 0.0, 3.0 / 16.0, 0.0, 3.0 / 128.0, 0.0, 15.0 / 2048.0, 0.0],
    [0.0, 0.0, 15.0 / 16.0, 0.0, -15.0 / 64.0, 0.0, -75.0 / 2048.0, 0.0, -105.0 / 8192.0],
    [0.0, 0.0, 0.0, -35.0 / 48.0, 0.0, 175.0 / 768.0, 0.0, 245.0 / 6144.0, 0.0],
    [0.0, 0.0, 0.0, 0.0, 315.0 / 512.0, 0.0, -441.0 / 2048.0, 0.0, -1323.0 / 32768.0],
    [0.0, 0.0, 0.0, 0.0, 0.0, -693.0 / 1280.0, 0.0, 2079.0 / 10240.0, 0.0],
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1001.0 / 2048.0, 0.0, -1573.0 / 8192.0],
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -6435.0 / 14336.0, 0.0],
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 109_395.0 / 262_144.0],
];

/// sin(x)/x, 1 at 0.
fn sinc(x: f64) -> f64 {
    if x == 0.0 { 1.0 } else { x.sin() / x }
}

/// asinh(x)/x, 1 at 0.
fn asinh_over_x(x: f64) -> f64 {
    if x == 0.0 { 1.0 } else { x.asinh() / x }
}

/// atanh(x)/x, 1 at 0.
fn atanh_over_x(x: f64) -> f64 {
    if x == 0.0 { 1.0 } else { x.atanh() / x }
}

fn horner(coeffs: &[f64], x: f64) -> f64 {
    coeffs.iter().rev().fold(0.0, |acc, c| acc * x + c)
}

impl Ellipsoid {
    /// WGS 84 (NIMA TR8350.2): a = 6 378 137 m, 1/f = 298.257 223 563.
    pub const WGS84: Ellipsoid = Ellipsoid { a_m: 6_378_137.0, f: 1.0 / 298.257_223_563 };
    /// GRS 80: a = 6 378 137 m, 1/f = 298.257 222 101 (differs from WGS 84 by 0.1 mm in b).
    pub const GRS80: Ellipsoid = Ellipsoid { a_m: 6_378_137.0, f: 1.0 / 298.257_222_101 };
    /// Krasovsky 1940 (SK-42, the seeds' ellipsoid): a = 6 378 245 m, 1/f = 298.3.
    pub const KRASOVSKY_1940: Ellipsoid = Ellipsoid { a_m: 6_378_245.0, f: 1.0 / 298.3 };

    /// A checked ellipsoid.
    pub fn new(a_m: f64, f: f64) -> Result<Ellipsoid, EllipsoidError> {
        let e = Ellipsoid { a_m, f };
        e.validate()?;
        Ok(e)
    }

    /// Checks that the parameters describe an oblate ellipsoid (or a sphere).
    pub fn validate(&self) -> Result<(), EllipsoidError> {
        if !(self.a_m.is_finite() && self.a_m > 0.0) {
            return Err(EllipsoidError::SemiMajorAxis(self.a_m));
        }
        if !(self.f.is_finite() && (0.0..1.0).contains(&self.f)) {
            return Err(EllipsoidError::Flattening(self.f));
        }
        Ok(())
    }

    /// First eccentricity squared e² = f(2 − f).
    pub fn e2(&self) -> f64 {
        self.f * (2.0 - self.f)
    }

    /// First eccentricity e.
    pub fn e(&self) -> f64 {
        self.e2().sqrt()
    }

    /// Semi-minor (polar) radius b = a(1 − f) \[m\].
    pub fn b_m(&self) -> f64 {
        self.a_m * (1.0 - self.f)
    }

    /// Third flattening n = (a − b)/(a + b) = f/(2 − f), the small parameter of the series.
    pub fn n(&self) -> f64 {
        self.f / (2.0 - self.f)
    }

    /// Second eccentricity squared e′² = e²/(1 − e²).
    pub fn ep2(&self) -> f64 {
        let e2 = self.e2();
        e2 / (1.0 - e2)
    }

    /// Radius of curvature in the meridian M(φ) = a(1 − e²)/(1 − e² sin²φ)^(3/2) \[m\].
    pub fn meridian_radius(&self, lat_rad: f64) -> f64 {
        let e2 = self.e2();
        let w2 = 1.0 - e2 * lat_rad.sin().powi(2);
        self.a_m * (1.0 - e2) / (w2 * w2.sqrt())
    }

    /// Radius of curvature in the prime vertical N(φ) = a/(1 − e² sin²φ)^(1/2) \[m\];
    /// the radius of the parallel is N·cos φ.
    pub fn prime_vertical_radius(&self, lat_rad: f64) -> f64 {
        self.a_m / (1.0 - self.e2() * lat_rad.sin().powi(2)).sqrt()
    }

    fn arc_coefficients(&self) -> [f64; 9] {
        let n = self.n();
        let mut c = [0.0; 9];
        for (ck, row) in c.iter_mut().zip(ARC_SERIES.iter()) {
            *ck = horner(row, n);
        }
        c
    }

    /// Rectifying radius A = a/(1+n)·B₀(n): the meridian arc is A·μ (μ the
    /// rectifying latitude) \[m\].
    pub fn rectifying_radius_m(&self) -> f64 {
        self.a_m / (1.0 + self.n()) * horner(&ARC_SERIES[0], self.n())
    }

    /// Length of the meridian from the equator to the pole \[m\]
    /// (WGS 84: 10 001 965.729 3 m).
    pub fn quarter_meridian_m(&self) -> f64 {
        self.rectifying_radius_m() * FRAC_PI_2
    }

    /// Meridian arc m(φ): signed distance along the meridian from the equator to
    /// latitude φ \[m\]. Series in n to n⁸ (see `ARC_SERIES`), exact in f64.
    pub fn meridian_arc(&self, lat_rad: f64) -> f64 {
        let c = self.arc_coefficients();
        let mut sum = c[0] * lat_rad;
        for (k, ck) in c.iter().enumerate().skip(1) {
            sum += ck * (2.0 * k as f64 * lat_rad).sin();
        }
        self.a_m / (1.0 + self.n()) * sum
    }

    /// (m(φ₂) − m(φ₁))/(φ₂ − φ₁), the mean meridian radius over the interval;
    /// M(φ) when the latitudes are equal. No cancellation for close latitudes:
    /// sin 2kφ₂ − sin 2kφ₁ = 2 cos k(φ₁+φ₂) · sin k(φ₂−φ₁).
    pub fn meridian_arc_slope(&self, lat1_rad: f64, lat2_rad: f64) -> f64 {
        let c = self.arc_coefficients();
        let dphi = lat2_rad - lat1_rad;
        let sphi = lat1_rad + lat2_rad;
        let mut sum = c[0];
        for (k, ck) in c.iter().enumerate().skip(1) {
            let k = k as f64;
            sum += ck * 2.0 * (k * sphi).cos() * k * sinc(k * dphi);
        }
        self.a_m / (1.0 + self.n()) * sum
    }

    /// m(φ₂) − m(φ₁) \[m\], accurate to the last bit also for millimetre legs.
    pub fn meridian_arc_diff(&self, lat1_rad: f64, lat2_rad: f64) -> f64 {
        (lat2_rad - lat1_rad) * self.meridian_arc_slope(lat1_rad, lat2_rad)
    }

    /// Latitude \[rad\] at meridian distance `arc_m` from the equator: the inverse
    /// of [`Ellipsoid::meridian_arc`], by Newton's method (dm/dφ = M) to the last
    /// bit. NaN when `|arc_m|` exceeds the quarter meridian or is not finite.
    pub fn meridian_arc_inverse(&self, arc_m: f64) -> f64 {
        let q = self.quarter_meridian_m();
        if arc_m.is_nan() || arc_m.abs() > q {
            return f64::NAN;
        }
        let n = self.n();
        let mu = arc_m / self.rectifying_radius_m();
        // First-order inverse series as the start: Newton then needs 2–3 steps.
        let mut phi = mu + 1.5 * n * (2.0 * mu).sin();
        for _ in 0..8 {
            let dphi = (arc_m - self.meridian_arc(phi)) / self.meridian_radius(phi);
            phi += dphi;
            if dphi.abs() <= 4.0 * f64::EPSILON * phi.abs().max(1.0) {
                break;
            }
        }
        phi.clamp(-FRAC_PI_2, FRAC_PI_2)
    }

    /// Isometric latitude ψ(φ) = asinh(tan φ) − e·atanh(e·sin φ): the Mercator
    /// ordinate divided by a. Computed as asinh(τ′) with τ′ = tan χ (χ the
    /// conformal latitude), which stays accurate near the poles. NaN for
    /// |φ| > π/2.
    pub fn isometric_latitude(&self, lat_rad: f64) -> f64 {
        if lat_rad.is_nan() || lat_rad.abs() > FRAC_PI_2 {
            return f64::NAN;
        }
        taupf(lat_rad.tan(), self.e()).asinh()
    }

    /// Latitude \[rad\] of isometric latitude ψ: Newton's iteration on
    /// τ = tan φ (Karney 2011, GeographicLib `Math::tauf`), which stops when a
    /// step is below √ε/10 so that the quadratic convergence leaves an error
    /// far below 1e-15 rad. ±∞ give the poles.
    pub fn isometric_latitude_inverse(&self, psi: f64) -> f64 {
        if psi.is_nan() {
            return f64::NAN;
        }
        tauf(psi.sinh(), self.e()).atan()
    }

    /// (ψ(φ₂) − ψ(φ₁))/(φ₂ − φ₁), exact for close latitudes; dψ/dφ =
    /// (1 − e²)/((1 − e² sin²φ)·cos φ) when they are equal. Uses
    /// asinh x − asinh y = asinh(x√(1+y²) − y√(1+x²)) and
    /// atanh u − atanh v = atanh((u − v)/(1 − uv)), with
    /// sin φ₂ − sin φ₁ = 2 cos φₘ sin(Δφ/2), so nothing large cancels.
    pub fn isometric_latitude_slope(&self, lat1_rad: f64, lat2_rad: f64) -> f64 {
        let e2 = self.e2();
        let dphi = lat2_rad - lat1_rad;
        let (s1, c1) = lat1_rad.sin_cos();
        let (s2, c2) = lat2_rad.sin_cos();
        let half = 0.5 * dphi;
        // cos φₘ from cos φ₁ + cos φ₂ = 2 cos φₘ cos(Δφ/2): cos((φ₁+φ₂)/2) of the
        // rounded sum would lose tan φₘ ulps near the poles (1e-14 at 89°).
        let cm = (c1 + c2) / (2.0 * half.cos());
        // sin φ₂ − sin φ₁ = 2 cos φₘ sin(Δφ/2), without cancellation.
        let dsin = 2.0 * cm * half.sin();
        let x = dsin / (c1 * c2);
        let denom = 1.0 - e2 * s1 * s2;
        let y = self.e() * dsin / denom;
        cm * sinc(half) * (asinh_over_x(x) / (c1 * c2) - e2 * atanh_over_x(y) / denom)
    }

    /// ψ(φ₂) − ψ(φ₁), accurate to the last bit also for millimetre legs.
    pub fn isometric_latitude_diff(&self, lat1_rad: f64, lat2_rad: f64) -> f64 {
        (lat2_rad - lat1_rad) * self.isometric_latitude_slope(lat1_rad, lat2_rad)
    }

    /// Meridional parts \[equatorial minutes of arc\]: ψ(φ)·10800/π, the Mercator
    /// ordinate in units of the equator's minute. The seed (001, eq. 16) writes
    /// the constant as 3437.7468, rounded from 10800/π = 3437.746 770 784 9…;
    /// the rounding is 8.5e-9 relative: 4e-5′ at 60°, 7e-5′ at 80°, 1.4e-4′ at 89°
    /// (see `rhumb::seed_meridional_parts_minutes`).
    pub fn meridional_parts_minutes(&self, lat_rad: f64) -> f64 {
        self.isometric_latitude(lat_rad) * (10_800.0 / PI)
    }
}

/// e·atanh(e·x) for 0 ≤ e < 1.
fn eatanhe(x: f64, e: f64) -> f64 {
    e * (e * x).atanh()
}

/// τ′ = tan χ from τ = tan φ (Karney 2011, eq. 7–9).
fn taupf(tau: f64, e: f64) -> f64 {
    if !tau.is_finite() {
        return tau;
    }
    let tau1 = tau.hypot(1.0);
    let sig = eatanhe(tau / tau1, e).sinh();
    sig.hypot(1.0) * tau - sig * tau1
}

/// τ = tan φ from τ′ = tan χ: Newton's method as in GeographicLib `Math::tauf`.
fn tauf(taup: f64, e: f64) -> f64 {
    const NUMIT: usize = 5;
    let eps = f64::EPSILON;
    let tol = eps.sqrt() / 10.0;
    let taumax = 2.0 / eps.sqrt();
    let e2m = 1.0 - e * e;
    // For |τ′| large, τ ≈ τ′·exp(e·atanh e): a better start than τ′/(1 − e²).
    let mut tau = if taup.abs() > 70.0 { taup * eatanhe(1.0, e).exp() } else { taup / e2m };
    let stol = tol * taup.abs().max(1.0);
    if tau.is_nan() || tau.abs() >= taumax {
        return tau;
    }
    for _ in 0..NUMIT {
        let taupa = taupf(tau, e);
        let dtau = (taup - taupa) * (1.0 + e2m * tau * tau) / (e2m * tau.hypot(1.0) * taupa.hypot(1.0));
        tau += dtau;
        if dtau.is_nan() || dtau.abs() < stol {
            break;
        }
    }
    tau
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::{assert_abs_diff_eq, assert_relative_eq};

    const D: f64 = PI / 180.0;

    #[test]
    fn derived_constants() {
        let w = Ellipsoid::WGS84;
        assert_abs_diff_eq!(w.b_m(), 6_356_752.314_245, epsilon = 1e-6);
        assert_abs_diff_eq!(w.e2(), 0.006_694_379_990_14, epsilon = 1e-14);
        let k = Ellipsoid::KRASOVSKY_1940;
        // The seed quotes e = 0.0818133 for Krasovsky.
        assert_abs_diff_eq!(k.e(), 0.081_813_334, epsilon = 1e-9);
        assert_abs_diff_eq!(k.b_m(), 6_356_863.018_773, epsilon = 1e-6);
        assert!(Ellipsoid::new(6_378_137.0, 1.0 / 298.257_223_563).is_ok());
        assert!(Ellipsoid::new(-1.0, 0.003).is_err());
        assert!(Ellipsoid::new(6e6, 1.0).is_err());
        assert!(Ellipsoid::new(6e6, f64::NAN).is_err());
        assert!(Ellipsoid::new(6e6, 0.0).is_ok());
    }

    #[test]
    fn radii_of_curvature() {
        let w = Ellipsoid::WGS84;
        // At the equator M = a(1 − e²), N = a; at the pole M = N = a²/b.
        assert_relative_eq!(w.meridian_radius(0.0), w.a_m * (1.0 - w.e2()), max_relative = 1e-15);
        assert_relative_eq!(w.prime_vertical_radius(0.0), w.a_m, max_relative = 1e-15);
        let polar = w.a_m * w.a_m / w.b_m();
        assert_relative_eq!(w.meridian_radius(FRAC_PI_2), polar, max_relative = 1e-15);
        assert_relative_eq!(w.prime_vertical_radius(-FRAC_PI_2), polar, max_relative = 1e-15);
        // A minute of latitude: 1842.9 m at the equator, 1861.6 m at the poles
        // (methods.md §2: 1843 m and 1862 m).
        assert_abs_diff_eq!(w.meridian_radius(0.0) * D / 60.0, 1842.9, epsilon = 0.05);
        assert_abs_diff_eq!(w.meridian_radius(FRAC_PI_2) * D / 60.0, 1861.6, epsilon = 0.05);
    }

    #[test]
    fn meridian_arc_reference_values() {
        // Reference values from mpmath quadrature of M(φ) at 40 digits,
        // independent of the series (WGS 84 quarter meridian 10 001 965.729 m
        // as GeographicLib prints it).
        let w = Ellipsoid::WGS84;
        let k = Ellipsoid::KRASOVSKY_1940;
        assert_abs_diff_eq!(w.quarter_meridian_m(), 10_001_965.729_312_7, epsilon = 1e-6);
        assert_abs_diff_eq!(w.meridian_arc(FRAC_PI_2), w.quarter_meridian_m(), epsilon = 1e-8);
        assert_abs_diff_eq!(k.quarter_meridian_m(), 10_002_137.497_542_9, epsilon = 1e-6);
        assert_abs_diff_eq!(w.meridian_arc(45.0 * D), 4_984_944.377_977_7, epsilon = 1e-6);
        assert_abs_diff_eq!(w.meridian_arc(-45.0 * D), -4_984_944.377_977_7, epsilon = 1e-6);
        // Sphere: m = aφ.
        let s = Ellipsoid { a_m: 6_371_000.0, f: 0.0 };
        assert_relative_eq!(s.meridian_arc(0.7), 6_371_000.0 * 0.7, max_relative = 1e-15);
    }

    #[test]
    fn meridian_arc_inverse_round_trip() {
        for e in [Ellipsoid::WGS84, Ellipsoid::KRASOVSKY_1940, Ellipsoid { a_m: 1.0, f: 0.0 }] {
            for i in -90..=90 {
                let phi = f64::from(i) * D;
                let back = e.meridian_arc_inverse(e.meridian_arc(phi));
                assert_abs_diff_eq!(back, phi, epsilon = 4e-16);
            }
        }
        let w = Ellipsoid::WGS84;
        assert!(w.meridian_arc_inverse(w.quarter_meridian_m() * 1.000_001).is_nan());
        assert!(w.meridian_arc_inverse(f64::NAN).is_nan());
    }

    #[test]
    fn arc_slope_matches_radius_and_difference() {
        let w = Ellipsoid::WGS84;
        for i in -89..=89 {
            let phi = f64::from(i) * D;
            assert_relative_eq!(w.meridian_arc_slope(phi, phi), w.meridian_radius(phi), max_relative = 2e-15);
            let d = w.meridian_arc_diff(phi, phi + 0.1);
            assert_abs_diff_eq!(d, w.meridian_arc(phi + 0.1) - w.meridian_arc(phi), epsilon = 1e-8);
        }
    }

    #[test]
    fn isometric_latitude_inverse_round_trip() {
        for e in [Ellipsoid::WGS84, Ellipsoid::KRASOVSKY_1940, Ellipsoid { a_m: 1.0, f: 0.0 }] {
            for i in -8999..=8999 {
                let phi = f64::from(i) * 0.01 * D;
                let psi = e.isometric_latitude(phi);
                assert_abs_diff_eq!(e.isometric_latitude_inverse(psi), phi, epsilon = 1e-15);
            }
        }
        let w = Ellipsoid::WGS84;
        assert_eq!(w.isometric_latitude_inverse(f64::INFINITY), FRAC_PI_2);
        assert_eq!(w.isometric_latitude_inverse(f64::NEG_INFINITY), -FRAC_PI_2);
        assert!(w.isometric_latitude(1.6).is_nan());
    }

    #[test]
    fn isometric_slope_matches_derivative_and_difference() {
        let w = Ellipsoid::WGS84;
        for i in -89..=89 {
            let phi = f64::from(i) * D;
            let e2 = w.e2();
            let deriv = (1.0 - e2) / ((1.0 - e2 * phi.sin().powi(2)) * phi.cos());
            assert_relative_eq!(w.isometric_latitude_slope(phi, phi), deriv, max_relative = 4e-15);
            let (a, b) = (phi, (phi + 0.3).min(89.5 * D));
            assert_abs_diff_eq!(
                w.isometric_latitude_diff(a, b),
                w.isometric_latitude(b) - w.isometric_latitude(a),
                epsilon = 4e-15
            );
        }
        // Long spans, both hemispheres.
        for (a, b) in [(-80.0, 80.0), (-89.0, 89.9), (10.0, -60.0), (0.0, 89.99)] {
            let (a, b) = (a * D, b * D);
            assert_relative_eq!(
                w.isometric_latitude_diff(a, b),
                w.isometric_latitude(b) - w.isometric_latitude(a),
                max_relative = 1e-14
            );
        }
    }
}
