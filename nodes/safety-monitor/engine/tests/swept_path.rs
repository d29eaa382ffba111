//! The swept path: the strip of a hull on a straight course and in a turn
//! against hand-worked figures, the outline from the CG reducer's hull
//! points or the parameters, the live margins to a channel's edges raised
//! and cleared with hysteresis, and the prediction over the next turn of a
//! hand-built plan and of a plan made by the planner.

mod common;

use common::*;
use planner_engine::geometry::LegGeometry;
use planner_engine::plan::{PlanSettings, plan};
use planner_engine::route::{LegSpec, Route, Waypoint};
use planner_engine::{Ship, wire};
use safety_monitor_engine::swept::turn_drift_angle;
use safety_monitor_engine::{Engine, HullOutline, ID_SWEPT_PATH, Input, Params, Rejection, swept_path_turn_id};
use usv_msgs::usv::{Alert, Trajectory};
use usv_navmath::rhumb::rhumb_direct;

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b}");
}

/// The test ship: 200 m × 32 m, CG at mid-length.
fn ship_params() -> Params {
    let mut p = Params::default();
    p.swept_path.hull.length_m = 200.0;
    p.swept_path.hull.beam_m = 32.0;
    p.swept_path.hull.bow_forward_of_cg_m = 100.0;
    p
}

#[test]
fn straight_course_extents_against_hand_values() {
    // (stern x, bow x, beam, drift °) → (port, starboard) [m]: a point
    // (x, y) lies −x·sin γ + y·cos γ to starboard of the track.
    let s10 = 10f64.to_radians().sin();
    let c10 = 10f64.to_radians().cos();
    let cases = [
        (-100.0, 100.0, 32.0, 0.0, (16.0, 16.0)),
        // 200·sin 10° + 32·cos 10° = 66.24 m, half each side.
        (-100.0, 100.0, 32.0, 10.0, (100.0 * s10 + 16.0 * c10, 100.0 * s10 + 16.0 * c10)),
        (-100.0, 100.0, 32.0, -10.0, (100.0 * s10 + 16.0 * c10, 100.0 * s10 + 16.0 * c10)),
        // CG 20 m aft of mid-length: set to starboard, the bow (120 m)
        // swings to port, the stern (80 m) to starboard.
        (-80.0, 120.0, 32.0, 10.0, (120.0 * s10 + 16.0 * c10, 80.0 * s10 + 16.0 * c10)),
        // Sideways (90°): the length across.
        (-80.0, 120.0, 32.0, 90.0, (120.0, 80.0)),
    ];
    for (stern, bow, beam, drift_deg, (port, stbd)) in cases {
        let e = HullOutline::rectangle(stern, bow, beam).straight_extent(f64::to_radians(drift_deg));
        close(e.port_m, port, 1e-9, &format!("port at {drift_deg}°"));
        close(e.starboard_m, stbd, 1e-9, &format!("starboard at {drift_deg}°"));
    }
    let e = HullOutline::rectangle(-100.0, 100.0, 32.0).straight_extent(10f64.to_radians());
    close(e.width_m(), 66.243_48, 1e-5, "width");
}

#[test]
fn turning_extents_against_hand_values() {
    // R = 600 m, pivot point L/3 from the stem: x_p = 100 − 66.67 = 33.33 m,
    // γ = −atan(33.33/600) = −3.180° to starboard. The centre lies, in the
    // body frame, at (R sin β, R cos β) = (33.28, 599.08): the starboard side
    // (y = 16) is nearest, at R cos β − 16 → inner = R − R cos β + 16 =
    // 16.92 m; the port quarter farthest, at √((100 + R sin β)² + (R cos β +
    // 16)²) → outer = 629.35 − 600 = 29.35 m.
    let hull = HullOutline::rectangle(-100.0, 100.0, 32.0);
    let xp = 100.0 - 200.0 / 3.0;
    let g = turn_drift_angle(xp, 600.0, true);
    close(g.to_degrees(), -3.179_830, 1e-6, "drift");
    let beta = -g;
    let inner = 600.0 - (600.0 * beta.cos() - 16.0);
    let outer = (100.0 + 600.0 * beta.sin()).hypot(600.0 * beta.cos() + 16.0) - 600.0;
    close(inner, 16.923_79, 1e-5, "inner by hand");
    close(outer, 29.351_13, 1e-5, "outer by hand");
    let e = hull.turn_extent(600.0, true, g);
    close(e.starboard_m, inner, 1e-9, "starboard (inner)");
    close(e.port_m, outer, 1e-9, "port (outer)");
    // To port: the mirror image.
    let e = hull.turn_extent(600.0, false, turn_drift_angle(xp, 600.0, false));
    close(e.port_m, inner, 1e-9, "port (inner)");
    close(e.starboard_m, outer, 1e-9, "starboard (outer)");
    // 5° more drift inward (wind or current): β = 8.18°: inner 16 +
    // 600(1 − cos β) = 22.10 m, outer 37.44 m.
    let e = hull.turn_extent(600.0, true, g - 5f64.to_radians());
    close(e.starboard_m, 22.104_17, 1e-5, "inner at 8.18°");
    close(e.port_m, 37.443_59, 1e-5, "outer at 8.18°");
    // A radius so large the turn is a straight course: the straight extents.
    let e = hull.turn_extent(1e7, true, 0.0);
    close(e.port_m, 16.0, 1e-3, "large radius");
    close(e.starboard_m, 16.0, 1e-3, "large radius");
}

