//! AIS targets: every `!AIVDM` sentence the simulator sends is framed as
//! IEC 61162-1 wants it, decodes with the stack's own sensor bridge *and*
//! with this file's own reader of the ITU-R M.1371-5 field tables (so the
//! encoder and the bridge's decoder, one crate, are not only agreeing with
//! each other), and says what the target did: encounters at the asked
//! CPA/TCPA, the reporting intervals of the tables, a course change, a target
//! that falls silent. The encoder also reproduces real transmissions
//! decoded by gpsd, byte for byte.

mod common;

use common::*;
use nalgebra::{Matrix3, Vector3};
use nmea_0183_rs::ais::transmit::{
    AisChannel, ClassAPosition, ClassAPositionType, ClassAStaticVoyage, ClassBCommunicationState, ClassBPosition,
    ClassBStaticPartA, ClassBStaticPartB,
};
use nmea_0183_rs::ais::{NavigationStatus, PositionTimestamp};
use sensor_bridge_engine::Output;
use std::collections::BTreeMap;
use usv_msgs::usv::{AisTarget, NmeaSentence};
use usv_navmath::angle::{ssa, wrap_2pi};
use usv_navmath::geodetic::ned_between;
use usv_navmath::units::KNOT_MPS;
use usv_navmath::{Ellipsoid, GeoPoint};
use vessel_sim::ais_out::sentences;
use vessel_sim::{AisReport, SimOutputs};

const D: f64 = std::f64::consts::PI / 180.0;
const WGS84: Ellipsoid = Ellipsoid::WGS84;

/// An independent reader of AIS payloads by the field tables of ITU-R
/// M.1371-5 (Annex 8 §3.3, messages 1, 5, 18, 24).
mod itu {
    /// The bits of a payload: each character c is c − 48, less 8 more above 40; the last `fill` bits are padding.
    pub fn bits(payload: &str, fill: usize) -> Vec<u8> {
        let mut out = Vec::with_capacity(payload.len() * 6);
        for b in payload.bytes() {
            let v = b.wrapping_sub(48);
            let v = if v > 40 { v - 8 } else { v };
            out.extend((0..6).rev().map(|i| (v >> i) & 1));
        }
        out.truncate(out.len().saturating_sub(fill));
        out
    }

    pub fn u(bits: &[u8], start: usize, len: usize) -> u32 {
        bits[start..start + len].iter().fold(0, |a, &b| (a << 1) | u32::from(b))
    }

    pub fn i(bits: &[u8], start: usize, len: usize) -> i32 {
        let raw = i64::from(u(bits, start, len));
        (if raw >= 1 << (len - 1) { raw - (1 << len) } else { raw }) as i32
    }

    /// 6-bit text as sent, padding included: 0–31 are `@`, `A`…`_`; 32–63 are ASCII 32–63.
    pub fn text(bits: &[u8], start: usize, chars: usize) -> String {
        (0..chars)
            .map(|k| {
                let v = u(bits, start + 6 * k, 6) as u8;
                char::from(if v < 32 { v + 64 } else { v })
            })
            .collect()
    }

    /// The text without its padding (`@`, trailing spaces), as a display shows it.
    pub fn shown(raw: &str) -> String {
        raw.split('@').next().unwrap_or("").trim_end().to_owned()
    }
}

/// One sentence's envelope: (count, number, sequence id, channel, payload, fill).
fn envelope(line: &str) -> (u8, u8, String, String, String, usize) {
    let (body, sum) = line.split_once('*').unwrap_or_else(|| panic!("no checksum: {line}"));
    let computed = body[1..].bytes().fold(0u8, |a, b| a ^ b);
    assert_eq!(format!("{computed:02X}"), sum, "checksum of {line}");
    assert!(line.len() + 2 <= 82, "{} characters with CR/LF: {line}", line.len() + 2);
    let f: Vec<&str> = body.split(',').collect();
    assert_eq!(f.len(), 7, "{line}");
    assert_eq!(f[0], "!AIVDM", "{line}");
    let num = |s: &str| s.parse::<u8>().unwrap_or_else(|_| panic!("{s:?} in {line}"));
    (num(f[1]), num(f[2]), f[3].to_owned(), f[4].to_owned(), f[5].to_owned(), usize::from(num(f[6])))
}

