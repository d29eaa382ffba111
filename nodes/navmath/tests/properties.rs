//! Property tests: round trips of the exact transforms and agreement of the
//! small-offset method within its stated error.

use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};
use usv_navmath::angle::angle_diff;
use usv_navmath::geodetic::{ecef_to_geodetic, geodetic_to_ecef, ned_between, offset_ned, offset_ned_mn};
use usv_navmath::rhumb::{RhumbError, rhumb_direct, rhumb_inverse};
use usv_navmath::{Ellipsoid, GeoPoint};

use nalgebra::Vector3;

fn ellipsoid() -> impl Strategy<Value = Ellipsoid> {
    prop_oneof![Just(Ellipsoid::WGS84), Just(Ellipsoid::KRASOVSKY_1940), Just(Ellipsoid::GRS80)]
}

/// Ground distance [m] between two nearby points, for comparing positions.
fn ground_error_m(ell: &Ellipsoid, a: &GeoPoint, b: &GeoPoint) -> f64 {
    ned_between(ell, a, b).norm()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn ecef_round_trip(ell in ellipsoid(), lat in -FRAC_PI_2..=FRAC_PI_2, lon in -PI..PI, alt in -10_000.0..1_000_000.0f64) {
        let p = GeoPoint::new(lat, lon, alt);
        let x = geodetic_to_ecef(&ell, &p);
        let q = ecef_to_geodetic(&ell, &x);
        let y = geodetic_to_ecef(&ell, &q);
        prop_assert!((x - y).norm() < 1e-8, "{p:?} -> {q:?}: {:e} m", (x - y).norm());
        prop_assert!((q.alt_m - alt).abs() < 1e-8, "{p:?} -> {q:?}");
        prop_assert!((q.lat_rad - lat).abs() < 2e-15, "{p:?} -> {q:?}");
        // Longitude is arbitrary at the poles.
        if lat.abs() < FRAC_PI_2 - 1e-9 {
            prop_assert!(angle_diff(q.lon_rad, lon).abs() * lat.cos() < 2e-15, "{p:?} -> {q:?}");
        }
    }

    #[test]
    fn offset_then_between_is_identity(ell in ellipsoid(), lat in -1.55..1.55f64, lon in -PI..PI, alt in -100.0..100.0f64,
                                       n in -10_000.0..10_000.0f64, e in -10_000.0..10_000.0f64, d in -100.0..100.0f64) {
        let p = GeoPoint::new(lat, lon, alt);
        let v = Vector3::new(n, e, d);
        let q = offset_ned(&ell, &p, &v);
        let back = ned_between(&ell, &p, &q);
        prop_assert!((back - v).norm() < 1e-8, "{p:?} {v:?}: {back:?}");
    }

    /// The seeds' M/N method within 1 mm of the exact offset at 50 m up to
    /// ±70° (its error is ≈ d²·tan φ/(2N): 0.54 mm at 70°, 1.1 mm at 80°).
    #[test]
    fn small_offset_method_within_1mm_at_50m(ell in ellipsoid(), lat in -1.2217..1.2217f64, lon in -PI..PI,
                                             bearing in 0.0..(2.0 * PI), alt in -50.0..50.0f64) {
        let p = GeoPoint::new(lat, lon, alt);
        let v = Vector3::new(50.0 * bearing.cos(), 50.0 * bearing.sin(), 0.0);
        let exact = offset_ned(&ell, &p, &v);
        let mn = offset_ned_mn(&ell, &p, &v);
        let err = ground_error_m(&ell, &exact, &mn);
        prop_assert!(err < 1e-3, "{p:?} bearing {bearing}: {err:e} m");
        let model = 2500.0 * lat.tan().abs() / (2.0 * ell.prime_vertical_radius(lat)) + 2500.0 / (2.0 * ell.a_m);
        prop_assert!(err < 1.2 * model + 1e-6, "{p:?}: {err:e} m vs model {model:e} m");
    }

    /// inverse∘direct and direct∘inverse for legs from 1 cm to 2000 km.
    #[test]
    fn rhumb_round_trips(ell in ellipsoid(), lat in -1.48..1.48f64, lon in -PI..PI, course in 0.0..(2.0 * PI),
                         log_s in -2.0..6.3f64) {
        let from = GeoPoint::new(lat, lon, 0.0);
        let s = 10f64.powf(log_s);
        match rhumb_direct(&ell, &from, course, s) {
            Err(RhumbError::PassesPole) => {}
            Err(e) => prop_assert!(false, "{e}"),
            Ok(to) => {
                // A leg spanning more than 180° of longitude is, by the
                // convention of rhumb_inverse, measured the other way round.
                // Δλ = s·sin C/(N cos φ at some latitude between the ends).
                let parallel = |p: &GeoPoint| ell.prime_vertical_radius(p.lat_rad) * p.lat_rad.cos();
                prop_assume!((s * course.sin()).abs() / parallel(&from).min(parallel(&to)) < PI - 1e-6);
                let leg = rhumb_inverse(&ell, &from, &to);
                prop_assert!((leg.distance_m - s).abs() < 1e-8 * s.max(1.0), "{from:?} {course} {s}: {leg:?}");
                // The course is defined to ~1e-8 m / s by the end point's rounding.
                prop_assert!(angle_diff(leg.course_rad, course).abs() < 1e-12 + 2e-8 / s, "{from:?} {course} {s}: {leg:?}");
                let again = rhumb_direct(&ell, &from, leg.course_rad, leg.distance_m);
                prop_assert!(matches!(again, Ok(p) if ground_error_m(&ell, &p, &to) < 1e-7), "{again:?} vs {to:?}");
            }
        }
    }

    #[test]
    fn rhumb_inverse_is_finite_and_antisymmetric(lat1 in -1.5..1.5f64, lon1 in -PI..PI, lat2 in -1.5..1.5f64, lon2 in -PI..PI) {
        let w = Ellipsoid::WGS84;
        let a = GeoPoint::new(lat1, lon1, 0.0);
        let b = GeoPoint::new(lat2, lon2, 0.0);
        let ab = rhumb_inverse(&w, &a, &b);
        let ba = rhumb_inverse(&w, &b, &a);
        prop_assert!(ab.course_rad.is_finite() && ab.distance_m.is_finite() && ab.distance_m >= 0.0);
        prop_assert!((ab.distance_m - ba.distance_m).abs() <= 1e-9 * ab.distance_m.max(1.0));
        // Reverse course differs by π, except for a leg of exactly 180° of longitude.
        if angle_diff(lon2, lon1).abs() < PI - 1e-9 {
            prop_assert!((angle_diff(ab.course_rad, ba.course_rad).abs() - PI).abs() < 1e-9);
        }
    }
}

/// Where the M/N method stops being within 1 mm at 50 m: the error at the
/// worst bearing (east–west) against latitude.
#[test]
fn small_offset_method_error_by_latitude() {
    let w = Ellipsoid::WGS84;
    let mut rows = Vec::new();
    for lat_deg in [0.0, 30.0, 45.0, 60.0, 70.0, 75.0, 77.0, 80.0, 85.0] {
        let p = GeoPoint::new(f64::to_radians(lat_deg), 0.3, 0.0);
        let v = Vector3::new(0.0, 50.0, 0.0);
        let err = ground_error_m(&w, &offset_ned(&w, &p, &v), &offset_ned_mn(&w, &p, &v));
        rows.push((lat_deg, err));
    }
    println!(
        "M/N method error at 50 m east: {}",
        rows.iter().map(|(l, e)| format!("{l}°: {:.2} mm", e * 1e3)).collect::<Vec<_>>().join(", ")
    );
    for (lat, err) in rows {
        assert_eq!(err < 1e-3, lat < 78.0, "{lat}: {err}");
    }
}
