//! The RTZ samples of AndyNibbs/RTZ against the reference checker's report
//! (`SampleFiles/2020-07-09Report.txt`, copied with the samples to
//! `tests/data/rtz-andynibbs/`).
//!
//! Every sample the report passes loads; every sample it fails is rejected;
//! where our checks cover the report's reason, the same kind of finding is
//! among ours. Documented differences (see the crate README):
//! - `12AndOldSTMSchema.rtz`: the report fails it on the old STM extension
//!   schema (which imports RTZ 1.1 into a 1.2 file); we do not load foreign
//!   extension schemas, and reject it because its waypoints lack the
//!   `revision` that 1.2 requires — same verdict, another (also true) reason.
//! - `*.rtzp` (zip containers): not read; rejected as unsupported.
//! - Where the reference repeats one fault as a schema error and a semantic
//!   error (geometryType, missing id), we report it once.

mod common;

use planner_engine::plan::{PlanError, PlanSettings};
use planner_engine::route::{IssueCode, IssueCode::*, Severity};
use planner_engine::rtz::{RtzOptions, parse_rtz};
use planner_engine::{load_route, plan};
use std::collections::HashMap;

struct Case {
    file: &'static str,
    /// The report's verdict: SUCCESS (true) or FAILURE (false).
    loads: bool,
    errors: Vec<IssueCode>,
    warnings: Vec<IssueCode>,
}

fn bad(a: &str) -> IssueCode {
    BadAttribute(a.into())
}

fn missing(a: &str) -> IssueCode {
    MissingAttribute(a.into())
}

fn cases() -> Vec<Case> {
    let c = |file, loads, errors, warnings| Case { file, loads, errors, warnings };
    vec![
        c("AllOptionalElements/RTZ1.2AllOptionalElementsAndAttributes.rtz", true, vec![], vec![]),
        c("DefaultWaypoint/DefaultWaypoint.rtz", true, vec![], vec![FirstWaypointLeg]),
        c("LegExtensionConsiderations/10SimpleLegExtension.rtz", false, vec![UnexpectedElement], vec![]),
        c("LegExtensionConsiderations/11SimpleLegExtension.rtz", false, vec![UnexpectedElement], vec![]),
        // Report: STM schema error. Ours: the missing 1.2 revisions (5 waypoints).
        c("LegExtensionConsiderations/12AndOldSTMSchema.rtz", false, vec![missing("revision"); 5], vec![]),
        c("LegExtensionConsiderations/12AndUpdatedUnofficalSTMSchema.rtz", true, vec![], vec![]),
        c("LegExtensionConsiderations/12SimpleLegExtension.rtz", true, vec![], vec![]),
        c("MandatoryElementsRtzSchema10/RTZ1.0MandatoryElementsAndAttributes.rtz", true, vec![], vec![]),
        c("MikhailTestFilesConvertedTo12/JPNGO_STLAW_BASE_RTZ.rtz", true, vec![], vec![]),
        c("MikhailTestFilesConvertedTo12/JPNGO_STLAW_BASIC_RTZ.rtz", true, vec![], vec![]),
        c("MikhailTestFilesConvertedTo12/JPNGO_STLAW_MANUFACTURER_RTZ.rtz", true, vec![], vec![Mmsi]),
        c("RevisionAttribute/RevisionAttribute.rtz", true, vec![], vec![FirstWaypointLeg]),
        c("RTZ11AllOptionalElements/RTZ1.1AllOptionalElementsAndAttributes.rtz", true, vec![], vec![FirstWaypointLeg]),
        c(
            "Warnings/ScheduleWarnings.rtz",
            false,
            vec![ScheduleTimeOrder],
            vec![FirstWaypointLeg, ScheduleWaypointOrder, ScheduleIncomplete],
        ),
        c(
            "Errors/Esoteric/EsotericRouteInfoError.rtz",
            false,
            vec![UnexpectedElement, ValidityPeriod],
            vec![NonStandardExtension],
        ),
        c(
            "Errors/Esoteric/EsotericScheduleError.rtz",
            false,
            vec![bad("windDirection"), bad("windSpeed"), bad("currentSpeed"), bad("currentDirection")],
            vec![],
        ),
        c("Errors/MainlineErrors/DuplicateWaypointIdError.rtz", false, vec![DuplicateWaypointId], vec![]),
        c("Errors/MainlineErrors/GeometryTypeError.rtz", false, vec![bad("geometryType")], vec![]),
        c("Errors/MainlineErrors/MissingWaypointIdError.rtz", false, vec![missing("id"), missing("revision")], vec![]),
        c("Errors/MainlineErrors/NegativeRevisionError.rtz", false, vec![bad("revision")], vec![]),
        c("Errors/MainlineErrors/NonsenseGeometryTypeError.rtz", false, vec![bad("geometryType")], vec![]),
        c("Errors/MainlineErrors/RouteNameDoesNotMatchFilenameError.rtz", false, vec![RouteNameMismatch], vec![]),
        c(
            "Errors/MainlineErrors/ScheduleError.rtz",
            false,
            vec![
                bad("etd"),
                ScheduleTimeOrder,
                ScheduleUnknownWaypoint,
                ScheduleUnknownWaypoint,
                ScheduleUnknownWaypoint,
                ScheduleUnknownWaypoint,
                ScheduleUnknownWaypoint,
            ],
            vec![ScheduleIncomplete, ScheduleIncomplete],
        ),
        c("Rtzp/Basic/DefaultWaypoint.rtz", true, vec![], vec![FirstWaypointLeg]),
        c("Rtzp/WithAttachments/source/rtzp_with_attachments.rtz", true, vec![], vec![]),
        // The report passes the containers; we do not open zip files.
        c("Rtzp/Basic/defaultwaypoint.rtzp", false, vec![Unsupported], vec![]),
        c("Rtzp/WithAttachments/rtzp_with_attachments.rtzp", false, vec![Unsupported], vec![]),
    ]
}

