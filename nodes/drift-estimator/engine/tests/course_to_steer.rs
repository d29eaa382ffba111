//! Course to steer and speed over ground (seed 000 eq. 2, 3/5, 7–9; methods.md §4),
//! checked against the §4 numbers and against the vector sum.

use approx::assert_abs_diff_eq;
use drift_estimator_engine::{
    CourseToSteer, LeewayModel, ShipParticulars, SteerError, SteeringWind, course_to_steer, current_drift_angle,
    speed_over_ground, true_wind_from_apparent,
};
use std::f64::consts::PI;
use usv_navmath::angle::angle_diff;
use usv_navmath::units::{KNOT_MPS, deg_to_rad, knots_to_mps, mps_to_knots, rad_to_deg};

/// The example container ship of the planner's ship file (loaded).
fn container_leeway() -> LeewayModel {
    let ship = ShipParticulars {
        block_coefficient: 0.66,
        draught_m: 10.5,
        waterline_length_m: 183.0,
        windage_area_m2: 3000.0,
    };
    LeewayModel::from_ship(&ship, deg_to_rad(15.0), 1.0).expect("valid ship")
}

#[test]
fn methods_section_4_check() {
    // PU = 090°, V_w = 10 kn, current 1 kn setting 180° → β = 5.74°, steer 084.26°, V_g = 9.95 kn.
    let r = course_to_steer(
        deg_to_rad(90.0),
        knots_to_mps(10.0),
        deg_to_rad(180.0),
        knots_to_mps(1.0),
        &LeewayModel::none(),
        SteeringWind::Calm,
    )
    .expect("solution");
    println!(
        "§4: beta = {:.4}°, steer = {:.4}°, V_g = {:.4} kn",
        rad_to_deg(r.current_angle_rad),
        rad_to_deg(r.heading_rad),
        mps_to_knots(r.speed_over_ground_mps)
    );
    // β is the angle the current sets the ship to starboard of her water track: here
    // the current sets south = to starboard of 090°, so β > 0 and she steers to port of PU.
    assert_abs_diff_eq!(rad_to_deg(r.current_angle_rad), 5.74, epsilon = 0.01);
    assert_abs_diff_eq!(rad_to_deg(r.heading_rad), 84.26, epsilon = 0.01);
    assert_abs_diff_eq!(mps_to_knots(r.speed_over_ground_mps), 9.95, epsilon = 0.01);
    assert_eq!(r.leeway_rad, 0.0);
    // eq. 2 on its own, and eq. 7–9 (plus sign, angle to the water track) against the solution.
    let beta = current_drift_angle(deg_to_rad(90.0), 10.0, deg_to_rad(180.0), 1.0).expect("beta");
    assert_abs_diff_eq!(beta, r.current_angle_rad, epsilon = 1e-12);
    let vg = speed_over_ground(knots_to_mps(10.0), r.water_track_rad, PI, KNOT_MPS);
    assert_abs_diff_eq!(vg, r.speed_over_ground_mps, epsilon = 1e-12);
}

