//! Every sentence the simulator sends goes through the stack's own sensor
//! bridge (`sensor-bridge-engine`) and must come out as the simulated value:
//! the bridge is the judge of "accepted as real sensors would be". Noise is
//! off, so the only differences are the field resolutions of `nmea_out`.
//! The ship turns (20° rudder) in a current and a wind, with the GNSS
//! antenna off the CG, so that every value is non-trivial: rate of turn,
//! transverse speed, apparent wind off the bow, COG ≠ heading.

mod common;

use common::*;
use sensor_bridge_engine::Output;
use usv_msgs::sensor_msgs::NavSatFix;
use usv_msgs::usv::NmeaSentence;
use usv_navmath::angle::ssa;
use usv_navmath::geodetic::ned_between;
use usv_navmath::units::KNOT_MPS;
use usv_navmath::{Ellipsoid, GeoPoint};
use vessel_sim::sim::antenna_position;
use vessel_sim_model::sensors::antenna_velocity_ne;

const D: f64 = std::f64::consts::PI / 180.0;

fn text() -> String {
    format!(
        "ship: mariner\nstart: {{lat_deg: 46.3, lon_deg: 30.9, heading_deg: 350, speed_kn: 12}}\n\
         start_utc: 2025-06-01T06:00:00Z\n\
         current: {{set_deg: 100, drift_kn: 1.5}}\nwind: {{from_deg: 300, speed_kn: 25}}\n\
         antenna: {{forward_m: 40, starboard_m: 3, up_m: 20}}\ndepth: {{below_transducer_m: 25, offset_m: 0.5}}\n{NO_NOISE}"
    )
}

#[test]
fn every_sentence_decodes_to_the_simulated_value() {
    let mut sim = simulator(&text());
    let scenario = sim.scenario().clone();
    let mut bridge = Bridge::new();
    let outs = run(&mut sim, 90.0, Some(20.0 * D));
    let mut checked = std::collections::BTreeMap::<&str, usize>::new();
    let mut max_position_error_m: f64 = 0.0;
    for o in &outs {
        let s = &o.truth;
        let t = s.time_s;
        let antenna = antenna_position(&scenario, s);
        let (vn, ve) = antenna_velocity_ne(s, &scenario.sensors.lever_arm_body());
        for line in &o.lines {
            for out in bridge.feed(line, t) {
                match out {
                    Output::Nmea(NmeaSentence { disposition, reason, sentence, .. }) => {
                        // Decoded; or ignored because a better sentence of the same epoch
                        // carried it (RMC's fix after GGA, VTG after RMC) or nothing is
                        // published for it (ZDA).
                        let fine = disposition == NmeaSentence::DISPOSITION_DECODED
                            || (disposition == NmeaSentence::DISPOSITION_IGNORED
                                && (reason == "superseded" || (reason == "no_message" && kind(&sentence) == "ZDA")));
                        assert!(fine, "{sentence}: disposition {disposition}, {reason}");
                    }
                    Output::Fix(f) => {
                        let got = GeoPoint::from_degrees(f.latitude, f.longitude, f.altitude);
                        let d = ned_between(&Ellipsoid::WGS84, &antenna, &got);
                        let horizontal = d.x.hypot(d.y);
                        max_position_error_m = max_position_error_m.max(horizontal);
                        assert!(horizontal < 0.01, "fix {horizontal} m off at t = {t}");
                        assert!(
                            (f.altitude - antenna.alt_m).abs() <= 0.005 + 1e-9,
                            "{} vs {}",
                            f.altitude,
                            antenna.alt_m
                        );
                        assert_eq!(f.position_covariance_type, NavSatFix::COVARIANCE_TYPE_KNOWN, "GST before GGA");
                        assert!(
                            (f.position_covariance[0] - 1e-4).abs() < 1e-12,
                            "σ 0.01 m: {:?}",
                            f.position_covariance
                        );
                        *checked.entry("fix").or_default() += 1;
                    }
                    Output::Velocity(v) => {
                        assert!((v.speed_over_ground_mps - vn.hypot(ve)).abs() <= 0.0005 * KNOT_MPS + 1e-9);
                        assert!(ssa(v.course_over_ground_rad - ve.atan2(vn)).abs() <= 0.005 * D + 1e-9);
                        *checked.entry("velocity").or_default() += 1;
                    }
                    Output::Heading(h) => {
                        assert!(ssa(h.heading_rad - s.heading_rad).abs() <= 0.005 * D + 1e-12);
                        assert!(h.rate_of_turn_valid, "ROT comes before HDT");
                        assert!((h.rate_of_turn_radps - s.yaw_rate_radps).abs() <= 0.005 * D / 60.0 + 1e-12);
                        *checked.entry("heading").or_default() += 1;
                    }
                    Output::WaterSpeed(w) => {
                        assert!((w.longitudinal_mps - s.surge_mps).abs() <= 0.0005 * KNOT_MPS + 1e-9);
                        if w.transverse_valid {
                            assert!((w.transverse_mps - s.sway_mps).abs() <= 0.0005 * KNOT_MPS + 1e-9);
                            *checked.entry("water speed (VBW)").or_default() += 1;
                        } else {
                            *checked.entry("water speed (VHW)").or_default() += 1;
                        }
                    }
                    Output::Wind(w) => {
                        assert!(ssa(w.direction_rad - s.apparent_wind_angle_rad).abs() <= 0.05 * D + 1e-9);
                        assert!((w.speed_mps - s.apparent_wind_speed_mps).abs() <= 0.005 * KNOT_MPS + 1e-9);
                        *checked.entry("wind").or_default() += 1;
                    }
                    Output::Rudder(r) => {
                        assert!(r.starboard_valid && !r.port_valid);
                        assert!((r.starboard_rad - s.rudder_rad).abs() <= 0.005 * D + 1e-12);
                        *checked.entry("rudder").or_default() += 1;
                    }
                    Output::Depth(d) => {
                        assert!((d.below_transducer_m - 25.0).abs() < 1e-9);
                        assert!(d.below_surface_valid && (d.below_surface_m - 25.5).abs() < 1e-9);
                        *checked.entry("depth").or_default() += 1;
                    }
                    other => panic!("unexpected output {other:?}"),
                }
            }
        }
    }
    println!("checked against the truth: {checked:?}; largest fix error {max_position_error_m:.5} m");
    // Rates over 90 s (epochs 0 … 90 s inclusive).
    for (ty, hz) in [
        ("GGA", 5),
        ("RMC", 5),
        ("VTG", 5),
        ("ZDA", 1),
        ("GST", 1),
        ("HDT", 10),
        ("ROT", 10),
        ("VHW", 2),
        ("VBW", 2),
        ("MWV", 2),
        ("RSA", 2),
        ("DPT", 1),
    ] {
        assert_eq!(count(&outs, ty), 90 * hz + 1, "{ty}");
    }
    // One fix per GGA, one velocity per RMC, heading per HDT, water speed per VHW + VBW.
    assert_eq!(checked["fix"], 451);
    assert_eq!(checked["velocity"], 451);
    assert_eq!(checked["heading"], 901);
    assert_eq!(checked["water speed (VBW)"], 181);
    // The values were not trivial.
    let last = outs.last().map(|o| o.truth).unwrap_or_else(|| panic!("no output"));
    assert!(last.yaw_rate_radps > 0.2 * D && last.sway_mps.abs() > 0.1 && last.apparent_wind_angle_rad > 0.1);
    assert!(last.rudder_rad > 19.0 * D);
    let counters = bridge.bridge.counters();
    assert_eq!(counters.inputs[0].rejected, 0, "{:?}", counters.inputs[0].reasons);
}

