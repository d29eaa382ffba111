//! The JSON documents (exact shape, round trip) and the SVG chart.

mod common;

use planner_engine::export::{PlanDocument, plan_to_json, turn_report_to_json};
use planner_engine::plan::PlanSettings;
use planner_engine::svg::{SvgOptions, plan_svg};
use planner_engine::turn::turn_report;
use planner_engine::{Plan, Route, plan};
use serde_json::Value;
use std::collections::BTreeSet;

fn demo() -> (Route, Plan) {
    let csv = "id,lat,lon,speed_kn,deviation_m\nA,46 10 N,30 40 E,,\nB,46 14 N,30 44 E,12,30\n\
               C,46 15 N,30 52 E,10,30\nD,46 10 N,30 56 E,8,20\nE,46 08 N,30 50 E,6,15\n";
    let route = planner_engine::csv::parse_csv(csv.as_bytes(), "demo.csv").unwrap_or_else(|e| panic!("{e}"));
    let settings = PlanSettings { draught_m: Some(9.0), ..PlanSettings::default() };
    let p = plan(&route, &common::example_ship(), &settings).unwrap_or_else(|e| panic!("{e}"));
    (route, p)
}

fn keys(v: &Value) -> BTreeSet<String> {
    v.as_object().map(|o| o.keys().cloned().collect()).unwrap_or_default()
}

fn set(k: &[&str]) -> BTreeSet<String> {
    k.iter().map(|s| s.to_string()).collect()
}

#[test]
fn plan_document_has_exactly_the_issue_shape() {
    let (_, p) = demo();
    let v: Value = serde_json::from_str(&plan_to_json(&p)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(keys(&v), set(&["points", "turns", "passage_time_s", "cost"]));
    let points = v["points"].as_array().map(Vec::as_slice).unwrap_or_default();
    assert_eq!(points.len(), p.point_count());
    for q in points {
        assert_eq!(keys(q), set(&["lat_deg", "lon_deg", "course_deg", "speed_kn", "t_s", "rudder_deg", "kind"]));
    }
    let kinds: BTreeSet<&str> = points.iter().filter_map(|q| q["kind"].as_str()).collect();
    assert_eq!(kinds, ["arc", "braking_start", "end_of_turn", "leg", "stop", "wheel_over"].into_iter().collect());
    let turns = v["turns"].as_array().map(Vec::as_slice).unwrap_or_default();
    assert_eq!(turns.len(), 3);
    for t in turns {
        assert_eq!(keys(t), set(&["wp", "turn_deg", "rudder_deg", "wheel_over", "end_of_turn", "dt1_s", "dt2_s"]));
        assert_eq!(keys(&t["wheel_over"]), set(&["lat_deg", "lon_deg"]));
        assert_eq!(keys(&t["end_of_turn"]), set(&["lat_deg", "lon_deg"]));
    }
    assert_eq!(turns[0]["wp"], "B");
    // The first point: WP A at t = 0 at the first leg's speed, in knots.
    assert_eq!(points[0]["t_s"], 0.0);
    assert!((points[0]["speed_kn"].as_f64().unwrap_or(0.0) - 12.0).abs() < 1e-9);
}

#[test]
fn json_round_trip_is_the_same_plan() {
    let (_, p) = demo();
    let doc = PlanDocument::from_plan(&p);
    let back = PlanDocument::from_json(&doc.to_json()).unwrap_or_else(|e| panic!("{e}"));
    // Bit for bit (serde_json with float_roundtrip).
    assert_eq!(back, doc);
    // And back in SI, the same points as the plan's matrices.
    let si = back.to_points();
    for (a, b) in si.iter().zip(p.points()) {
        assert_eq!(a.kind, b.kind);
        assert_eq!(a.t_s, b.t_s);
        for (x, y) in [
            (a.lat_rad, b.lat_rad),
            (a.lon_rad, b.lon_rad),
            (a.course_rad, b.course_rad),
            (a.speed_mps, b.speed_mps),
            (a.rudder_rad, b.rudder_rad),
        ] {
            assert!((x - y).abs() <= 4.0 * f64::EPSILON * y.abs().max(1.0), "{x} vs {y}");
        }
    }
    // A document with an extra or missing field is refused.
    assert!(PlanDocument::from_json(r#"{"points":[],"turns":[],"passage_time_s":1,"cost":2,"x":3}"#).is_err());
    assert!(PlanDocument::from_json(r#"{"points":[],"turns":[],"passage_time_s":1}"#).is_err());
}

#[test]
fn turn_report_document_has_exactly_the_issue_shape() {
    let r = turn_report(0.88, 9.61, 1.69, 28.0, 12.0).unwrap_or_else(|e| panic!("{e}"));
    let v: Value = serde_json::from_str(&turn_report_to_json(&r)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        keys(&v),
        set(&["dt1_s", "dt2_s", "tau_s", "dk1_deg", "dk2_deg", "advance_m", "transfer_m", "wheel_over_distance_m"])
    );
    assert!(v["wheel_over_distance_m"].as_f64().unwrap_or(0.0) > 0.0);
}

#[test]
fn svg_draws_route_legs_arcs_wheel_over_braking_and_a_scale_bar() {
    let (route, p) = demo();
    let s = plan_svg(&p, &route, &SvgOptions::default());
    assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
    assert_eq!(s.matches("wheel-over t=").count(), 3);
    assert_eq!(s.matches("end of turn t=").count(), 3);
    assert_eq!(s.matches("braking start t=").count(), 1);
    assert!(s.contains("stroke=\"#d0342c\""), "arcs");
    assert!(s.contains("stroke=\"#1f5fbf\""), "legs");
    assert!(s.contains("stroke-dasharray=\"6 4\""), "route");
    assert!(s.contains(" nmi (scale at ") || s.contains(" cables ("), "scale bar");
    for id in ["A", "B", "C", "D", "E"] {
        assert!(s.contains(&format!(">WP {id}<")));
    }
    // Well-formed enough for an XML parser.
    assert!(roxmltree::Document::parse(&s).is_ok());
}

#[test]
fn point_kind_codes_are_the_message_constants() {
    use planner_engine::PointKind;
    for code in 0..=5u8 {
        assert_eq!(PointKind::from_code(code).map(PointKind::code), Some(code));
    }
    assert_eq!(PointKind::from_code(6), None);
    assert_eq!(PointKind::Leg.code(), 0);
    assert_eq!(PointKind::Stop.code(), 5);
    // Segments carry the waypoint index the message wants, in sailing order.
    let (route, p) = demo();
    let idx: Vec<usize> = p.segments.iter().map(|s| s.waypoint_index).collect();
    assert_eq!(idx, [1, 1, 2, 2, 3, 3, 4]);
    for s in &p.segments {
        match &s.kind {
            planner_engine::plan::SegmentKind::Leg { to_wp, .. } => {
                assert_eq!(&route.waypoints[s.waypoint_index].id, to_wp)
            }
            planner_engine::plan::SegmentKind::Arc { wp } => assert_eq!(&route.waypoints[s.waypoint_index].id, wp),
        }
    }
}
