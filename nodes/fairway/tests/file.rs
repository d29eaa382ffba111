//! Area files that are not areas are refused with the feature's index and
//! the reason (RFC 7946 §3.1.1, §3.1.6; `usv:area`).

mod common;

use common::*;
use usv_fairway::{AreaKind, FairwayError, FairwayMap};

fn refused(text: &str) -> Vec<(Option<usize>, String)> {
    match FairwayMap::parse(text, "test.geojson") {
        Ok(_) => panic!("accepted: {text}"),
        Err(e @ FairwayError::Invalid { .. }) => {
            println!("{e}");
            e.problems().iter().map(|p| (p.feature, p.reason.clone())).collect()
        }
        Err(e) => panic!("{e}"),
    }
}

fn good() -> String {
    feature("fairway", "channel", &[ring(&rect(-500.0, 500.0, -100.0, 100.0))])
}

#[test]
fn the_constructed_chornomorsk_file_reads() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../planner/engine/tests/data/chornomorsk_fairway.geojson");
    let map = match FairwayMap::load(&path) {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    let kinds: Vec<AreaKind> = map.areas().iter().map(|a| a.kind).collect();
    assert_eq!(kinds, [AreaKind::Fairway, AreaKind::NoGo]);
    println!(
        "radius {:.0} m, scale error bound {:.2e}, {} edge pieces",
        map.radius_m(),
        map.scale_error_bound(),
        map.edge_count()
    );
    assert!(map.radius_m() < 2500.0 && map.scale_error_bound() < 1e-7);
}

