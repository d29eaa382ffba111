//! Seed 001 Table 3: "Safmarine Nuba" entering Chornomorsk, Fishing Port 8.

mod common;

use approx::assert_abs_diff_eq;
use planner_engine::plan::{FitProblem, PlanError, PlanSettings, rudder_for_turn};
use planner_engine::{load_route, plan};
use usv_navmath::Ellipsoid;
use usv_navmath::angle::angle_diff;
use usv_navmath::rhumb::rhumb_inverse;

fn route() -> planner_engine::Route {
    match load_route(&common::crate_dir().join("tests/data/chornomorsk_table3.csv")) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn leg_courses_turn_angles_and_rudder() {
    let r = route();
    let w = &r.waypoints;
    let courses: Vec<f64> = (1..4)
        .map(|i| rhumb_inverse(&Ellipsoid::WGS84, &w[i - 1].position, &w[i].position).course_rad.to_degrees())
        .collect();
    println!("courses {courses:?}");
    // From the rounded coordinates the table prints (the seed's own 288.5°,
    // 345.7°, 20.8° do not follow from them; see methods.md §7).
    for (got, want) in courses.iter().zip([288.1, 345.8, 19.1]) {
        assert_abs_diff_eq!(*got, want, epsilon = 0.05);
    }
    let turns: Vec<f64> =
        (0..2).map(|i| angle_diff(courses[i + 1].to_radians(), courses[i].to_radians()).to_degrees()).collect();
    println!("turn angles {turns:?}");
    assert_abs_diff_eq!(turns[0], 57.7, epsilon = 0.1);
    assert_abs_diff_eq!(turns[1], 33.3, epsilon = 0.1);
    // Eq. 8: both are 30°–60° turns, 10° rudder; so are the seed's own 57.2°
    // and 35.1°, so the rudder choice is the paper's.
    for t in turns.iter().chain([57.2, 35.1].iter()) {
        assert_abs_diff_eq!(rudder_for_turn(t.abs().to_radians()).to_degrees(), 10.0, epsilon = 1e-12);
    }
    // And the boundaries of eq. 8.
    for (t, rudder) in [(29.9, 5.0), (30.0, 10.0), (60.0, 10.0), (60.1, 15.0), (5.0, 5.0), (120.0, 15.0)] {
        assert_abs_diff_eq!(rudder_for_turn(f64::to_radians(t)).to_degrees(), rudder, epsilon = 1e-12);
    }
}

/// With the example 183 m container ship the approach does not fit, and the
/// plan says where and by how much — physically, because the legs are short
/// for this ship: with 10° rudder her steady turning radius is about 730 m
/// (4 L) and her turn lags the rudder by T1 + T2 ≈ 37 s (≈ 300 m at 15.9 kn,
/// the same distance at any speed). The 57.7° turn at WP 1 ends about 530 m
/// past WP 1 and the 33.3° turn at WP 2 needs its wheel-over about 460 m
/// before WP 2: 990 m of a 784 m leg. The last leg (235 m, 1.3 L) cannot hold
/// the end of that turn, nor the 620 m of slow ahead → half astern. Seed 001
/// itself keeps rudder ≤ 15° and sends for a tug where that is not enough.
#[test]
fn with_the_example_ship_the_turn_at_wp2_and_the_braking_do_not_fit() {
    let ship = common::example_ship();
    for draught in [10.5, 8.5, 6.5] {
        let settings = PlanSettings { draught_m: Some(draught), ..PlanSettings::default() };
        let err = match plan(&route(), &ship, &settings) {
            Ok(_) => panic!("the Chornomorsk approach should not fit a 183 m ship at {draught} m"),
            Err(e) => e,
        };
        println!("draught {draught} m:\n{err}");
        let PlanError::DoesNotFit { problems } = &err else { panic!("unexpected error {err}") };
        assert_eq!(problems.len(), 3, "{problems:#?}");
        // The turn at WP 1 fits its leg from WP 0 (2.2 km); nothing names it
        // as not fitting.
        assert!(!problems.iter().any(|p| matches!(p, FitProblem::TurnDoesNotFit { wp, .. } if wp == "1")));
        match &problems[0] {
            FitProblem::TurnDoesNotFit {
                wp,
                leg_from_wp,
                previous_turn,
                previous_end_m,
                wheel_over_distance_m,
                leg_length_m,
                ..
            } => {
                assert_eq!((wp.as_str(), leg_from_wp.as_str(), *previous_turn), ("2", "1", true));
                assert!(previous_end_m + wheel_over_distance_m > *leg_length_m);
                // Not a near miss: at least 100 m short at any draught.
                assert!(previous_end_m + wheel_over_distance_m - leg_length_m > 100.0);
            }
            p => panic!("first problem {p:?}"),
        }
        assert!(
            matches!(&problems[1], FitProblem::EndOfTurnBeyondLeg { wp, next_wp, .. } if wp == "2" && next_wp == "3")
        );
        assert!(matches!(&problems[2], FitProblem::BrakingDoesNotFit { wp, .. } if wp == "3"));
        // The message names the waypoints.
        let text = err.to_string();
        assert!(text.contains("turn at WP 2") && text.contains("WP 3"), "{text}");
    }
}

#[test]
fn the_first_turn_alone_plans_and_is_physically_sized() {
    let ship = common::example_ship();
    let mut r = route();
    r.waypoints.truncate(3);
    let settings = PlanSettings { draught_m: Some(10.5), braking: None, ..PlanSettings::default() };
    let p = match plan(&r, &ship, &settings) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(p.turns.len(), 1);
    let t = &p.turns[0];
    println!(
        "WP 1: turn {:.1}°, rudder {:.0}°, Δt1 {:.1} s, Δt2 {:.1} s, τ {:.1} s, ΔK1 {:.1}°, ΔK2 {:.1}°, advance {:.0} m, \
         transfer {:.0} m, wheel-over {:.0} m before, end {:.0} m after, speed {:.2} → {:.2} kn",
        t.turn_rad.to_degrees(),
        t.rudder_rad.to_degrees(),
        t.dt1_s,
        t.dt2_s,
        t.tau_s,
        t.dk1_rad.to_degrees(),
        t.dk2_rad.to_degrees(),
        t.advance_m,
        t.transfer_m,
        t.wheel_over_distance_m,
        t.end_of_turn_distance_m,
        t.approach_speed_mps / 0.514444,
        t.end_speed_mps / 0.514444,
    );
    assert_eq!(t.wp, "1");
    assert_abs_diff_eq!(t.rudder_rad.to_degrees(), 10.0, epsilon = 1e-12);
    // The steady radius bounds the geometry from below: an instantaneous
    // circle of radius R would need R·tan(Θ/2) either side of the waypoint;
    // the lag of the ship's response only moves the turn further out.
    let radius = 1.0 / (t.model.a_omega_rad_s / t.approach_speed_mps);
    let tangent = radius * (0.5 * t.turn_rad.abs()).tan();
    println!("steady radius {radius:.0} m, tangent length {tangent:.0} m");
    assert!((700.0..760.0).contains(&radius), "{radius}");
    assert!(t.wheel_over_distance_m > tangent && t.end_of_turn_distance_m > 0.9 * tangent);
    assert!(t.wheel_over_distance_m < 2.0 * tangent);
    // Speed loss at 10° rudder (seed 001 eq. 2): V̄ = 1 − 0.056·10/Φ.
    assert!(t.steady_speed_ratio > 0.8 && t.steady_speed_ratio < 0.9, "{}", t.steady_speed_ratio);
    assert!(t.end_speed_mps < t.approach_speed_mps);
    // Plane turn against ellipsoidal legs: centimetres over a kilometre.
    assert!(t.closure_m < 0.25, "closure {} m", t.closure_m);
}
