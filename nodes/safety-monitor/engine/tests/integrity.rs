//! Position integrity: the 95 % radial error of the bivariate normal against
//! hand values and an independent integration, the covariances refused, the
//! alarm raised and cleared with hysteresis, and a real receiver's fixes as
//! the sensor bridge fills them.

mod common;

use common::*;
use safety_monitor_engine::integrity::{Horizontal, horizontal_covariance, probability_within, radius_of_probability};
use safety_monitor_engine::{Engine, ID_POSITION_INTEGRITY, Input, Output, Params, Rejection};
use sensor_bridge_engine::{BridgeConfig, Input as BridgeInput, Output as BridgeOutput, SensorBridge};
use usv_msgs::sensor_msgs::{NavSatFix, NavSatStatus};
use usv_msgs::usv::Alert;

/// √(−2 ln 0.05): the 95 % radius of a circular error in units of σ.
const K95: f64 = 2.447_746_830_680_816;

#[test]
fn radius_of_95_percent_against_hand_values() {
    // (σ1, σ2) [m] → r95 [m]. The circle: σ·√(−2 ln 0.05) (3 m → 7.34 m);
    // the line: 1.96·σ1. The ellipses by an independent method: ∫ of the
    // normal density of x1 times erf(√(r² − x1²)/(σ2√2)) over |x1| < r,
    // Simpson with 100 000 steps, bisected in r (Python, math.erf; 20 000
    // steps give the same to 1e-5 m).
    let cases = [
        (3.0, 3.0, 3.0 * K95),
        (3.0, 0.0, 3.0 * 1.959_963_984_540_054),
        (4.0, 2.0, 8.143_435),
        (5.0, 1.0, 9.852_038),
        (1.0, 0.98, 2.423_516),
    ];
    for (s1, s2, want) in cases {
        let r = radius_of_probability(s1 * s1, s2 * s2, 0.95);
        assert!((r - want).abs() < 2e-5, "σ = ({s1}, {s2}): {r} vs {want}");
        assert!((probability_within(s1 * s1, s2 * s2, r) - 0.95).abs() < 1e-9);
    }
    assert!((3.0 * K95 - 7.343_24).abs() < 1e-5);
    // 2DRMS of the 3 m circle is 2·√18 = 8.49 m: it holds 98.2 %, not 95 %.
    let drms2 = 2.0 * 18f64.sqrt();
    assert!((probability_within(9.0, 9.0, drms2) - (1.0 - (-4.0f64).exp())).abs() < 1e-9);
    assert_eq!(radius_of_probability(0.0, 0.0, 0.95), 0.0);
}

#[test]
fn the_radius_depends_on_the_ellipse_not_on_its_orientation() {
    // σ = (4, 2) m turned by 30°: E = 16 cos² + 4 sin², N = 16 sin² + 4 cos²,
    // EN = (16 − 4) sin cos → λ = 16 and 4, r95 8.1434 m as unturned.
    let (s, c) = 30f64.to_radians().sin_cos();
    let h = Horizontal {
        east_m2: 16.0 * c * c + 4.0 * s * s,
        north_m2: 16.0 * s * s + 4.0 * c * c,
        east_north_m2: 12.0 * s * c,
    };
    let (l1, l2) = h.eigenvalues();
    assert!((l1 - 16.0).abs() < 1e-12 && (l2 - 4.0).abs() < 1e-12);
    assert!((h.radial_error_95_m() - 8.143_435).abs() < 2e-5);
}

fn with_covariance(c: [f64; 4], kind: u8) -> NavSatFix {
    let mut f = fix(0.0, &Plane::at_deg(46.3, 30.9).origin, 1.0, 1.0);
    f.position_covariance = [c[0], c[1], 0.0, c[2], c[3], 0.0, 0.0, 0.0, 1.0];
    f.position_covariance_type = kind;
    f
}

