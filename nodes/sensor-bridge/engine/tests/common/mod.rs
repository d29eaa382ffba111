//! Helpers shared by the integration tests.
#![allow(dead_code)]

use sensor_bridge_engine::{BridgeConfig, Input, Output, SensorBridge, SourceId};
use std::path::{Path, PathBuf};
use usv_msgs::builtin_interfaces::Time;

/// `tests/data/` of the workspace (the recordings and their licences).
pub fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../tests/data")
}

/// Adds the `*hh` checksum to a sentence body given without it, e.g.
/// `nmea("$GPHDT,1.0,T")` → `"$GPHDT,1.0,T*34"`.
pub fn nmea(body: &str) -> String {
    let cs = body.bytes().skip(1).fold(0u8, |a, b| a ^ b);
    format!("{body}*{cs:02X}")
}

/// A TAG block with checksum around `content`.
pub fn tag(content: &str) -> String {
    let cs = content.bytes().fold(0u8, |a, b| a ^ b);
    format!("\\{content}*{cs:02X}\\")
}

pub const T0: Time = Time { sec: 1_765_000_000, nanosec: 0 };

/// `T0 + s` seconds.
pub fn at(s: f64) -> Time {
    Time::from_nanos(T0.to_nanos() + (s * 1e9).round() as i64)
}

pub fn bridge() -> (SensorBridge, SourceId) {
    bridge_with(BridgeConfig::default())
}

pub fn bridge_with(cfg: BridgeConfig) -> (SensorBridge, SourceId) {
    let mut b = SensorBridge::new(cfg).expect("valid config");
    let s = b.add_source("test:in");
    (b, s)
}

/// Feeds one line (CR/LF appended) at time `t`.
pub fn feed(b: &mut SensorBridge, s: SourceId, line: &str, t: Time) -> Vec<Output> {
    let mut bytes = line.as_bytes().to_vec();
    bytes.extend_from_slice(b"\r\n");
    b.step(Input::Stream { source: s, bytes: &bytes }, t)
}

/// The Nmea outputs' (disposition, reason) pairs.
pub fn dispositions(out: &[Output]) -> Vec<(u8, String)> {
    out.iter()
        .filter_map(|o| match o {
            Output::Nmea(n) => Some((n.disposition, n.reason.clone())),
            _ => None,
        })
        .collect()
}

/// The typed (non-Nmea) outputs.
pub fn typed(out: &[Output]) -> Vec<&Output> {
    out.iter().filter(|o| !matches!(o, Output::Nmea(_))).collect()
}

/// Every f64 of every output, for the "always finite" checks.
pub fn floats(o: &Output) -> Vec<f64> {
    match o {
        Output::Nmea(_) => vec![],
        Output::Fix(m) => {
            let mut v = vec![m.latitude, m.longitude, m.altitude];
            v.extend(m.position_covariance);
            v
        }
        Output::Velocity(m) => {
            vec![m.course_over_ground_rad, m.speed_over_ground_mps, m.velocity_north_mps, m.velocity_east_mps]
        }
        Output::Heading(m) => vec![m.heading_rad, m.raw_heading_rad, m.correction_rad, m.rate_of_turn_radps],
        Output::WaterSpeed(m) => vec![m.longitudinal_mps, m.transverse_mps, m.total_distance_m, m.trip_distance_m],
        Output::Wind(m) => vec![m.direction_rad, m.speed_mps],
        Output::Depth(m) => vec![m.below_transducer_m, m.below_surface_m, m.below_keel_m],
        Output::Rudder(m) => vec![m.starboard_rad, m.port_rad],
        Output::Current(m) => vec![m.set_rad, m.drift_mps],
        Output::Ais(m) => vec![
            m.latitude_rad,
            m.longitude_rad,
            m.speed_over_ground_mps,
            m.course_over_ground_rad,
            m.heading_rad,
            m.rate_of_turn_radps,
            m.draught_m,
        ],
        Output::Health(m) => m.inputs.iter().chain(m.streams.iter()).map(|s| s.age_s).collect(),
    }
}