/// Rebuilds the ground velocity from the solution with the vector sum and the
/// leeway model at the solved heading, and checks it makes good the track.
fn verify_by_vectors(
    r: &CourseToSteer,
    track: f64,
    u: f64,
    set: f64,
    drift: f64,
    leeway: &LeewayModel,
    wind: SteeringWind,
) {
    let h = r.heading_rad;
    // The leeway the model gives at the solved heading and ground velocity.
    let alpha = match wind {
        SteeringWind::Calm => 0.0,
        SteeringWind::ApparentHeld { relative_from_rad, speed_mps } => {
            leeway.leeway_rad(relative_from_rad, speed_mps, u).unwrap_or(0.0)
        }
        SteeringWind::TrueOverGround { from_rad, speed_mps } => {
            // Apparent wind = true wind − ship's ground velocity (both as "towards" vectors).
            let to = from_rad + PI;
            let n = speed_mps * to.cos() - r.speed_over_ground_mps * track.cos();
            let e = speed_mps * to.sin() - r.speed_over_ground_mps * track.sin();
            let rel = e.atan2(n) + PI - h;
            leeway.leeway_rad(rel, n.hypot(e), u).unwrap_or(0.0)
        }
    };
    assert_abs_diff_eq!(alpha, r.leeway_rad, epsilon = 1e-9);
    // water = u·forward + u·tan α·starboard; ground = water + current.
    let (f_n, f_e) = (h.cos(), h.sin());
    let (s_n, s_e) = (-h.sin(), h.cos());
    let g_n = u * f_n + u * alpha.tan() * s_n + drift * set.cos();
    let g_e = u * f_e + u * alpha.tan() * s_e + drift * set.sin();
    let along = g_n * track.cos() + g_e * track.sin();
    let cross = -g_n * track.sin() + g_e * track.cos();
    assert!(cross.abs() < 1e-9, "cross-track ground speed {cross}");
    assert!(along > 0.0);
    assert_abs_diff_eq!(along, r.speed_over_ground_mps, epsilon = 1e-9);
    // eq. 7–9 with the speed along the water track and the angle to the water track.
    let vg = speed_over_ground(u / alpha.cos(), r.water_track_rad, set, drift);
    assert_abs_diff_eq!(vg, r.speed_over_ground_mps, epsilon = 1e-9);
    assert_abs_diff_eq!(angle_diff(r.water_track_rad, h), alpha, epsilon = 1e-9);
    assert_abs_diff_eq!(angle_diff(track, r.water_track_rad), r.current_angle_rad, epsilon = 1e-9);
}

