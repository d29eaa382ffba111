//! Rhumb lines (loxodromes) on the ellipsoid, and the seed's own method for
//! comparison.
//!
//! A rhumb line crosses every meridian at the same course C. In Mercator
//! coordinates (λ, ψ) it is straight, so tan C = Δλ/Δψ; along it
//! dm = ds·cos C, so s = Δm/cos C. Written as s = hypot(Δλ, Δψ)·(Δm/Δψ) this
//! has no 0/0 on east–west legs: the ratio Δm/Δψ tends to N(φ)·cos φ (parallel
//! sailing) as Δφ → 0, and [`Ellipsoid::meridian_arc_slope`] /
//! [`Ellipsoid::isometric_latitude_slope`] compute it without cancellation,
//! so near-east–west legs go smoothly into parallel sailing. This is the
//! formulation of GeographicLib's `Rhumb` (Karney), which the tests use as
//! the reference through pygeodesy.
//!
//! Δλ is wrapped into (−π, π]: a leg across the 180° meridian goes the short
//! way; a leg of exactly 180° of longitude goes east.

use crate::angle::{wrap_2pi, wrap_pi};
use crate::ellipsoid::Ellipsoid;
use crate::geodetic::GeoPoint;
use crate::units::NMI_M;
use std::f64::consts::PI;
use std::fmt;

/// A rhumb leg: course \[rad\] clockwise from true north in `[0, 2π)` and
/// length along the ellipsoid \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RhumbLeg {
    pub course_rad: f64,
    pub distance_m: f64,
}

/// Why a rhumb line could not be followed.
#[derive(Debug, Clone, PartialEq)]
pub enum RhumbError {
    /// An input is NaN or infinite, or the start latitude is beyond ±90°.
    InvalidInput,
    /// The line would reach a pole before covering the distance: a rhumb line
    /// spirals into the pole and does not continue past it.
    PassesPole,
}

impl fmt::Display for RhumbError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RhumbError::InvalidInput => write!(f, "non-finite input or latitude beyond ±90°"),
            RhumbError::PassesPole => write!(f, "the rhumb line reaches a pole before the given distance"),
        }
    }
}

impl std::error::Error for RhumbError {}

/// Δm/Δψ between two latitudes \[m\], N(φ)·cos φ when they are equal.
fn arc_per_isometric(ell: &Ellipsoid, lat1: f64, lat2: f64) -> f64 {
    ell.meridian_arc_slope(lat1, lat2) / ell.isometric_latitude_slope(lat1, lat2)
}

/// Rhumb course and distance from `from` to `to` on `ell` (heights ignored).
/// Exact to ~1e-15 rad and ~1e-9 m relative for any leg not touching a pole.
/// Identical points give course 0, distance 0.
pub fn rhumb_inverse(ell: &Ellipsoid, from: &GeoPoint, to: &GeoPoint) -> RhumbLeg {
    let dlam = wrap_pi(to.lon_rad - from.lon_rad);
    let dphi = to.lat_rad - from.lat_rad;
    let psi_slope = ell.isometric_latitude_slope(from.lat_rad, to.lat_rad);
    let dpsi = dphi * psi_slope;
    let course = wrap_2pi(dlam.atan2(dpsi));
    let distance = dlam.hypot(dpsi) * ell.meridian_arc_slope(from.lat_rad, to.lat_rad) / psi_slope;
    RhumbLeg { course_rad: course, distance_m: distance }
}

