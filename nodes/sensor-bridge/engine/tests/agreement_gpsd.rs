//! Agreement with gpsd's own decodes shipped with its test logs:
//! `test/daemon/*.log.chk` (gpsd's JSON output interleaved with the input
//! lines, so outputs can be aligned line by line), `sample.aivdm.js.chk`
//! (scaled JSON) and `sample.aivdm.chk` (unscaled pipe format).
//!
//! Positions, speeds, courses, headings and AIS fields are compared; the
//! rate is printed (`-- --nocapture`) and asserted. Differences of
//! convention are counted separately and explained where they are counted.

mod common;

use common::*;
use sensor_bridge_engine::units::KNOT_MPS;
use sensor_bridge_engine::{BridgeConfig, Output, UNKNOWN_ALTITUDE_VARIANCE_M2};
use usv_msgs::sensor_msgs::NavSatFix;
use usv_msgs::usv::{AisTarget, GnssVelocity, Heading};

#[derive(Default, Debug, Clone)]
struct LineRec {
    text: String,
    reason: String,
    fix: bool,
    vel: bool,
}

#[derive(Default)]
struct Latest {
    fix: Option<NavSatFix>,
    /// The line our latest fix came from.
    fix_line: String,
    vel: Option<GnssVelocity>,
    true_heading: Option<Heading>,
    mag_heading: Option<Heading>,
    ais_new: Vec<AisTarget>,
    ais_last: Vec<AisTarget>,
    rejected_since_json: Vec<String>,
    /// Lines since the last TPV of an earlier epoch (this cycle's sentences).
    cycle: Vec<LineRec>,
    last_tpv_time: Option<String>,
    /// gpsd's latest GST record, and the one that was latest when our last fix was made.
    gst: Option<serde_json::Value>,
    gst_at_fix: Option<serde_json::Value>,
}

impl Latest {
    fn take(&mut self, out: Vec<Output>) {
        for o in out {
            check_invariants(&o);
            match o {
                Output::Fix(f) => {
                    self.fix = Some(f);
                    if let Some(r) = self.cycle.last_mut() {
                        r.fix = true;
                        self.fix_line = r.text.clone();
                    }
                    self.gst_at_fix = self.gst.clone();
                }
                Output::Velocity(v) => {
                    self.vel = Some(v);
                    if let Some(r) = self.cycle.last_mut() {
                        r.vel = true;
                    }
                }
                Output::Heading(h) if h.reference == Heading::REFERENCE_TRUE => self.true_heading = Some(h),
                Output::Heading(h) => self.mag_heading = Some(h),
                Output::Ais(t) => self.ais_new.push(t),
                Output::Nmea(n) => {
                    if !n.reason.is_empty() {
                        self.rejected_since_json.push(format!("{} ({})", n.sentence, n.reason));
                    }
                    self.cycle.push(LineRec { text: n.sentence, reason: n.reason, fix: false, vel: false });
                }
                _ => {}
            }
        }
    }
}

fn sentence_type(line: &str) -> &str {
    line.get(3..6).unwrap_or("")
}

fn field(line: &str, i: usize) -> &str {
    line.split('*').next().unwrap_or("").split(',').nth(i).unwrap_or("")
}

/// Why gpsd's position differs from ours this cycle, when the reason is a
/// documented difference of policy rather than a decoding error.
fn explain_position(l: &Latest, theirs: (f64, f64)) -> Option<&'static str> {
    let c = &l.cycle;
    let ours_ty = sentence_type(&l.fix_line);
    if matches!(ours_ty, "RMC" | "GLL" | "GNS")
        && c.iter().any(|r| {
            sentence_type(&r.text) == "GGA" && r.reason == "superseded" && field(&r.text, 1) == field(&l.fix_line, 1)
        })
    {
        return Some("first epoch of a file published from RMC/GLL (it preceded the input's first GGA)");
    }
    if let Some(f) = &l.fix {
        let other_same_epoch = c.iter().any(|r| {
            matches!(sentence_type(&r.text), "GGA" | "RMC" | "GLL" | "GNS")
                && !r.fix
                && matches!(r.reason.as_str(), "" | "superseded")
        });
        if (f.latitude - theirs.0).abs() < 2e-6 && (f.longitude - theirs.1).abs() < 2e-6 && other_same_epoch {
            return Some(
                "same epoch in sentences of different precision: gpsd keeps the last, we the best-ranked (GGA)",
            );
        }
    }
    if c.iter().any(|r| r.reason == "not_gnss_fix") {
        return Some("simulator / dead-reckoning / manual fix not published");
    }
    if c.iter().any(|r| r.text.starts_with("$P") && r.reason == "unknown_sentence") {
        return Some("gpsd position from a proprietary sentence");
    }
    if c.iter().any(|r| {
        matches!(sentence_type(&r.text), "GGA" | "RMC" | "GLL" | "GNS")
            && matches!(r.reason.as_str(), "bad_field" | "out_of_range")
    }) {
        return Some("position sentence rejected for a malformed field (gpsd uses the rest of it)");
    }
    None
}