#[test]
fn the_outline_from_hull_points_and_the_beam() {
    // Bow and stern on the centre line (as the cg_reducer files give them)
    // and the beam from the parameters: the rectangle.
    let a = HullOutline::from_points(&[(100.0, 0.0), (-100.0, 0.0)], 32.0, -50.0, 50.0);
    assert_eq!(a.straight_extent(0.0), HullOutline::rectangle(-100.0, 100.0, 32.0).straight_extent(0.0));
    close(a.length_m(), 200.0, 1e-12, "length");
    // No points: the parameters' length.
    let b = HullOutline::from_points(&[], 32.0, -97.75, 97.75);
    close(b.length_m(), 195.5, 1e-12, "length");
    // Bridge wings 20 m out at x = 40 widen it there.
    let c = HullOutline::from_points(&[(100.0, 0.0), (-100.0, 0.0), (40.0, 20.0), (40.0, -20.0)], 32.0, 0.0, 0.0);
    let e = c.straight_extent(0.0);
    close(e.port_m, 20.0, 1e-12, "wing");
    close(e.starboard_m, 20.0, 1e-12, "wing");
    assert_eq!(c.vertices().len(), 6);
}

/// The engine with a straight channel 200 m wide along 000° through the
/// origin of `plane`.
fn on_a_straight_channel(plane: Plane, p: Params) -> Engine {
    let channel =
        StraightChannel { plane, axis_ne: (0.0, 0.0), axis_course_rad: 0.0, width_m: 200.0, along_m: (-1e6, 1e6) };
    Engine::with_channel(p, Box::new(channel)).expect("valid")
}

#[test]
fn the_live_margins_raise_and_clear_with_hysteresis() {
    // 200 m × 32 m at 10° drift (33.12 m each side) in a 200 m channel,
    // d_min = 40 m, hysteresis 5 m; the CG `e` metres to starboard of the
    // axis: starboard margin = 100 − e − 33.12.
    let plane = Plane::at_deg(46.3, 30.9);
    let mut p = ship_params();
    p.swept_path.min_edge_distance_m = 40.0;
    let mut e = on_a_straight_channel(plane, p);
    let half_width = 100.0 * 10f64.to_radians().sin() + 16.0 * 10f64.to_radians().cos();
    // (offset, margin, active after) — raised below 40 m, held below 45 m.
    let steps = [
        (20.0, 100.0 - 20.0 - half_width, false), // 46.88
        (30.0, 100.0 - 30.0 - half_width, true),  // 36.88: raised
        (25.0, 100.0 - 25.0 - half_width, true),  // 41.88: held
        (21.0, 100.0 - 21.0 - half_width, false), // 45.88: cleared
        (-30.0, 70.0 - half_width, true),         // port side now 36.88
    ];
    let mut active = false;
    for (k, (offset, margin, want)) in steps.iter().enumerate() {
        let s = k as f64 * 10.0;
        let pos = plane.geo(0.0, *offset);
        e.step(Input::Cg(Box::new(cg(s, &pos, 0.0, 6.0, 10f64.to_radians(), Some(0.0)))), t(s));
        let out = e.step(Input::Tick, t(s));
        let live = status(&out).swept_path.live.clone().expect("a CG");
        let least = live.port_margin_m.expect("in the channel").min(live.starboard_margin_m.expect("in the channel"));
        close(least, *margin, 0.01, &format!("margin at {offset} m"));
        close(live.extent.width_m(), 66.243_48, 1e-5, "width");
        let sent = of(&out, ID_SWEPT_PATH);
        if *want != active {
            assert_eq!(sent.len(), 1, "{offset}: {sent:?}");
            let c = sent[0];
            assert_eq!((c.active, c.kind, c.priority), (*want, Alert::KIND_SWEPT_PATH, Alert::PRIORITY_WARNING));
            close(c.value, *margin, 0.01, "value");
            assert_eq!(c.limit, 40.0);
            if *want {
                let side = if *offset > 0.0 { "starboard" } else { "port" };
                assert!(c.text.contains(&format!("{side} margin")), "{}", c.text);
            }
        }
        active = *want;
    }
}

