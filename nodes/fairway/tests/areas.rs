//! Queries against hand-built areas, with hand-worked distances.

mod common;

use approx::assert_abs_diff_eq;
use common::*;
use std::f64::consts::{FRAC_PI_2, PI};
use usv_fairway::{FairwayMap, Water};
use usv_navmath::Ellipsoid;
use usv_navmath::rhumb::rhumb_inverse;

fn map(features: &[String]) -> FairwayMap {
    match FairwayMap::parse(&collection(features), "test") {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    }
}

/// A channel 200 m wide (east −100 … 100 m), 2 km long, with a notch: a
/// bite out of its eastern edge 40 m deep, 60 m long (north 300 … 360 m).
fn notched_channel() -> FairwayMap {
    let outline = vec![
        (-1000.0, -100.0),
        (-1000.0, 100.0),
        (300.0, 100.0),
        (330.0, 60.0),
        (360.0, 100.0),
        (1000.0, 100.0),
        (1000.0, -100.0),
    ];
    map(&[feature("fairway", "channel", &[ring(&outline)])])
}

#[test]
fn point_in_area_and_distance_to_the_edge() {
    let m = notched_channel();
    // (north, east, navigable, clearance): hand-worked.
    let cases = [
        (0.0, 0.0, true, 100.0),
        (0.0, 70.0, true, 30.0),
        (0.0, -95.0, true, 5.0),
        (0.0, 120.0, false, -20.0),
        // The notch's apex at (330, 60): 10 m east of it is outside by the
        // distance to the notch's sides (slopes 40 in 30: 10·30/50 = 6 m).
        (330.0, 70.0, false, -6.0),
        (330.0, 50.0, true, 10.0),
        (-1000.0 - 30.0, 0.0, false, -30.0),
    ];
    for (n, e, navigable, clearance) in cases {
        let p = at(n, e);
        assert_eq!(m.is_navigable(&p), navigable, "({n}, {e})");
        let c = m.clearance(&p);
        assert_abs_diff_eq!(c.clearance_m, clearance, epsilon = 1e-3);
        assert_abs_diff_eq!(m.distance_to_edge_m(&p), clearance.abs(), epsilon = 1e-3);
        assert_eq!(c.water == Water::Navigable, navigable);
        assert_eq!(c.area, Some(0));
    }
}

/// Both ends of the chord are inside, 7 m from the notch's sides; between
/// them the chord runs 15 m into the notch and back. Sampling the ends alone
/// would pass it.
#[test]
fn a_chord_out_and_back_between_its_ends_is_caught() {
    let m = notched_channel();
    let (a, b) = (at(310.0, 75.0), at(350.0, 75.0));
    for p in [a, b] {
        assert!(m.is_navigable(&p));
        // (10, −25) from the notch's corner across its side (30, −40)/50.
        assert_abs_diff_eq!(m.clearance(&p).clearance_m, 7.0, epsilon = 1e-3);
    }
    let crossings = m.segment_crossings(&a, &b);
    println!("{crossings:?}");
    assert_eq!(crossings.len(), 2, "out and back");
    // The notch's sides cross east 75 m at north 300 + 30·25/40 = 318.75 m
    // and 360 − 18.75 = 341.25 m: fractions 0.21875 and 0.78125.
    assert_abs_diff_eq!(crossings[0].fraction, 0.21875, epsilon = 1e-6);
    assert_abs_diff_eq!(crossings[1].fraction, 0.78125, epsilon = 1e-6);
    let c = m.segment_clearance(&a, &b);
    assert_eq!(c.water, Water::OutsideFairways);
    // Deepest at the middle (north 330): 15 m east of the apex's line…
    // the distance to the notch's sides is 15·30/50 = 9 m.
    assert_abs_diff_eq!(c.clearance_m, -9.0, epsilon = 0.05);
    assert_abs_diff_eq!(c.fraction, 0.5, epsilon = 0.02);
    // West of the notch the same chord stays inside: its least clearance is
    // exact, the distance from the notch's apex to the chord (at east 50 m).
    let c = m.segment_clearance(&at(310.0, 50.0), &at(350.0, 50.0));
    assert_abs_diff_eq!(c.clearance_m, 10.0, epsilon = 1e-6);
    assert_abs_diff_eq!(c.fraction, 0.5, epsilon = 1e-6);
}