fn explain_speed(l: &Latest) -> Option<&'static str> {
    let c = &l.cycle;
    let speed_sentences: Vec<&LineRec> = c.iter().filter(|r| matches!(sentence_type(&r.text), "RMC" | "VTG")).collect();
    if c.iter().any(|r| {
        matches!(sentence_type(&r.text), "RMC" | "VTG") && matches!(r.reason.as_str(), "bad_field" | "out_of_range")
    }) {
        return Some("speed sentence rejected for a malformed field (gpsd uses the rest of it)");
    }
    if let Some(r) = c.iter().rev().find(|r| r.vel) {
        // We published a velocity this cycle: it must be the sentence's own
        // value; gpsd's TPV speed sometimes is its own estimate instead.
        let (kn, kmh) = if sentence_type(&r.text) == "RMC" {
            (field(&r.text, 7), "")
        } else {
            (field(&r.text, 5), field(&r.text, 7))
        };
        let sentence_mps =
            kn.parse::<f64>().map(|k| k * KNOT_MPS).or_else(|_| kmh.parse::<f64>().map(|k| k / 3.6)).ok();
        let ours = l.vel.as_ref().map(|v| v.speed_over_ground_mps);
        return match (sentence_mps, ours) {
            (Some(s), Some(o)) if (s - o).abs() < 1e-9 => {
                Some("gpsd's TPV speed is its own estimate, not the sentence's value (ours is the sentence's)")
            }
            _ => None,
        };
    }
    let no_course = speed_sentences.iter().any(|r| {
        let (course, speed) = if sentence_type(&r.text) == "RMC" {
            (field(&r.text, 8), field(&r.text, 7))
        } else {
            (field(&r.text, 1), field(&r.text, 5))
        };
        course.is_empty() && !speed.is_empty()
    });
    if no_course {
        return Some("speed without course: no GnssVelocity (it has no course_valid flag)");
    }
    if speed_sentences
        .iter()
        .all(|r| r.reason == "status_invalid" || r.reason == "empty_fields" || r.reason == "superseded")
    {
        return Some("gpsd derives speed from successive fixes when the cycle's sentences give none");
    }
    None
}