/// Asserts the output invariants: finite floats, angles in [0, 2π) where the
/// .msg says so, non-negative speeds.
pub fn check_invariants(o: &Output) {
    use std::f64::consts::TAU;
    for x in floats(o) {
        assert!(x.is_finite(), "non-finite value in {o:?}");
    }
    let in_circle = |a: f64| (0.0..TAU).contains(&a);
    match o {
        Output::Fix(m) => {
            assert!(m.latitude.abs() <= 90.0 && m.longitude.abs() <= 180.0, "{m:?}");
        }
        Output::Velocity(m) => assert!(in_circle(m.course_over_ground_rad) && m.speed_over_ground_mps >= 0.0, "{m:?}"),
        Output::Heading(m) => assert!(in_circle(m.heading_rad) && in_circle(m.raw_heading_rad), "{m:?}"),
        Output::Wind(m) => assert!(in_circle(m.direction_rad) && m.speed_mps >= 0.0, "{m:?}"),
        Output::Depth(m) => assert!(m.below_transducer_m >= 0.0, "{m:?}"),
        Output::Current(m) => assert!(in_circle(m.set_rad) && m.drift_mps >= 0.0, "{m:?}"),
        Output::Ais(m) => {
            assert!(m.latitude_rad.abs() <= std::f64::consts::FRAC_PI_2 + 1e-12, "{m:?}");
            if m.course_over_ground_valid {
                assert!(in_circle(m.course_over_ground_rad), "{m:?}");
            }
        }
        _ => {}
    }
}

/// Field-by-field agreement tally.
#[derive(Debug, Default)]
pub struct Agreement {
    pub checks: u64,
    pub agreed: u64,
    /// (context, field, ours, theirs) of every disagreement.
    pub disagreements: Vec<(String, String, String, String)>,
    /// Disagreements explained by a documented difference of convention.
    pub convention: BTreeMap<String, u64>,
}

use std::collections::BTreeMap;

impl Agreement {
    pub fn check(
        &mut self,
        ctx: &str,
        field: &str,
        ok: bool,
        ours: impl std::fmt::Debug,
        theirs: impl std::fmt::Debug,
    ) {
        self.checks += 1;
        if ok {
            self.agreed += 1;
        } else {
            self.disagreements.push((ctx.to_owned(), field.to_owned(), format!("{ours:?}"), format!("{theirs:?}")));
        }
    }
    /// Counts a known convention difference (not a disagreement, not an agreement).
    pub fn convention(&mut self, what: &str) {
        *self.convention.entry(what.to_owned()).or_default() += 1;
    }
    pub fn rate(&self) -> f64 {
        if self.checks == 0 { 100.0 } else { 100.0 * self.agreed as f64 / self.checks as f64 }
    }
    pub fn report(&self, name: &str) {
        println!(
            "{name}: {}/{} field checks agree ({:.3} %), documented convention differences: {:?}",
            self.agreed,
            self.checks,
            self.rate(),
            self.convention
        );
        for d in self.disagreements.iter().take(25) {
            println!("  DISAGREE {} {}: ours {} theirs {}", d.0, d.1, d.2, d.3);
        }
    }
}