fn samples() -> std::path::PathBuf {
    common::workspace_data().join("rtz-andynibbs/SampleFiles")
}

fn counts(v: &[IssueCode]) -> HashMap<IssueCode, usize> {
    let mut m = HashMap::new();
    for c in v {
        *m.entry(c.clone()).or_insert(0) += 1;
    }
    m
}

#[test]
fn every_sample_agrees_with_the_reference_report() {
    let mut seen = 0;
    for case in cases() {
        let path = samples().join(case.file);
        let result = load_route(&path);
        let issues = match &result {
            Ok(r) => r.warnings.clone(),
            Err(e) => e.issues().to_vec(),
        };
        assert_eq!(result.is_ok(), case.loads, "{}: {:?}", case.file, result.as_ref().map(|r| &r.warnings).err());
        let errors: Vec<IssueCode> =
            issues.iter().filter(|i| i.severity == Severity::Error).map(|i| i.code.clone()).collect();
        let warnings: Vec<IssueCode> =
            issues.iter().filter(|i| i.severity == Severity::Warning).map(|i| i.code.clone()).collect();
        assert_eq!(counts(&errors), counts(&case.errors), "{}: errors {issues:#?}", case.file);
        assert_eq!(counts(&warnings), counts(&case.warnings), "{}: warnings {issues:#?}", case.file);
        // Every rejection names the file, and every finding its element.
        if let Err(e) = &result {
            let text = e.to_string();
            assert!(text.contains(case.file.rsplit('/').next().unwrap_or("")), "{text}");
            assert!(issues.iter().all(|i| !i.element.is_empty() && !i.message.is_empty()));
        }
        seen += 1;
    }
    // Every .rtz/.rtzp file of the collection is in the table.
    let mut on_disk = Vec::new();
    fn walk(d: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        let Ok(rd) = std::fs::read_dir(d) else { return };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out)
            } else if p.extension().is_some_and(|x| x == "rtz" || x == "rtzp") {
                out.push(p)
            }
        }
    }
    walk(&samples(), &mut on_disk);
    assert_eq!(on_disk.len(), seen, "samples on disk not in the table");
}