/// The message of one transmission, checked for its framing, as bits.
fn message_bits(lines: &[String]) -> Vec<u8> {
    let envelopes: Vec<_> = lines.iter().map(|l| envelope(l)).collect();
    let n = envelopes.len();
    let mut payload = String::new();
    for (k, (count, number, seq, channel, part, fill)) in envelopes.iter().enumerate() {
        assert_eq!((usize::from(*count), usize::from(*number)), (n, k + 1), "{lines:?}");
        assert_eq!(seq.is_empty(), n == 1, "a sequential message id on multi-sentence messages only: {lines:?}");
        assert!(seq.is_empty() || seq.len() == 1 && seq.as_bytes()[0].is_ascii_digit(), "{lines:?}");
        assert_eq!(channel, &envelopes[0].3, "one channel for the fragments of one message");
        assert!(*fill <= 5 && (k + 1 == n || *fill == 0), "fill bits on the last fragment only: {lines:?}");
        assert!(part.len() <= 60 && !part.is_empty());
        payload.push_str(part);
    }
    let bits = itu::bits(&payload, envelopes[n - 1].5);
    // Messages end on a whole byte (the spare bits of the tables included).
    assert_eq!(bits.len() % 8, 0, "{lines:?}");
    bits
}

fn text() -> String {
    format!(
        "ship: mariner\nstart: {{lat_deg: 46.3, lon_deg: 30.9, heading_deg: 350, speed_kn: 12}}\n\
         start_utc: 2025-06-01T06:00:00Z\n\
         current: {{set_deg: 100, drift_kn: 1.0}}\nwind: {{from_deg: 300, speed_kn: 20}}\n{NO_NOISE}\
         targets:\n\
         - {{mmsi: 272100001, name: 'DNIPRO TRADER', call_sign: UBCD7, ship_type: 70,\n   \
            dimensions: {{to_bow_m: 150, to_stern_m: 40, to_port_m: 14, to_starboard_m: 16}},\n   \
            encounter: {{tcpa_s: 300, cpa_m: 800, cpa_side: starboard, course_deg: 250, speed_kn: 13}}}}\n\
         - {{mmsi: 272100002, name: 'ODESA STAR', encounter: {{tcpa_s: 420, cpa_m: 400, cpa_side: port, course_deg: 170, speed_kn: 9}}}}\n\
         - {{mmsi: 272100003, name: 'SEA FOX', call_sign: SF1234, class: B, ship_type: 37,\n   \
            dimensions: {{to_bow_m: 8, to_stern_m: 4, to_port_m: 2, to_starboard_m: 3}},\n   \
            start: {{lat_deg: 46.31, lon_deg: 30.91, course_deg: 45, speed_kn: 6}}}}\n\
         - {{mmsi: 272100004, name: 'FAST CAT', ship_type: 40, start: {{lat_deg: 46.28, lon_deg: 30.95, course_deg: 300, speed_kn: 25}}}}\n\
         - {{mmsi: 272100005, name: MIDDLE, start: {{lat_deg: 46.32, lon_deg: 30.85, course_deg: 80, speed_kn: 18}},\n   \
            changes: [{{at_s: 100, course_deg: 120}}]}}\n\
         - {{mmsi: 272100006, name: DRIFTER, class: B, start: {{lat_deg: 46.29, lon_deg: 30.88, course_deg: 200, speed_kn: 1.5}}}}\n\
         - {{mmsi: 272100007, name: GONE, start: {{lat_deg: 46.33, lon_deg: 30.93, course_deg: 10, speed_kn: 11}}, silent_from_s: 95}}\n"
    )
}

/// Every AIS transmission of a run with the step's own-ship truth.
fn transmissions(outs: &[SimOutputs]) -> Vec<(&AisReport, &SimOutputs)> {
    outs.iter().flat_map(|o| o.ais.iter().map(move |r| (r, o))).collect()
}

fn position_of(bits: &[u8], lon_at: usize, lat_at: usize) -> GeoPoint {
    let lon = f64::from(itu::i(bits, lon_at, 28)) / 600_000.0;
    let lat = f64::from(itu::i(bits, lat_at, 27)) / 600_000.0;
    GeoPoint::from_degrees(lat, lon, 0.0)
}

/// Half a step of 1/10 000 minute of latitude and of longitude at `lat`, in metres, and a little.
fn position_tolerance_m(lat_rad: f64) -> f64 {
    let step_m = 1852.0 / 10_000.0;
    0.5 * step_m * (1.0 + lat_rad.cos()) + 1e-3
}