#[test]
fn times_are_whole_epochs_from_the_start_utc() {
    let mut sim = simulator(&text());
    let outs = run(&mut sim, 1.0, None);
    let gga: Vec<&String> = outs.iter().flat_map(|o| o.lines.iter()).filter(|l| kind(l) == "GGA").collect();
    let times: Vec<&str> = gga.iter().filter_map(|l| l.split(',').nth(1)).collect();
    assert_eq!(times, ["060000.00", "060000.20", "060000.40", "060000.60", "060000.80", "060001.00"]);
    let zda: Vec<&String> = outs.iter().flat_map(|o| o.lines.iter()).filter(|l| kind(l) == "ZDA").collect();
    assert!(zda[0].starts_with("$GPZDA,060000.00,01,06,2025,00,00*"), "{}", zda[0]);
    let rmc = outs.iter().flat_map(|o| o.lines.iter()).find(|l| kind(l) == "RMC").cloned().unwrap_or_default();
    assert!(rmc.contains(",010625,,,A*"), "{rmc}");
    // Within an epoch: ZDA, GST, GGA, RMC, VTG, ROT, HDT, VHW, VBW, MWV, RSA, DPT.
    let first: Vec<&str> = outs[0].lines.iter().map(|l| kind(l)).collect();
    assert_eq!(first, ["ZDA", "GST", "GGA", "RMC", "VTG", "ROT", "HDT", "VHW", "VBW", "MWV", "RSA", "DPT"]);
    let talkers: Vec<&str> = outs[0].lines.iter().filter_map(|l| l.get(1..3)).collect();
    assert_eq!(talkers, ["GP", "GP", "GP", "GP", "GP", "TI", "HE", "VW", "VW", "WI", "RC", "SD"]);
}
