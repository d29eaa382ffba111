//! Every recording in `tests/data/` through the engine: no panic, every
//! output finite and in range, a per-file table of what became of the lines
//! (`cargo test -p sensor-bridge-engine --test corpus -- --nocapture`), and
//! the expected values shipped with aerorust-nmea and nmea_navsat_driver.

mod common;

use common::*;
use sensor_bridge_engine::{BridgeConfig, Input, Output, SensorBridge};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use usv_msgs::usv::NmeaSentence as N;

fn corpus_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let mut entries: Vec<_> =
            std::fs::read_dir(dir).expect("tests/data").map(|e| e.expect("entry").path()).collect();
        entries.sort();
        for p in entries {
            // tests/data/bags holds rosbag2 bags of typed topics, not NMEA recordings.
            if p.is_dir() && p.file_name().is_some_and(|n| n == "bags") {
                continue;
            }
            if p.is_dir() {
                walk(&p, out);
                continue;
            }
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
            let skip = name.starts_with("LICENSE")
                || name == "COPYING"
                || name.starts_with("README")
                || name.ends_with(".md")
                || name.ends_with(".chk")
                || name.ends_with(".json")
                || name.ends_with(".expected")
                || name.ends_with(".yaml");
            if !skip {
                out.push(p);
            }
        }
    }
    let mut v = Vec::new();
    walk(&data_dir(), &mut v);
    v
}

#[derive(Default, Debug, Clone, PartialEq)]
struct Tally {
    lines: u64,
    decoded: u64,
    ignored: u64,
    rejected: u64,
    pending: u64,
    messages: u64,
    reasons: BTreeMap<String, u64>,
}

impl Tally {
    fn add(&mut self, out: &[Output]) {
        for o in out {
            check_invariants(o);
            match o {
                Output::Nmea(n) => {
                    self.lines += 1;
                    match n.disposition {
                        N::DISPOSITION_DECODED => self.decoded += 1,
                        N::DISPOSITION_IGNORED => self.ignored += 1,
                        N::DISPOSITION_REJECTED => self.rejected += 1,
                        _ => self.pending += 1,
                    }
                    if !n.reason.is_empty() {
                        *self.reasons.entry(n.reason.clone()).or_default() += 1;
                    }
                }
                _ => self.messages += 1,
            }
        }
    }
}

fn run(bytes: &[u8], cfg: &BridgeConfig, chunk: Option<usize>) -> Tally {
    let mut b = SensorBridge::new(cfg.clone()).expect("config");
    let s = b.add_source("file:corpus");
    let mut t = Tally::default();
    match chunk {
        None => {
            for (i, line) in bytes.split_inclusive(|&c| c == b'\n').enumerate() {
                t.add(&b.step(Input::Stream { source: s, bytes: line }, at(0.05 * i as f64)));
            }
        }
        Some(n) => {
            for (i, c) in bytes.chunks(n).enumerate() {
                t.add(&b.step(Input::Stream { source: s, bytes: c }, at(0.05 * i as f64)));
            }
        }
    }
    t.add(&b.step(Input::Stream { source: s, bytes: b"\n" }, at(1e6)));
    t.add(&b.step(Input::Tick, at(1e6)));
    let c = b.counters();
    assert_eq!(c.inputs[0].lines, t.lines);
    t
}