fn compare_tpv(a: &mut Agreement, ctx: &str, j: &serde_json::Value, l: &mut Latest) {
    let num = |k: &str| j.get(k).and_then(|v| v.as_f64());
    let time = j.get("time").and_then(|v| v.as_str()).map(str::to_owned);
    if num("mode").unwrap_or(0.0) >= 2.0 {
        if let (Some(lat), Some(lon)) = (num("lat"), num("lon")) {
            let ok =
                l.fix.as_ref().is_some_and(|f| (f.latitude - lat).abs() < 5e-7 && (f.longitude - lon).abs() < 5e-7);
            if ok {
                a.check(ctx, "lat/lon", true, (), ());
            } else if let Some(why) = explain_position(l, (lat, lon)) {
                a.convention(why);
            } else {
                a.check(ctx, "lat/lon", false, l.fix.as_ref().map(|f| (f.latitude, f.longitude)), (lat, lon));
            }
            if let (Some(hae), Some(f)) = (num("altHAE"), &l.fix) {
                let msl = num("altMSL");
                if (f.altitude - hae).abs() < 1e-3 {
                    a.check(ctx, "altHAE", true, f.altitude, hae);
                } else if !ok || matches!(sentence_type(&l.fix_line), "RMC" | "GLL") {
                    // position already explained, or our fix is from a sentence without altitude
                    a.convention("altitude of a fix from RMC/GLL (no altitude in the sentence)");
                } else if f.position_covariance[8] == UNKNOWN_ALTITUDE_VARIANCE_M2
                    && msl.is_some_and(|m| (m - f.altitude).abs() < 1e-3)
                {
                    // The sentence gave no geoid separation: gpsd adds the
                    // separation of its own geoid model, we publish the MSL
                    // altitude as received (and mark the vertical variance unknown).
                    a.convention("altitude without geoid separation (gpsd: own geoid model)");
                } else {
                    a.check(ctx, "altHAE", false, f.altitude, hae);
                }
            }
            // Our covariance from GST must carry gpsd's decode of that GST.
            if let (Some(f), Some(g)) = (&l.fix, &l.gst_at_fix)
                && f.position_covariance_type == NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN
            {
                let gn = |k: &str| g.get(k).and_then(|v| v.as_f64()).unwrap_or(f64::NAN);
                let ok = (f.position_covariance[0].sqrt() - gn("lon")).abs() < 1e-6
                    && (f.position_covariance[4].sqrt() - gn("lat")).abs() < 1e-6;
                a.check(
                    ctx,
                    "GST sigma",
                    ok,
                    (f.position_covariance[0].sqrt(), f.position_covariance[4].sqrt()),
                    (gn("lon"), gn("lat")),
                );
            }
        }
        if let Some(speed) = num("speed") {
            let ok = l.vel.as_ref().is_some_and(|v| (v.speed_over_ground_mps - speed).abs() < 6e-4);
            if ok {
                a.check(ctx, "speed", true, (), ());
            } else if let Some(why) = explain_speed(l) {
                a.convention(why);
            } else {
                a.check(ctx, "speed", false, l.vel.as_ref().map(|v| v.speed_over_ground_mps), speed);
            }
        }
        if let Some(track) = num("track") {
            let ok = l.vel.as_ref().is_some_and(|v| {
                let d = (v.course_over_ground_rad.to_degrees() - track).abs();
                d < 1e-3 || (d - 360.0).abs() < 1e-3
            });
            if ok {
                a.check(ctx, "track", true, (), ());
            } else if let Some(why) = explain_speed(l) {
                a.convention(why);
            } else {
                a.check(ctx, "track", false, l.vel.as_ref().map(|v| v.course_over_ground_rad.to_degrees()), track);
            }
        }
    }
    if time.is_some() && time != l.last_tpv_time {
        l.last_tpv_time = time;
        l.cycle.clear();
    }
}

fn compare_att(a: &mut Agreement, ctx: &str, j: &serde_json::Value, l: &Latest) {
    let num = |k: &str| j.get(k).and_then(|v| v.as_f64());
    let close = |x: f64, y: f64| {
        let d = (x - y).abs();
        d < 1e-3 || (d - 360.0).abs() < 1e-3
    };
    if let Some(h) = num("heading") {
        if j.get("mag_st").is_some() {
            // TNT Revolution: gpsd reports $PTNTHTM compass heading; proprietary, not ours.
            return;
        }
        match &l.true_heading {
            Some(x) => a.check(ctx, "heading", close(x.heading_rad.to_degrees(), h), x.heading_rad.to_degrees(), h),
            None => a.check(ctx, "heading", false, "no heading", h),
        }
    }
    if let Some(h) = num("mheading") {
        match &l.mag_heading {
            Some(x) => {
                a.check(ctx, "mheading", close(x.raw_heading_rad.to_degrees(), h), x.raw_heading_rad.to_degrees(), h)
            }
            None => a.check(ctx, "mheading", false, "no magnetic heading", h),
        }
    }
}

const OUR_AIS_TYPES: [u64; 7] = [1, 2, 3, 5, 18, 19, 24];

