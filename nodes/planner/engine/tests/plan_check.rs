//! The plan check before activation, on seed 001's Chornomorsk approach
//! (Table 3) in the channel this project constructed around it
//! (`tests/data/make_chornomorsk_fairway.py`: not a chart), with the 42 m
//! patrol vessel that fits the approach (`tests/chornomorsk.rs`).

mod common;

use approx::assert_abs_diff_eq;
use planner_engine::plan::PlanSettings;
use planner_engine::plan_check::{CheckSettings, DepthLimit, Place, PlanChecker, Problem, UkcSource, Violation};
use planner_engine::rtz::{RtzOptions, parse_rtz};
use planner_engine::{Plan, Route, Ship, load_route, plan};
use usv_fairway::FairwayMap;
use usv_navmath::geodetic::offset_ned;
use usv_navmath::units::knots_to_mps;
use usv_navmath::{Ellipsoid, GeoPoint};

fn data(name: &str) -> std::path::PathBuf {
    common::crate_dir().join("tests/data").join(name)
}

fn patrol_vessel() -> Ship {
    match Ship::load(&common::crate_dir().join("ships/example_patrol_vessel_42m.yaml")) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    }
}

fn areas(name: &str) -> FairwayMap {
    match FairwayMap::load(&data(name)) {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    }
}

fn chornomorsk() -> Route {
    match load_route(&data("chornomorsk_table3.csv")) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

fn planned(route: &Route, ship: &Ship, draught_m: f64) -> Plan {
    let settings = PlanSettings { draught_m: Some(draught_m), ..PlanSettings::default() };
    match plan(route, ship, &settings) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    }
}

fn checker(map: Option<FairwayMap>) -> PlanChecker {
    match PlanChecker::new(CheckSettings { d_min_m: 10.0, under_keel_clearance_m: 1.0 }, map) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

/// The least distance of the ship's side from the edge over the plan's
/// chords, and where (the segment index).
fn least_side_clearance(map: &FairwayMap, plan: &Plan, half_beam: f64) -> (f64, usize) {
    let pts: Vec<(GeoPoint, usize)> =
        plan.segments.iter().enumerate().flat_map(|(i, s)| s.points().map(move |p| (p.position(), i))).collect();
    pts.windows(2)
        .map(|w| (map.segment_clearance(&w[0].0, &w[1].0).clearance_m - half_beam, w[1].1))
        .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a })
}

#[test]
fn the_chornomorsk_plan_passes_in_the_200_m_channel() {
    let ship = patrol_vessel();
    let route = chornomorsk();
    let map = areas("chornomorsk_fairway.geojson");
    let check = checker(Some(map.clone()));
    let (ballast, loaded) = ship.draught_range_m();
    for draught in [loaded, ballast] {
        let p = planned(&route, &ship, draught);
        let found = check.check(&p, &route, &ship);
        assert!(found.is_empty(), "{}", planner_engine::plan_check::summary(&found));
        let (side, segment) = least_side_clearance(&map, &p, 0.5 * ship.raw.beam_m);
        println!(
            "draught {draught} m: {} points, least side clearance {side:.1} m on segment {segment}",
            p.point_count()
        );
        // The pier's face is 40 m to port of the last leg: the ship's side
        // passes 40 − 3.56 m from it, the least anywhere on the approach.
        assert_abs_diff_eq!(side, 40.0 - 0.5 * 7.11, epsilon = 0.05);
        assert_eq!(segment, p.segments.len() - 1, "the least clearance is on the last leg, abeam the pier");
    }
}

#[test]
fn a_narrowed_channel_refuses_the_plan_naming_the_leg() {
    let ship = patrol_vessel();
    let route = chornomorsk();
    let check = checker(Some(areas("chornomorsk_fairway_narrow.geojson")));
    let p = planned(&route, &ship, 2.8);
    let found = check.check(&p, &route, &ship);
    for v in &found {
        println!("{v}");
    }
    let on_leg: Vec<&Violation> = found
        .iter()
        .filter(|v| matches!(&v.place, Place::Leg { from, to } if from.id == "1" && to.id == "2"))
        .collect();
    assert_eq!(on_leg.len(), 1, "one violation on the leg WP 1 → WP 2");
    let v = on_leg[0];
    // The port edge is 10 m from the track; the side is 3.56 m off the CG.
    match &v.problem {
        Problem::TooClose { side_m, d_min_m, area } => {
            assert_abs_diff_eq!(*side_m, 10.0 - 0.5 * 7.11, epsilon = 0.05);
            assert_eq!(*d_min_m, 10.0);
            assert!(area.starts_with("Chornomorsk approach channel"), "{area}");
        }
        other => panic!("{other:?}"),
    }
    assert_abs_diff_eq!(v.short_m(), 0.5 * 7.11, epsilon = 0.05);
    // The whole straight part of the leg between the two turns.
    let (t1, t2) = (&p.turns[0], &p.turns[1]);
    let straight = p.legs[1].length_m - t1.end_of_turn_distance_m - t2.wheel_over_distance_m;
    assert!(v.stretch_m > 0.9 * straight && v.stretch_m < straight + 80.0, "{} of {straight}", v.stretch_m);
    let text = v.to_string();
    assert!(text.starts_with("leg WP 1 → WP 2: the ship's side passes 6.4 m from the edge"), "{text}");
    assert!(text.contains("46°19.") && text.contains("N 30°39.") && text.contains("3.6 m short"), "{text}");
    // The arcs that end and start on that leg come as close at their ends;
    // nothing else is touched.
    for other in found.iter().filter(|x| !std::ptr::eq(*x, v)) {
        assert!(matches!(&other.place, Place::Arc { at } if at.id == "1" || at.id == "2"), "{other}");
        assert!(matches!(other.problem, Problem::TooClose { .. }), "{other}");
    }
    let summary = planner_engine::plan_check::summary(&found);
    assert!(summary.starts_with(&format!("{} violations; first: ", found.len())), "{summary}");
    // As the node raises it on alarms/conditions: the first violation and the count.
    let c = planner_engine::wire::plan_check_refused("chornomorsk_table3", &found, Default::default());
    assert!(c.active && c.id == "plan_check" && c.source == "planner");
    assert!(c.text.ends_with(&summary), "{}", c.text);
    let (value, limit) = found[0].value_and_limit();
    assert_eq!((c.value, c.limit), (value, limit));
    assert_eq!(limit, 10.0);
    let cleared = planner_engine::wire::plan_check_cleared("other", 4, Default::default());
    assert!(!cleared.active && cleared.id == c.id && cleared.kind == c.kind);
}