#[test]
fn messages_name_line_element_and_reason() {
    let e = match load_route(&samples().join("Errors/MainlineErrors/NegativeRevisionError.rtz")) {
        Err(e) => e,
        Ok(_) => panic!("must be rejected"),
    };
    let text = e.to_string();
    println!("{text}");
    assert!(text.contains("NegativeRevisionError.rtz"));
    assert!(text.contains("line 8"));
    assert!(text.contains("waypoint id=1"));
    assert!(text.contains("revision=\"-1\""));
    let e = match load_route(&samples().join("Errors/MainlineErrors/DuplicateWaypointIdError.rtz")) {
        Err(e) => e,
        Ok(_) => panic!("must be rejected"),
    };
    assert!(e.to_string().contains("waypoint id 11 appears more than once"), "{e}");
}

#[test]
fn rtz_semantics_defaults_units_and_schedule_speeds() {
    // DefaultWaypoint.rtz: the default leg is orthodrome, most legs set it
    // back to loxodrome; the transatlantic leg to WP 6 keeps the default.
    let r = match load_route(&samples().join("DefaultWaypoint/DefaultWaypoint.rtz")) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    use planner_engine::geometry::LegGeometry::*;
    let geo: Vec<_> = r.waypoints[1..].iter().map(|w| w.leg.geometry).collect();
    assert_eq!(geo[4], Orthodrome, "leg to WP 6");
    assert!(geo.iter().enumerate().all(|(i, g)| i == 4 || *g == Loxodrome));
    let w6 = &r.waypoints[5];
    assert_eq!(w6.id, "6");
    // starboardXTD 4.0 NM on the leg; portsideXTD likewise; speedMax from the default (15 kn).
    assert!((w6.leg.xtd_starboard_m.unwrap_or(0.0) - 4.0 * 1852.0).abs() < 1e-9);
    assert!((w6.leg.speed_max_mps.unwrap_or(0.0) - 15.0 * 1852.0 / 3600.0).abs() < 1e-9);
    // A leg's own value wins over the default: WP 2 has speedMax 8.
    assert!((r.waypoints[1].leg.speed_max_mps.unwrap_or(0.0) - 8.0 * 1852.0 / 3600.0).abs() < 1e-9);
    // Radius from the default waypoint (0.6 NM).
    assert!((w6.turn_radius_m.unwrap_or(0.0) - 0.6 * 1852.0).abs() < 1e-9);

    // Schedule speeds belong to the leg arriving at the waypoint; manual
    // wins over calculated; another schedule can be chosen.
    let path = samples().join("MikhailTestFilesConvertedTo12/JPNGO_STLAW_MANUFACTURER_RTZ.rtz");
    let bytes = std::fs::read(&path).unwrap_or_default();
    let file = path.display().to_string();
    let first = parse_rtz(&bytes, &file, &RtzOptions::default());
    let other = parse_rtz(&bytes, &file, &RtzOptions { schedule_id: Some("1".into()), ..RtzOptions::default() });
    let (Ok(first), Ok(other)) = (first, other) else { panic!("loads") };
    let kn = |r: &planner_engine::Route, i: usize| r.waypoints[i].leg.planned_speed_mps.map(|v| v * 3600.0 / 1852.0);
    assert_eq!(kn(&first, 0), None, "no leg arrives at the first waypoint");
    for (i, want) in [(1, 10.0), (2, 10.5), (3, 11.0), (4, 11.5), (5, 12.0)] {
        assert!((kn(&first, i).unwrap_or(0.0) - want).abs() < 1e-9, "wp index {i}");
        assert!((kn(&other, i).unwrap_or(0.0) - 11.4).abs() < 1e-9);
    }
    // 1.0: ids not in index order, all four quadrants, across 180°.
    let r = match load_route(&samples().join("MandatoryElementsRtzSchema10/RTZ1.0MandatoryElementsAndAttributes.rtz")) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let ids: Vec<&str> = r.waypoints.iter().map(|w| w.id.as_str()).collect();
    assert_eq!(ids, ["11", "2", "43", "4", "0", "5"]);
}

