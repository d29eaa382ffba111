//! Properties of the cross-section: a position moved along the normal of
//! its course by x is x nearer the edge on one side and x farther on the
//! other, for random (star-shaped, so simple) fairways.

mod common;

use common::*;
use nalgebra::Vector3;
use proptest::prelude::*;
use usv_fairway::FairwayMap;
use usv_navmath::geodetic::{ned_between, ned_to_ecef_rotation, offset_ned};
use usv_navmath::{Ellipsoid, GeoPoint};

/// A star-shaped ring: radii at evenly spread bearings.
fn star(radii: &[f64]) -> Vec<(f64, f64)> {
    let n = radii.len() as f64;
    radii
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let a = std::f64::consts::TAU * i as f64 / n;
            (r * a.cos(), r * a.sin())
        })
        .collect()
}

/// `p` moved `x` metres to starboard of `course_rad` (straight in space),
/// on the surface, and the course there that points the same way.
fn moved(p: &GeoPoint, course_rad: f64, x: f64) -> (GeoPoint, f64) {
    let ell = Ellipsoid::WGS84;
    let (s, c) = course_rad.sin_cos();
    let starboard = Vector3::new(-s, c, 0.0);
    let mut q = offset_ned(&ell, p, &(starboard * x));
    q.alt_m = 0.0;
    let ahead_ecef = ned_to_ecef_rotation(p) * Vector3::new(c, s, 0.0);
    let ahead_at_q = ned_to_ecef_rotation(&q).inverse() * ahead_ecef;
    (q, ahead_at_q.y.atan2(ahead_at_q.x))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn moving_along_the_normal_moves_the_edges_by_as_much(
        radii in prop::collection::vec(200.0f64..1500.0, 5..12),
        start in (-150.0f64..150.0, -150.0f64..150.0),
        course_deg in 0.0f64..360.0,
        frac in -0.98f64..0.98,
    ) {
        let m = FairwayMap::parse(&collection(&[feature("fairway", "star", &[ring(&star(&radii))])]), "star").unwrap();
        let p = at(start.0, start.1);
        prop_assume!(m.is_navigable(&p));
        let course = course_deg.to_radians();
        let (port, starboard) = m.edges_across(&p, course).unwrap();
        prop_assert!(port > 0.0 && starboard > 0.0 && port.is_finite() && starboard.is_finite());
        // Anywhere on the open stretch between the two edges.
        let x = if frac >= 0.0 { frac * starboard } else { frac * port };
        let (q, course_q) = moved(&p, course, x);
        let (port_q, starboard_q) = m.edges_across(&q, course_q).unwrap();
        let tol = 1e-4 + 1e-6 * x.abs();
        prop_assert!((port_q - (port + x)).abs() < tol, "port {port} → {port_q}, x {x}");
        prop_assert!((starboard_q - (starboard - x)).abs() < tol, "starboard {starboard} → {starboard_q}, x {x}");
        // The channel's width B_k across this course is the same anywhere on it.
        prop_assert!(((port_q + starboard_q) - (port + starboard)).abs() < 2.0 * tol);
    }

    #[test]
    fn in_a_straight_channel_the_distance_to_the_nearer_edge_moves_by_x(
        half_width in 20.0f64..300.0,
        across in -0.95f64..0.95,
        x_frac in -0.9f64..0.9,
        along in -3000.0f64..3000.0,
    ) {
        let m = FairwayMap::parse(
            &collection(&[feature("fairway", "straight", &[ring(&rect(-5000.0, 5000.0, -half_width, half_width))])]),
            "straight",
        ).unwrap();
        let e = across * half_width;
        let p = at(along, e);
        // Towards the nearer edge (east if e > 0), staying on its side of the centre line.
        let towards_east = e > 0.0;
        let room = half_width - e.abs();
        let x = x_frac.abs() * e.abs().min(room).max(0.0) * x_frac.signum();
        let q = at(along, if towards_east { e + x } else { e - x });
        let d_p = m.distance_to_edge_m(&p);
        let d_q = m.distance_to_edge_m(&q);
        let moved_m = ned_between(&Ellipsoid::WGS84, &p, &q).norm();
        prop_assert!((moved_m - x.abs()).abs() < 1e-4);
        prop_assert!((d_q - (d_p - x)).abs() < 1e-4 + 1e-6 * x.abs(), "d {d_p} → {d_q}, x {x}");
    }
}