/// A straight leg of the patrol vessel with a pier's corner poking 2 m
/// across the track halfway between two of its points (37 m apart): no
/// point is in the pier, every point is 11.7 m from it; the chord between
/// them runs through its corner.
#[test]
fn a_leg_over_a_no_go_corner_between_two_points_is_caught() {
    let ship = patrol_vessel();
    let ell = Ellipsoid::WGS84;
    let start = GeoPoint::from_degrees(46.25, 30.80, 0.0);
    let course = 30f64.to_radians();
    let (s, c) = course.sin_cos();
    let along = |d: f64, across: f64| {
        let mut p = offset_ned(&ell, &start, &nalgebra::Vector3::new(d * c - across * s, d * s + across * c, 0.0));
        p.alt_m = 0.0;
        p
    };
    let wp = |id: &str, p: GeoPoint| planner_engine::route::Waypoint {
        id: id.into(),
        name: Some(format!("mark {id}")),
        position: p,
        turn_radius_m: None,
        leg: planner_engine::route::LegSpec { planned_speed_mps: Some(knots_to_mps(8.0)), ..Default::default() },
        line: None,
    };
    let route = Route {
        name: "pier corner".into(),
        source: "test".into(),
        waypoints: vec![wp("A", start), wp("B", along(1500.0, 0.0))],
        warnings: vec![],
    };
    let settings = PlanSettings { draught_m: Some(2.8), braking: None, ..PlanSettings::default() };
    let p = match plan(&route, &ship, &settings) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    };
    // A 50 m square pier to port, turned 45°: its corner halfway between
    // the 10th and 11th leg points, 2 m to starboard of the track.
    let spacing = settings.leg_spacing_m;
    let mid = 10.5 * spacing;
    let h = 50.0 / 2f64.sqrt();
    let corners = [(mid, 2.0), (mid + h, 2.0 - h), (mid, 2.0 - 2.0 * h), (mid - h, 2.0 - h), (mid, 2.0)];
    let pos: Vec<String> = corners
        .iter()
        .map(|(d, x)| {
            let g = along(*d, *x);
            format!("[{:.12}, {:.12}]", g.lon_rad.to_degrees(), g.lat_rad.to_degrees())
        })
        .collect();
    let text = format!(
        r#"{{"type": "FeatureCollection", "features": [{{"type": "Feature", "properties": {{"usv:area": "no_go", "name": "pier"}}, "geometry": {{"type": "Polygon", "coordinates": [[{}]]}}}}]}}"#,
        pos.join(", ")
    );
    let map = match FairwayMap::parse(&text, "pier.geojson") {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    for pt in p.points() {
        assert!(map.is_navigable(&pt.position()), "a plan point lies in the pier: the test would not test the chord");
        assert!(map.clearance(&pt.position()).clearance_m > 11.0);
    }
    let check = match PlanChecker::new(CheckSettings { d_min_m: 5.0, under_keel_clearance_m: 1.0 }, Some(map)) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    };
    let found = check.check(&p, &route, &ship);
    for v in &found {
        println!("{v}");
    }
    // Judged by its points alone (11.7 m − 3.56 m of half beam > 5 m) the
    // leg would pass.
    assert_eq!(found.len(), 1, "{found:?}");
    let v = &found[0];
    assert!(matches!(&v.place, Place::Leg { from, to } if from.id == "A" && to.id == "B"));
    match &v.problem {
        Problem::InNoGo { inside_m, area } => {
            // 2 m into a right-angled corner: 2·sin 45° from its sides. The
            // plan's rhumb-line leg bows about 1.8 cm off the straight line
            // in space the pier was placed by, there, 389 m along a 1.5 km leg.
            assert_abs_diff_eq!(*inside_m, 2f64.sqrt(), epsilon = 0.03);
            assert_eq!(area, "pier");
        }
        other => panic!("{other:?}"),
    }
    assert!(
        v.to_string()
            .starts_with("leg WP A \"mark A\" → WP B \"mark B\": the CG enters the no-go area \"pier\" by 1.4 m"),
        "{v}"
    );
}

