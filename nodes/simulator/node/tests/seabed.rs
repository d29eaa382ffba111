//! The sea bed under the sounder: DPT along a track over a shoal follows the
//! chart (hand-worked profile), the lost bottom is an empty depth field the
//! bridge ignores, false echoes come once per window.

mod common;

use common::*;
use sensor_bridge_engine::Output;
use usv_msgs::usv::NmeaSentence;
use usv_navmath::rhumb::{rhumb_direct, rhumb_inverse};
use usv_navmath::units::KNOT_MPS;
use usv_navmath::{Ellipsoid, GeoPoint};
use vessel_sim::SimOutputs;

const WGS84: Ellipsoid = Ellipsoid::WGS84;

/// The shoal 2000 m east of the start, on the parallel the ship sails.
fn shoal_centre() -> GeoPoint {
    let start = GeoPoint::from_degrees(46.3, 30.9, 0.0);
    rhumb_direct(&WGS84, &start, std::f64::consts::FRAC_PI_2, 2000.0).unwrap_or(start)
}

/// East at 12 kn from 46°18′N 30°54′E over a 30 m bottom with a shoal 2 km
/// ahead: plateau 8 m out to 300 m, rising to 30 m over 500 m; transducer 6 m
/// down, `forward_m` forward of the CG.
fn over_the_shoal(forward_m: f64, extra: &str) -> String {
    let c = shoal_centre();
    format!(
        "ship: mariner\nstart: {{lat_deg: 46.3, lon_deg: 30.9, heading_deg: 90, speed_kn: 12}}\n{NO_NOISE}\
         depth: {{default_m: 30, transducer_depth_m: 6, offset_m: 6, transducer_forward_m: {forward_m},\n  \
         shoals: [{{lat_deg: {:.10}, lon_deg: {:.10}, radius_m: 300, depth_m: 8, slope_m: 500}}]}}\n{extra}",
        c.lat_rad.to_degrees(),
        c.lon_rad.to_degrees()
    )
}

/// The chart by hand: water depth at `d` m from the shoal's centre, less the transducer's 6 m.
fn charted_below_transducer(d: f64) -> f64 {
    let water = if d <= 300.0 {
        8.0
    } else if d >= 800.0 {
        30.0
    } else {
        8.0 + 22.0 * (d - 300.0) / 500.0
    };
    water - 6.0
}

/// (time, depth field) of every DPT line.
fn dpt(outs: &[SimOutputs]) -> Vec<(f64, String)> {
    outs.iter()
        .flat_map(|o| o.lines.iter().filter(|l| kind(l) == "DPT").map(move |l| (o.truth.time_s, l.clone())))
        .map(|(t, l)| (t, l.split(',').nth(1).unwrap_or("?").to_owned()))
        .collect()
}

#[test]
fn dpt_follows_the_shoal_along_the_track() {
    let mut sim = simulator(&over_the_shoal(0.0, ""));
    let outs = run(&mut sim, 480.0, None);
    let centre = shoal_centre();
    let mut bridge = Bridge::new();
    let mut decoded = 0;
    for o in &outs {
        for l in o.lines.iter().filter(|l| kind(l) == "DPT") {
            let field: f64 = l.split(',').nth(1).and_then(|f| f.parse().ok()).unwrap_or(f64::NAN);
            let d = rhumb_inverse(&WGS84, &centre, &o.truth.position).distance_m;
            let expected = charted_below_transducer(d);
            assert!(
                (field - expected).abs() <= 0.005 + 1e-9,
                "t = {}: {d} m from the centre, {field} vs {expected}",
                o.truth.time_s
            );
            for out in bridge.feed(l, o.truth.time_s) {
                if let Output::Depth(x) = out {
                    assert!((x.below_transducer_m - field).abs() < 1e-9);
                    assert!(
                        x.below_surface_valid && (x.below_surface_m - field - 6.0).abs() < 1e-9,
                        "offset + to the waterline"
                    );
                    decoded += 1;
                }
            }
        }
    }
    assert_eq!(decoded, 481);
    // Hand-worked along the track (v = 12 kn = 6.173 m/s): 24 m until 1200 m
    // run (800 m from the centre, 194.4 s), 2 m on the plateau from 1700 m to
    // 2300 m run (275.4 s to 372.6 s: the readings of 276…372 s).
    let v = 12.0 * KNOT_MPS;
    let readings = dpt(&outs);
    let at = |t: f64| readings.iter().find(|r| (r.0 - t).abs() < 1e-6).map(|r| r.1.clone()).unwrap_or_default();
    assert_eq!(at(0.0), "24.00");
    assert_eq!(at(194.0), "24.00");
    assert_ne!(at(195.0), "24.00");
    // 250 s: 1543.3 m run, 456.7 m from the centre: 8 + 22·156.7/500 − 6 = 8.89 m.
    assert_eq!(at(250.0), format!("{:.2}", 8.0 + 22.0 * (2000.0 - 250.0 * v - 300.0) / 500.0 - 6.0));
    let plateau: Vec<f64> = readings.iter().filter(|r| r.1 == "2.00").map(|r| r.0).collect();
    assert_eq!(plateau.len(), 97, "{plateau:?}");
    assert!((plateau[0] - 276.0).abs() < 1e-6 && (plateau[96] - 372.0).abs() < 1e-6);
    // 450 s: 2778 m run, 778 m beyond the centre, on the far slope: 8 + 22·478/500 − 6 = 23.03 m.
    assert_eq!(at(450.0), "23.03");
    assert_eq!(at(480.0), "24.00", "2963 m run, past the shoal");
}

