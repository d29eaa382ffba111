//! The planner as a node on real DDS: it plans its route file at start and
//! publishes the plan (transient local, so this late subscriber still gets
//! it); the published plan is the same as the offline `planner plan` JSON
//! export; a route from shore that cannot be planned is refused with the
//! waypoint named on /diagnostics and the plan in force stays; a good route
//! from shore gives the next revision. With an area file, a plan that fails
//! the plan check is not published and raises the `plan_check` alert
//! condition, which the next plan that passes clears.

use std::process::Command;
use std::time::Duration;
use usv_msgs::topics;
use usv_msgs::usv::{Alert, AlertCondition, Route, RouteWaypoint, Trajectory, TrajectoryPoint};
use usv_nav_tests::*;

fn ship() -> std::path::PathBuf {
    repo_root().join("nodes/planner/engine/ships/example_container_2100teu.yaml")
}

fn demo_route() -> std::path::PathBuf {
    repo_root().join("launch-scripts/params/default/routes/odesa-gulf.csv")
}

fn kind_code(kind: &str) -> u8 {
    match kind {
        "leg" => TrajectoryPoint::KIND_LEG,
        "wheel_over" => TrajectoryPoint::KIND_WHEEL_OVER,
        "arc" => TrajectoryPoint::KIND_ARC,
        "end_of_turn" => TrajectoryPoint::KIND_END_OF_TURN,
        "braking_start" => TrajectoryPoint::KIND_BRAKING_START,
        "stop" => TrajectoryPoint::KIND_STOP,
        other => panic!("unknown kind {other}"),
    }
}

fn wp(id: &str, lat_deg: f64, lat_min: f64, lon_deg: f64, lon_min: f64, speed_kn: f64) -> RouteWaypoint {
    RouteWaypoint {
        id: id.into(),
        latitude_rad: (lat_deg + lat_min / 60.0).to_radians(),
        longitude_rad: (lon_deg + lon_min / 60.0).to_radians(),
        speed_mps: speed_kn * 1852.0 / 3600.0,
        ..RouteWaypoint::default()
    }
}