#[test]
fn covariances_as_the_bridge_fills_them_and_the_ones_refused() {
    let (approx, diag, known) = (
        NavSatFix::COVARIANCE_TYPE_APPROXIMATED,
        NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN,
        NavSatFix::COVARIANCE_TYPE_KNOWN,
    );
    // HDOP 1.2 × UERE 4 m = 4.8 m each axis: r95 = 4.8·2.4477 = 11.75 m.
    let r = horizontal_covariance(&with_covariance([23.04, 0.0, 0.0, 23.04], approx)).expect("usable");
    assert!((r.radial_error_95_m() - 4.8 * K95).abs() < 1e-9);
    let cases: [([f64; 4], u8, Result<(), Rejection>); 9] = [
        ([9.0, 0.0, 0.0, 9.0], diag, Ok(())),
        ([9.0, 2.0, 2.0, 4.0], known, Ok(())),
        ([9.0, 0.0, 0.0, 9.0], NavSatFix::COVARIANCE_TYPE_UNKNOWN, Err(Rejection::CovarianceUnknown)),
        // A type code NavSatFix does not have.
        ([9.0, 0.0, 0.0, 9.0], 7, Err(Rejection::CovarianceInvalid)),
        ([f64::NAN, 0.0, 0.0, 9.0], diag, Err(Rejection::CovarianceInvalid)),
        ([-1.0, 0.0, 0.0, 9.0], diag, Err(Rejection::CovarianceInvalid)),
        // |ρ| > 1: not a covariance.
        ([1.0, 2.0, 2.0, 1.0], known, Err(Rejection::CovarianceInvalid)),
        ([9.0, 1.0, 2.0, 9.0], known, Err(Rejection::CovarianceInvalid)),
        // "Known" and all zeros: never filled.
        ([0.0, 0.0, 0.0, 0.0], known, Err(Rejection::CovarianceUnknown)),
    ];
    for (c, kind, want) in cases {
        assert_eq!(horizontal_covariance(&with_covariance(c, kind)).map(|_| ()), want, "{c:?} type {kind}");
    }
}

/// One fix a second with σ(s) on both axes (`None`: no fix sent), and a
/// tick; the times the integrity alarm was raised and cleared.
fn run(p: Params, until_s: u32, make: impl Fn(f64) -> Option<NavSatFix>) -> (Vec<f64>, Vec<f64>, Engine) {
    let mut e = Engine::new(p).expect("valid");
    let (mut raised, mut cleared) = (Vec::new(), Vec::new());
    for k in 0..=until_s {
        let s = f64::from(k);
        if let Some(f) = make(s) {
            e.step(Input::Fix(Box::new(f)), t(s));
        }
        let out = e.step(Input::Tick, t(s));
        for c in of(&out, ID_POSITION_INTEGRITY) {
            assert_eq!(
                (c.kind, c.priority, c.source.as_str()),
                (Alert::KIND_POSITION_INTEGRITY, Alert::PRIORITY_ALARM, "safety_monitor")
            );
            match (c.active, raised.len() > cleared.len()) {
                (true, false) => raised.push(s),
                (false, true) => cleared.push(s),
                _ => {}
            }
        }
    }
    (raised, cleared, e)
}

#[test]
fn the_alarm_follows_the_radial_error_with_hysteresis() {
    // Limit 10 m, hysteresis 1 m. σ = 3 m (r95 7.34 m) until t = 9, 4.2 m
    // (10.28 m) from t = 10: raised; 3.8 m (9.30 m, above 9 m) from t = 20:
    // held; 3.6 m (8.81 m) from t = 30: cleared.
    let plane = Plane::at_deg(46.3, 30.9);
    let sigma = |s: f64| {
        if s < 10.0 {
            3.0
        } else if s < 20.0 {
            4.2
        } else if s < 30.0 {
            3.8
        } else {
            3.6
        }
    };
    let (raised, cleared, e) = run(Params::default(), 40, |s| Some(fix(s, &plane.origin, sigma(s), sigma(s))));
    assert_eq!((raised, cleared), (vec![10.0], vec![30.0]));
    let out = {
        let mut e = e;
        e.step(Input::Tick, t(40.0))
    };
    let st = status(&out);
    assert!((st.position.radial_error_95_m.expect("usable") - 3.6 * K95).abs() < 1e-6);
}

