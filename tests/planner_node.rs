//! The planner as a node on real DDS: it plans its route file at start and
//! publishes the plan (transient local, so this late subscriber still gets
//! it); the published plan is the same as the offline `planner plan` JSON
//! export; a route from shore that cannot be planned is refused with the
//! waypoint named on /diagnostics and the plan in force stays; a good route
//! from shore gives the next revision.

use std::process::Command;
use std::time::Duration;
use usv_msgs::topics;
use usv_msgs::usv::{Route, RouteWaypoint, Trajectory, TrajectoryPoint};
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