#[test]
fn every_ais_sentence_decodes_to_the_target_truth() {
    let mut sim = simulator(&text());
    let scenario = sim.scenario().clone();
    let outs = run(&mut sim, 400.0, None);
    let mut bridge = Bridge::new();
    let mut checked = BTreeMap::<u8, usize>::new();
    let mut channels = BTreeMap::<u32, Vec<String>>::new();
    let mut max_position_error_m: f64 = 0.0;
    let mut parts_a = Vec::new();
    for (r, _) in transmissions(&outs) {
        let target = scenario.targets.iter().find(|t| t.mmsi == r.mmsi).unwrap_or_else(|| panic!("{}", r.mmsi));
        let bits = message_bits(&r.lines);
        channels.entry(r.mmsi).or_default().push(envelope(&r.lines[0]).3);
        assert_eq!(u32::from(r.message_type), itu::u(&bits, 0, 6), "{:?}", r.lines);
        assert_eq!(itu::u(&bits, 8, 30), r.mmsi, "{:?}", r.lines);
        let mut decoded: Vec<AisTarget> = Vec::new();
        for l in &r.lines {
            for out in bridge.feed(l, r.state.time_s) {
                match out {
                    Output::Nmea(n) => assert!(
                        n.disposition == NmeaSentence::DISPOSITION_DECODED
                            || n.disposition == NmeaSentence::DISPOSITION_PENDING,
                        "{l}: {} {}",
                        n.disposition,
                        n.reason
                    ),
                    Output::Ais(t) => decoded.push(t),
                    other => panic!("{other:?}"),
                }
            }
        }
        let utc_second = ((START_UTC + r.state.time_s + 0.005).floor() as u64 % 60) as u32;
        let s = &r.state;
        let sog_kn = s.speed_mps / KNOT_MPS;
        let cog_deg = wrap_2pi(s.course_rad) / D;
        match r.message_type {
            1 | 18 => {
                let t = decoded.first().unwrap_or_else(|| panic!("nothing decoded from {:?}", r.lines));
                // The bridge's decoder.
                assert_eq!((t.mmsi, t.message_type), (r.mmsi, r.message_type));
                assert!(t.position_valid && t.speed_over_ground_valid && t.course_over_ground_valid && t.heading_valid);
                let got = GeoPoint::new(t.latitude_rad, t.longitude_rad, 0.0);
                let e = ned_between(&WGS84, &s.position, &got).xy().norm();
                max_position_error_m = max_position_error_m.max(e);
                assert!(e <= position_tolerance_m(s.position.lat_rad), "{} m: {:?}", e, r.lines);
                assert!((t.speed_over_ground_mps / KNOT_MPS - sog_kn).abs() <= 0.05 + 1e-6);
                assert!(ssa(t.course_over_ground_rad - s.course_rad).abs() <= 0.05 * D + 1e-9);
                assert!(ssa(t.heading_rad - s.course_rad).abs() <= 0.5 * D + 1e-9, "heading = course over ground");
                // The field tables.
                let (sog_at, lon_at, lat_at, cog_at, hdg_at, sec_at) =
                    if r.message_type == 1 { (50, 61, 89, 116, 128, 137) } else { (46, 57, 85, 112, 124, 133) };
                let p = position_of(&bits, lon_at, lat_at);
                assert!(ned_between(&WGS84, &s.position, &p).xy().norm() <= position_tolerance_m(s.position.lat_rad));
                assert!((f64::from(itu::u(&bits, sog_at, 10)) / 10.0 - sog_kn).abs() <= 0.05 + 1e-6);
                let cog = f64::from(itu::u(&bits, cog_at, 12)) / 10.0;
                assert!(cog < 360.0 && ssa((cog - cog_deg) * D).abs() <= 0.05 * D + 1e-9, "{cog} vs {cog_deg}");
                let hdg = itu::u(&bits, hdg_at, 9);
                assert!(hdg < 360 && ssa((f64::from(hdg) - cog_deg) * D).abs() <= 0.5 * D + 1e-9);
                assert_eq!(itu::u(&bits, sec_at, 6), utc_second, "time stamp: the UTC second of the report");
                if r.message_type == 1 {
                    assert_eq!(bits.len(), 168);
                    assert_eq!(itu::u(&bits, 38, 4), 0, "under way using engine");
                    let rot = itu::i(&bits, 42, 8);
                    let expected = (4.733 * (s.rate_of_turn_radps / D * 60.0).abs().sqrt()).round() as i32;
                    assert_eq!(rot, expected * s.rate_of_turn_radps.signum() as i32, "ROT_AIS");
                    assert!(t.rate_of_turn_valid && t.navigation_status == 0);
                } else {
                    assert_eq!(bits.len(), 168);
                    assert_eq!(itu::u(&bits, 141, 1), 1, "class B CS unit flag");
                    assert_eq!((itu::u(&bits, 148, 1), itu::u(&bits, 149, 19)), (1, 0b110_0000_0000_0000_0110));
                }
            }
            5 => {
                assert_eq!(r.lines.len(), 2, "message 5 is two sentences");
                assert_eq!(bits.len(), 424);
                let t = decoded.first().unwrap_or_else(|| panic!("nothing decoded from {:?}", r.lines));
                assert!(t.static_valid && t.message_type == 5 && t.mmsi == r.mmsi);
                assert_eq!(
                    (t.name.as_str(), t.call_sign.as_str(), t.ship_type),
                    (target.name.as_str(), target.call_sign.as_str(), target.ship_type)
                );
                let d = target.dimensions;
                assert_eq!(
                    (t.to_bow_m, t.to_stern_m, t.to_port_m, t.to_starboard_m),
                    (d.to_bow_m, d.to_stern_m, d.to_port_m.into(), d.to_starboard_m.into())
                );
                assert_eq!(itu::shown(&itu::text(&bits, 112, 20)), target.name);
                assert_eq!(itu::shown(&itu::text(&bits, 70, 7)), target.call_sign);
                assert_eq!(itu::u(&bits, 232, 8), u32::from(target.ship_type));
                assert_eq!(
                    [itu::u(&bits, 240, 9), itu::u(&bits, 249, 9), itu::u(&bits, 258, 6), itu::u(&bits, 264, 6)],
                    [u32::from(d.to_bow_m), d.to_stern_m.into(), d.to_port_m.into(), d.to_starboard_m.into()]
                );
            }
            24 => {
                let part = itu::u(&bits, 38, 2);
                if part == 0 {
                    assert_eq!(itu::shown(&itu::text(&bits, 40, 20)), target.name);
                } else {
                    assert_eq!(itu::shown(&itu::text(&bits, 90, 7)), target.call_sign);
                    assert_eq!(itu::u(&bits, 40, 8), u32::from(target.ship_type));
                }
                // The first part A waits for its part B; later ones merge with the last part B (within 6 min).
                let first_a = part == 0 && !parts_a.contains(&r.mmsi);
                if part == 0 {
                    parts_a.push(r.mmsi);
                }
                if first_a {
                    assert!(decoded.is_empty(), "part A waits for part B");
                } else {
                    let t = decoded.first().unwrap_or_else(|| panic!("parts A and B not merged: {:?}", r.lines));
                    assert_eq!(
                        (t.name.as_str(), t.call_sign.as_str(), t.ship_type),
                        (target.name.as_str(), target.call_sign.as_str(), target.ship_type)
                    );
                    let d = target.dimensions;
                    assert_eq!(
                        (t.to_bow_m, t.to_stern_m, t.to_port_m, t.to_starboard_m),
                        (d.to_bow_m, d.to_stern_m, d.to_port_m.into(), d.to_starboard_m.into())
                    );
                }
            }
            other => panic!("message {other}"),
        }
        *checked.entry(r.message_type).or_default() += 1;
    }
    println!("AIS transmissions checked: {checked:?}; largest position error {max_position_error_m:.3} m");
    for (mmsi, list) in &channels {
        assert!(
            list.iter().zip(list.iter().skip(1)).all(|(a, b)| a != b),
            "{mmsi}: channels do not alternate: {list:?}"
        );
        assert_eq!(list[0], "A");
    }
    // Every class, every message: 1 and 5 from class A, 18 and 24 from class B.
    for m in [1, 5, 18, 24] {
        assert!(checked.get(&m).is_some_and(|&n| n > 0), "no message {m}: {checked:?}");
    }
    let c = bridge.bridge.counters();
    assert_eq!(c.inputs[0].rejected, 0, "{:?}", c.inputs[0].reasons);
}