/// (name, track °, u m/s, set °, drift m/s, leeway model, wind, expected heading ° or NaN).
type Case = (&'static str, f64, f64, f64, f64, LeewayModel, SteeringWind, f64);

#[test]
fn table_of_current_and_wind_cases() {
    let ship = container_leeway();
    let none = LeewayModel::none();
    let calm = SteeringWind::Calm;
    let true_wind =
        |from_deg: f64, mps: f64| SteeringWind::TrueOverGround { from_rad: deg_to_rad(from_deg), speed_mps: mps };
    // (name, track °, u m/s, set °, drift m/s, leeway model, wind, expected heading ° or NaN = only vector-checked)
    let cases: Vec<Case> = vec![
        ("head current", 0.0, 5.0, 180.0, 1.0, none, calm, 0.0),
        ("following current", 0.0, 5.0, 0.0, 1.0, none, calm, 0.0),
        // Current setting east (to starboard of 000°): steer to port, asin(0.2) = 11.537°.
        ("beam current to starboard", 0.0, 5.0, 90.0, 1.0, none, calm, 360.0 - 11.536_959),
        ("beam current to port", 0.0, 5.0, 270.0, 1.0, none, calm, 11.536_959),
        ("oblique current", 45.0, 4.0, 135.0 + 30.0, 1.5, none, calm, f64::NAN),
        ("across the 0/360 line", 350.0, 6.0, 80.0, 2.0, none, calm, f64::NAN),
        // Wind from starboard (east, on a northerly track) sets her to port: steer to starboard.
        ("wind from starboard", 0.0, 8.0, 0.0, 0.0, ship, true_wind(90.0, 12.0), f64::NAN),
        ("wind from port", 0.0, 8.0, 0.0, 0.0, ship, true_wind(270.0, 12.0), f64::NAN),
        (
            "wind held relative, starboard beam",
            0.0,
            8.0,
            0.0,
            0.0,
            ship,
            SteeringWind::ApparentHeld { relative_from_rad: deg_to_rad(90.0), speed_mps: 14.0 },
            f64::NAN,
        ),
        ("wind and current together", 120.0, 7.0, 200.0, 1.2, ship, true_wind(30.0, 15.0), f64::NAN),
        ("gale, leeway clamped", 0.0, 4.0, 90.0, 0.5, ship, true_wind(100.0, 30.0), f64::NAN),
    ];
    for (name, track_deg, u, set_deg, drift, model, wind, expected_deg) in cases {
        let (track, set) = (deg_to_rad(track_deg), deg_to_rad(set_deg));
        let r = course_to_steer(track, u, set, drift, &model, wind).unwrap_or_else(|e| panic!("{name}: {e}"));
        println!(
            "{name:36} steer {:7.3}°  beta {:7.3}°  alpha {:7.3}°  V_g {:6.3} m/s  ({} it.)",
            rad_to_deg(r.heading_rad),
            rad_to_deg(r.current_angle_rad),
            rad_to_deg(r.leeway_rad),
            r.speed_over_ground_mps,
            r.iterations
        );
        if expected_deg.is_finite() {
            assert!(angle_diff(r.heading_rad, deg_to_rad(expected_deg)).abs() < 1e-6, "{name}: {r:?}");
        }
        verify_by_vectors(&r, track, u, set, drift, &model, wind);
        match name {
            "head current" => assert_abs_diff_eq!(r.speed_over_ground_mps, 4.0, epsilon = 1e-12),
            "following current" => assert_abs_diff_eq!(r.speed_over_ground_mps, 6.0, epsilon = 1e-12),
            "wind from starboard" => {
                assert!(r.leeway_rad < -deg_to_rad(1.0), "set to port: {r:?}");
                assert!(angle_diff(r.heading_rad, track) > 0.0, "steers to starboard, into the wind");
            }
            "wind from port" => {
                assert!(r.leeway_rad > deg_to_rad(1.0), "set to starboard: {r:?}");
                assert!(angle_diff(r.heading_rad, track) < 0.0, "steers to port, into the wind");
            }
            "gale, leeway clamped" => assert_abs_diff_eq!(r.leeway_rad.abs(), deg_to_rad(15.0), epsilon = 1e-12),
            _ => {}
        }
    }
}

#[test]
fn no_solution_is_an_error_not_nan() {
    let none = LeewayModel::none();
    // Cross current stronger than the ship.
    let e = course_to_steer(0.0, 2.0, deg_to_rad(90.0), 2.5, &none, SteeringWind::Calm).unwrap_err();
    assert!(matches!(e, SteerError::CurrentExceedsSpeed { .. }), "{e}");
    // Head current stronger than the ship: no headway.
    let e = course_to_steer(0.0, 2.0, deg_to_rad(180.0), 2.5, &none, SteeringWind::Calm).unwrap_err();
    assert!(matches!(e, SteerError::NoHeadway { .. }), "{e}");
    // Oblique: cross component below the speed but the along-track component eats the rest.
    let e = course_to_steer(0.0, 2.0, deg_to_rad(150.0), 3.0, &none, SteeringWind::Calm).unwrap_err();
    assert!(matches!(e, SteerError::NoHeadway { .. } | SteerError::CurrentExceedsSpeed { .. }), "{e}");
    // Bad input.
    for (u, drift) in [(0.0, 1.0), (-1.0, 1.0), (f64::NAN, 1.0), (5.0, -1.0), (5.0, f64::INFINITY)] {
        let e = course_to_steer(0.0, u, 0.0, drift, &none, SteeringWind::Calm).unwrap_err();
        assert!(matches!(e, SteerError::InvalidInput(_)), "{e}");
    }
}

#[test]
fn true_and_apparent_wind_round_trip() {
    // Ship heading 030°, moving 8 m/s over ground on 035°, true wind from 300° at 12 m/s.
    let (h, cog, sog) = (deg_to_rad(30.0), deg_to_rad(35.0), 8.0);
    let (from, w) = (deg_to_rad(300.0), 12.0);
    // Apparent wind = true − ship velocity, as "towards" vectors.
    let to = from + PI;
    let (n, e) = (w * to.cos() - sog * cog.cos(), w * to.sin() - sog * cog.sin());
    let rel = e.atan2(n) + PI - h;
    let (from2, w2) = true_wind_from_apparent(h, rel, n.hypot(e), cog, sog);
    assert_abs_diff_eq!(angle_diff(from2, from), 0.0, epsilon = 1e-12);
    assert_abs_diff_eq!(w2, w, epsilon = 1e-12);
}
