//! Property tests: random bytes and mutated real sentences thrown at
//! `SensorBridge::step` never panic, and every f64 in every output is finite
//! (and angles / speeds are within their documented ranges).
//!
//! The number of cases defaults to a few thousand per property so that the
//! whole crate's debug test run stays well under a minute on two cores. For a
//! long run set `BRIDGE_FUZZ_CASES`, e.g.
//!
//! ```text
//! BRIDGE_FUZZ_CASES=1000000 cargo test -p sensor-bridge-engine --release --test fuzz
//! ```
//!
//! Failures are shrunk by proptest and the seed is written to
//! `tests/fuzz.proptest-regressions`.

mod common;

use common::*;
use proptest::prelude::*;
use sensor_bridge_engine::{BridgeConfig, ChecksumPolicy, Input, SensorBridge};
use std::sync::OnceLock;
use usv_msgs::builtin_interfaces::Time;

fn cases(default: u32) -> u32 {
    std::env::var("BRIDGE_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// Every distinct NMEA/AIS line of the recordings in tests/data.
fn corpus() -> &'static Vec<Vec<u8>> {
    static LINES: OnceLock<Vec<Vec<u8>>> = OnceLock::new();
    LINES.get_or_init(|| {
        let mut v = Vec::new();
        fn walk(dir: &std::path::Path, v: &mut Vec<Vec<u8>>) {
            let mut entries: Vec<_> = std::fs::read_dir(dir)
                .map(|r| r.filter_map(|e| e.ok()).map(|e| e.path()).collect())
                .unwrap_or_default();
            entries.sort();
            for p in entries {
                // tests/data/bags holds rosbag2 bags of typed topics, not NMEA recordings.
                if p.is_dir() && p.file_name().is_some_and(|n| n == "bags") {
                    continue;
                }
                if p.is_dir() {
                    walk(&p, v);
                } else if let Ok(bytes) = std::fs::read(&p) {
                    for l in bytes.split(|&c| c == b'\n') {
                        let l = l.strip_suffix(b"\r").unwrap_or(l);
                        if matches!(l.first(), Some(b'$' | b'!' | b'\\')) && l.len() < 300 {
                            v.push(l.to_vec());
                        }
                    }
                }
            }
        }
        walk(&data_dir(), &mut v);
        v.sort();
        v.dedup();
        assert!(v.len() > 3000, "corpus has {} lines", v.len());
        v
    })
}

const TOKENS: &[&str] = &[
    "",
    "1e400",
    "NaN",
    "-nan",
    "inf",
    "-0",
    "+",
    ".",
    "-1",
    "360.0",
    "400",
    "9999999999",
    "95",
    "4860.000",
    "9000.0001",
    "A",
    "V",
    "N",
    "E",
    "W",
    "T",
    "M",
    "*",
    "$",
    "!",
    "\\",
    ",,,,,,,",
    "\u{e9}",
    "0x1F",
    "99.99",
    "-180.0",
    "18000.0",
    "235960",
    "246000",
    "320299",
    "9",
    "0",
    "5",
];

#[derive(Debug, Clone)]
enum Mutation {
    SetByte(usize, u8),
    Insert(usize, u8),
    Delete(usize, usize),
    /// Replace comma-separated field `n` with a nasty token.
    Field(usize, usize),
    Truncate(usize),
    Duplicate,
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Mutation::SetByte(p, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Mutation::Insert(p, b)),
        (any::<usize>(), 1usize..8).prop_map(|(p, n)| Mutation::Delete(p, n)),
        (0usize..16, 0..TOKENS.len()).prop_map(|(f, t)| Mutation::Field(f, t)),
        (0usize..16, 0..TOKENS.len()).prop_map(|(f, t)| Mutation::Field(f, t)),
        (0usize..16, 0..TOKENS.len()).prop_map(|(f, t)| Mutation::Field(f, t)),
        any::<usize>().prop_map(Mutation::Truncate),
        Just(Mutation::Duplicate),
    ]
}

fn apply(line: &mut Vec<u8>, m: &Mutation) {
    let n = line.len().max(1);
    match *m {
        Mutation::SetByte(p, b) => {
            if !line.is_empty() {
                line[p % n] = b;
            }
        }
        Mutation::Insert(p, b) => line.insert(p % (line.len() + 1), b),
        Mutation::Delete(p, k) => {
            let start = p % n;
            let end = (start + k).min(line.len());
            if start < end {
                line.drain(start..end);
            }
        }
        Mutation::Field(f, t) => {
            let text = String::from_utf8_lossy(line).into_owned();
            let (body, rest) = match text.find('*') {
                Some(i) => (text[..i].to_owned(), text[i..].to_owned()),
                None => (text.clone(), String::new()),
            };
            let mut fields: Vec<String> = body.split(',').map(str::to_owned).collect();
            let idx = 1 + f % fields.len().max(1);
            if idx < fields.len() {
                fields[idx] = TOKENS[t].to_owned();
            }
            *line = format!("{}{}", fields.join(","), rest).into_bytes();
        }
        Mutation::Truncate(p) => line.truncate(p % n),
        Mutation::Duplicate => {
            let copy = line.clone();
            line.extend_from_slice(&copy);
        }
    }
}

/// Recomputes the `*hh` of the sentence part so that mutations reach the
/// field decoders instead of all dying at the checksum.
fn fix_checksum(line: &mut [u8]) {
    let start = line.iter().position(|&c| c == b'$' || c == b'!');
    let star = line.iter().rposition(|&c| c == b'*');
    if let (Some(s), Some(e)) = (start, star)
        && s < e
        && e + 3 <= line.len()
    {
        let cs = line[s + 1..e].iter().fold(0u8, |a, b| a ^ b);
        let hex = format!("{cs:02X}");
        line[e + 1] = hex.as_bytes()[0];
        line[e + 2] = hex.as_bytes()[1];
    }
}