#[test]
fn reporting_intervals_follow_speed_and_course_change() {
    let mut sim = simulator(&text());
    let outs = run(&mut sim, 800.0, None);
    let mut times = BTreeMap::<(u32, u8), Vec<f64>>::new();
    for (r, _) in transmissions(&outs) {
        times.entry((r.mmsi, r.message_type)).or_default().push(r.state.time_s);
    }
    let gaps = |mmsi: u32, m: u8| -> Vec<f64> {
        times.get(&(mmsi, m)).map(|t| t.windows(2).map(|w| w[1] - w[0]).collect()).unwrap_or_default()
    };
    let all = |g: &[f64], s: f64| !g.is_empty() && g.iter().all(|x| (x - s).abs() < 1e-6);
    assert!(all(&gaps(272_100_001, 1), 10.0), "13 kn: 10 s {:?}", gaps(272_100_001, 1));
    assert!(all(&gaps(272_100_004, 1), 2.0), "25 kn: 2 s");
    assert!(all(&gaps(272_100_003, 18), 30.0), "class B at 6 kn: 30 s");
    assert!(all(&gaps(272_100_006, 18), 180.0), "class B at 1.5 kn: 3 min");
    // 18 kn: 6 s; turning 40° from 100 s at 30°/min (to 180 s): 2 s, the first at 100 s.
    let middle = &times[&(272_100_005, 1)];
    for w in middle.windows(2) {
        let (a, b) = (w[0], w[1]);
        let expected = if (100.0..180.0).contains(&b) { if a < 100.0 { 100.0 - a } else { 2.0 } } else { 6.0 };
        assert!((b - a - expected).abs() < 1e-6, "{a} → {b}: expected {expected}");
    }
    assert!(middle.iter().any(|&t| (t - 100.0).abs() < 1e-9), "a report when the turn begins");
    assert_eq!(middle.iter().filter(|&&t| (100.0..180.0).contains(&t)).count(), 40);
    // Static data at the first report and every 6 min: 3 in 800 s (class B: parts A and B each time).
    for (mmsi, index) in [(272_100_001, 0), (272_100_002, 1), (272_100_004, 3), (272_100_005, 4)] {
        let first = 0.3 * f64::from(index);
        let t = &times[&(mmsi, 5)];
        assert_eq!(t.len(), 3, "{mmsi}: {t:?}");
        assert!(t.iter().zip([first, first + 360.0, first + 720.0]).all(|(a, b)| (a - b).abs() < 1e-9), "{t:?}");
        assert!((times[&(mmsi, 1)][0] - first).abs() < 1e-9, "position and static data at the start");
    }
    for mmsi in [272_100_003, 272_100_006] {
        assert_eq!(times[&(mmsi, 24)].len(), 6, "{mmsi}: parts A and B, 3 times");
    }
}