/// The point `distance_m` along the rhumb line from `from` at course
/// `course_rad`; the height is carried over. Negative distances go backwards.
/// Δλ = s·sin C/(Δm/Δψ), which is parallel sailing on an east–west course and
/// has no tan C blow-up near it.
pub fn rhumb_direct(
    ell: &Ellipsoid,
    from: &GeoPoint,
    course_rad: f64,
    distance_m: f64,
) -> Result<GeoPoint, RhumbError> {
    if !(from.is_finite() && course_rad.is_finite() && distance_m.is_finite())
        || from.lat_rad.abs() > std::f64::consts::FRAC_PI_2
    {
        return Err(RhumbError::InvalidInput);
    }
    let (sc, cc) = course_rad.sin_cos();
    let m2 = ell.meridian_arc(from.lat_rad) + distance_m * cc;
    if m2.abs() > ell.quarter_meridian_m() {
        return Err(RhumbError::PassesPole);
    }
    let lat2 = ell.meridian_arc_inverse(m2);
    let dlam = distance_m * sc / arc_per_isometric(ell, from.lat_rad, lat2);
    if !dlam.is_finite() {
        // Only at a pole itself: every course there is a meridian.
        return Err(RhumbError::PassesPole);
    }
    Ok(GeoPoint::new(lat2, wrap_pi(from.lon_rad + dlam), from.alt_m))
}

/// The seed's rounded constant for minutes per radian (001, eq. 16); exact is
/// 10800/π = 3437.746 770 784 939…
pub const MP_SEED_CONSTANT: f64 = 3437.7468;

/// Meridional parts \[minutes\] exactly as seed 001 eq. 16 writes them:
/// 3437.7468·ln{tan(45° + φ/2)·((1 − e sin φ)/(1 + e sin φ))^(e/2)}.
pub fn seed_meridional_parts_minutes(ell: &Ellipsoid, lat_rad: f64) -> f64 {
    let e = ell.e();
    let s = lat_rad.sin();
    MP_SEED_CONSTANT * ((PI / 4.0 + lat_rad / 2.0).tan() * ((1.0 - e * s) / (1.0 + e * s)).powf(e / 2.0)).ln()
}

/// The intermediate and final values of the seed's rhumb computation (001,
/// eq. 14–19), for tests and for showing the difference to [`rhumb_inverse`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedRhumbLeg {
    /// MP of the start and end latitudes \[minutes\] (eq. 16, rounded constant).
    pub mp_from_min: f64,
    pub mp_to_min: f64,
    /// RD: difference of longitude, end − start, wrapped into ±180° \[minutes\].
    pub rd_min: f64,
    /// RSh: difference of latitude, end − start \[minutes\].
    pub rsh_min: f64,
    /// RMP: difference of meridional parts, end − start \[minutes\].
    pub rmp_min: f64,
    /// Course from start to end \[rad\], `[0, 2π)` (eq. 18).
    pub course_rad: f64,
    /// d = RSh·sec C with 1′ = 1 nmi = 1852 m (eq. 19); |RD|·cos φm when the
    /// course is within ~0.06° of east–west \[m\].
    pub distance_m: f64,
}