#[test]
fn outside_the_channel_the_warning_clears_and_without_one_nothing_is_checked() {
    let plane = Plane::at_deg(46.3, 30.9);
    let mut p = ship_params();
    p.swept_path.min_edge_distance_m = 40.0;
    let mut e = on_a_straight_channel(plane, p.clone());
    e.step(Input::Cg(Box::new(cg(0.0, &plane.geo(0.0, 80.0), 0.0, 6.0, 0.0, None))), t(0.0));
    assert!(of(&e.step(Input::Tick, t(0.0)), ID_SWEPT_PATH)[0].active);
    e.step(Input::Cg(Box::new(cg(1.0, &plane.geo(0.0, 150.0), 0.0, 6.0, 0.0, None))), t(1.0));
    let out = e.step(Input::Tick, t(1.0));
    let c = of(&out, ID_SWEPT_PATH);
    assert!(!c[0].active && c[0].text.contains("outside"), "{c:?}");

    let mut e = Engine::new(p).expect("valid");
    e.step(Input::Cg(Box::new(cg(0.0, &plane.geo(0.0, 80.0), 0.0, 6.0, 0.0, None))), t(0.0));
    let out = e.step(Input::Tick, t(0.0));
    assert!(of(&out, ID_SWEPT_PATH).is_empty());
    let st = status(&out);
    assert!(!st.swept_path.channel_configured);
    close(st.swept_path.live.as_ref().expect("a CG").extent.width_m(), 32.0, 1e-9, "width");
}

#[test]
fn the_live_strip_in_a_turn_and_bad_hull_points() {
    // Turning at 0.01 rad/s at 6 m/s: R = 600 m, with the drift angle the
    // pivot point gives (−3.18°): the hand figures of the turn above. The
    // hull from nav/cg: bow, stern, pivot point; one hull point is garbage.
    let plane = Plane::at_deg(46.3, 30.9);
    let mut e = Engine::new(ship_params()).expect("valid");
    let xp = 100.0 - 200.0 / 3.0;
    let mut s = cg(0.0, &plane.origin, 0.0, 6.0, turn_drift_angle(xp, 600.0, true), Some(0.01));
    s.hull_points = vec![
        hull_point("bow", 100.0, 0.0),
        hull_point("stern", -100.0, 0.0),
        hull_point("pivot_point", xp, 0.0),
        hull_point("mast", f64::NAN, 0.0),
    ];
    e.step(Input::Cg(Box::new(s)), t(0.0));
    let out = e.step(Input::Tick, t(0.0));
    let live = status(&out).swept_path.live.clone().expect("a CG");
    close(live.turning_radius_m.expect("turning"), 600.0, 1e-9, "radius");
    close(live.extent.starboard_m, 16.923_79, 1e-5, "inner");
    close(live.extent.port_m, 29.351_13, 1e-5, "outer");
    assert_eq!(e.counters().rejected.get(&Rejection::HullPointInvalid), Some(&1));
    // A CG state with a NaN course is refused.
    let mut bad = cg(1.0, &plane.origin, f64::NAN, 6.0, 0.0, None);
    bad.velocity_valid = true;
    e.step(Input::Cg(Box::new(bad)), t(1.0));
    assert_eq!(e.counters().rejected.get(&Rejection::CgInvalid), Some(&1));
}