#[test]
fn a_transducer_forward_of_the_cg_sees_the_shoal_first() {
    // 80 m forward: the plateau from 1620 m to 2220 m of the CG's run (262.4 s to 359.6 s).
    let mut sim = simulator(&over_the_shoal(80.0, ""));
    let outs = run(&mut sim, 450.0, None);
    let plateau: Vec<f64> = dpt(&outs).into_iter().filter(|r| r.1 == "2.00").map(|r| r.0).collect();
    assert_eq!(plateau.len(), 97);
    assert!((plateau[0] - 263.0).abs() < 1e-6 && (plateau[96] - 359.0).abs() < 1e-6, "{plateau:?}");
}

#[test]
fn bottom_lost_sends_empty_depths_that_the_bridge_ignores() {
    let mut sim = simulator(&over_the_shoal(0.0, "faults: [{at_s: 10, duration_s: 5, kind: bottom_lost}]\n"));
    let outs = run(&mut sim, 20.0, None);
    let mut bridge = Bridge::new();
    for o in &outs {
        let t = o.truth.time_s;
        for l in o.lines.iter().filter(|l| kind(l) == "DPT") {
            let lost = (10.0 - 1e-9..15.0 - 1e-9).contains(&t);
            let field = l.split(',').nth(1).unwrap_or("?");
            assert_eq!(field.is_empty(), lost, "t = {t}: {l}");
            assert!(l.starts_with(if lost { "$SDDPT,,6.00,*" } else { "$SDDPT,24.00,6.00,*" }), "t = {t}: {l}");
            let out = bridge.feed(l, t);
            let depth = out.iter().any(|o| matches!(o, Output::Depth(_)));
            assert_eq!(depth, !lost, "t = {t}");
            if lost {
                let ignored = |o: &Output| {
                    matches!(o, Output::Nmea(n)
                        if n.disposition == NmeaSentence::DISPOSITION_IGNORED && n.reason == "empty_fields")
                };
                assert!(out.iter().any(ignored), "{out:?}");
            }
        }
    }
    assert_eq!(dpt(&outs).iter().filter(|r| r.1.is_empty()).count(), 5, "10, 11, 12, 13, 14 s");
    assert_eq!(step(&mut sim, &Default::default(), 20.0).status.active_faults, Vec::<String>::new());
}

#[test]
fn false_echoes_come_once_per_window_at_random_moments() {
    let with = |echoes: &str| {
        format!(
            "ship: mariner\nstart: {{lat_deg: 46.3, lon_deg: 30.9, heading_deg: 90, speed_kn: 12}}\n{}\
             depth: {{below_transducer_m: 25, offset_m: -2}}\n",
            NO_NOISE.replace("depth_m: 0 }", &format!("depth_m: 0{echoes} }}"))
        )
    };
    let text = with(", depth_false_echo_m: 0.5, depth_false_echo_every_min: 1");
    let mut sim = simulator(&text);
    let outs = run(&mut sim, 599.0, None);
    let readings = dpt(&outs);
    assert_eq!(readings.len(), 600);
    let echoes: Vec<f64> = readings.iter().filter(|r| r.1 != "25.00").map(|r| r.0).collect();
    assert!(readings.iter().all(|r| r.1 == "25.00" || r.1 == "24.50"), "only the bottom and 0.5 m spikes");
    // One in each minute, not at the same second of every minute.
    let windows: Vec<u64> = echoes.iter().map(|t| (t / 60.0).floor() as u64).collect();
    assert_eq!(windows, (0..10).collect::<Vec<u64>>(), "{echoes:?}");
    let seconds: std::collections::BTreeSet<u64> = echoes.iter().map(|t| (t % 60.0).round() as u64).collect();
    assert!(seconds.len() >= 5, "{echoes:?}");
    // The same seed, the same echoes; off by default.
    let again = dpt(&run(&mut simulator(&text), 599.0, None));
    assert_eq!(readings, again);
    assert!(dpt(&run(&mut simulator(&with("")), 599.0, None)).iter().all(|r| r.1 == "25.00"));
}
