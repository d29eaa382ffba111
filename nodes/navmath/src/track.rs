//! Cross-track error: THE one function the track controller and the
//! deviation alarm share (issue 4: "one sign convention for XTE, one function,
//! not two").
//!
//! Sign convention, once for the stack:
//!
//! ```text
//! // cross-track error (metres), +ve to STARBOARD of the track, -ve to port
//! // (ArduPilot writes "+ve to left of track" for its bearing error; we
//! //  follow the bridge convention of IEC 62065 / the rudder sign: starboard
//! //  positive, so a positive XTE needs a correction to port).
//! ```
//!
//! The leg is the rhumb line (loxodrome) from `from` to `to` on the ellipsoid,
//! the course the planner and the route use. Method:
//!
//! 1. The foot F of the perpendicular from the point P to the rhumb line is
//!    found by iterating on the distance s along the line: F(s) =
//!    [`rhumb_direct`] from `from`, and s += the along-course component of the
//!    exact vector F→P in the local NED frame at F ([`ned_between`], through
//!    ECEF). The rhumb line's geodesic curvature is ~tan φ/R, so each step
//!    shrinks the error by ~|XTE|·tan φ/R: two or three steps to 0.1 mm for a
//!    10 km offset, on legs of any length (the along-track distance is then
//!    the rhumb distance s, exact to the rhumb functions' ~1e-9 relative).
//! 2. The XTE is the across-course component at F, turned from the straight
//!    chord into an arc on the normal section perpendicular to the leg
//!    (radius ρ, 1/ρ = sin²C/M + cos²C/N, Euler): ρ·atan2(h, ρ − down). The
//!    chord alone would be short by h³/(6R²) (4 mm at 10 km, 4 m at 100 km);
//!    with the arc the remaining error is the normal-section/geodesic
//!    difference, well below a millimetre for XTE up to tens of kilometres.
//!
//! Why not a local NED frame at the leg's start only: on a 300 km leg the
//! tangent plane at the start is 7 km below the far end, and the rhumb line is
//! not straight in it (it curves by ~s²·tan φ/(2R), 4 km at 60°N). Why not
//! plain Mercator: conformal, but the scale changes along the leg, so an XTE
//! measured there needs the local scale anyway; the foot-point iteration
//! gives it exactly.
//!
//! Heights are ignored (every point is taken on the ellipsoid). Δλ is wrapped,
//! so legs across the 180° meridian work.

use crate::ellipsoid::Ellipsoid;
use crate::geodetic::{GeoPoint, ned_between};
use crate::rhumb::{rhumb_direct, rhumb_inverse};
use std::fmt;

/// Where a point is relative to a leg.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrackPosition {
    /// Cross-track error \[m\]: positive when the point is to STARBOARD of the
    /// track (right of the leg seen in its direction of travel), negative to
    /// port.
    pub xte_m: f64,
    /// Distance along the rhumb line from `from` to the foot of the
    /// perpendicular \[m\]; negative before `from`, above `leg_length_m` past
    /// `to`.
    pub along_track_m: f64,
    /// Length of the leg along the rhumb line \[m\], > 0.
    pub leg_length_m: f64,
    /// Rhumb course of the leg \[rad\], clockwise from true north, `[0, 2π)`.
    pub course_rad: f64,
}

impl TrackPosition {
    /// Distance still to sail along the leg to `to` \[m\] (negative past it).
    pub fn to_go_m(&self) -> f64 {
        self.leg_length_m - self.along_track_m
    }

    /// Fraction of the leg sailed: 0 abeam `from`, 1 abeam `to`.
    pub fn fraction(&self) -> f64 {
        self.along_track_m / self.leg_length_m
    }
}

/// Why a cross-track error could not be computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackError {
    /// A coordinate is NaN or infinite, or a latitude is beyond ±90°.
    InvalidInput,
    /// The leg is shorter than [`MIN_LEG_M`]: it has no direction.
    DegenerateLeg,
    /// The foot of the perpendicular would lie beyond a pole (a rhumb line
    /// spirals into the pole), or the iteration did not settle: the point is
    /// thousands of kilometres off a polar leg.
    NoFoot,
}

impl fmt::Display for TrackError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrackError::InvalidInput => write!(f, "non-finite coordinate or latitude beyond ±90°"),
            TrackError::DegenerateLeg => write!(f, "leg shorter than {MIN_LEG_M} m has no direction"),
            TrackError::NoFoot => write!(f, "no foot of the perpendicular on the rhumb line"),
        }
    }
}

impl std::error::Error for TrackError {}

/// Shortest leg that has a direction \[m\].
pub const MIN_LEG_M: f64 = 1e-3;

/// Along-track residual at which the foot iteration stops \[m\].
const FOOT_TOLERANCE_M: f64 = 1e-5;
const MAX_ITERATIONS: usize = 12;