#[test]
fn the_next_turn_is_predicted_against_the_bend() {
    // On leg 1, 500 m before the wheel-over, plan time 200 s, no drift.
    // Over the arc: outer (port) extent 29.35 m against 40 m to the outer
    // edge → 10.65 m; inner 16.92 m against 30 m → 13.08 m. d_min = 12 m:
    // predicted port margin 10.65 m. The live strip (16 m each side in the
    // 100 m leg channel: 34 m) is clear.
    let plane = Plane::at_deg(1.0, 30.0);
    let mut p = ship_params();
    p.swept_path.min_edge_distance_m = 12.0;
    let mut e = Engine::with_channel(p, Box::new(hand_channel(plane))).expect("valid");
    e.step(Input::Trajectory(Box::new(hand_plan(&plane))), t(0.0));
    e.step(Input::Cg(Box::new(cg(200.0, &plane.geo(-500.0, 0.0), 0.0, 5.0, 0.0, None))), t(200.0));
    let out = e.step(Input::Tick, t(200.0));
    let st = status(&out);
    let live = st.swept_path.live.as_ref().expect("a CG");
    close(live.port_margin_m.expect("in the leg channel"), 34.0, 0.01, "live port");
    let pred = st.swept_path.predicted.as_ref().expect("a turn ahead");
    assert_eq!((pred.turn.as_str(), pred.waypoint, pred.to_starboard), ("WP1", 1, true));
    close(pred.min_radius_m, 600.0, 0.05, "radius");
    close(pred.drift_angle_rad.to_degrees(), -3.1798, 1e-3, "drift in the turn");
    close(pred.extent.port_m, 29.351, 0.01, "outer");
    close(pred.extent.starboard_m, 16.924, 0.01, "inner");
    let worst = pred.worst.as_ref().expect("in the bend");
    close(worst.port_margin_m, 10.649, 0.02, "port margin");
    close(worst.starboard_margin_m, 13.076, 0.02, "starboard margin");
    let id = swept_path_turn_id("WP1", 1);
    assert_eq!(id, "swept_path/WP1");
    let c = of(&out, &id);
    assert_eq!(c.len(), 1);
    assert!(c[0].active && c[0].text.contains("predicted in the turn at WP1: port margin 10.6 m"), "{}", c[0].text);
    assert!(of(&out, ID_SWEPT_PATH).is_empty(), "the live strip is clear");

    // Past the turn, on leg 2: the prediction clears.
    e.step(Input::Cg(Box::new(cg(520.0, &plane.geo(600.0, 900.0), 90f64.to_radians(), 5.0, 0.0, None))), t(520.0));
    let out = e.step(Input::Tick, t(520.0));
    let c = of(&out, &id);
    assert!(c.len() == 1 && !c[0].active && c[0].text.contains("passed"), "{c:?}");
    assert!(status(&out).swept_path.predicted.is_none());
}

#[test]
fn the_drift_on_the_straight_is_carried_into_the_turn() {
    // The same, set 5° to starboard on leg 1 (wind or current): in the turn
    // it is taken at 5° on either side, the worse per side: β = 8.18°
    // inward gives inner 22.10 m and outer 37.44 m → margins 7.90 m and
    // 2.56 m; the live strip 100·sin 5° + 16·cos 5° = 24.65 m each side.
    let plane = Plane::at_deg(1.0, 30.0);
    let mut p = ship_params();
    p.swept_path.min_edge_distance_m = 5.0;
    let mut e = Engine::with_channel(p, Box::new(hand_channel(plane))).expect("valid");
    e.step(Input::Trajectory(Box::new(hand_plan(&plane))), t(0.0));
    e.step(Input::Cg(Box::new(cg(200.0, &plane.geo(-500.0, 0.0), 0.0, 5.0, 5f64.to_radians(), Some(0.0)))), t(200.0));
    let out = e.step(Input::Tick, t(200.0));
    let st = status(&out);
    close(st.swept_path.live.as_ref().expect("a CG").extent.port_m, 24.655, 0.01, "live");
    let worst = st.swept_path.predicted.as_ref().and_then(|p| p.worst.clone()).expect("in the bend");
    close(worst.port_margin_m, 40.0 - 37.444, 0.02, "port margin");
    close(worst.starboard_margin_m, 30.0 - 22.104, 0.02, "starboard margin");
    let c = of(&out, "swept_path/WP1");
    assert!(c.len() == 1 && c[0].active, "{c:?}");
    close(c[0].value, 2.556, 0.02, "value");
}

#[test]
fn a_turn_beyond_the_lookahead_is_not_predicted() {
    let plane = Plane::at_deg(1.0, 30.0);
    let mut p = ship_params();
    p.swept_path.turn_lookahead_s = 60.0;
    let mut e = Engine::with_channel(p, Box::new(hand_channel(plane))).expect("valid");
    e.step(Input::Trajectory(Box::new(hand_plan(&plane))), t(0.0));
    // 100 s of plan time before the wheel-over.
    e.step(Input::Cg(Box::new(cg(200.0, &plane.geo(-500.0, 0.0), 0.0, 5.0, 0.0, None))), t(200.0));
    assert!(status(&e.step(Input::Tick, t(200.0))).swept_path.predicted.is_none());
    // 40 s before it.
    e.step(Input::Cg(Box::new(cg(260.0, &plane.geo(-200.0, 0.0), 0.0, 5.0, 0.0, None))), t(260.0));
    assert!(status(&e.step(Input::Tick, t(260.0))).swept_path.predicted.is_some());
}