#[test]
fn every_recording_runs_clean() {
    let cfg = BridgeConfig::default();
    let files = corpus_files();
    assert!(files.len() >= 70, "corpus incomplete: {} files", files.len());
    let mut total = Tally::default();
    println!(
        "\n{:<52} {:>7} {:>7} {:>7} {:>7} {:>5} {:>6}  top reasons",
        "file", "lines", "decoded", "ignored", "reject", "pend", "msgs"
    );
    for f in &files {
        let bytes = std::fs::read(f).expect("read");
        let t = run(&bytes, &cfg, None);
        // Framing must not depend on how the stream is chunked (except where
        // a line spans chunks with different receive times, which only
        // changes freshness, not dispositions, in these files).
        let t2 = run(&bytes, &cfg, Some(777));
        assert_eq!((t.lines, t.rejected), (t2.lines, t2.rejected), "{} chunked differently", f.display());
        let name = f.strip_prefix(data_dir()).unwrap_or(f).display().to_string();
        let mut reasons: Vec<_> = t.reasons.iter().collect();
        reasons.sort_by(|a, b| b.1.cmp(a.1));
        let top: Vec<String> = reasons.iter().take(4).map(|(r, n)| format!("{r} {n}")).collect();
        println!(
            "{:<52} {:>7} {:>7} {:>7} {:>7} {:>5} {:>6}  {}",
            name,
            t.lines,
            t.decoded,
            t.ignored,
            t.rejected,
            t.pending,
            t.messages,
            top.join(", ")
        );
        total.lines += t.lines;
        total.decoded += t.decoded;
        total.ignored += t.ignored;
        total.rejected += t.rejected;
        total.pending += t.pending;
        total.messages += t.messages;
        for (r, n) in t.reasons {
            *total.reasons.entry(r).or_default() += n;
        }
    }
    println!(
        "{:<52} {:>7} {:>7} {:>7} {:>7} {:>5} {:>6}",
        format!("TOTAL ({} files)", files.len()),
        total.lines,
        total.decoded,
        total.ignored,
        total.rejected,
        total.pending,
        total.messages
    );
    println!("reasons over all files: {:?}", total.reasons);
    assert!(total.decoded > 8_000, "{total:?}");
}

/// aerorust-nmea ships, for every line of nmea1.log, the sentence type its
/// parser recognised. Ours must name the same type and not reject the line.
/// The log is from an aircraft (152 kn at 2177 m), so the speed limit is
/// raised from the ship default (102.2 kn) for this file.
#[test]
fn aerorust_nmea1_expected_types() {
    let dir = data_dir().join("aerorust-nmea");
    let log = std::fs::read_to_string(dir.join("nmea1.log")).expect("log");
    let expected = std::fs::read_to_string(dir.join("nmea1.log.expected")).expect("expected");
    let mut cfg = BridgeConfig::default();
    cfg.limits.max_speed_mps = 200.0;
    let (mut b, s) = bridge_with(cfg);
    let (mut agree, mut n) = (0usize, 0usize);
    let mut fixes = 0;
    for (i, (line, want)) in log.lines().zip(expected.lines()).enumerate() {
        let out = feed(&mut b, s, line, at(0.1 * i as f64));
        for o in &out {
            check_invariants(o);
            if let Output::Fix(f) = o {
                fixes += 1;
                assert!((55.0..56.0).contains(&f.latitude), "{f:?}");
            }
        }
        let nm = out.iter().find_map(|o| if let Output::Nmea(n) = o { Some(n) } else { None }).expect("one line");
        let got_type = nm.sentence.get(3..6).unwrap_or("");
        n += 1;
        let ok = got_type == want && nm.disposition != N::DISPOSITION_REJECTED;
        if ok {
            agree += 1;
        } else {
            println!("line {}: expected {want}, got {} ({})", i + 1, nm.sentence, nm.reason);
        }
    }
    assert_eq!(log.lines().count(), expected.lines().count());
    println!("aerorust nmea1.log: {agree}/{n} lines agree ({:.2} %), {fixes} fixes", 100.0 * agree as f64 / n as f64);
    assert_eq!(agree, n);
    let gga_with_fix =
        log.lines().filter(|l| l.starts_with("$GPGGA") && l.split(',').nth(6).is_some_and(|q| q != "0")).count();
    assert_eq!(fixes, gga_with_fix, "one fix per GGA epoch with a fix (quality 0 lines give none)");
}

/// nmea_navsat_driver's config_log.yaml: nmea.log gives 120 NavSatFix
/// messages, latitude within [48.7733, 48.7734].
#[test]
fn nmea_navsat_driver_expected_fixes() {
    let log = std::fs::read_to_string(data_dir().join("nmea_navsat_driver/nmea.log")).expect("log");
    let (mut b, s) = bridge();
    let mut lats = Vec::new();
    for (i, line) in log.lines().enumerate() {
        for o in feed(&mut b, s, line, at(0.25 * i as f64)) {
            check_invariants(&o);
            if let Output::Fix(f) = o {
                lats.push(f.latitude);
            }
        }
    }
    println!(
        "nmea_navsat_driver nmea.log: {} fixes, latitude {:?}..{:?}",
        lats.len(),
        lats.iter().cloned().fold(f64::MAX, f64::min),
        lats.iter().cloned().fold(f64::MIN, f64::max)
    );
    assert_eq!(lats.len(), 120);
    assert!(lats.iter().all(|l| (48.7733..=48.7734).contains(l)));
}