#[test]
fn encounters_happen_at_the_asked_cpa_and_tcpa() {
    // Recovered from the AIS positions as sent (1/10 000′) against the own
    // ship's true CG: d²(t) is a parabola for straight relative motion; a
    // least-squares fit over ±60 s gives TCPA and D_CPA.
    let mut sim = simulator(&text());
    let scenario = sim.scenario().clone();
    let outs = run(&mut sim, 500.0, None);
    let heading = scenario.start.heading_rad;
    for (mmsi, tcpa, cpa, starboard) in [(272_100_001, 300.0, 800.0, true), (272_100_002, 420.0, 400.0, false)] {
        let mut samples = Vec::new();
        for (r, o) in transmissions(&outs) {
            if r.mmsi != mmsi || r.message_type != 1 {
                continue;
            }
            assert!((o.truth.time_s - r.state.time_s).abs() < 1e-6, "reports on the step grid: {}", r.state.time_s);
            let bits = message_bits(&r.lines);
            let rel = ned_between(&WGS84, &o.truth.position, &position_of(&bits, 61, 89));
            samples.push((r.state.time_s, rel.x, rel.y));
        }
        let near: Vec<&(f64, f64, f64)> = samples.iter().filter(|s| (s.0 - tcpa).abs() <= 60.0 + 1e-6).collect();
        assert!(near.len() >= 12, "{mmsi}: {} reports near the CPA", near.len());
        // d² = a·τ² + b·τ + c, τ = t − tcpa.
        let (mut m, mut v) = (Matrix3::<f64>::zeros(), Vector3::<f64>::zeros());
        for &&(t, n, e) in &near {
            let tau = t - tcpa;
            let row = Vector3::new(tau * tau, tau, 1.0);
            m += row * row.transpose();
            v += row * (n * n + e * e);
        }
        let abc = m.try_inverse().map(|inv| inv * v).unwrap_or_else(|| panic!("singular fit"));
        let got_tcpa = tcpa - abc[1] / (2.0 * abc[0]);
        let got_cpa = (abc[2] - abc[1] * abc[1] / (4.0 * abc[0])).sqrt();
        println!("{mmsi}: TCPA {got_tcpa:.3} s (asked {tcpa}), CPA {got_cpa:.3} m (asked {cpa})");
        assert!((got_tcpa - tcpa).abs() < 1.0, "{mmsi}: TCPA {got_tcpa}");
        assert!((got_cpa - cpa).abs() < 1.0, "{mmsi}: CPA {got_cpa}");
        // The side: the target's relative bearing from her heading at the CPA.
        let at = near.iter().min_by(|a, b| (a.0 - tcpa).abs().total_cmp(&(b.0 - tcpa).abs())).map(|s| (s.1, s.2));
        let (n, e) = at.unwrap_or((0.0, 0.0));
        let bearing = wrap_2pi(e.atan2(n) - heading) / D;
        assert_eq!(bearing > 0.0 && bearing < 180.0, starboard, "{mmsi}: relative bearing {bearing}");
    }
}

