//! Parameters: defaults valid and printable, unknown keys refused, every
//! range checked.

use safety_monitor_engine::{Engine, Params};

#[test]
fn defaults_are_valid_and_round_trip_through_yaml() {
    let p = Params::default();
    p.validate().expect("defaults valid");
    let yaml = serde_yaml::to_string(&p).expect("serialise");
    let back: Params = serde_yaml::from_str(&yaml).expect("parse");
    assert_eq!(back, p);
    // A partial file keeps the defaults for the rest.
    let q: Params = serde_yaml::from_str(
        "depth:\n  safety_depth_m: 3.0\n  draught_m: 9.5\nswept_path:\n  hull:\n    beam_m: 40.0\n",
    )
    .expect("parse");
    assert_eq!((q.depth.safety_depth_m, q.depth.draught_m, q.swept_path.hull.beam_m), (3.0, Some(9.5), 40.0));
    assert_eq!(q.depth.transducer_depth_m, None);
    assert_eq!(q.position, Params::default().position);
}

#[test]
fn unknown_keys_are_refused() {
    for text in ["safety_depth_m: 2.0\n", "depth:\n  safety_depth: 2.0\n", "swept_path:\n  hull:\n    draught_m: 9.0\n"]
    {
        assert!(serde_yaml::from_str::<Params>(text).is_err(), "{text}");
    }
}

#[test]
fn out_of_range_values_are_refused() {
    type Change = Box<dyn Fn(&mut Params)>;
    let cases: Vec<(&str, Change)> = vec![
        ("depth.safety_depth_m", Box::new(|p| p.depth.safety_depth_m = -1.0)),
        ("depth.safety_depth_m", Box::new(|p| p.depth.safety_depth_m = f64::NAN)),
        ("depth.transducer_depth_m", Box::new(|p| p.depth.transducer_depth_m = Some(-0.5))),
        ("depth.draught_m", Box::new(|p| p.depth.draught_m = Some(0.0))),
        ("depth.median_samples", Box::new(|p| p.depth.median_samples = 4)),
        ("depth.median_samples", Box::new(|p| p.depth.median_samples = 0)),
        ("depth.trend_min_span_s", Box::new(|p| p.depth.trend_min_span_s = 100.0)),
        ("depth.outlier_threshold", Box::new(|p| p.depth.outlier_threshold = 1.0)),
        ("depth.trend_horizon_s", Box::new(|p| p.depth.trend_horizon_s = 0.0)),
        ("position.radial_error_limit_m", Box::new(|p| p.position.radial_error_limit_m = 0.0)),
        ("position.radial_error_hysteresis_m", Box::new(|p| p.position.radial_error_hysteresis_m = 10.0)),
        ("position.fix_timeout_s", Box::new(|p| p.position.fix_timeout_s = f64::INFINITY)),
        ("dead_reckoning.fix_point_body_m[1]", Box::new(|p| p.dead_reckoning.fix_point_body_m = [0.0, 600.0, 0.0])),
        ("dead_reckoning.log_factor", Box::new(|p| p.dead_reckoning.log_factor = 2.0)),
        ("dead_reckoning.heading_error_rad", Box::new(|p| p.dead_reckoning.heading_error_rad = 1.0)),
        ("dead_reckoning.restart_interval_s", Box::new(|p| p.dead_reckoning.restart_interval_s = 1.0)),
        ("swept_path.min_edge_distance_m", Box::new(|p| p.swept_path.min_edge_distance_m = -1.0)),
        ("swept_path.arc_step_m", Box::new(|p| p.swept_path.arc_step_m = 0.0)),
        ("swept_path.hull.beam_m", Box::new(|p| p.swept_path.hull.beam_m = 0.0)),
        ("swept_path.hull.bow_forward_of_cg_m", Box::new(|p| p.swept_path.hull.bow_forward_of_cg_m = 300.0)),
        (
            "swept_path.hull.pivot_point_forward_of_cg_m",
            Box::new(|p| p.swept_path.hull.pivot_point_forward_of_cg_m = Some(150.0)),
        ),
        ("condition_refresh_s", Box::new(|p| p.condition_refresh_s = 0.5)),
    ];
    for (field, change) in cases {
        let mut p = Params::default();
        change(&mut p);
        let err = p.validate().expect_err(field).to_string();
        assert!(err.contains(field), "{field}: {err}");
        assert!(Engine::new(p).is_err());
    }
}
