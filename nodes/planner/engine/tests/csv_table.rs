//! The CSV waypoint table: accepted and rejected inputs.

use planner_engine::csv::parse_csv;
use planner_engine::route::{IssueCode, Severity};

#[test]
fn good_tables() {
    let t = "# comment\n\nid,lat,lon,speed_kn,deviation_m,name,safety,geometry\n\
             A,46 18.93 N,30 41.58 E,,,Start,,\n\
             B,46.3216667,30.6658333,8,20,Pilot,0.9,orthodrome\n";
    let r = match parse_csv(t.as_bytes(), "dir/approach.csv") {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(r.name, "approach");
    assert_eq!(r.waypoints.len(), 2);
    let b = &r.waypoints[1];
    assert_eq!(b.id, "B");
    assert_eq!(b.name.as_deref(), Some("Pilot"));
    assert_eq!(b.line, Some(5));
    assert!((b.leg.planned_speed_mps.unwrap_or(0.0) - 8.0 * 1852.0 / 3600.0).abs() < 1e-12);
    assert_eq!(b.leg.xtd_port_m, Some(20.0));
    assert_eq!(b.leg.safety_coefficient, Some(0.9));
    assert_eq!(b.leg.geometry, planner_engine::geometry::LegGeometry::Orthodrome);
    assert!((r.waypoints[0].position.lat_rad.to_degrees() - (46.0 + 18.93 / 60.0)).abs() < 1e-12);
    // Columns in any order, BOM tolerated; values on the first row warn.
    let t = "\u{feff}lon,lat,id,speed_kn\n30.5,46.1,1,9\n30.6,46.2,2,\n";
    let r = match parse_csv(t.as_bytes(), "b.csv") {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(r.warnings.len(), 1);
    assert_eq!(r.warnings[0].code, IssueCode::FirstWaypointLeg);
}

#[test]
fn bad_tables_name_line_and_reason() {
    // (table, code expected among the errors, text expected in the message)
    let cases: [(&str, IssueCode, &str); 12] = [
        ("id,lat,lon,sped_kn\n1,1,1,5\n2,2,2,5\n", IssueCode::CsvFormat, "unknown column \"sped_kn\""),
        ("id,lat\n1,1\n2,2\n", IssueCode::CsvFormat, "required column \"lon\""),
        ("", IssueCode::CsvFormat, "no header"),
        ("id,lat,lon\n1,1,1\n", IssueCode::MissingElement, "at least two"),
        ("id,lat,lon\n1,1,1\n2,2\n", IssueCode::CsvFormat, "line 3"),
        ("id,lat,lon\n1,95,1\n2,2,2\n", IssueCode::BadValue("lat".into()), "beyond ±90"),
        ("id,lat,lon\n1,1,181\n2,2,2\n", IssueCode::BadValue("lon".into()), "beyond ±180"),
        ("id,lat,lon\n1,1,1\n1,2,2\n", IssueCode::DuplicateWaypointId, "appears twice"),
        ("id,lat,lon,speed_kn\n1,1,1,\n2,2,2,-3\n", IssueCode::BadValue("speed_kn".into()), "positive number of knots"),
        ("id,lat,lon,speed_kn\n1,1,1,\n2,2,2,NaN\n", IssueCode::BadValue("speed_kn".into()), "NaN"),
        ("id,lat,lon\n1,46 61 N,1\n2,2,2\n", IssueCode::BadValue("lat".into()), "minutes"),
        ("id,lat,lon\n,1,1\n2,2,2\n", IssueCode::MissingAttribute("id".into()), "empty id"),
    ];
    for (table, code, text) in cases {
        let e = match parse_csv(table.as_bytes(), "t.csv") {
            Ok(r) => panic!("accepted {table:?}: {r:?}"),
            Err(e) => e,
        };
        let msg = e.to_string();
        assert!(msg.starts_with("t.csv:"), "{msg}");
        assert!(
            e.issues().iter().any(|i| i.severity == Severity::Error && i.code == code),
            "{table:?}: {code:?} not in {:#?}",
            e.issues()
        );
        assert!(msg.contains(text), "{table:?}: {msg}");
    }
}