/// The approach as RTZ with depths on its legs: seed 001's waypoints, the
/// patrol vessel at 2.8 m, 1 m under the keel by the setting.
fn rtz(legs: [&str; 3]) -> Route {
    let text = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<route xmlns="http://www.cirm.org/RTZ/1/1" version="1.1">
  <routeInfo routeName="chornomorsk-depths"/>
  <waypoints>
    <waypoint id="0" name="Approach"><position lat="46.3155" lon="30.693"/></waypoint>
    <waypoint id="1" name="Channel bend"><position lat="46.321666667" lon="30.665833333"/><leg {}/></waypoint>
    <waypoint id="2" name="Inner bend"><position lat="46.3285" lon="30.663333333"/><leg {}/></waypoint>
    <waypoint id="3" name="Fishing Port 8"><position lat="46.3305" lon="30.664333333"/><leg {}/></waypoint>
  </waypoints>
</route>"#,
        legs[0], legs[1], legs[2]
    );
    let opts = RtzOptions { require_name_matches_file: false, ..RtzOptions::default() };
    match parse_rtz(text.as_bytes(), "depths.rtz", &opts) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn legs_shallower_than_draught_plus_clearance_are_refused_by_name() {
    let ship = patrol_vessel();
    let route = rtz([
        r#"safetyDepth="5.0" staticUKC="2.5""#,
        r#"safetyContour="10.0" safetyDepth="3.8""#,
        r#"safetyDepth="3.0""#,
    ]);
    assert_eq!(route.waypoints[3].leg.safety_depth_m, Some(3.0));
    assert_eq!(route.waypoints[2].leg.safety_contour_m, Some(10.0));
    assert_eq!(route.waypoints[1].leg.static_ukc_m, Some(2.5));
    let settings =
        PlanSettings { draught_m: Some(2.8), default_speed_mps: Some(knots_to_mps(5.0)), ..PlanSettings::default() };
    let p = match plan(&route, &ship, &settings) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    };
    let found = checker(None).check(&p, &route, &ship);
    for v in &found {
        println!("{v}");
    }
    // Leg 1: 5.0 m against 2.8 + 2.5 (the leg's staticUKC beats the 1 m
    // setting) = 5.3 m. Leg 2: 3.8 m = 2.8 + 1.0 exactly, and the 10 m
    // contour: both pass. Leg 3: 3.0 m against 3.8 m.
    assert_eq!(found.len(), 2, "{found:?}");
    let expect = [("0", "1", 5.0, 2.5, UkcSource::StaticUkc, 0.3), ("2", "3", 3.0, 1.0, UkcSource::Setting, 0.8)];
    for (v, (from_id, to_id, limit, ukc, source, short)) in found.iter().zip(expect) {
        assert!(matches!(&v.place, Place::Leg { from, to } if from.id == from_id && to.id == to_id), "{v}");
        match &v.problem {
            Problem::TooShallow { limit: DepthLimit::SafetyDepth, limit_m, draught_m, ukc_m, ukc_source } => {
                assert_eq!((*limit_m, *draught_m, *ukc_m, *ukc_source), (limit, 2.8, ukc, source));
            }
            other => panic!("{other:?}"),
        }
        assert_abs_diff_eq!(v.short_m(), short, epsilon = 1e-9);
    }
    assert_eq!(
        found[1].to_string(),
        "leg WP 2 \"Inner bend\" → WP 3 \"Fishing Port 8\" (from 46°19.710′N 30°39.800′E): safety depth 3.00 m is less \
         than draught 2.80 m + under-keel clearance 1.00 m = 3.80 m: 0.80 m short"
    );
    // A trimmed ship: the deeper draught of the leg counts.
    let trimmed = rtz([
        r#"safetyDepth="9""#,
        r#"safetyDepth="9""#,
        r#"safetyContour="4.0" draughtAft="3.2" draughtForward="2.6""#,
    ]);
    let p = match plan(&trimmed, &ship, &settings) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    };
    let found = checker(None).check(&p, &trimmed, &ship);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        matches!(found[0].problem, Problem::TooShallow { limit: DepthLimit::SafetyContour, draught_m, .. } if draught_m == 3.2)
    );
    assert_abs_diff_eq!(found[0].short_m(), 0.2, epsilon = 1e-9);
}

#[test]
fn settings_that_would_pass_anything_are_refused() {
    for (d_min, ukc) in [(f64::NAN, 1.0), (10.0, f64::INFINITY), (-1.0, 1.0), (10.0, -0.5)] {
        let err = PlanChecker::new(CheckSettings { d_min_m: d_min, under_keel_clearance_m: ukc }, None).err();
        assert!(err.is_some(), "{d_min} {ukc}");
    }
}
