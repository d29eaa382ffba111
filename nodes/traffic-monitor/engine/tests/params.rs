//! Parameters: defaults valid and printable, unknown keys refused, every
//! range checked.

use traffic_monitor_engine::{Engine, Params};

#[test]
fn defaults_are_valid_and_round_trip_through_yaml() {
    let p = Params::default();
    p.validate().expect("defaults valid");
    let yaml = serde_yaml::to_string(&p).expect("serialise");
    let back: Params = serde_yaml::from_str(&yaml).expect("parse");
    assert_eq!(back, p);
    // A partial file keeps the defaults for the rest.
    let q: Params = serde_yaml::from_str("cpa_limit_m: 926.0\nadvice:\n  margin_m: 100.0\n").expect("parse");
    assert_eq!((q.cpa_limit_m, q.advice.margin_m, q.tcpa_limit_s), (926.0, 100.0, 720.0));
}

#[test]
fn unknown_keys_are_refused() {
    for text in ["cpa_limit: 1852\n", "advice:\n  turning:\n    t3_s: 1.0\n"] {
        assert!(serde_yaml::from_str::<Params>(text).is_err(), "{text}");
    }
}

#[test]
fn out_of_range_values_are_refused() {
    type Change = Box<dyn Fn(&mut Params)>;
    let cases: Vec<(&str, Change)> = vec![
        ("cpa_limit_m", Box::new(|p| p.cpa_limit_m = 0.0)),
        ("cpa_limit_m", Box::new(|p| p.cpa_limit_m = f64::NAN)),
        ("tcpa_limit_s", Box::new(|p| p.tcpa_limit_s = -1.0)),
        ("cpa_hysteresis_m", Box::new(|p| p.cpa_hysteresis_m = 5000.0)),
        ("lost_after_s", Box::new(|p| p.lost_after_s = 200.0)),
        ("lost_after_slow_s", Box::new(|p| p.lost_after_slow_s = 400.0)),
        ("lost_after_class_b_s", Box::new(|p| p.lost_after_class_b_s = 10.0)),
        ("max_targets", Box::new(|p| p.max_targets = 0)),
        ("own_mmsi", Box::new(|p| p.own_mmsi = 1_000_000_000)),
        ("condition_refresh_s", Box::new(|p| p.condition_refresh_s = 0.0)),
        ("advice.max_alteration_rad", Box::new(|p| p.advice.max_alteration_rad = 4.0)),
        ("advice.speed_time_constant_s", Box::new(|p| p.advice.speed_time_constant_s = -5.0)),
        ("advice.turning", Box::new(|p| p.advice.turning.t2_s = p.advice.turning.t1_s)),
        ("advice.turning.a_omega_rad_s", Box::new(|p| p.advice.turning.a_omega_rad_s = 0.0)),
    ];
    for (field, change) in cases {
        let mut p = Params::default();
        change(&mut p);
        let err = p.validate().expect_err(field).to_string();
        assert!(err.contains(field), "{field}: {err}");
        assert!(Engine::new(p).is_err());
    }
}