/// Signed cross-track error (positive to STARBOARD), along-track distance and
/// course of `point` relative to the rhumb leg `from` → `to` on `ell`.
///
/// Exact to ~1e-4 m in XTE and along-track distance for XTE up to ~10 km on
/// legs of any length that keep away from the poles (see the module docs).
pub fn cross_track(
    ell: &Ellipsoid,
    from: &GeoPoint,
    to: &GeoPoint,
    point: &GeoPoint,
) -> Result<TrackPosition, TrackError> {
    if !(from.is_valid() && to.is_valid() && point.is_valid()) {
        return Err(TrackError::InvalidInput);
    }
    let from = GeoPoint::new(from.lat_rad, from.lon_rad, 0.0);
    let to = GeoPoint::new(to.lat_rad, to.lon_rad, 0.0);
    let point = GeoPoint::new(point.lat_rad, point.lon_rad, 0.0);
    let leg = rhumb_inverse(ell, &from, &to);
    if leg.distance_m.is_nan() || leg.distance_m < MIN_LEG_M {
        return Err(TrackError::DegenerateLeg);
    }
    let course = leg.course_rad;
    let (sc, cc) = course.sin_cos();
    let mut s = 0.0;
    let mut foot = from;
    for _ in 0..MAX_ITERATIONS {
        let ned = ned_between(ell, &foot, &point);
        let along = ned.x * cc + ned.y * sc;
        if !along.is_finite() {
            return Err(TrackError::NoFoot);
        }
        if along.abs() <= FOOT_TOLERANCE_M {
            let across = -ned.x * sc + ned.y * cc;
            let m = ell.meridian_radius(foot.lat_rad);
            let n = ell.prime_vertical_radius(foot.lat_rad);
            let rho = 1.0 / (sc * sc / m + cc * cc / n);
            let xte = across.signum() * rho * across.abs().atan2(rho - ned.z);
            return Ok(TrackPosition {
                xte_m: xte,
                along_track_m: s,
                leg_length_m: leg.distance_m,
                course_rad: course,
            });
        }
        s += along;
        foot = rhumb_direct(ell, &from, course, s).map_err(|_| TrackError::NoFoot)?;
    }
    Err(TrackError::NoFoot)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geodetic::offset_ned;
    use nalgebra::Vector3;

    /// The point `xte` metres to starboard (negative: port) of the point `s`
    /// metres along the leg, built with the rhumb and NED functions.
    fn offset_point(ell: &Ellipsoid, from: &GeoPoint, to: &GeoPoint, s: f64, xte: f64) -> GeoPoint {
        let leg = rhumb_inverse(ell, from, to);
        let foot = rhumb_direct(ell, from, leg.course_rad, s).unwrap();
        let (sc, cc) = leg.course_rad.sin_cos();
        let p = offset_ned(ell, &foot, &Vector3::new(-sc * xte, cc * xte, 0.0));
        GeoPoint::new(p.lat_rad, p.lon_rad, 0.0)
    }

    #[test]
    fn table_port_and_starboard_on_every_kind_of_leg() {
        let w = Ellipsoid::WGS84;
        // (name, from lat, lon, to lat, lon [deg], along [m], xte [m], expected course [deg] or NaN)
        type Case = (&'static str, f64, f64, f64, f64, f64, f64, f64);
        let table: [Case; 14] = [
            ("north leg, stbd = east", 10.0, 20.0, 11.0, 20.0, 50_000.0, 250.0, 0.0),
            ("north leg, port = west", 10.0, 20.0, 11.0, 20.0, 50_000.0, -250.0, 0.0),
            ("south leg, stbd = west", -30.0, 20.0, -31.0, 20.0, 10_000.0, 800.0, 180.0),
            ("east leg on 60N, stbd = south", 60.0, 5.0, 60.0, 7.0, 30_000.0, 120.0, 90.0),
            ("east leg on 60N, port", 60.0, 5.0, 60.0, 7.0, 30_000.0, -120.0, 90.0),
            ("west leg on 45S, stbd = north", -45.0, 10.0, -45.0, 8.0, 1_000.0, 55.0, 270.0),
            ("equator east, stbd = south", 0.0, 0.0, 0.0, 1.0, 5_000.0, 3_000.0, 90.0),
            ("across 180 eastwards", -40.0, 179.5, -40.2, -179.5, 40_000.0, 700.0, f64::NAN),
            ("across 180 eastwards, port", -40.0, 179.5, -40.2, -179.5, 40_000.0, -700.0, f64::NAN),
            ("across 180 westwards", 50.0, -179.8, 50.1, 179.7, 20_000.0, 90.0, f64::NAN),
            ("NE 300 km leg, northern", 46.0, 30.0, 48.0, 33.0, 290_000.0, -5_000.0, f64::NAN),
            ("SW 400 km leg, southern", -20.0, -5.0, -23.0, -7.0, 380_000.0, 9_000.0, f64::NAN),
            ("before the start", 10.0, 20.0, 11.0, 20.0, -2_000.0, 30.0, 0.0),
            ("past the end", 10.0, 20.0, 11.0, 20.0, 112_000.0, -30.0, 0.0),
        ];
        for (name, la1, lo1, la2, lo2, s, xte, course_deg) in table {
            let a = GeoPoint::from_degrees(la1, lo1, 0.0);
            let b = GeoPoint::from_degrees(la2, lo2, 0.0);
            let p = offset_point(&w, &a, &b, s, xte);
            let t = cross_track(&w, &a, &b, &p).unwrap();
            // offset_ned moves along the tangent plane; the surface arc to
            // that point is ρ·atan(h/ρ), shorter by ~h³/(3ρ²).
            let expected = xte - xte.powi(3) / (3.0 * 6.37e6f64.powi(2));
            assert!((t.xte_m - expected).abs() < 2e-3 + 1e-6 * xte.abs(), "{name}: xte {} vs {xte}", t.xte_m);
            assert_eq!(t.xte_m > 0.0, xte > 0.0, "{name}: sign");
            assert!((t.along_track_m - s).abs() < 2e-3 + 1e-6 * xte.abs(), "{name}: along {} vs {s}", t.along_track_m);
            if course_deg.is_finite() {
                assert!((t.course_rad.to_degrees() - course_deg).abs() < 1e-9, "{name}: course");
            }
            assert!((t.to_go_m() - (t.leg_length_m - s)).abs() < 1e-2, "{name}");
        }
    }

    #[test]
    fn independent_references_meridian_and_equator() {
        let w = Ellipsoid::WGS84;
        // On the equator going east, a point due south is at the meridian arc.
        let a = GeoPoint::from_degrees(0.0, 0.0, 0.0);
        let b = GeoPoint::from_degrees(0.0, 2.0, 0.0);
        for dlat in [-0.01f64, 0.005, -0.5, 0.9] {
            let p = GeoPoint::from_degrees(dlat, 1.0, 0.0);
            let t = cross_track(&w, &a, &b, &p).unwrap();
            let arc = w.meridian_arc(dlat.to_radians());
            assert!((t.xte_m + arc).abs() < 1e-3 + 2e-6 * arc.abs(), "{dlat}: {} vs {}", t.xte_m, -arc);
        }
        // Going north along a meridian, a point a little east is to starboard
        // by the parallel arc N·cos φ·Δλ (the geodesic differs by < 1 µm here).
        let a = GeoPoint::from_degrees(50.0, 3.0, 0.0);
        let b = GeoPoint::from_degrees(51.0, 3.0, 0.0);
        let p = GeoPoint::from_degrees(50.5, 3.01, 0.0);
        let t = cross_track(&w, &a, &b, &p).unwrap();
        let lat = 50.5f64.to_radians();
        let parallel = w.prime_vertical_radius(lat) * lat.cos() * 0.01f64.to_radians();
        assert!((t.xte_m - parallel).abs() < 1e-3, "{} vs {parallel}", t.xte_m);
        // The perpendicular from P meets the meridian north of P's parallel
        // (a parallel is not a geodesic): by d²·tan φ/(2N), 4.7 cm here.
        let lift = parallel.powi(2) * lat.tan() / (2.0 * w.prime_vertical_radius(lat));
        let along = w.meridian_arc_diff(50f64.to_radians(), lat) + lift;
        assert!((t.along_track_m - along).abs() < 1e-3, "{} vs {along}", t.along_track_m);
        // Same point, leg reversed: same size, port.
        let r = cross_track(&w, &b, &a, &p).unwrap();
        assert!((r.xte_m + t.xte_m).abs() < 1e-6);
    }

    #[test]
    fn on_the_line_is_zero_and_bad_input_is_an_error() {
        let w = Ellipsoid::WGS84;
        let a = GeoPoint::from_degrees(-33.0, 151.0, 0.0);
        let b = GeoPoint::from_degrees(-34.0, 152.5, 0.0);
        let leg = rhumb_inverse(&w, &a, &b);
        let mid = rhumb_direct(&w, &a, leg.course_rad, 0.5 * leg.distance_m).unwrap();
        let t = cross_track(&w, &a, &b, &mid).unwrap();
        assert!(t.xte_m.abs() < 1e-4 && (t.fraction() - 0.5).abs() < 1e-9, "{t:?}");
        assert_eq!(cross_track(&w, &a, &a, &mid), Err(TrackError::DegenerateLeg));
        let nan = GeoPoint::new(f64::NAN, 0.0, 0.0);
        assert_eq!(cross_track(&w, &a, &b, &nan), Err(TrackError::InvalidInput));
        let beyond = GeoPoint::new(2.0, 0.0, 0.0);
        assert_eq!(cross_track(&w, &beyond, &b, &mid), Err(TrackError::InvalidInput));
    }
}
