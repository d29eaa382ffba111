//! Every fault kind, exactly as scheduled: active for at_s ≤ t < at_s +
//! duration_s of simulation time, and nothing of it before or after.

mod common;

use common::*;
use sensor_bridge_engine::Output;
use usv_msgs::usv::NmeaSentence;
use usv_navmath::geodetic::ned_between;
use usv_navmath::{Ellipsoid, GeoPoint};
use vessel_sim::SimOutputs;
use vessel_sim::sim::antenna_position;

const D: f64 = std::f64::consts::PI / 180.0;

fn with_faults(faults: &str) -> String {
    format!(
        "ship: mariner\nstart: {{lat_deg: 46.3, lon_deg: 30.9, heading_deg: 90, speed_kn: 12}}\n\
         depth: {{below_transducer_m: 30}}\n{NO_NOISE}faults: [{faults}]\n"
    )
}

/// The sentence types sent at each 0.1 s step, with the step's time.
fn kinds_at(outs: &[SimOutputs]) -> Vec<(f64, Vec<String>)> {
    outs.iter().map(|o| (o.truth.time_s, o.lines.iter().map(|l| kind(l).to_owned()).collect())).collect()
}

fn inside(t: f64, at: f64, dur: f64) -> bool {
    t >= at - 1e-9 && t < at + dur - 1e-9
}

#[test]
fn gnss_dropout_stops_gga_rmc_vtg_gst_and_nothing_else() {
    let mut sim = simulator(&with_faults("{at_s: 3, duration_s: 2, kind: gnss_dropout}"));
    let outs = run(&mut sim, 8.0, None);
    for (t, kinds) in kinds_at(&outs) {
        let has = |k: &str| kinds.iter().any(|x| x == k);
        let gnss = ["GGA", "RMC", "VTG"].iter().all(|k| has(k));
        let on_gnss_epoch = ((t * 5.0).round() - t * 5.0).abs() < 1e-6;
        if inside(t, 3.0, 2.0) {
            assert!(!["GGA", "RMC", "VTG", "GST"].iter().any(|k| has(k)), "t = {t}: {kinds:?}");
        } else if on_gnss_epoch {
            assert!(gnss, "t = {t}: {kinds:?}");
        }
        // The gyro and the receiver's clock go on.
        assert!(has("HDT"), "t = {t}");
        if ((t - t.round()).abs()) < 1e-6 {
            assert!(has("ZDA"), "t = {t}");
        }
    }
    assert_eq!(count(&outs, "GGA"), 41 - 10, "5 Hz over 8 s, less 2 s");
    let labels = step(&mut sim, &Default::default(), 8.0).status.active_faults;
    assert!(labels.is_empty(), "{labels:?}");
}

#[test]
fn position_jump_moves_gga_and_rmc_north_while_active() {
    let mut sim = simulator(&with_faults("{at_s: 2, duration_s: 1.5, kind: position_jump, jump_m: 50}"));
    let scenario = sim.scenario().clone();
    let outs = run(&mut sim, 5.0, None);
    let mut jumped = 0;
    for o in &outs {
        let antenna = antenna_position(&scenario, &o.truth);
        for l in o.lines.iter().filter(|l| matches!(kind(l), "GGA" | "RMC")) {
            let f: Vec<&str> = l.split(',').collect();
            let (lat, lon) = if kind(l) == "GGA" { (2, 4) } else { (3, 5) };
            let deg = |s: &str, d: usize| {
                s[..d].parse::<f64>().unwrap_or(f64::NAN) + s[d..].parse::<f64>().unwrap_or(f64::NAN) / 60.0
            };
            let p = GeoPoint::from_degrees(deg(f[lat], 2), deg(f[lon], 3), antenna.alt_m);
            let d = ned_between(&Ellipsoid::WGS84, &antenna, &p);
            let expected = if inside(o.truth.time_s, 2.0, 1.5) { 50.0 } else { 0.0 };
            assert!((d.x - expected).abs() < 0.01 && d.y.abs() < 0.01, "t = {}: {d:?} {l}", o.truth.time_s);
            jumped += usize::from(expected > 0.0);
        }
    }
    assert_eq!(jumped, 2 * 8, "GGA and RMC at 2.0, 2.2, …, 3.4 s");
}

