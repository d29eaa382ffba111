//! Planning errors are explicit and name the waypoint.

mod common;

use planner_engine::csv::parse_csv;
use planner_engine::plan::{BrakingSettings, FitProblem, PlanError, PlanSettings};
use planner_engine::ship::{EngineOrder, Manoeuvre, Ship};
use planner_engine::{Route, plan};

fn route(csv: &str) -> Route {
    parse_csv(csv.as_bytes(), "t.csv").unwrap_or_else(|e| panic!("{e}"))
}

fn settings() -> PlanSettings {
    PlanSettings { draught_m: Some(9.0), ..PlanSettings::default() }
}

const GOOD: &str = "id,lat,lon,speed_kn\nA,46 10 N,30 40 E,\nB,46 14 N,30 44 E,12\nC,46 15 N,30 52 E,6\n";

#[test]
fn too_few_waypoints_and_zero_length_leg() {
    let ship = common::example_ship();
    let mut r = route(GOOD);
    r.waypoints.truncate(1);
    assert!(matches!(plan(&r, &ship, &settings()), Err(PlanError::TooFewWaypoints { count: 1, .. })));
    let r = route("id,lat,lon,speed_kn\nA,46 10 N,30 40 E,\nB,46 10 N,30 40 E,12\nC,46 15 N,30 52 E,6\n");
    match plan(&r, &ship, &settings()) {
        Err(e @ PlanError::ZeroLengthLeg { .. }) => {
            assert_eq!(e.to_string(), "the leg from WP A to WP B has zero length")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_route_that_fits_plans() {
    let p = plan(&route(GOOD), &common::example_ship(), &settings()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(p.turns.len(), 1);
    assert!(p.braking.is_some());
    assert!(p.passage_time_s > 0.0 && p.cost_m > 0.0);
    // §8: cost = Σ S_i·(V_nom/V_i)/P_i, time Σ S_i/V_i.
    let v_nom = 20.8 * 1852.0 / 3600.0;
    let cost: f64 = p.legs.iter().map(|l| l.length_m * v_nom / l.speed_mps).sum();
    assert!((p.cost_m - cost).abs() < 1e-6);
    let t: f64 = p.legs.iter().map(|l| l.length_m / l.speed_mps).sum();
    assert!((p.route_time_s - t).abs() < 1e-9);
}

#[test]
fn turn_too_sharp_names_the_waypoint() {
    // B → C nearly reverses A → B.
    let r = route("id,lat,lon,speed_kn\nA,46 10 N,30 40 E,\nB,46 14 N,30 40 E,8\nC,46 10 N,30 40.1 E,6\n");
    match plan(&r, &common::example_ship(), &settings()) {
        Err(PlanError::TurnTooSharp { wp, turn_deg }) => {
            assert_eq!(wp, "B");
            assert!(turn_deg.abs() > 170.0);
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_first_turn_needs_room_after_the_route_start() {
    let r = route("id,lat,lon,speed_kn\nA,46 10 N,30 40 E,\nB,46 10.2 N,30 40 E,8\nC,46 10.2 N,30 50 E,6\n");
    match plan(&r, &common::example_ship(), &settings()) {
        Err(PlanError::DoesNotFit { problems }) => {
            assert!(matches!(&problems[0], FitProblem::TurnDoesNotFit { wp, previous_turn: false, .. } if wp == "B"));
            let text = problems[0].to_string();
            assert!(text.contains("the leg from WP A is only 371 m long"), "{text}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn braking_faster_than_the_table_is_refused() {
    let r = route("id,lat,lon,speed_kn\nA,46 10 N,30 40 E,\nB,46 14 N,30 44 E,12\nC,46 15 N,30 52 E,12\n");
    match plan(&r, &common::example_ship(), &settings()) {
        Err(e @ PlanError::BrakingTooFast { .. }) => assert!(e.to_string().contains("braking at WP C"), "{e}"),
        other => panic!("{other:?}"),
    }
    // Without braking the same route plans; its last point is under way.
    let s = PlanSettings { braking: None, ..settings() };
    let p = plan(&r, &common::example_ship(), &s).unwrap_or_else(|e| panic!("{e}"));
    let last = p.points().last().map(|q| (q.kind, q.speed_mps));
    assert_eq!(last.map(|l| l.0), Some(planner_engine::PointKind::Leg));
}

#[test]
fn missing_draught_missing_manoeuvre_and_bad_settings() {
    let ship = common::example_ship();
    let s = PlanSettings { draught_m: None, ..PlanSettings::default() };
    assert!(matches!(plan(&route(GOOD), &ship, &s), Err(PlanError::NoDraught)));
    let s = PlanSettings { draught_m: Some(12.0), ..PlanSettings::default() };
    assert!(matches!(plan(&route(GOOD), &ship, &s), Err(PlanError::Ship(_))));
    let s = PlanSettings {
        braking: Some(BrakingSettings {
            manoeuvre: Manoeuvre { from: EngineOrder::HalfAhead, to: EngineOrder::HalfAstern },
            stop_short_of_last_wp_m: 0.0,
        }),
        ..settings()
    };
    match plan(&route(GOOD), &ship, &s) {
        Err(e @ PlanError::Ship(_)) => assert!(e.to_string().contains("half_ahead → half_astern"), "{e}"),
        other => panic!("{other:?}"),
    }
    let s = PlanSettings { leg_spacing_m: 0.0, ..settings() };
    assert!(matches!(plan(&route(GOOD), &ship, &s), Err(PlanError::BadSettings { .. })));
    // A ship file without 15° data cannot plan a 90° turn: the error says so.
    let text =
        std::fs::read_to_string(common::crate_dir().join("ships/example_container_2100teu.yaml")).unwrap_or_default();
    let text = text.replace("      - { rudder_deg: 15, a_omega_deg_s: 0.9082, t1_s: 30.81, t2_s: 6.162 }\n", "");
    let small = Ship::from_yaml(&text, "small.yaml").unwrap_or_else(|e| panic!("{e}"));
    let r = route("id,lat,lon,speed_kn\nA,46 10 N,30 40 E,\nB,46 14 N,30 40 E,8\nC,46 14 N,30 50 E,6\n");
    match plan(&r, &small, &settings()) {
        Err(e @ PlanError::Ship(_)) => assert!(e.to_string().contains("15.0° rudder"), "{e}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn settings_are_a_typed_file_with_defaults() {
    let s: PlanSettings = serde_json::from_str(r#"{"arc_step":"5","draught_m":8.0}"#).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.arc_step, planner_engine::plan::ArcStep::Deg5);
    assert!((s.leg_spacing_m - 37.04).abs() < 1e-12);
    assert!(serde_json::from_str::<PlanSettings>(r#"{"leg_spacing":8.0}"#).is_err());
}
