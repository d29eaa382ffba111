//! Agreement with libais's expected decodes: `typeexamples.nmea` /
//! `typeexamples.json` (one JSON per line, USCG receiver metadata after
//! `*hh`) and `tagblock.nmea` / `tagblock.json` (ORBCOMM TAG blocks, a
//! two-part type 5 grouped with `g:` and interleaved with another message).
//! libais prints float32 values, hence the 2e-5° position tolerance (one float32 ulp at 161° is 1.5e-5°).

mod common;

use common::*;
use sensor_bridge_engine::{Output, tag_block};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::usv::AisTarget;

const OURS: [u64; 7] = [1, 2, 3, 5, 18, 19, 24];

#[test]
fn libais_typeexamples_agree() {
    let dir = data_dir().join("libais");
    let nmea = std::fs::read_to_string(dir.join("typeexamples.nmea")).expect("nmea");
    let json = std::fs::read_to_string(dir.join("typeexamples.json")).expect("json");
    let (mut b, s) = bridge();
    let mut a = Agreement::default();
    let mut compared = 0;
    for (i, (line, j)) in nmea.lines().zip(json.lines()).enumerate() {
        let j: serde_json::Value = serde_json::from_str(j).expect("json line");
        let ty = j["type"].as_u64().unwrap_or(0);
        let out = feed(&mut b, s, line, at(i as f64));
        out.iter().for_each(check_invariants);
        let n = out.iter().find_map(|o| if let Output::Nmea(n) = o { Some(n.clone()) } else { None }).expect("nmea");
        let t: Option<&AisTarget> = out.iter().find_map(|o| if let Output::Ais(t) = o { Some(t) } else { None });
        let ctx = format!("typeexamples.nmea:{}", i + 1);
        // The USCG metadata after *hh is stripped, never a rejection.
        assert_ne!(n.reason, "trailing_data", "{line}");
        match (OURS.contains(&ty), t) {
            (true, Some(t)) => {
                compare_ais(&mut a, &ctx, &j, t, true, 2e-5);
                compared += 1;
            }
            (true, None) if ty == 24 => {
                // Only part A of this vessel is in the file: AisTarget carries
                // merged A+B static data, so it waits for part B.
                assert_eq!(n.reason, "ais_type24_pending");
                a.convention("type-24 part A alone is held until its part B");
            }
            (true, None) => a.check(&ctx, "ais message", false, n.reason.clone(), ty),
            (false, t) => {
                a.check(&ctx, "ignored type", t.is_none() && n.reason == "ais_unsupported_type", n.reason.clone(), ty)
            }
        }
    }
    a.report("libais typeexamples");
    assert_eq!(compared, 5);
    assert!(a.disagreements.is_empty());
}

#[test]
fn libais_tagblock_agrees() {
    let dir = data_dir().join("libais");
    let nmea = std::fs::read_to_string(dir.join("tagblock.nmea")).expect("nmea");
    let json = std::fs::read_to_string(dir.join("tagblock.json")).expect("json");
    let expected: Vec<serde_json::Value> = json.lines().map(|l| serde_json::from_str(l).expect("json")).collect();
    let (mut b, s) = bridge();
    let mut a = Agreement::default();
    let mut got: Vec<(AisTarget, String)> = Vec::new();
    for (i, line) in nmea.lines().enumerate() {
        let out = feed(&mut b, s, line, at(i as f64));
        out.iter().for_each(check_invariants);
        // The TAG block travels on with the sentence; for a multi-part
        // message, the group tag of its first line is compared (libais does).
        let first_line_of_message = |o: &Output| if let Output::Ais(t) = o { Some(t.clone()) } else { None };
        for t in out.iter().filter_map(first_line_of_message) {
            let source_line = if line.contains("g:2-2-1604") {
                nmea.lines().next().unwrap_or("").to_owned()
            } else {
                line.to_owned()
            };
            got.push((t, source_line));
        }
    }
    assert_eq!(got.len(), expected.len());
    for (k, j) in expected.iter().enumerate() {
        let mmsi = j["mmsi"].as_u64().unwrap_or(0) as u32;
        // Same order as libais: messages complete in the same sequence.
        let (t, line) = &got[k];
        a.check("tagblock.json", "order", t.mmsi == mmsi, t.mmsi, mmsi);
        let ctx = format!("tagblock.json:{}", k + 1);
        compare_ais(&mut a, &ctx, j, t, true, 2e-5);
        let tag = tag_block(line).expect("has a TAG block").expect("valid TAG block");
        a.check(
            &ctx,
            "tagblock_station",
            j["tagblock_station"].as_str() == tag.source.as_deref(),
            &tag.source,
            &j["tagblock_station"],
        );
        let ts = j["tagblock_timestamp"].as_str().unwrap_or("");
        // "2014-12-10T00:41:53.000000Z" → seconds since the epoch.
        let want = sensor_bridge_engine::Date::new(
            ts[0..4].parse().unwrap_or(0),
            ts[5..7].parse().unwrap_or(0),
            ts[8..10].parse().unwrap_or(0),
        )
        .map(|d| {
            d.days_since_epoch() * 86_400
                + ts[11..13].parse::<i64>().unwrap_or(0) * 3600
                + ts[14..16].parse::<i64>().unwrap_or(0) * 60
                + ts[17..19].parse::<i64>().unwrap_or(0)
        });
        a.check(
            &ctx,
            "tagblock_timestamp",
            tag.unix_time_ns.map(|n| n / 1_000_000_000) == want,
            tag.unix_time_ns,
            want,
        );
        if let Some(g) = j.get("tagblock_group") {
            let want = (
                g["sentence"].as_u64().unwrap_or(0) as u32,
                g["groupsize"].as_u64().unwrap_or(0) as u32,
                g["id"].as_u64().unwrap_or(0) as u32,
            );
            a.check(&ctx, "tagblock_group", tag.group == Some(want), tag.group, want);
        }
    }
    a.report("libais tagblock");
    assert!(a.disagreements.is_empty());
    let _ = Time::ZERO;
}