#[test]
fn a_fix_without_usable_quality_raises_the_alarm_and_is_counted() {
    let plane = Plane::at_deg(46.3, 30.9);
    // Good until t = 9; from t = 10 the covariance is unknown (a receiver
    // without GST or HDOP); good again from t = 20; from t = 30 the status
    // says no fix; good from t = 40.
    let make = |s: f64| {
        let mut f = fix(s, &plane.origin, 2.0, 2.0);
        if (10.0..20.0).contains(&s) {
            f.position_covariance = [0.0; 9];
            f.position_covariance_type = NavSatFix::COVARIANCE_TYPE_UNKNOWN;
        }
        if (30.0..40.0).contains(&s) {
            f.status.status = NavSatStatus::STATUS_NO_FIX;
        }
        Some(f)
    };
    let (raised, cleared, e) = run(Params::default(), 50, make);
    assert_eq!((raised, cleared), (vec![10.0, 30.0], vec![20.0, 40.0]));
    let c = e.counters();
    assert_eq!(c.rejected.get(&Rejection::CovarianceUnknown), Some(&10));
    assert_eq!(c.rejected.get(&Rejection::FixNoFix), Some(&10));
    assert_eq!(c.fixes, 51);
}

#[test]
fn no_fix_for_the_timeout_raises_the_alarm_and_garbage_is_refused() {
    let plane = Plane::at_deg(46.3, 30.9);
    // Fixes until t = 10, then only garbage (NaN latitude, latitude 95°):
    // refused, so the last fix ages: alarm after 5 s (t = 16).
    let make = |s: f64| {
        let mut f = fix(s, &plane.origin, 2.0, 2.0);
        if s > 10.0 {
            f.latitude = if s % 2.0 == 0.0 { f64::NAN } else { 95.0 };
        }
        Some(f)
    };
    let (raised, cleared, e) = run(Params::default(), 20, make);
    assert_eq!((raised, cleared), (vec![16.0], vec![]));
    assert_eq!(e.counters().rejected.get(&Rejection::FixInvalidPosition), Some(&10));
    // And none at all since start: after the timeout.
    let (raised, _, _) = run(Params::default(), 10, |_| None);
    assert_eq!(raised, vec![6.0]);
}

#[test]
fn a_real_receivers_fixes_through_the_sensor_bridge() {
    // gpsd's u-blox NEO-M9N sample (Novato, 2020): RMC, GGA (HDOP
    // 0.54–0.61) and GST (σlat, σlon 0.94–1.00 m) once a second. The
    // bridge gives the fix the GST's σ as DIAGONAL_KNOWN (its ellipse,
    // 2.5 × 2.4 m, disagrees with σlat/σlon: see bridge.rs) once a GST has
    // come: r95 from 2.4477·0.94 = 2.30 m to 2.4477·1.00 = 2.45 m; the first
    // GST (0.98, 1.00) gives 2.4235 m (the independent integration above).
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../tests/data/gpsd/daemon/ublox-neo-m9n-nmea.log");
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut bridge = SensorBridge::new(BridgeConfig::default()).expect("bridge");
    let src = bridge.add_source("recording");
    let mut engine = Engine::new(Params::default()).expect("engine");
    let (mut fixes, mut radii, mut alarms_after_first_gst) = (0, Vec::new(), 0);
    let mut gst_seen = false;
    for (i, line) in bytes.split_inclusive(|b| *b == b'\n').enumerate() {
        let s = i as f64 / 23.0;
        gst_seen |= line.windows(3).any(|w| w == b"GST");
        for o in bridge.step(BridgeInput::Stream { source: src, bytes: line }, t(s)) {
            if let BridgeOutput::Fix(f) = o {
                fixes += 1;
                engine.step(Input::Fix(Box::new(f)), t(s));
                let out = engine.step(Input::Tick, t(s));
                if let Some(r) = status(&out).position.radial_error_95_m {
                    radii.push(r);
                }
                if gst_seen {
                    alarms_after_first_gst += of(&out, ID_POSITION_INTEGRITY).iter().filter(|c| c.active).count();
                }
                assert!(out.iter().all(|o| !matches!(o, Output::Condition(c) if !c.value.is_finite())));
            }
        }
    }
    assert!(fixes >= 50, "{fixes} fixes");
    let first_known = radii.iter().copied().find(|r| *r < 2.45).expect("a GST-based radius");
    assert!((first_known - 2.423_516).abs() < 1e-5, "{first_known}");
    assert!(radii.iter().filter(|r| **r < 2.46).all(|r| (2.30..=2.45).contains(r)), "{radii:?}");
    assert_eq!(alarms_after_first_gst, 0);
}