/// A route from off Odesa by legs of (course [deg], length [m]), planned by
/// the planner for its example container ship (a seed 003 turn).
fn planned(legs: &[(f64, f64)], speed_mps: f64) -> Trajectory {
    let ship = Ship::load(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../planner/engine/ships/example_container_2100teu.yaml"),
    )
    .expect("example ship file");
    let mut p = usv_navmath::GeoPoint::from_degrees(46.30, 30.90, 0.0);
    let leg = LegSpec { geometry: LegGeometry::Loxodrome, planned_speed_mps: Some(speed_mps), ..LegSpec::default() };
    let wp = |k: usize, p| Waypoint {
        id: format!("WP{k}"),
        name: None,
        position: p,
        turn_radius_m: None,
        leg: leg.clone(),
        line: None,
    };
    let mut waypoints = vec![wp(0, p)];
    for (k, (course_deg, length_m)) in legs.iter().enumerate() {
        p = rhumb_direct(&WGS84, &p, course_deg.to_radians(), *length_m).expect("leg");
        waypoints.push(wp(k + 1, p));
    }
    let route = Route { name: "test".into(), source: "test".into(), waypoints, warnings: vec![] };
    let settings = PlanSettings {
        draught_m: Some(10.0),
        default_speed_mps: Some(speed_mps),
        braking: None,
        ..PlanSettings::default()
    };
    let made = plan(&route, &ship, &settings).expect("the test route plans");
    wire::trajectory_msg(&made, &route, "test-plan", 1, t(0.0))
}

#[test]
fn a_planner_made_turn_is_predicted_and_leaves_a_straight_channel() {
    // The example ship, 45° to starboard at 8 m/s: the planner turns with
    // 10° of rudder (seed 001 eq. 8), steady radius V/aω = 8.18 m/s /
    // 0.6435°/s = 728.3 m at any speed (aω ∝ V). Its arc approaches that
    // radius from above. The channel of leg 1, 300 m wide, does not hold the
    // turn: the arc reaches 150 m to starboard at 37.5° of it.
    let plane = Plane::at_deg(46.30, 30.90);
    let trajectory = planned(&[(0.0, 4000.0), (45.0, 4000.0)], 8.0);
    let mut p = Params::default();
    p.swept_path.turn_lookahead_s = 900.0;
    let channel =
        StraightChannel { plane, axis_ne: (0.0, 0.0), axis_course_rad: 0.0, width_m: 300.0, along_m: (-100.0, 1e5) };
    let mut e = Engine::with_channel(p, Box::new(channel)).expect("valid");
    e.step(Input::Trajectory(Box::new(trajectory)), t(0.0));
    e.step(Input::Cg(Box::new(cg(125.0, &plane.geo(1000.0, 0.0), 0.0, 8.0, 0.0, None))), t(125.0));
    let out = e.step(Input::Tick, t(125.0));
    let st = status(&out);
    let pred = st.swept_path.predicted.as_ref().expect("the turn ahead");
    assert_eq!((pred.turn.as_str(), pred.to_starboard), ("WP1", true));
    let steady = 15.9 * 1852.0 / 3600.0 / 0.6435f64.to_radians();
    close(steady, 728.3, 0.1, "steady radius");
    // (750.6 m: the rate of turn reaches 97 % of aω in this 45° turn.)
    assert!(pred.min_radius_m >= steady - 1.0 && pred.min_radius_m < 1.05 * steady, "{}", pred.min_radius_m);
    // The example ship's default hull (195.5 m × 32.2 m, pivot 32.6 m
    // forward of the CG): γ = −atan(32.6/R).
    close(pred.drift_angle_rad, -(97.75 - 195.5 / 3.0f64).atan2(pred.min_radius_m), 1e-9, "drift");
    let worst = pred.worst.as_ref().expect("in the channel at the start of the turn");
    // Sampled every 10 m, the last point of the arc inside the channel is
    // a few metres from its edge: the hull (16.8 m to starboard of the CG)
    // is across it (−10.5 m).
    assert!(worst.starboard_margin_m < 0.0, "{worst:?}");
    let live = st.swept_path.live.as_ref().expect("a CG");
    close(live.starboard_margin_m.expect("in the channel"), 150.0 - 16.1, 1e-6, "live");
    let c = of(&out, "swept_path/WP1");
    assert!(c.len() == 1 && c[0].active && c[0].text.contains("predicted in the turn at WP1: starboard"), "{c:?}");
    assert!(of(&out, ID_SWEPT_PATH).is_empty());
}