#[test]
fn planner_node_publishes_the_offline_plan_and_revises_it_from_shore() {
    let dir = test_dir("planner_node");
    let domain = unique_domain();

    // The offline plan of the same inputs, as a navigator would check it.
    let json_path = dir.join("plan.json");
    let out = Command::new(bin_path("planner"))
        .args(["plan", "--route"])
        .arg(demo_route())
        .arg("--ship")
        .arg(ship())
        .args(["--draught", "10", "--out"])
        .arg(&json_path)
        .output()
        .expect("planner plan");
    assert!(out.status.success(), "planner plan failed: {}", String::from_utf8_lossy(&out.stderr));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).expect("plan.json")).expect("json");
    let json_points = doc["points"].as_array().expect("points");

    let params = dir.join("planner.yaml");
    std::fs::write(
        &params,
        format!(
            "planner:\n  ros__parameters:\n    ship_file: {}\n    route_file: {}\n    draught_m: 10.0\n    plan_id: demo\n",
            ship().display(),
            demo_route().display()
        ),
    )
    .expect("params");
    let _planner = NodeProcess::start("planner", &["--params-file", params.to_str().unwrap_or_default()], domain, &dir);
    std::thread::sleep(Duration::from_secs(1));

    // Joined after the plan was published: transient local delivers it.
    let plans = Listener::start(topics::PLAN_TRAJECTORY, domain, "/usv");
    let got = plans.wait_for(Duration::from_secs(20), |p: &[Trajectory]| !p.is_empty());
    let plan = got.last().expect("no plan arrived on plan/trajectory");
    assert_eq!((plan.plan_id.as_str(), plan.revision), ("demo", 1));
    assert_eq!(plan.waypoints.len(), 5);
    assert_eq!(plan.turns.len(), 3);
    assert!((plan.passage_time_s - doc["passage_time_s"].as_f64().expect("passage")).abs() < 1e-6);

    // The published rows are the JSON export's points, in order.
    let rows: Vec<&TrajectoryPoint> = plan.segments.iter().flat_map(|s| s.points.iter()).collect();
    assert_eq!(rows.len(), json_points.len(), "points on the wire vs in the JSON export");
    for (i, (r, j)) in rows.iter().zip(json_points).enumerate() {
        let f = |k: &str| j[k].as_f64().unwrap_or(f64::NAN);
        assert!((r.latitude_rad.to_degrees() - f("lat_deg")).abs() < 1e-9, "point {i} latitude");
        assert!((r.longitude_rad.to_degrees() - f("lon_deg")).abs() < 1e-9, "point {i} longitude");
        assert!((r.course_rad.to_degrees() - f("course_deg")).abs() < 1e-9, "point {i} course");
        assert!((r.speed_mps * 3600.0 / 1852.0 - f("speed_kn")).abs() < 1e-9, "point {i} speed");
        assert!((r.time_s - f("t_s")).abs() < 1e-9, "point {i} time");
        assert!((r.rudder_rad.to_degrees() - f("rudder_deg")).abs() < 1e-9, "point {i} rudder");
        assert_eq!(r.kind, kind_code(j["kind"].as_str().unwrap_or("")), "point {i} kind");
    }

    let diagnostics = Listener::start(topics::DIAGNOSTICS, domain, "/usv");
    let shore = TestPublisher::start(topics::PLAN_ROUTE, domain, "/usv");

    // The Chornomorsk approach of seed 001 with this 183 m ship: the turn at
    // WP 2 cannot fit on the 784 m leg. Refused, named, plan 1 stays.
    shore.publish(Route {
        route_name: "chornomorsk-fp8".into(),
        source: "test shore post".into(),
        waypoints: vec![
            wp("0", 46.0, 18.93, 30.0, 41.58, 0.0),
            wp("1", 46.0, 19.30, 30.0, 39.95, 8.0),
            wp("2", 46.0, 19.71, 30.0, 39.80, 6.0),
            wp("3", 46.0, 19.83, 30.0, 39.86, 5.0),
        ],
        ..Route::default()
    });
    let refused = diagnostics.wait_for(Duration::from_secs(20), |d| {
        diag_statuses(d, "planner: plan").iter().any(|s| s.message.contains("chornomorsk-fp8"))
    });
    let status = diag_statuses(&refused, "planner: plan")
        .into_iter()
        .rev()
        .find(|s| s.message.contains("chornomorsk-fp8"))
        .expect("the refusal is not on /diagnostics");
    assert_eq!(status.level, usv_msgs::diagnostic_msgs::DiagnosticStatus::ERROR);
    assert!(status.message.contains("WP 2"), "the refusal does not name the waypoint: {}", status.message);
    assert_eq!(diag_value(&status, "revision"), Some("1"), "a refused route must not replace the plan in force");

    // A good route from shore: revision 2.
    shore.publish(Route {
        route_name: "gulf-short".into(),
        source: "test shore post".into(),
        waypoints: vec![
            wp("A", 46.0, 25.0, 31.0, 5.0, 0.0),
            wp("B", 46.0, 21.0, 30.0, 59.0, 12.0),
            wp("C", 46.0, 17.5, 30.0, 51.0, 8.0),
        ],
        ..Route::default()
    });
    let got = plans.wait_for(Duration::from_secs(20), |p: &[Trajectory]| p.iter().any(|t| t.revision == 2));
    let second = got.iter().find(|t| t.revision == 2).expect("no revision 2 after a good route");
    assert_eq!(second.route_name, "gulf-short");
    assert_eq!(second.turns.len(), 1);
}