#[test]
fn a_course_change_turns_at_the_turn_rate_and_reports_faster() {
    let text = format!(
        "ship: mariner\nstart: {{lat_deg: 46.3, lon_deg: 30.9, heading_deg: 180, speed_kn: 10}}\n{NO_NOISE}\
         targets:\n- {{mmsi: 272200001, name: TURNER, start: {{lat_deg: 46.35, lon_deg: 30.9, course_deg: 0, speed_kn: 12}},\n   \
           changes: [{{at_s: 60, course_deg: 91}}], turn_rate_deg_min: 30}}\n"
    );
    let mut sim = simulator(&text);
    let outs = run(&mut sim, 330.0, None);
    let mut bridge = Bridge::new();
    let mut reports = Vec::new();
    for (r, _) in transmissions(&outs) {
        for l in &r.lines {
            for out in bridge.feed(l, r.state.time_s) {
                if let Output::Ais(t) = out
                    && t.message_type == 1
                {
                    reports.push((r.state.time_s, t));
                }
            }
        }
    }
    let v = 12.0 * KNOT_MPS;
    let radius = v / (0.5 * D);
    let turn_start = reports.iter().find(|(t, _)| (*t - 60.0).abs() < 1e-9).map(|(_, a)| a.clone());
    let turn_start = turn_start.unwrap_or_else(|| panic!("a report when the turn begins"));
    let p0 = GeoPoint::new(turn_start.latitude_rad, turn_start.longitude_rad, 0.0);
    // ROT_AIS 26 (30°/min) is decoded back as (26/4.733)² = 30.17°/min.
    let rot_turning = (26.0f64 / 4.733).powi(2) * D / 60.0;
    for (t, a) in &reports {
        let cog = a.course_over_ground_rad / D;
        // 91° at 0.5°/s: from 60 s to 242 s.
        let (course, rot) = match *t {
            t if t < 60.0 => (0.0, 0.0),
            t if t < 242.0 => (0.5 * (t - 60.0), rot_turning),
            _ => (91.0, 0.0),
        };
        assert!(ssa((cog - course) * D).abs() <= 0.05 * D + 1e-9, "t = {t}: COG {cog} vs {course}");
        assert!((a.heading_rad / D - course).abs() <= 0.5 + 1e-9, "t = {t}: heading {}", a.heading_rad / D);
        assert!(
            a.rate_of_turn_valid && (a.rate_of_turn_radps - rot).abs() < 1e-9,
            "t = {t}: ROT {}",
            a.rate_of_turn_radps
        );
        // A quarter circle of radius v/r from the turn's start (the tangent plane is flat to 4 cm here).
        if (60.0..=240.0).contains(t) {
            let phi = (0.5 * (t - 60.0)) * D;
            let d = ned_between(&WGS84, &p0, &GeoPoint::new(a.latitude_rad, a.longitude_rad, 0.0));
            let (north, east) = (radius * phi.sin(), radius * (1.0 - phi.cos()));
            assert!((d.x - north).abs() < 0.4 && (d.y - east).abs() < 0.4, "t = {t}: {d:?} vs {north}, {east}");
        }
    }
    let times: Vec<f64> = reports.iter().map(|r| r.0).collect();
    for w in times.windows(2) {
        let expected = if (60.0..242.0).contains(&w[0]) && w[1] < 242.0 { 10.0 / 3.0 } else { 10.0 };
        assert!((w[1] - w[0] - expected).abs() < 1e-6, "{} → {}", w[0], w[1]);
    }
    // 55 reports in the turn (60, 63⅓, …, 240), the next 10 s after the last, not at its end.
    assert_eq!(times.iter().filter(|&&t| (60.0..242.0).contains(&t)).count(), 55);
    assert!(times.iter().any(|&t| (t - 250.0).abs() < 1e-6), "{times:?}");
}