/// A square no-go area turned 45°, its corner 2 m across a track, between
/// two points 37 m apart, each outside it and 11.7 m from its sides.
#[test]
fn a_chord_over_the_corner_of_a_no_go_area_is_caught() {
    let s = 50.0 / 2f64.sqrt();
    // Corner at east −2 m (2 m to the west of a northbound track).
    let diamond = vec![(0.0, -2.0), (s, -2.0 + s), (0.0, -2.0 + 2.0 * s), (-s, -2.0 + s)];
    let m = map(&[feature("no_go", "pier head", &[ring(&diamond)])]);
    let (a, b) = (at(-18.5, 0.0), at(18.5, 0.0));
    for p in [a, b] {
        assert!(m.is_navigable(&p));
        // 16.5/√2 from the pier's nearer side.
        assert_abs_diff_eq!(m.clearance(&p).clearance_m, 16.5 / 2f64.sqrt(), epsilon = 1e-3);
    }
    let c = m.segment_clearance(&a, &b);
    assert_eq!(c.water, Water::NoGo(0));
    // The deepest point of the chord in the corner is at north 0, 2 m in:
    // 2·sin 45° from the sides.
    assert_abs_diff_eq!(c.clearance_m, -(2.0f64.sqrt()), epsilon = 0.05);
    assert_eq!(m.segment_crossings(&a, &b).len(), 2);
    // Open water around: nothing bounds it to the west but the pier,
    // heading north.
    let (port, starboard) = m.edges_across(&at(-30.0, 0.0), 0.0).unwrap_or((0.0, 0.0));
    assert!(port.is_infinite());
    assert!(starboard > 0.0 && starboard.is_finite());
}

#[test]
fn the_cross_section_of_a_straight_channel() {
    let m = map(&[feature("fairway", "straight", &[ring(&rect(-2000.0, 2000.0, -60.0, 90.0))])]);
    let p = at(0.0, 0.0);
    // (course °, port m, starboard m): northbound port is west.
    // At 30° the normal meets the edges obliquely: 60/cos 30°, 90/cos 30°.
    let oblique = 30f64.to_radians().cos();
    for (course, port, starboard) in [(0.0, 60.0, 90.0), (180.0, 90.0, 60.0), (30.0, 60.0 / oblique, 90.0 / oblique)] {
        let c = f64::to_radians(course);
        let (pt, sb) = m.edges_across(&p, c).unwrap_or((f64::NAN, f64::NAN));
        assert_abs_diff_eq!(pt, port, epsilon = 1e-3);
        assert_abs_diff_eq!(sb, starboard, epsilon = 1e-3);
    }
    // Heading east the normal runs along the channel: 2 km to the ends.
    let (pt, sb) = m.edges_across(&p, FRAC_PI_2).unwrap_or((f64::NAN, f64::NAN));
    assert_abs_diff_eq!(pt, 2000.0, epsilon = 1e-2);
    assert_abs_diff_eq!(sb, 2000.0, epsilon = 1e-2);
    // Outside, or with a broken course or position: no cross-section.
    assert_eq!(m.edges_across(&at(0.0, 100.0), 0.0), None);
    assert_eq!(m.edges_across(&p, f64::NAN), None);
    assert_eq!(m.edges_across(&usv_navmath::GeoPoint::new(f64::NAN, 0.0, 0.0), PI), None);
}

/// The plane's lengths against the ellipsoid: far out in a 60 km area, a
/// point's distance to the edge against the rhumb-line distance (for 500 m
/// within nanometres of the geodesic) to the nearest edge point.
#[test]
fn the_projection_error_stays_within_its_stated_bound() {
    let m = map(&[feature("fairway", "wide", &[ring(&rect(-30_000.0, 30_000.0, -30_000.0, 30_000.0))])]);
    let bound = m.scale_error_bound();
    println!("radius {:.0} m, bound {bound:.3e}", m.radius_m());
    // ρ ≈ 42.4 km: ρ²/(2R²) ≈ 2.2e-5.
    assert!(bound > 1e-5 && bound < 3e-5, "{bound}");
    let ell = Ellipsoid::WGS84;
    // (position, the nearest point of the edge), metres north and east.
    let cases = [
        ((29_500.0, 0.0), (30_000.0, 0.0)),
        ((0.0, -29_500.0), (0.0, -30_000.0)),
        ((29_500.0, 29_000.0), (30_000.0, 29_000.0)),
    ];
    for ((n, e), (edge_n, edge_e)) in cases {
        let p = at(n, e);
        let c = m.clearance(&p);
        let edge_point = at(edge_n, edge_e);
        let true_m = rhumb_inverse(&ell, &p, &edge_point).distance_m;
        let rel = (c.clearance_m - true_m).abs() / true_m;
        println!("({n}, {e}): plane {:.4} m, ellipsoid {true_m:.4} m, relative {rel:.2e}", c.clearance_m);
        assert!(rel <= bound, "{rel} > {bound}");
    }
}