/// Seed 001 eq. 14–19, literally but for the direction: the seed writes
/// RD = λ₁ − λ_obs yet names the result from the planned point to the
/// observed one; here every difference is end − start (`to − from`), which is
/// what its Table 2 actually computes. Δλ is wrapped into ±180°, which the
/// seed does not do. Distances take a minute of latitude as 1852 m, which is
/// off by up to 0.5 % (methods.md §2): use [`rhumb_inverse`] for real work.
pub fn seed_rhumb_inverse_minutes(ell: &Ellipsoid, from: &GeoPoint, to: &GeoPoint) -> SeedRhumbLeg {
    let minutes = |rad: f64| rad.to_degrees() * 60.0;
    let mp_from = seed_meridional_parts_minutes(ell, from.lat_rad);
    let mp_to = seed_meridional_parts_minutes(ell, to.lat_rad);
    let rd = minutes(wrap_pi(to.lon_rad - from.lon_rad));
    let rsh = minutes(to.lat_rad - from.lat_rad);
    let rmp = mp_to - mp_from;
    let course = wrap_2pi(rd.atan2(rmp));
    let cos_c = course.cos();
    // Near east–west RSh·sec C is 0/0; the seed's fallback is the departure.
    let distance_nmi =
        if cos_c.abs() < 1e-6 { rd.abs() * (0.5 * (from.lat_rad + to.lat_rad)).cos() } else { rsh / cos_c };
    SeedRhumbLeg {
        mp_from_min: mp_from,
        mp_to_min: mp_to,
        rd_min: rd,
        rsh_min: rsh,
        rmp_min: rmp,
        course_rad: course,
        distance_m: distance_nmi * NMI_M,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn meridian_and_parallel_legs() {
        let w = Ellipsoid::WGS84;
        let a = GeoPoint::from_degrees(10.0, 20.0, 0.0);
        let north = GeoPoint::from_degrees(11.0, 20.0, 0.0);
        let leg = rhumb_inverse(&w, &a, &north);
        assert_abs_diff_eq!(leg.course_rad, 0.0, epsilon = 1e-15);
        assert_abs_diff_eq!(leg.distance_m, w.meridian_arc_diff(a.lat_rad, north.lat_rad), epsilon = 1e-8);
        let leg = rhumb_inverse(&w, &north, &a);
        assert_abs_diff_eq!(leg.course_rad, PI, epsilon = 1e-15);
        let east = GeoPoint::from_degrees(10.0, 21.0, 0.0);
        let leg = rhumb_inverse(&w, &a, &east);
        assert_abs_diff_eq!(leg.course_rad, PI / 2.0, epsilon = 1e-15);
        let parallel = w.prime_vertical_radius(a.lat_rad) * a.lat_rad.cos() * 1f64.to_radians();
        assert_abs_diff_eq!(leg.distance_m, parallel, epsilon = 1e-8);
        let same = rhumb_inverse(&w, &a, &a);
        assert_eq!((same.course_rad, same.distance_m), (0.0, 0.0));
    }

    #[test]
    fn across_the_antimeridian_goes_the_short_way() {
        let w = Ellipsoid::WGS84;
        let a = GeoPoint::from_degrees(-40.0, 179.5, 0.0);
        let b = GeoPoint::from_degrees(-40.0, -179.5, 0.0);
        let leg = rhumb_inverse(&w, &a, &b);
        assert_abs_diff_eq!(leg.course_rad, PI / 2.0, epsilon = 1e-15);
        assert!(leg.distance_m < 90_000.0, "{}", leg.distance_m);
        let back = rhumb_direct(&w, &a, leg.course_rad, leg.distance_m);
        assert!(matches!(back, Ok(p) if (p.lon_rad - b.lon_rad).abs() < 1e-14));
    }

    #[test]
    fn direct_refuses_to_pass_the_pole_and_bad_input() {
        let w = Ellipsoid::WGS84;
        let a = GeoPoint::from_degrees(89.0, 0.0, 0.0);
        assert_eq!(rhumb_direct(&w, &a, 0.1, 200_000.0), Err(RhumbError::PassesPole));
        assert_eq!(rhumb_direct(&w, &a, f64::NAN, 1.0), Err(RhumbError::InvalidInput));
        assert_eq!(rhumb_direct(&w, &GeoPoint::new(2.0, 0.0, 0.0), 0.0, 1.0), Err(RhumbError::InvalidInput));
    }

    #[test]
    fn near_east_west_is_continuous_with_parallel_sailing() {
        let w = Ellipsoid::WGS84;
        let a = GeoPoint::from_degrees(60.0, 5.0, 0.0);
        let exact = rhumb_inverse(&w, &a, &GeoPoint::from_degrees(60.0, 6.0, 0.0));
        let mut prev = exact.distance_m;
        for k in [-6, -8, -10, -12, -14] {
            let dlat = 10f64.powi(k);
            let leg = rhumb_inverse(&w, &a, &GeoPoint::from_degrees(60.0 + dlat, 6.0, 0.0));
            // Distance changes smoothly (no jump at the switch to parallel sailing).
            assert!((leg.distance_m - exact.distance_m).abs() < 1e-3, "{k}: {}", leg.distance_m);
            assert!(leg.course_rad < PI / 2.0);
            prev = prev.max(leg.distance_m);
        }
        assert!(prev.is_finite());
    }
}