#[test]
fn a_target_falls_silent_for_good() {
    let mut sim = simulator(&text());
    let outs = run(&mut sim, 400.0, None);
    let gone: Vec<&AisReport> =
        transmissions(&outs).into_iter().map(|x| x.0).filter(|r| r.mmsi == 272_100_007).collect();
    let times: Vec<(u8, f64)> = gone.iter().map(|r| (r.message_type, r.state.time_s)).collect();
    // Index 6: reports at 1.8 + 10·k s; static data at 1.8 s; the last report at 91.8 s.
    assert!(times.iter().all(|&(_, t)| t < 95.0), "{times:?}");
    assert_eq!(times.iter().filter(|x| x.0 == 1).count(), 10, "{times:?}");
    assert!(times.iter().any(|&(m, t)| m == 1 && (t - 91.8).abs() < 1e-9));
    assert_eq!(times.iter().filter(|x| x.0 == 5).count(), 1);
    // And nothing of it on the line afterwards (the bridge would have published it).
    let late = outs.iter().filter(|o| o.truth.time_s >= 95.0).flat_map(|o| o.lines.iter());
    let mut bridge = Bridge::new();
    for l in late {
        let found = bridge.feed(l, 100.0).into_iter().any(|o| matches!(o, Output::Ais(t) if t.mmsi == 272_100_007));
        assert!(!found, "{l}");
    }
}

#[test]
fn a_silenced_ais_receiver_sends_nothing_and_the_targets_sail_on() {
    let faulty = format!("{}faults: [{{at_s: 20, duration_s: 30, kind: silent, sensor: ais}}]\n", text());
    let (mut a, mut b) = (simulator(&faulty), simulator(&text()));
    let (outs_a, outs_b) = (run(&mut a, 80.0, None), run(&mut b, 80.0, None));
    let sent = |outs: &[SimOutputs]| -> Vec<f64> {
        outs.iter().flat_map(|o| o.ais.iter()).filter(|r| !r.lines.is_empty()).map(|r| r.state.time_s).collect()
    };
    let (sa, sb) = (sent(&outs_a), sent(&outs_b));
    assert!(sa.iter().all(|&t| !(20.0..50.0).contains(&t)), "{sa:?}");
    let kept: Vec<f64> = sb.iter().copied().filter(|&t| !(20.0..50.0).contains(&t)).collect();
    assert_eq!(sa, kept, "the same transmissions outside the fault");
}

#[test]
fn the_encoder_reproduces_real_transmissions_decoded_by_gpsd() {
    // Real sentences from gpsd's test/sample.aivdm (Copyright 2010 the GPSD
    // project, BSD-2-Clause: tests/data/gpsd-COPYING; ntpsec/gpsd at
    // 46977faa8f94eb036ca68c24a3fc0d233732e707), each built here from gpsd's
    // decode of it (test/sample.aivdm.js.chk). Padding of text fields and the
    // one field gpsd does not print (EPFD of 24B) are read from the payload.
    let a = AisChannel::A;
    let type1 = ClassAPosition {
        message_type: ClassAPositionType::PositionReport,
        repeat_indicator: 0,
        mmsi: 371_798_000,
        navigation_status: NavigationStatus::UnderWayEngine,
        rate_of_turn: Some(-127),
        sog: Some(12.3),
        position_accuracy: true,
        longitude: Some(-74_037_230.0 / 600_000.0),
        latitude: Some(29_028_980.0 / 600_000.0),
        cog: Some(224.0),
        heading: Some(215),
        timestamp: PositionTimestamp::Exact(33),
        maneuver_indicator: 0,
        raim: false,
        communication_state: 34_017,
    };
    assert_eq!(sentences(&type1, a, 0).unwrap_or_default(), ["!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4A"]);

    let ever_diadem = ["55?MbV02;H;s<HtKR20EHE:0@T4@Dn2222222216L961O5Gf0NSQEp6ClRp8", "88888888880"];
    let bits = itu::bits(&ever_diadem.concat(), 2);
    let (callsign, name, destination) = (itu::text(&bits, 70, 7), itu::text(&bits, 112, 20), itu::text(&bits, 302, 20));
    assert_eq!(
        (itu::shown(&callsign), itu::shown(&name), itu::shown(&destination)),
        ("3FOF8".into(), "EVER DIADEM".into(), "NEW YORK".into())
    );
    let type5 = ClassAStaticVoyage {
        repeat_indicator: 0,
        mmsi: 351_759_000,
        ais_version: 0,
        imo: 9_134_270,
        callsign,
        vessel_name: name,
        ship_type: 70,
        dimension_to_bow: 225,
        dimension_to_stern: 70,
        dimension_to_port: 1,
        dimension_to_starboard: 31,
        position_fixing_device: 1,
        eta_month: Some(5),
        eta_day: Some(15),
        eta_hour: Some(14),
        eta_minute: Some(0),
        draught_meters: Some(12.2),
        destination,
        dte: false,
    };
    assert_eq!(
        sentences(&type5, a, 1).unwrap_or_default(),
        [
            "!AIVDM,2,1,1,A,55?MbV02;H;s<HtKR20EHE:0@T4@Dn2222222216L961O5Gf0NSQEp6ClRp8,0*1C",
            "!AIVDM,2,2,1,A,88888888880,2*25"
        ]
    );

    let type18 = ClassBPosition {
        repeat_indicator: 0,
        mmsi: 338_087_471,
        sog: Some(0.1),
        position_accuracy: false,
        longitude: Some(-74.072_131_666_666_67),
        latitude: Some(40.684_54),
        cog: Some(79.6),
        heading: None,
        timestamp: PositionTimestamp::Exact(49),
        transmit_power_low: false,
        class_b_cs: true,
        display_available: false,
        dsc_capable: true,
        full_band_capable: true,
        message_22_capable: true,
        assigned_mode: false,
        raim: true,
        communication_state: ClassBCommunicationState::Itdma(917_510 - (1 << 19)),
    };
    assert_eq!(sentences(&type18, a, 0).unwrap_or_default(), ["!AIVDM,1,1,,A,B52K>;h00Fc>jpUlNV@ikwpUoP06,0*4C"]);

    let part_a = ClassBStaticPartA { repeat_indicator: 0, mmsi: 271_041_815, vessel_name: "PROGUY".into() };
    assert_eq!(sentences(&part_a, a, 0).unwrap_or_default(), ["!AIVDM,1,1,,A,H42O55i18tMET00000000000000,2*6D"]);
    let b_bits = itu::bits("H42O55lti4hhhilD3nink000?050", 0);
    let part_b = ClassBStaticPartB {
        repeat_indicator: 0,
        mmsi: 271_041_815,
        ship_type: 60,
        manufacturer_id: "1D0".into(),
        model_code: 12,
        serial_number: 199_796,
        callsign: itu::text(&b_bits, 90, 7),
        dimension_to_bow: 0,
        dimension_to_stern: 15,
        dimension_to_port: 0,
        dimension_to_starboard: 5,
        position_fixing_device: itu::u(&b_bits, 162, 4) as u8,
        vdes_capabilities: 0,
    };
    assert_eq!(itu::shown(&part_b.callsign), "TC6163");
    assert_eq!(sentences(&part_b, a, 0).unwrap_or_default(), ["!AIVDM,1,1,,A,H42O55lti4hhhilD3nink000?050,0*40"]);
}