#[test]
fn each_malformed_feature_is_named_by_index() {
    let pos = |s: &str| {
        format!(
            r#"{{"type": "Feature", "properties": {{"usv:area": "no_go"}}, "geometry": {{"type": "Polygon", "coordinates": [[{s}]]}}}}"#
        )
    };
    // (feature 1 as written, what the reason must say)
    let cases: Vec<(String, &str)> = vec![
        (pos("[30.66, 46.32], [30.67, 46.32], [30.67, 46.33], [30.66, 46.331]"), "not closed"),
        (pos("[30.66, 46.32], [30.67, 46.32], [30.66, 46.32]"), "3 positions"),
        (pos("[30.66, 146.32], [30.67, 46.32], [30.67, 46.33], [30.66, 146.32]"), "latitude 146.32"),
        (pos("[230.66, 46.32], [30.67, 46.32], [30.67, 46.33], [230.66, 46.32]"), "longitude 230.66"),
        (pos("[30.66], [30.67, 46.32], [30.67, 46.33], [30.66]"), "1 numbers"),
        // Three corners on one line (1.5 m long: the parallel is straight there).
        (pos("[30.66, 46.32], [30.66001, 46.32], [30.66002, 46.32], [30.66, 46.32]"), "no area"),
        (pos("[30.66, 46.32], [30.66, 46.32], [30.66, 46.32], [30.66, 46.32]"), "fewer than three distinct corners"),
        // Out along a parallel and back over it.
        (pos("[30.66, 46.32], [30.67, 46.32], [30.68, 46.32], [30.66, 46.32]"), "crosses itself"),
        // A bow tie.
        (pos("[30.66, 46.32], [30.67, 46.33], [30.67, 46.32], [30.66, 46.33], [30.66, 46.32]"), "crosses itself"),
        (
            r#"{"type": "Feature", "properties": {"usv:area": "harbour"}, "geometry": {"type": "Polygon", "coordinates": [[[30.66, 46.32], [30.67, 46.32], [30.67, 46.33], [30.66, 46.32]]]}}"#.into(),
            "\"fairway\" or \"no_go\"",
        ),
        (
            r#"{"type": "Feature", "properties": {"name": "Pier 3"}, "geometry": {"type": "Polygon", "coordinates": [[[30.66, 46.32], [30.67, 46.32], [30.67, 46.33], [30.66, 46.32]]]}}"#.into(),
            "no property \"usv:area\"",
        ),
        (
            r#"{"type": "Feature", "properties": {"usv:area": "no_go"}, "geometry": {"type": "LineString", "coordinates": [[30.66, 46.32], [30.67, 46.32]]}}"#.into(),
            "LineString",
        ),
        (r#"{"type": "Feature", "properties": {"usv:area": "no_go"}, "geometry": null}"#.into(), "no geometry"),
        (r#"{"type": "Point", "coordinates": [30.66, 46.32]}"#.into(), "not a GeoJSON Feature"),
        (
            feature(
                "fairway",
                "holed",
                &[ring(&rect(-500.0, 500.0, -100.0, 100.0)), ring(&rect(600.0, 700.0, -10.0, 10.0))],
            ),
            "ring 1 (hole) lies outside",
        ),
    ];
    for (bad, reason) in cases {
        let problems = refused(&collection(&[good(), bad.clone(), good()]));
        assert_eq!(problems.len(), 1, "{bad}: {problems:?}");
        assert_eq!(problems[0].0, Some(1), "{bad}: {problems:?}");
        assert!(problems[0].1.contains(reason), "{bad}: {:?} does not say {reason:?}", problems[0].1);
    }
}

#[test]
fn every_problem_is_reported_not_just_the_first() {
    let open = r#"{"type": "Feature", "properties": {"usv:area": "fairway", "name": "open"}, "geometry": {"type": "Polygon", "coordinates": [[[30.66, 46.32], [30.67, 46.32], [30.67, 46.33], [30.66, 46.34]]]}}"#;
    let text = collection(&[good(), open.into(), good(), open.into()]);
    let err = FairwayMap::parse(&text, "two.geojson").err().map(|e| e.to_string()).unwrap_or_default();
    println!("{err}");
    assert!(err.starts_with("two.geojson: area file refused: 2 problems"), "{err}");
    assert!(err.contains("feature #1 (\"open\"): ring 0 (exterior): not closed"), "{err}");
    assert!(err.contains("feature #3 (\"open\")"), "{err}");
}

#[test]
fn files_that_are_no_feature_collection_are_refused() {
    for (text, reason) in [
        ("not json", "not JSON"),
        (r#"{"type": "Feature", "properties": {}, "geometry": null}"#, "a FeatureCollection is expected"),
        (r#"{"type": "FeatureCollection"}"#, "without a \"features\" array"),
        (r#"{"type": "FeatureCollection", "features": []}"#, "no features"),
        // JSON has no NaN; a number too large for f64 is not JSON to serde_json.
        (
            r#"{"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"usv:area": "no_go"}, "geometry": {"type": "Polygon", "coordinates": [[[1e999, 46.32], [30.67, 46.32], [30.67, 46.33], [1e999, 46.32]]]}}]}"#,
            "not JSON",
        ),
    ] {
        let problems = refused(text);
        assert_eq!(problems.len(), 1, "{text}");
        assert_eq!(problems[0].0, None);
        assert!(problems[0].1.contains(reason), "{text}: {:?}", problems[0].1);
    }
    let far = collection(&[good(), feature("no_go", "far", &[ring(&rect(250_000.0, 251_000.0, 0.0, 1000.0))])]);
    let problems = refused(&far);
    assert!(problems.iter().any(|p| p.1.contains("split the file")), "{problems:?}");
}

#[test]
fn a_multipolygon_a_third_coordinate_and_the_other_winding_are_taken() {
    let text = r#"{"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {"usv:area": "fairway"}, "geometry": {"type": "MultiPolygon", "coordinates": [
        [[[30.66, 46.32, 0], [30.66, 46.33, 0], [30.67, 46.33, 0], [30.67, 46.32, 0], [30.66, 46.32, 0]]],
        [[[30.68, 46.32], [30.69, 46.32], [30.69, 46.33], [30.68, 46.33], [30.68, 46.32]]]
      ]}}]}"#;
    let map = match FairwayMap::parse(text, "multi") {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(map.areas()[0].name, "feature #0");
    let inside = usv_navmath::GeoPoint::from_degrees(46.325, 30.665, 0.0);
    let between = usv_navmath::GeoPoint::from_degrees(46.325, 30.675, 0.0);
    let second = usv_navmath::GeoPoint::from_degrees(46.325, 30.685, 0.0);
    assert!(map.is_navigable(&inside) && map.is_navigable(&second) && !map.is_navigable(&between));
}