fn bridge_for(optional: bool) -> (SensorBridge, sensor_bridge_engine::SourceId) {
    let mut cfg = BridgeConfig::default();
    if optional {
        cfg.framing.checksum = ChecksumPolicy::Optional;
    }
    cfg.depth.transducer_depth_m = Some(0.5);
    cfg.vessel.draught_m = Some(1.5);
    let mut b = SensorBridge::new(cfg).expect("config");
    let s = b.add_source("fuzz");
    (b, s)
}

fn run(b: &mut SensorBridge, input: Input<'_>, now: Time) {
    for o in b.step(input, now) {
        check_invariants(&o);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(10_000), failure_persistence: None, ..ProptestConfig::default() })]

    /// Arbitrary bytes as stream chunks and datagrams, with arbitrary times.
    #[test]
    fn random_bytes_never_panic(
        chunks in proptest::collection::vec((proptest::collection::vec(any::<u8>(), 0..200), any::<bool>(), -5i64..5_000_000_000), 1..8),
        optional in any::<bool>(),
    ) {
        let (mut b, s) = bridge_for(optional);
        let mut t = T0.to_nanos();
        for (bytes, datagram, dt) in &chunks {
            t += dt;
            let now = Time::from_nanos(t);
            if *datagram {
                run(&mut b, Input::Datagram { source: s, bytes }, now);
            } else {
                run(&mut b, Input::Stream { source: s, bytes }, now);
            }
        }
        run(&mut b, Input::Stream { source: s, bytes: b"\r\n" }, Time::from_nanos(t));
        run(&mut b, Input::Tick, Time::from_nanos(t));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(20_000), failure_persistence: None, ..ProptestConfig::default() })]

    /// Windows of consecutive real lines (so multi-part AIS and GST → GGA
    /// sequences occur), each mutated, checksums mostly repaired, fed with
    /// small (sometimes negative) time steps, as a stream or as datagrams.
    #[test]
    fn mutated_real_sentences_never_panic(
        start in any::<usize>(),
        lines in proptest::collection::vec((proptest::collection::vec(mutation(), 0..4), 0u8..10, -100_000_000i64..800_000_000), 1..7),
        optional in any::<bool>(),
        datagram in any::<bool>(),
        chunk in 1usize..64,
    ) {
        let corpus = corpus();
        let (mut b, s) = bridge_for(optional);
        let mut t = T0.to_nanos();
        let mut stream = Vec::new();
        for (k, (muts, repair, dt)) in lines.iter().enumerate() {
            let mut line = corpus[(start.wrapping_add(k)) % corpus.len()].clone();
            for m in muts {
                apply(&mut line, m);
            }
            if *repair < 8 {
                fix_checksum(&mut line);
            }
            t += dt;
            if datagram {
                let mut dg = if *repair % 2 == 0 { b"UdPbC\0".to_vec() } else { Vec::new() };
                dg.extend_from_slice(&line);
                run(&mut b, Input::Datagram { source: s, bytes: &dg }, Time::from_nanos(t));
            } else {
                stream.extend_from_slice(&line);
                stream.extend_from_slice(b"\r\n");
            }
        }
        for c in stream.chunks(chunk) {
            t += 7_000_000;
            run(&mut b, Input::Stream { source: s, bytes: c }, Time::from_nanos(t));
        }
        run(&mut b, Input::Tick, Time::from_nanos(t));
    }
}

/// The nasty tokens in every field position of a few valid sentences of each
/// type, exhaustively (not random): nothing non-finite ever comes out.
#[test]
fn every_token_in_every_field() {
    let templates = [
        "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,",
        "$GNGNS,014035.00,4332.69262,S,17235.48549,E,RRNN,13,0.9,25.63,11.24,,,V",
        "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W,A,V",
        "$GPGLL,4916.45,N,12311.12,W,225444,A,D",
        "$GPVTG,054.7,T,034.4,M,005.5,N,010.2,K,A",
        "$GPGST,123519,1.0,2.0,1.0,45.0,1.0,2.0,3.0",
        "$GPZDA,201530.00,04,07,2002,00,00",
        "$HEHDT,274.07,T",
        "$GNTHS,244.28,A",
        "$HCHDG,98.3,1.0,E,12.6,W",
        "$04HDM,186.5,M",
        "$HEROT,-12.5,A",
        "$VWVHW,10.0,T,12.0,M,5.5,N,10.2,K",
        "$VDVBW,-1.0,-0.5,A,1.0,0.1,A,0.1,A,0.1,A",
        "$VWVLW,1234.5,N,12.25,N,1.0,N,2.0,N",
        "$WIMWV,214.8,R,0.1,K,A",
        "$IIMWD,046.,T,046.,M,10.1,N,05.2,M",
        "$IIDPT,4.1,-1.0,100",
        "$SDDBT,7.7,f,2.3,M,1.3,F",
        "$IIRSA,10.5,A,-3.0,A",
        "$IIVDR,10.1,T,12.3,M,1.2,N",
        "!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0",
        "!AIVDM,1,1,,B,H42O55lti4hhhilD3nink000?050,0",
    ];
    let (mut b, s) = bridge_for(false);
    let mut k = 0;
    for tpl in templates {
        let fields: Vec<&str> = tpl.split(',').collect();
        for i in 1..fields.len() {
            for tok in TOKENS {
                let mut f: Vec<&str> = fields.clone();
                f[i] = tok;
                k += 1;
                for o in feed(&mut b, s, &nmea(&f.join(",")), at(k as f64 * 0.01)) {
                    check_invariants(&o);
                }
            }
        }
    }
}