#[test]
fn a_stall_skips_old_reports_instead_of_sending_a_burst() {
    let mut sim = simulator(&text());
    step(&mut sim, &Default::default(), 0.0);
    let o = step(&mut sim, &Default::default(), 100.0);
    // Only the reports of the last MAX_CATCH_UP_S (1 s): 13 kn at 100 s, 9 kn at 90.3 s is not, …
    let times: Vec<(u32, f64)> = o.ais.iter().map(|r| (r.mmsi, r.state.time_s)).collect();
    assert!(!times.is_empty() && times.iter().all(|&(_, t)| (99.0..=100.0 + 1e-9).contains(&t)), "{times:?}");
    assert!(times.iter().any(|&(m, t)| m == 272_100_001 && (t - 100.0).abs() < 1e-9), "{times:?}");
    // And the schedules go on from there.
    let next = step(&mut sim, &Default::default(), 110.0);
    assert!(next.ais.iter().any(|r| r.mmsi == 272_100_001 && (r.state.time_s - 110.0).abs() < 1e-9));
}

#[test]
fn the_example_scenario_sails_with_its_targets_through_the_bridge() {
    let scenario = vessel_sim::Scenario::from_yaml(vessel_sim::scenario::EXAMPLE, std::path::Path::new("example.yaml"))
        .unwrap_or_else(|e| panic!("{e}"));
    let mut sim = vessel_sim::Simulator::new(scenario, START_UTC).unwrap_or_else(|e| panic!("{e}"));
    let outs = run(&mut sim, 100.0, None);
    let mut bridge = Bridge::new();
    let mut targets = BTreeMap::<u32, usize>::new();
    for o in &outs {
        for l in &o.lines {
            for out in bridge.feed(l, o.truth.time_s) {
                if let Output::Ais(t) = out {
                    *targets.entry(t.mmsi).or_default() += 1;
                }
            }
        }
    }
    // 100 s: the class A target at 14.0 kn (10 s: 11 reports and its message 5);
    // the class B (30 s: 4 reports, and 24 A + B merged once).
    assert_eq!(targets.get(&272_100_001), Some(&12), "{targets:?}");
    assert_eq!(targets.get(&272_100_002), Some(&5), "{targets:?}");
    let c = bridge.bridge.counters();
    assert_eq!(c.inputs[0].rejected, 0, "{:?}", c.inputs[0].reasons);
    assert!(count(&outs, "DPT") == 101);
}