/// Compares one decoded AIS message of gpsd / libais JSON with ours.
/// `scaled`: gpsd "scaled":true / libais (degrees, knots) vs gpsd unscaled
/// (1/10000 minute, 1/10 knot, 1/10 degree, raw ROT indicator).
/// `tol_deg`: position tolerance (libais prints float32 values).
pub fn compare_ais(
    a: &mut Agreement,
    ctx: &str,
    j: &serde_json::Value,
    t: &usv_msgs::usv::AisTarget,
    scaled: bool,
    tol_deg: f64,
) {
    use sensor_bridge_engine::units::KNOT_MPS;
    let num = |k: &str| j.get(k).and_then(|v| v.as_f64().or_else(|| v.as_str().and_then(|s| s.parse().ok())));
    let text = |k: &str| j.get(k).and_then(|v| v.as_str()).map(str::to_owned);
    let mtype = num("type").unwrap_or(-1.0) as u8;
    a.check(ctx, "type", mtype == t.message_type, t.message_type, mtype);
    a.check(ctx, "mmsi", num("mmsi") == Some(f64::from(t.mmsi)), t.mmsi, num("mmsi"));
    if let (Some(lat), Some(lon)) = (num("lat"), num("lon")) {
        let (lat, lon) = if scaled { (lat, lon) } else { (lat / 600_000.0, lon / 600_000.0) };
        let na = lat >= 91.0 || lon >= 181.0 || lat <= -91.0 || lon <= -181.0;
        if na {
            a.check(ctx, "position_valid", !t.position_valid, t.position_valid, "n/a");
        } else {
            let ok = t.position_valid
                && (t.latitude_rad.to_degrees() - lat).abs() <= tol_deg
                && (t.longitude_rad.to_degrees() - lon).abs() <= tol_deg;
            a.check(ctx, "position", ok, (t.latitude_rad.to_degrees(), t.longitude_rad.to_degrees()), (lat, lon));
        }
    }
    if let Some(s) = num("speed") {
        let kn = if scaled { s } else { s / 10.0 };
        if kn >= 102.25 {
            a.check(ctx, "speed_valid", !t.speed_over_ground_valid, t.speed_over_ground_valid, "n/a");
        } else {
            let ours = t.speed_over_ground_mps / KNOT_MPS;
            a.check(ctx, "speed", t.speed_over_ground_valid && (ours - kn).abs() < 1e-3, ours, kn);
        }
    }
    if let Some(c) = num("course") {
        let deg = if scaled { c } else { c / 10.0 };
        if deg >= 360.0 {
            a.check(ctx, "course_valid", !t.course_over_ground_valid, t.course_over_ground_valid, "n/a");
        } else {
            let ours = t.course_over_ground_rad.to_degrees();
            a.check(ctx, "course", t.course_over_ground_valid && (ours - deg).abs() < 1e-3, ours, deg);
        }
    }
    if let Some(h) = num("heading") {
        if h >= 360.0 {
            a.check(ctx, "heading_valid", !t.heading_valid, t.heading_valid, "n/a");
        } else {
            a.check(
                ctx,
                "heading",
                t.heading_valid && (t.heading_rad.to_degrees() - h).abs() < 1e-9,
                t.heading_rad.to_degrees(),
                h,
            );
        }
    }
    match j.get("turn") {
        Some(serde_json::Value::Number(n)) if !scaled => {
            let raw = n.as_f64().unwrap_or(0.0);
            if raw.abs() >= 127.0 {
                a.check(ctx, "turn_valid", !t.rate_of_turn_valid, t.rate_of_turn_valid, raw);
            } else {
                let want = raw.signum() * (raw / 4.733).powi(2);
                let ours = t.rate_of_turn_radps.to_degrees() * 60.0;
                a.check(ctx, "turn", t.rate_of_turn_valid && (ours - want).abs() < 1e-6, ours, want);
            }
        }
        Some(serde_json::Value::Number(n)) => {
            let want = n.as_f64().unwrap_or(0.0);
            let ours = t.rate_of_turn_radps.to_degrees() * 60.0;
            a.check(ctx, "turn", t.rate_of_turn_valid && (ours - want).abs() < 0.01 * want.abs().max(1.0), ours, want);
        }
        Some(serde_json::Value::String(s)) => {
            if let Ok(want) = s.parse::<f64>() {
                let ours = t.rate_of_turn_radps.to_degrees() * 60.0;
                a.check(ctx, "turn", t.rate_of_turn_valid && (ours - want).abs() < 0.006, ours, want);
            } else {
                a.check(ctx, "turn_valid", !t.rate_of_turn_valid, t.rate_of_turn_valid, s);
            }
        }
        Some(serde_json::Value::Null) => {
            a.check(ctx, "turn_valid", !t.rate_of_turn_valid, t.rate_of_turn_valid, "null")
        }
        _ => {}
    }
    if matches!(mtype, 1..=3)
        && let Some(s) = num("status")
    {
        a.check(ctx, "status", f64::from(t.navigation_status) == s, t.navigation_status, s);
    }
    if let Some(acc) = j.get("accuracy").and_then(|v| v.as_bool()) {
        a.check(ctx, "accuracy", acc == t.position_accuracy_high, t.position_accuracy_high, acc);
    }
    if let Some(n) = text("shipname") {
        a.check(ctx, "shipname", n.trim_end() == t.name, &t.name, n);
    }
    if let Some(n) = text("callsign") {
        a.check(ctx, "callsign", n.trim_end() == t.call_sign, &t.call_sign, n);
    }
    if let Some(n) = text("destination") {
        a.check(ctx, "destination", n.trim_end() == t.destination, &t.destination, n);
    }
    for (k, ours) in [
        ("shiptype", f64::from(t.ship_type)),
        ("to_bow", f64::from(t.to_bow_m)),
        ("to_stern", f64::from(t.to_stern_m)),
        ("to_port", f64::from(t.to_port_m)),
        ("to_starboard", f64::from(t.to_starboard_m)),
        ("imo", f64::from(t.imo_number)),
    ] {
        if let Some(v) = num(k) {
            a.check(ctx, k, (v - ours).abs() < 1e-9, ours, v);
        }
    }
    if let Some(d) = num("draught") {
        let m = if scaled { d } else { d / 10.0 };
        a.check(ctx, "draught", (m - t.draught_m).abs() < 1e-3, t.draught_m, m);
    }
}