fn compare_ais_json(a: &mut Agreement, ctx: &str, j: &serde_json::Value, l: &mut Latest, scaled: bool) {
    let ty = j.get("type").and_then(|v| v.as_u64()).unwrap_or(0);
    let mmsi = j.get("mmsi").and_then(|v| v.as_u64()).unwrap_or(0) as u32;
    if !OUR_AIS_TYPES.contains(&ty) {
        return;
    }
    let found = l.ais_new.iter().position(|t| t.mmsi == mmsi && u64::from(t.message_type) == ty);
    let t = match found {
        Some(i) => Some(l.ais_new.remove(i)),
        // gpsd sometimes prints the same AIS report again a few lines later.
        None => l.ais_last.iter().find(|t| t.mmsi == mmsi && u64::from(t.message_type) == ty).cloned(),
    };
    match t {
        Some(t) => {
            compare_ais(a, ctx, j, &t, scaled, 2e-7);
            l.ais_last.retain(|x| x.mmsi != t.mmsi || x.message_type != t.message_type);
            l.ais_last.push(t);
        }
        None if ty == 24 => {
            // gpsd publishes a type-24 part B with whatever part A it has seen
            // (possibly none); we publish only complete A+B pairs.
            a.convention("type 24 published by gpsd before both parts were seen");
        }
        None => a.check(
            ctx,
            "ais message",
            false,
            format!("none; lines not decoded: {:?}", l.rejected_since_json),
            format!("type {ty} mmsi {mmsi}"),
        ),
    }
}

#[test]
fn gpsd_daemon_chk_files_agree() {
    let dir = data_dir().join("gpsd/daemon");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("dir")
        .map(|e| e.expect("e").path())
        .filter(|p| p.to_string_lossy().ends_with(".chk"))
        .collect();
    files.sort();
    let mut total = Agreement::default();
    for f in files {
        let text = std::fs::read(&f).expect("read");
        let text = String::from_utf8_lossy(&text);
        let name = f.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let (mut b, s) = bridge_with(BridgeConfig::default());
        let mut l = Latest::default();
        let mut a = Agreement::default();
        for (i, line) in text.lines().enumerate() {
            let ctx = format!("{name}:{}", i + 1);
            if line.starts_with('{') {
                let Ok(j) = serde_json::from_str::<serde_json::Value>(line) else { continue };
                match j.get("class").and_then(|c| c.as_str()) {
                    Some("TPV") => compare_tpv(&mut a, &ctx, &j, &mut l),
                    Some("GST") => l.gst = Some(j.clone()),
                    Some("ATT") => compare_att(&mut a, &ctx, &j, &l),
                    Some("AIS") => compare_ais_json(
                        &mut a,
                        &ctx,
                        &j,
                        &mut l,
                        j.get("scaled").and_then(|v| v.as_bool()).unwrap_or(false),
                    ),
                    _ => {}
                }
                l.rejected_since_json.clear();
            } else if !line.trim().is_empty() {
                let out = feed(&mut b, s, line, at(0.05 * i as f64));
                l.take(out);
            }
        }
        a.report(&name);
        total.checks += a.checks;
        total.agreed += a.agreed;
        total.disagreements.extend(a.disagreements);
        for (k, v) in a.convention {
            *total.convention.entry(k).or_default() += v;
        }
    }
    println!(
        "\nALL gpsd daemon .chk: {}/{} agree ({:.3} %), conventions {:?}",
        total.agreed,
        total.checks,
        total.rate(),
        total.convention
    );
    assert!(total.checks > 5_000, "too few comparisons: {}", total.checks);
    assert!(
        total.disagreements.is_empty(),
        "{} disagreements, first: {:?}",
        total.disagreements.len(),
        total.disagreements.first()
    );
}