#[test]
fn loadable_samples_plan_or_say_which_turn_does_not_fit() {
    let ship = common::example_ship();
    // Ocean routes: a point every nautical mile keeps the debug run short.
    let settings = PlanSettings {
        draught_m: Some(8.0),
        leg_spacing_m: 1852.0,
        braking: None,
        default_speed_mps: Some(7.0),
        ..PlanSettings::default()
    };
    let mut planned = 0;
    for case in cases().into_iter().filter(|c| c.loads) {
        let route = match load_route(&samples().join(case.file)) {
            Ok(r) => r,
            Err(e) => panic!("{e}"),
        };
        match plan(&route, &ship, &settings) {
            Ok(p) => {
                planned += 1;
                assert!(p.point_count() > route.waypoints.len());
            }
            // St John's and Milford Haven harbour legs of a few hundred metres.
            Err(PlanError::DoesNotFit { problems }) => {
                assert!(
                    case.file.contains("DefaultWaypoint") || case.file.contains("RevisionAttribute"),
                    "{}",
                    case.file
                );
                assert!(!problems.is_empty());
            }
            Err(e) => panic!("{}: {e}", case.file),
        }
    }
    assert!(planned >= 8);
}

#[test]
fn hostile_xml_is_rejected_not_a_panic() {
    let opts = RtzOptions { require_name_matches_file: false, ..RtzOptions::default() };
    let cases: [&[u8]; 8] = [
        b"",
        b"not xml",
        b"<?xml version=\"1.0\"?><route/>",
        b"<route xmlns=\"http://www.cirm.org/RTZ/1/2\" version=\"1.2\"/>",
        b"<!DOCTYPE r [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;\">]><route>&b;</route>",
        b"\xff\xfe<route/>",
        b"<route xmlns=\"http://www.cirm.org/RTZ/1/2\" version=\"1.1\"><routeInfo routeName=\"x\"/><waypoints>\
           <waypoint id=\"1\" revision=\"0\"><position lat=\"95\" lon=\"0\"/></waypoint>\
           <waypoint id=\"2\" revision=\"0\"><position lat=\"NaN\" lon=\"1e400\"/></waypoint></waypoints></route>",
        b"<route xmlns=\"http://www.cirm.org/RTZ/1/2\" version=\"1.2\"><routeInfo routeName=\"x\"/><waypoints>\
           <waypoint id=\"1\" revision=\"0\"><position lat=\"1\" lon=\"0\"/></waypoint></waypoints>text</route>",
    ];
    for c in cases {
        match parse_rtz(c, "x.rtz", &opts) {
            Ok(r) => panic!("accepted {:?} as {r:?}", String::from_utf8_lossy(c)),
            Err(e) => assert!(!e.issues().is_empty(), "{e}"),
        }
    }
}

#[test]
fn options_for_routes_without_a_file_and_the_size_limit() {
    let path = samples().join("Errors/MainlineErrors/RouteNameDoesNotMatchFilenameError.rtz");
    let bytes = std::fs::read(&path).unwrap_or_default();
    // Sent from shore: no file name to match.
    let opts = RtzOptions { require_name_matches_file: false, ..RtzOptions::default() };
    assert!(parse_rtz(&bytes, "from shore", &opts).is_ok());
    // Above the 400 kB limit (padding in a comment keeps it valid XML).
    let mut big = bytes.clone();
    big.extend(b"<!--");
    big.extend(std::iter::repeat_n(b'x', 410 * 1024));
    big.extend(b"-->");
    match parse_rtz(&big, "RouteNameDoesMatchFilename.rtz", &RtzOptions::default()) {
        Err(e) => assert!(e.issues().iter().any(|i| i.code == FileTooLarge), "{e}"),
        Ok(_) => panic!("too large"),
    }
    let unlimited = RtzOptions { max_file_bytes: None, ..RtzOptions::default() };
    assert!(parse_rtz(&big, "RouteNameDoesMatchFilename.rtz", &unlimited).is_ok());
}