#[test]
fn frozen_heading_holds_hdt_and_zeroes_rot_then_lets_go() {
    let mut sim = simulator(&with_faults("{at_s: 20, duration_s: 10, kind: frozen_heading}"));
    // Turning, so that a frozen heading is visibly wrong.
    let outs = run(&mut sim, 35.0, Some(20.0 * D));
    let mut at_start = None;
    for o in &outs {
        let t = o.truth.time_s;
        for l in &o.lines {
            let field = l.split(',').nth(1).and_then(|v| v.parse::<f64>().ok()).unwrap_or(f64::NAN);
            match kind(l) {
                "HDT" if inside(t, 20.0, 10.0) => {
                    let frozen = *at_start.get_or_insert(field);
                    assert_eq!(field, frozen, "t = {t}");
                }
                "HDT" => assert!((field - o.truth.heading_rad.to_degrees()).abs() < 0.006, "t = {t}: {l}"),
                "ROT" if inside(t, 20.0, 10.0) => assert_eq!(field, 0.0, "t = {t}"),
                "ROT" => assert!(t < 1.0 || field > 0.0, "turning to starboard at t = {t}: {l}"),
                _ => {}
            }
        }
    }
    let frozen = at_start.unwrap_or(f64::NAN);
    let at_20 = outs.iter().find(|o| (o.truth.time_s - 20.0).abs() < 1e-6).map(|o| o.truth.heading_rad.to_degrees());
    assert!(at_20.is_some_and(|h| (h - frozen).abs() < 0.006), "{frozen} vs {at_20:?}");
    let at_30 = outs.iter().find(|o| (o.truth.time_s - 29.9).abs() < 1e-6).map(|o| o.truth.heading_rad.to_degrees());
    assert!(at_30.is_some_and(|h| h - frozen > 1.0), "the ship turned on while the gyro was frozen: {at_30:?}");
}

#[test]
fn silent_stops_exactly_that_instruments_sentences() {
    for (sensor, types) in [
        ("gnss", &["GGA", "RMC", "VTG", "GST", "ZDA"][..]),
        ("gyro", &["HDT", "ROT"][..]),
        ("log", &["VHW", "VBW"][..]),
        ("wind", &["MWV"][..]),
        ("rudder", &["RSA"][..]),
        ("depth", &["DPT"][..]),
    ] {
        let mut sim = simulator(&with_faults(&format!("{{at_s: 2, duration_s: 3, kind: silent, sensor: {sensor}}}")));
        let outs = run(&mut sim, 7.0, None);
        let all = ["GGA", "RMC", "VTG", "GST", "ZDA", "HDT", "ROT", "VHW", "VBW", "MWV", "RSA", "DPT"];
        for (t, kinds) in kinds_at(&outs) {
            for k in &kinds {
                assert!(!(inside(t, 2.0, 3.0) && types.contains(&k.as_str())), "{sensor}: {k} at t = {t}");
            }
        }
        // Before and after: everything; during: all the others.
        for k in all {
            let n = count(&outs, k);
            let rate = match k {
                "GGA" | "RMC" | "VTG" => 5,
                "HDT" | "ROT" => 10,
                "ZDA" | "GST" | "DPT" => 1,
                _ => 2,
            };
            let expected = 7 * rate + 1 - if types.contains(&k) { 3 * rate } else { 0 };
            assert_eq!(n, expected, "{sensor}: {k}");
        }
    }
}

#[test]
fn garbage_comes_at_its_rate_and_the_bridge_refuses_every_line() {
    let mut sim = simulator(&with_faults("{at_s: 2, duration_s: 10, kind: garbage, lines_per_s: 5}"));
    let outs = run(&mut sim, 14.0, None);
    let mut bridge = Bridge::new();
    let mut garbage = 0;
    let mut reasons = std::collections::BTreeSet::new();
    for o in &outs {
        let t = o.truth.time_s;
        for l in &o.lines {
            if bridge_rejects(&mut bridge, l, t, &mut reasons) {
                assert!(inside(t, 2.0, 10.0), "garbage at t = {t}: {l:?}");
                garbage += 1;
            }
        }
    }
    assert_eq!(garbage, 50, "5 lines/s for 10 s");
    // Several kinds of garbage, each refused for its own reason.
    assert!(reasons.len() >= 3, "{reasons:?}");
    // And nothing else was refused.
    let c = bridge.bridge.counters();
    assert_eq!(c.inputs[0].rejected, 50, "{:?}", c.inputs[0].reasons);
}

/// Feeds `line` and says whether the bridge rejected it (recording why).
fn bridge_rejects(bridge: &mut Bridge, line: &str, t: f64, reasons: &mut std::collections::BTreeSet<String>) -> bool {
    bridge.feed(line, t).into_iter().any(|o| match o {
        Output::Nmea(n) if n.disposition == NmeaSentence::DISPOSITION_REJECTED => {
            reasons.insert(n.reason);
            true
        }
        _ => false,
    })
}

#[test]
fn active_faults_are_reported_in_the_status() {
    let mut sim = simulator(&with_faults(
        "{at_s: 1, duration_s: 2, kind: gnss_dropout}, {at_s: 2, duration_s: 2, kind: silent, sensor: wind}",
    ));
    let labels = |sim: &mut vessel_sim::Simulator, t: f64| step(sim, &Default::default(), t).status.active_faults;
    assert!(labels(&mut sim, 0.5).is_empty());
    assert_eq!(labels(&mut sim, 1.0), ["gnss_dropout"]);
    assert_eq!(labels(&mut sim, 2.5), ["gnss_dropout", "silent(wind)"]);
    assert_eq!(labels(&mut sim, 3.0), ["silent(wind)"]);
    assert!(labels(&mut sim, 4.0).is_empty());
}
