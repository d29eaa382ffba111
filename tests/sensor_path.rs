//! End to end on real DDS: a recorded log of a dual-antenna GNSS receiver
//! with heading (gpsd's SkyTraq PX1172RH recording: GGA, RMC, HDT, THS) is sent over UDP to the sensor bridge process; the CG reducer
//! process turns antenna fixes into CG fixes; this test subscribes as a third
//! participant and checks the geometry of every CG fix against the antenna fix
//! it came from.

use std::net::UdpSocket;
use std::time::{Duration, Instant};
use usv_msgs::sensor_msgs::NavSatFix;
use usv_msgs::topics;
use usv_msgs::usv::CgState;
use usv_nav_tests::*;

/// Antenna 20 m aft of the CG, 3 m to starboard, 15 m above it.
const LEVER_ARM: [f64; 3] = [-20.0, 3.0, -15.0];

fn cg_params(dir: &std::path::Path) -> std::path::PathBuf {
    let p = dir.join("cg_reducer.yaml");
    std::fs::write(
        &p,
        format!(
            "cg_reducer:\n  ros__parameters:\n    antenna:\n      position_m: [{}, {}, {}]\n    hull_points:\n      bow: [80.0, 0.0, 0.0]\n      stern: [-75.0, 0.0, 0.0]\n",
            LEVER_ARM[0], LEVER_ARM[1], LEVER_ARM[2]
        ),
    )
    .expect("params");
    p
}

fn sentences() -> Vec<String> {
    let text = std::fs::read_to_string(test_data("gpsd/daemon/skytraq-PX1172RH_DS.log")).expect("hemi.log");
    text.lines().filter(|l| l.starts_with('$')).map(str::to_owned).collect()
}

/// North/east metres from a to b on WGS 84 with the local radii at height h
/// (this recording is 1100 m up: ignoring h would be 1.7e-4 of the distance):
/// exact enough (< 1 mm) at tens of metres, and independent of the reducer's
/// ECEF route.
fn local_ne(lat_a: f64, lon_a: f64, lat_b: f64, lon_b: f64, h: f64) -> (f64, f64) {
    let (a, f) = (6_378_137.0_f64, 1.0 / 298.257_223_563);
    let e2 = f * (2.0 - f);
    let phi = 0.5 * (lat_a + lat_b);
    let w = (1.0 - e2 * phi.sin().powi(2)).sqrt();
    let m = a * (1.0 - e2) / w.powi(3) + h;
    let n = a / w + h;
    ((lat_b - lat_a) * m, (lon_b - lon_a) * n * phi.cos())
}