/// The patrol vessel's Chornomorsk approach (seed 001 Table 3) in the
/// constructed channel narrowed to 10 m on the port side of the leg
/// WP 1 → WP 2: the route file is planned at start and refused by the plan
/// check, nothing is published, the condition names the first violation and
/// the count. A route from shore that keeps to the wide part of the channel
/// passes, becomes revision 1 and clears the condition.
#[test]
fn planner_node_refuses_a_plan_that_fails_the_plan_check() {
    let dir = test_dir("planner_node_plan_check");
    let domain = unique_domain();
    let engine = repo_root().join("nodes/planner/engine");
    let params = dir.join("planner.yaml");
    std::fs::write(
        &params,
        format!(
            "planner:\n  ros__parameters:\n    ship_file: {}\n    route_file: {}\n    draught_m: 2.8\n    fairway_file: {}\n    d_min_m: 10.0\n",
            engine.join("ships/example_patrol_vessel_42m.yaml").display(),
            engine.join("tests/data/chornomorsk_table3.csv").display(),
            engine.join("tests/data/chornomorsk_fairway_narrow.geojson").display(),
        ),
    )
    .expect("params");
    let conditions = Listener::start(topics::ALARMS_CONDITIONS, domain, "/usv");
    let diagnostics = Listener::start(topics::DIAGNOSTICS, domain, "/usv");
    let plans = Listener::start(topics::PLAN_TRAJECTORY, domain, "/usv");
    let _planner = NodeProcess::start("planner", &["--params-file", params.to_str().unwrap_or_default()], domain, &dir);

    // Sent at once and again every 5 s while it holds.
    let got = conditions
        .wait_for(Duration::from_secs(30), |c: &[AlertCondition]| c.iter().any(|c| c.id == "plan_check" && c.active));
    let raised = got.iter().find(|c| c.id == "plan_check" && c.active).expect("no plan_check condition raised");
    assert_eq!(
        (raised.source.as_str(), raised.kind, raised.priority),
        ("planner", Alert::KIND_PLAN_REFUSED, Alert::PRIORITY_WARNING)
    );
    assert!(
        raised.text.starts_with(
            "route chornomorsk_table3 refused by the plan check, plan in force kept: 3 violations; first: arc at WP 1"
        ),
        "{}",
        raised.text
    );
    // The first violation: the ship's side passes about 5.8 m from the edge, d_min 10 m.
    assert!(raised.value > 5.0 && raised.value < 6.5 && raised.limit == 10.0, "{} / {}", raised.value, raised.limit);
    let refused = diagnostics.wait_for(Duration::from_secs(20), |d| {
        diag_statuses(d, "planner: plan").iter().any(|s| s.message.contains("refused by the plan check"))
    });
    let status = diag_statuses(&refused, "planner: plan")
        .into_iter()
        .rev()
        .find(|s| s.message.contains("refused by the plan check"))
        .expect("the refusal is not on /diagnostics");
    assert_eq!(status.level, usv_msgs::diagnostic_msgs::DiagnosticStatus::ERROR);
    assert_eq!(diag_value(&status, "revision"), Some("0"));
    assert_eq!(diag_value(&status, "refused_by_plan_check"), Some("1"));
    assert!(plans.snapshot().is_empty(), "a plan that failed the check was published");

    // From the approach to 0.6 of the first leg, at 5 kn: 100 m of channel
    // either side all the way.
    let shore = TestPublisher::start(topics::PLAN_ROUTE, domain, "/usv");
    shore.publish(Route {
        route_name: "first-leg".into(),
        source: "test shore post".into(),
        waypoints: vec![wp("0", 46.0, 18.93, 30.0, 41.58, 0.0), wp("P", 46.0, 19.152, 30.0, 40.602, 5.0)],
        ..Route::default()
    });
    let got = plans.wait_for(Duration::from_secs(20), |p: &[Trajectory]| !p.is_empty());
    let plan = got.last().expect("the route that passes the check was not published");
    assert_eq!((plan.route_name.as_str(), plan.revision), ("first-leg", 1));
    let got = conditions
        .wait_for(Duration::from_secs(20), |c: &[AlertCondition]| c.iter().any(|c| c.id == "plan_check" && !c.active));
    let cleared = got.iter().find(|c| c.id == "plan_check" && !c.active).expect("the condition was not cleared");
    assert!(cleared.text.contains("first-leg passed the plan check"), "{}", cleared.text);
}

/// A broken area file stops the node at start with the feature and the
/// reason, before it joins DDS (as a broken ship file does).
#[test]
fn planner_node_does_not_start_with_a_broken_area_file() {
    let dir = test_dir("planner_node_broken_areas");
    let areas = dir.join("broken.geojson");
    std::fs::write(
        &areas,
        r#"{"type": "FeatureCollection", "features": [
  {"type": "Feature", "properties": {"usv:area": "no_go", "name": "Pier 2"},
   "geometry": {"type": "Polygon", "coordinates": [[[30.66, 46.32], [30.67, 46.32], [30.67, 46.33], [30.66, 46.331]]]}}]}"#,
    )
    .expect("areas");
    let params = dir.join("planner.yaml");
    std::fs::write(
        &params,
        format!(
            "planner:\n  ros__parameters:\n    ship_file: {}\n    fairway_file: broken.geojson\n",
            ship().display()
        ),
    )
    .expect("params");
    let (status, _out, err) =
        run_to_exit("planner", &["--params-file", params.to_str().unwrap_or_default()], &[], Duration::from_secs(30));
    let status = status.expect("the planner did not stop");
    assert!(!status.success(), "started with a broken area file");
    assert!(
        err.contains("broken.geojson") && err.contains("feature #0 (\"Pier 2\")") && err.contains("not closed"),
        "{err}"
    );
}
