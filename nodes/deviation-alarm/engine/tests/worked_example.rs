//! methods.md §2 worked example (seed 001, Table 2, corrected), through the engine.

mod common;

use common::time;
use deviation_alarm_engine::{AlertState, Engine, Input, Output, Params, Priority};
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{CgState, Trajectory, TrajectoryPoint, TrajectorySegment};
use usv_navmath::rhumb::seed_rhumb_inverse_minutes;
use usv_navmath::{Ellipsoid, GeoPoint};

fn dm(deg: f64, min: f64) -> f64 {
    (deg + min / 60.0).to_radians()
}

#[test]
fn seed_001_table_2_deviation_is_an_alarm() {
    let params = Params { ellipsoid: Ellipsoid::KRASOVSKY_1940, allowed_deviation_m: 10.0, ..Params::default() };
    let mut eng = Engine::new(params).unwrap();
    let planned = GeoPoint::new(-dm(20.0, 14.6), -dm(5.0, 22.7), 0.0);
    let observed = GeoPoint::new(-dm(20.0, 14.605), -dm(5.0, 22.703), 0.0);
    let point = |lat: f64, lon: f64, t: f64| TrajectoryPoint {
        latitude_rad: lat,
        longitude_rad: lon,
        course_rad: std::f64::consts::PI,
        speed_mps: 5.0,
        time_s: t,
        kind: TrajectoryPoint::KIND_LEG,
        ..Default::default()
    };
    // Planned point for t = 0 is the first point; the leg runs south.
    let plan = Trajectory {
        header: Header::new(time(0.0), ""),
        plan_id: "seed001".into(),
        revision: 1,
        start_time: time(0.0),
        segments: vec![TrajectorySegment {
            kind: TrajectorySegment::KIND_LEG,
            waypoint_index: 1,
            points: vec![
                point(planned.lat_rad, planned.lon_rad, 0.0),
                point(planned.lat_rad - 1e-4, planned.lon_rad, 100.0),
            ],
        }],
        ..Default::default()
    };
    eng.step(Input::Plan(Box::new(plan)), time(0.0));
    let cg = CgState {
        header: Header::new(time(0.0), "cg"),
        latitude_rad: observed.lat_rad,
        longitude_rad: observed.lon_rad,
        heading_rad: std::f64::consts::PI,
        heading_age_s: 0.0,
        ..Default::default()
    };
    let out = eng.step(Input::Cg(Box::new(cg)), time(0.0));
    let d = out
        .iter()
        .find_map(|o| if let Output::Deviation(d) = o { Some(d.clone()) } else { None })
        .expect("a deviation record");
    println!("Krasovsky, meridian arc: d = {:.4} m at {:.3}°", d.distance_m, d.direction_rad.to_degrees());
    assert!((d.distance_m - 10.60).abs() < 0.005, "{}", d.distance_m);
    assert!((d.direction_rad.to_degrees() - 209.5).abs() < 0.05, "{}", d.direction_rad.to_degrees());
    assert!((d.planned_latitude_rad - planned.lat_rad).abs() < 1e-12);

    // The seed's own arithmetic (1′ = 1852 m): 10.64 m; MP as corrected.
    let seed = seed_rhumb_inverse_minutes(&Ellipsoid::KRASOVSKY_1940, &planned, &observed);
    println!(
        "seed: MP {:.4}′ / {:.4}′, d = {:.4} m at {:.3}°",
        seed.mp_from_min,
        seed.mp_to_min,
        seed.distance_m,
        seed.course_rad.to_degrees()
    );
    assert!((seed.distance_m - 10.64).abs() < 0.005, "{}", seed.distance_m);
    assert!((seed.mp_from_min + 1232.7243).abs() < 1e-3 && (seed.mp_to_min + 1232.7296).abs() < 1e-3);

    // 10.60 m > 10 m allowed: the deviation alarm is raised at once.
    let a = eng.alert("deviation").expect("deviation evaluated");
    assert_eq!((a.state, a.priority), (AlertState::ActiveUnacknowledged, Priority::Alarm));
    assert!(a.text.contains("10.6 m") && a.text.contains("209.5°"), "{}", a.text);
    assert!(out.iter().any(|o| matches!(o, Output::Alerts(l) if l.alerts.iter().any(|a| a.id == "deviation"))));
}