#[test]
fn recorded_log_over_udp_gives_cg_fixes_with_the_lever_arm_applied() {
    let dir = test_dir("sensor_path");
    let domain = unique_domain();
    let port = 20000 + domain * 10;
    let params = cg_params(&dir);

    let cg_fixes = Listener::start(topics::NAV_CG, domain, "/usv");
    let antenna_fixes = Listener::start(topics::SENSORS_GNSS_FIX, domain, "/usv");
    let cg_navsat = Listener::start(topics::NAV_CG_FIX, domain, "/usv");
    let diagnostics = Listener::start(topics::DIAGNOSTICS, domain, "/usv");

    let mut reducer =
        NodeProcess::start("cg-reducer", &["--params-file", params.to_str().unwrap_or_default()], domain, &dir);
    let input = format!("udp://127.0.0.1:{port}");
    let mut bridge = NodeProcess::start("sensor-bridge", &["--input", &input], domain, &dir);

    let tx = UdpSocket::bind("127.0.0.1:0").expect("udp");
    let lines = sentences();
    let deadline = Instant::now() + Duration::from_secs(60);
    // Best-effort topics deliver nothing before discovery has matched the
    // endpoints, so the log is sent round and round until enough arrived.
    'feed: while Instant::now() < deadline {
        for line in &lines {
            let _ = tx.send_to(format!("{line}\r\n").as_bytes(), ("127.0.0.1", port));
            std::thread::sleep(Duration::from_millis(2));
            if cg_fixes.count() >= 60 && cg_navsat.count() >= 20 {
                break 'feed;
            }
        }
    }
    assert!(bridge.alive() && reducer.alive(), "a node died");

    let cgs: Vec<CgState> = cg_fixes.snapshot();
    let fixes: Vec<NavSatFix> = antenna_fixes.snapshot();
    assert!(cgs.len() >= 60, "only {} CG states arrived", cgs.len());

    let mut paired = 0;
    for cg in &cgs {
        assert!(cg.latitude_rad.is_finite() && cg.longitude_rad.is_finite() && cg.heading_rad.is_finite());
        // The recording is of a dual-antenna receiver near Bend, Oregon, heading about 244.5 degrees.
        let hdg = cg.heading_rad.to_degrees();
        assert!((243.5..245.5).contains(&hdg), "heading {hdg}");
        assert!(cg.heading_age_s <= 1.0, "heading {} s old", cg.heading_age_s);
        assert_eq!(cg.hull_points.len(), 2);
        assert_eq!(cg.hull_points[0].name, "bow");

        let Some(fix) = fixes.iter().find(|f| f.header.stamp == cg.header.stamp) else { continue };
        paired += 1;
        let (lat_a, lon_a) = (fix.latitude.to_radians(), fix.longitude.to_radians());
        // Antenna position relative to the CG, seen from the CG, in north/east metres.
        let (dn, de) = local_ne(cg.latitude_rad, cg.longitude_rad, lat_a, lon_a, cg.altitude_m);
        let h = cg.heading_rad;
        let expect_n = LEVER_ARM[0] * h.cos() - LEVER_ARM[1] * h.sin();
        let expect_e = LEVER_ARM[0] * h.sin() + LEVER_ARM[1] * h.cos();
        assert!(
            (dn - expect_n).abs() < 0.01 && (de - expect_e).abs() < 0.01,
            "antenna from CG: got N {dn:.3} E {de:.3}, expected N {expect_n:.3} E {expect_e:.3}"
        );
        // z is down: the antenna 15 m above the CG puts the CG 15 m lower.
        assert!((fix.altitude - cg.altitude_m - 15.0).abs() < 0.01, "alt {} vs {}", fix.altitude, cg.altitude_m);

        // Bow point 80 m ahead of the CG along the heading.
        let bow = &cg.hull_points[0];
        let (bn, be) = local_ne(cg.latitude_rad, cg.longitude_rad, bow.latitude_rad, bow.longitude_rad, cg.altitude_m);
        assert!((bn - 80.0 * h.cos()).abs() < 0.01 && (be - 80.0 * h.sin()).abs() < 0.01, "bow N {bn} E {be}");
    }
    assert!(paired >= 10, "only {paired} CG states could be paired with their antenna fix");

    // nav/cg/fix is the same point for map tools, in degrees.
    for nf in cg_navsat.snapshot() {
        if let Some(cg) = cgs.iter().find(|c| c.header.stamp == nf.header.stamp) {
            assert!((nf.latitude.to_radians() - cg.latitude_rad).abs() < 1e-12);
            assert!((nf.longitude.to_radians() - cg.longitude_rad).abs() < 1e-12);
        }
    }

    // Both nodes report on /diagnostics.
    let diag = diagnostics.wait_for(Duration::from_secs(5), |d| {
        let names: Vec<&str> = d.iter().flat_map(|a| a.status.iter().map(|s| s.name.as_str())).collect();
        names.iter().any(|n| n.starts_with("sensor_bridge")) && names.iter().any(|n| n.starts_with("cg_reducer"))
    });
    let names: Vec<String> = diag.iter().flat_map(|a| a.status.iter().map(|s| s.name.clone())).collect();
    assert!(names.iter().any(|n| n.starts_with("sensor_bridge")), "no bridge diagnostics in {names:?}");
    assert!(names.iter().any(|n| n.starts_with("cg_reducer")), "no reducer diagnostics in {names:?}");

    // SIGTERM ends both cleanly.
    for node in [&mut bridge, &mut reducer] {
        let status = node.stop(Duration::from_secs(5));
        assert!(
            matches!(status, Some(s) if s.success()),
            "{} did not exit cleanly: {status:?}\n{}",
            node.name,
            node.log_text()
        );
    }
}