/// sample.aivdm against gpsd's scaled JSON (`.js.chk`) and unscaled pipe
/// output (`.chk`), matched in order by (type, MMSI).
#[test]
fn gpsd_sample_aivdm_agrees() {
    let dir = data_dir().join("gpsd");
    let input = std::fs::read(dir.join("sample.aivdm")).expect("sample");
    let (mut b, s) = bridge();
    let mut ours: Vec<AisTarget> = Vec::new();
    let mut too_short = 0;
    for (i, line) in input.split(|&c| c == b'\n').enumerate() {
        let line = String::from_utf8_lossy(line);
        for o in feed(&mut b, s, line.trim_end(), at(0.05 * i as f64)) {
            check_invariants(&o);
            match o {
                Output::Ais(t) => ours.push(t),
                Output::Nmea(n) if n.reason == "ais_decode_error" => too_short += 1,
                _ => {}
            }
        }
    }
    // One line, `!AIVDM,1,1,,A,13aIkM@P00PJ@qPNL=e@0?wJ28JO,5*63`, is a type 1
    // whose 5 fill bits leave 163 of its 168 bits: gpsd zero-pads and
    // decodes it, we (and nmea-0183-rs) reject a message shorter than its type.
    assert_eq!(too_short, 1);
    let mut too_short_pipe = too_short;
    // Scaled JSON.
    let js = std::fs::read_to_string(dir.join("sample.aivdm.js.chk")).expect("js.chk");
    let mut a = Agreement::default();
    let mut next = 0;
    let mut matched = 0;
    for (i, line) in js.lines().enumerate() {
        let Ok(j) = serde_json::from_str::<serde_json::Value>(line) else { continue };
        let ty = j.get("type").and_then(|v| v.as_u64()).unwrap_or(0);
        if !OUR_AIS_TYPES.contains(&ty) {
            continue;
        }
        let mmsi = j.get("mmsi").and_then(|v| v.as_u64()).unwrap_or(0) as u32;
        let ctx = format!("sample.aivdm.js.chk:{}", i + 1);
        match ours[next..].iter().position(|t| t.mmsi == mmsi && u64::from(t.message_type) == ty) {
            Some(k) => {
                compare_ais(&mut a, &ctx, &j, &ours[next + k], true, 1e-7);
                next += k + 1;
                matched += 1;
            }
            None if too_short > 0 => {
                too_short -= 1;
                a.convention("AIS message shorter than its type (gpsd zero-pads, we reject)");
            }
            None => a.check(&ctx, "ais message", false, "none", format!("type {ty} mmsi {mmsi}")),
        }
    }
    a.report("sample.aivdm.js.chk");
    println!("  {matched} gpsd records of types 1-3/5/18/19/24 matched; we published {}", ours.len());
    assert!(a.disagreements.is_empty());
    assert!(matched >= 14, "{matched}");

    // Unscaled pipe format: type|repeat|mmsi|... (see gpsd's ais_json.c).
    let chk = std::fs::read_to_string(dir.join("sample.aivdm.chk")).expect("chk");
    let mut p = Agreement::default();
    let mut next = 0;
    for (i, line) in chk.lines().enumerate() {
        let f: Vec<&str> = line.split('|').collect();
        let ty: u64 = f[0].parse().unwrap_or(0);
        if !OUR_AIS_TYPES.contains(&ty) || f.len() < 3 {
            continue;
        }
        let mmsi: u32 = f[2].parse().unwrap_or(0);
        let ctx = format!("sample.aivdm.chk:{}", i + 1);
        let Some(k) = ours[next..].iter().position(|t| t.mmsi == mmsi && u64::from(t.message_type) == ty) else {
            if too_short_pipe > 0 {
                too_short_pipe -= 1;
                p.convention("AIS message shorter than its type (gpsd zero-pads, we reject)");
            } else {
                p.check(&ctx, "ais message", false, "none", line);
            }
            continue;
        };
        let t = &ours[next + k];
        next += k + 1;
        let j = match ty {
            1..=3 => {
                serde_json::json!({"type": ty, "mmsi": mmsi, "status": f[3].parse::<f64>().ok(), "turn": f[4].parse::<f64>().ok(),
                "speed": f[5].parse::<f64>().ok(), "accuracy": f[6] == "1", "lon": f[7].parse::<f64>().ok(), "lat": f[8].parse::<f64>().ok(),
                "course": f[9].parse::<f64>().ok(), "heading": f[10].parse::<f64>().ok()})
            }
            5 => {
                serde_json::json!({"type": ty, "mmsi": mmsi, "imo": f[3].parse::<f64>().ok(), "callsign": f[5], "shipname": f[6],
                "shiptype": f[7].parse::<f64>().ok(), "to_bow": f[8].parse::<f64>().ok(), "to_stern": f[9].parse::<f64>().ok(),
                "to_port": f[10].parse::<f64>().ok(), "to_starboard": f[11].parse::<f64>().ok(), "draught": f[14].parse::<f64>().ok(), "destination": f[15]})
            }
            18 => {
                serde_json::json!({"type": ty, "mmsi": mmsi, "speed": f[4].parse::<f64>().ok(), "accuracy": f[5] == "1",
                "lon": f[6].parse::<f64>().ok(), "lat": f[7].parse::<f64>().ok(), "course": f[8].parse::<f64>().ok(), "heading": f[9].parse::<f64>().ok()})
            }
            _ => serde_json::json!({"type": ty, "mmsi": mmsi}),
        };
        compare_ais(&mut p, &ctx, &j, t, false, 2e-7);
    }
    p.report("sample.aivdm.chk");
    assert!(p.disagreements.is_empty());
}
