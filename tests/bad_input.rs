//! Bad input over UDP, end to end: garbage, bad checksums, truncated lines,
//! `1e400` / `NaN` / `inf` in numeric fields, impossible values and over-long
//! lines must neither stop the bridge process nor put a non-finite number on
//! any topic; each is reported on `sensors/nmea` as REJECTED with its reason
//! and counted per reason on /diagnostics; and good lines after them are
//! decoded as before.

use std::net::UdpSocket;
use std::time::Duration;
use usv_msgs::topics;
use usv_msgs::usv::NmeaSentence;
use usv_nav_tests::*;

/// Every sensors/* topic, each with its own Listener.
struct SensorTopics {
    nmea: Listener<usv_msgs::usv::NmeaSentence>,
    fix: Listener<usv_msgs::sensor_msgs::NavSatFix>,
    velocity: Listener<usv_msgs::usv::GnssVelocity>,
    heading: Listener<usv_msgs::usv::Heading>,
    water_speed: Listener<usv_msgs::usv::WaterSpeed>,
    wind: Listener<usv_msgs::usv::Wind>,
    depth: Listener<usv_msgs::usv::Depth>,
    rudder: Listener<usv_msgs::usv::Rudder>,
    current: Listener<usv_msgs::usv::WaterCurrent>,
    ais: Listener<usv_msgs::usv::AisTarget>,
    health: Listener<usv_msgs::usv::SensorHealth>,
}

impl SensorTopics {
    fn start(domain: u16) -> SensorTopics {
        SensorTopics {
            nmea: Listener::start(topics::SENSORS_NMEA, domain, "/usv"),
            fix: Listener::start(topics::SENSORS_GNSS_FIX, domain, "/usv"),
            velocity: Listener::start(topics::SENSORS_GNSS_VELOCITY, domain, "/usv"),
            heading: Listener::start(topics::SENSORS_HEADING, domain, "/usv"),
            water_speed: Listener::start(topics::SENSORS_WATER_SPEED, domain, "/usv"),
            wind: Listener::start(topics::SENSORS_WIND, domain, "/usv"),
            depth: Listener::start(topics::SENSORS_DEPTH, domain, "/usv"),
            rudder: Listener::start(topics::SENSORS_RUDDER, domain, "/usv"),
            current: Listener::start(topics::SENSORS_CURRENT, domain, "/usv"),
            ais: Listener::start(topics::SENSORS_AIS, domain, "/usv"),
            health: Listener::start(topics::SENSORS_HEALTH, domain, "/usv"),
        }
    }

    /// (topic, messages so far) for every topic.
    fn counts(&self) -> Vec<(&'static str, usize)> {
        vec![
            ("sensors/nmea", self.nmea.count()),
            ("sensors/gnss/fix", self.fix.count()),
            ("sensors/gnss/velocity", self.velocity.count()),
            ("sensors/heading", self.heading.count()),
            ("sensors/water_speed", self.water_speed.count()),
            ("sensors/wind", self.wind.count()),
            ("sensors/depth", self.depth.count()),
            ("sensors/rudder", self.rudder.count()),
            ("sensors/current", self.current.count()),
            ("sensors/ais", self.ais.count()),
            ("sensors/health", self.health.count()),
        ]
    }

    /// "topic #i: path" for every non-finite f64 received on any topic.
    fn non_finite(&self) -> Vec<String> {
        fn scan<M: serde::Serialize>(topic: &str, msgs: Vec<M>, out: &mut Vec<String>) {
            for (i, m) in msgs.iter().enumerate() {
                out.extend(non_finite_fields(m).into_iter().map(|p| format!("{topic} #{i}: {p}")));
            }
        }
        let mut out = Vec::new();
        scan("sensors/nmea", self.nmea.snapshot(), &mut out);
        scan("sensors/gnss/fix", self.fix.snapshot(), &mut out);
        scan("sensors/gnss/velocity", self.velocity.snapshot(), &mut out);
        scan("sensors/heading", self.heading.snapshot(), &mut out);
        scan("sensors/water_speed", self.water_speed.snapshot(), &mut out);
        scan("sensors/wind", self.wind.snapshot(), &mut out);
        scan("sensors/depth", self.depth.snapshot(), &mut out);
        scan("sensors/rudder", self.rudder.snapshot(), &mut out);
        scan("sensors/current", self.current.snapshot(), &mut out);
        scan("sensors/ais", self.ais.snapshot(), &mut out);
        scan("sensors/health", self.health.snapshot(), &mut out);
        out
    }
}

/// One good sentence per sensor stream, to match every topic before the test.
fn probes(epoch: u32) -> Vec<Vec<u8>> {
    let t = format!("10{:02}{:02}.00", epoch / 60 % 60, epoch % 60);
    [
        nmea("HEHDT,10.0,T"),
        nmea(&format!("GPGGA,{t},4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")),
        nmea("GPVTG,054.7,T,034.4,M,005.5,N,010.2,K,A"),
        nmea("VWVHW,,T,,M,5.5,N,10.2,K"),
        nmea("WIMWV,041.4,R,5.2,N,A"),
        nmea("SDDPT,12.5,0.5"),
        nmea("IIRSA,10.5,A,-3.0,A"),
        nmea("IIVDR,10.1,T,12.3,M,1.2,N"),
        "!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4A".to_owned(),
    ]
    .into_iter()
    .map(|l| format!("{l}\r\n").into_bytes())
    .collect()
}

/// A bad datagram, the text `sensors/nmea` shows for it (the first line of
/// the datagram), and the reason expected.
struct Bad {
    bytes: Vec<u8>,
    shown: String,
    reason: &'static str,
}

fn bad(line: &str, reason: &'static str) -> Bad {
    Bad { bytes: format!("{line}\r\n").into_bytes(), shown: line.to_owned(), reason }
}

fn bad_lines() -> Vec<Bad> {
    let mut long = String::from("GPTXT,01,01,02,");
    long.push_str(&"A".repeat(5000));
    let long_line = nmea(&long);
    let mut sentence_too_long = String::from("GPTXT,01,01,02,");
    sentence_too_long.push_str(&"B".repeat(130));
    let sentence_too_long = nmea(&sentence_too_long);
    vec![
        // Garbage.
        Bad {
            bytes: b"\x00\x01\xff\xfe\x80garbage\x07\r\n".to_vec(),
            shown: "\\x00\\x01\\xFF\\xFE\\x80garbage\\x07".into(),
            reason: "non_ascii",
        },
        bad("hello, world", "not_nmea"),
        // Bad checksum (the right one is 19).
        bad("$HEHDT,274.07,T*00", "bad_checksum"),
        // Truncated: the checksum cut short; a line that ends before its
        // `*hh` is, by the reason table, one without a checksum (a line cut
        // off by the next sentence follows below).
        bad("$HEHDT,274.07,T*1", "truncated"),
        bad("$GPGGA,123519.00,4807.0", "missing_checksum"),
        bad("$HEHDT,274.07,T", "missing_checksum"),
        // Numbers that are not NMEA numbers, with valid checksums.
        bad(&nmea("HEHDT,1e400,T"), "bad_field"),
        bad(&nmea("HEHDT,NaN,T"), "bad_field"),
        bad(&nmea("HEHDT,inf,T"), "bad_field"),
        bad(&nmea("GPGGA,123520.00,4807.038,N,01131.000,E,1,08,0.9,1e400,M,46.9,M,,"), "bad_field"),
        bad(&nmea("GPGGA,123520.00,4807.038,N,01131.000,E,1,08,NaN,545.4,M,46.9,M,,"), "bad_field"),
        bad(&nmea("WIMWV,045.0,R,1e400,N,A"), "bad_field"),
        bad(&nmea("SDDPT,NaN,0.5"), "bad_field"),
        bad(&nmea("IIRSA,inf,A,,V"), "bad_field"),
        bad(&nmea("VWVHW,,T,,M,1e400,N,,K"), "bad_field"),
        bad(&nmea("IIVDR,10.1,T,,M,NaN,N"), "bad_field"),
        // Impossible values.
        bad(&nmea("GPGGA,123521.00,9500.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), "out_of_range"),
        bad(&nmea("WIMWV,400.0,R,10.0,N,A"), "out_of_range"),
        // Over-long: a 5000-byte line (shown cut at framing.max_line_length,
        // 256) and a sentence over max_sentence_length (102).
        Bad { bytes: format!("{long_line}\r\n").into_bytes(), shown: long_line[..256].to_owned(), reason: "too_long" },
        bad(&sentence_too_long, "too_long"),
    ]
}

#[test]
fn bad_lines_are_rejected_with_reasons_counted_and_never_stop_the_bridge() {
    let dir = test_dir("bad_input");
    let domain = unique_domain();
    let port = free_udp_port();
    let uri = format!("udp://127.0.0.1:{port}");

    let t = SensorTopics::start(domain);
    let diagnostics = Listener::start(topics::DIAGNOSTICS, domain, "/usv");
    let mut bridge = NodeProcess::start_env("sensor-bridge", &["--input", &uri], domain, &dir, &[]);
    let tx = UdpSocket::bind("127.0.0.1:0").expect("udp");
    let send = |bytes: &[u8]| {
        tx.send_to(bytes, ("127.0.0.1", port)).expect("udp send");
        std::thread::sleep(Duration::from_millis(2));
    };

    // Match every topic first: best-effort topics drop what is sent before.
    let mut epoch = 0;
    let all_matched = wait_until(Duration::from_secs(20), || {
        epoch += 1;
        probes(epoch).iter().for_each(|p| send(p));
        std::thread::sleep(Duration::from_millis(100));
        t.counts().iter().all(|(_, n)| *n > 0)
    });
    assert!(all_matched, "not every sensors/* topic delivered a probe within 20 s: {:?}", t.counts());
    let probe_rejections: Vec<NmeaSentence> =
        t.nmea.snapshot().into_iter().filter(|m| m.disposition == NmeaSentence::DISPOSITION_REJECTED).collect();
    assert!(probe_rejections.is_empty(), "the probes must be good lines: {probe_rejections:?}");

    let bad = bad_lines();
    for b in &bad {
        send(&b.bytes);
    }
    // One datagram with a line cut off by the next sentence, which still decodes (resync).
    let resync_good = nmea("HEHDT,33.30,T");
    send(format!("$GPGGA,123519.00,48{resync_good}\r\n").as_bytes());
    // Good lines after the garbage.
    let good = [
        nmea("HEHDT,123.40,T"),
        nmea("GPGGA,123530.00,5230.500,N,01322.250,E,1,08,0.9,10.0,M,40.0,M,,"),
        nmea("WIMWV,045.0,R,10.0,N,A"),
    ];
    for g in &good {
        send(format!("{g}\r\n").as_bytes());
    }
    let wanted = bad.len() + 2 + good.len();
    let seen_all = |n: &[NmeaSentence]| {
        good.iter().all(|g| n.iter().any(|m| &m.sentence == g)) && n.iter().any(|m| m.sentence == "$GPGGA,123519.00,48")
    };
    let raw = t.nmea.wait_for(Duration::from_secs(10), seen_all);
    assert!(seen_all(&raw), "the lines after the garbage did not all arrive on sensors/nmea ({wanted} sent)");

    // The process survived all of it.
    std::thread::sleep(Duration::from_millis(300));
    assert!(bridge.alive(), "the bridge died:\n{}", bridge.log_plain());

    // Every bad line: REJECTED, with its reason.
    let mut expected_counts: std::collections::BTreeMap<&str, u64> = Default::default();
    for b in &bad {
        let hits: Vec<&NmeaSentence> = raw.iter().filter(|m| m.sentence == b.shown).collect();
        assert_eq!(hits.len(), 1, "{:?} should appear once on sensors/nmea; got {hits:?}", b.shown);
        assert_eq!(hits[0].disposition, NmeaSentence::DISPOSITION_REJECTED, "{:?}", hits[0]);
        assert_eq!(hits[0].reason, b.reason, "reason for {:?}", b.shown);
        assert_eq!(hits[0].source, uri);
        *expected_counts.entry(b.reason).or_default() += 1;
    }
    let cut = raw.iter().find(|m| m.sentence == "$GPGGA,123519.00,48").unwrap();
    assert_eq!((cut.disposition, cut.reason.as_str()), (NmeaSentence::DISPOSITION_REJECTED, "truncated"), "{cut:?}");
    *expected_counts.entry("truncated").or_default() += 1;
    let resynced = raw.iter().find(|m| m.sentence == resync_good).expect("the sentence after the cut-off one");
    assert_eq!(resynced.disposition, NmeaSentence::DISPOSITION_DECODED, "{resynced:?}");
    // No line of the whole run was framed more than once or lost: seq has no gaps once matched.
    let seqs: Vec<u32> = raw.iter().map(|m| m.seq).collect();
    assert!(seqs.windows(2).all(|w| w[1] == w[0] + 1), "sensors/nmea seq gaps: {seqs:?}");

    // The good lines after the garbage are decoded, with their values.
    for g in &good {
        let m = raw.iter().find(|m| &m.sentence == g).unwrap();
        assert_eq!(m.disposition, NmeaSentence::DISPOSITION_DECODED, "{m:?}");
    }
    let headings = t
        .heading
        .wait_for(Duration::from_secs(3), |h| h.iter().any(|m| (m.heading_rad - 123.4f64.to_radians()).abs() < 1e-9));
    assert!(
        headings.iter().any(|m| (m.heading_rad - 123.4f64.to_radians()).abs() < 1e-9),
        "HDT after the garbage not published"
    );
    assert!(
        headings.iter().any(|m| (m.heading_rad - 33.3f64.to_radians()).abs() < 1e-9),
        "HDT after the cut-off line not published"
    );
    let lat = 52.0 + 30.5 / 60.0;
    let fixes = t.fix.wait_for(Duration::from_secs(3), |f| f.iter().any(|m| (m.latitude - lat).abs() < 1e-9));
    let fix = fixes.iter().find(|m| (m.latitude - lat).abs() < 1e-9).expect("GGA after the garbage not published");
    assert!((fix.altitude - 50.0).abs() < 1e-9 && (fix.longitude - (13.0 + 22.25 / 60.0)).abs() < 1e-9, "{fix:?}");
    let winds = t
        .wind
        .wait_for(Duration::from_secs(3), |w| w.iter().any(|m| (m.direction_rad - 45f64.to_radians()).abs() < 1e-9));
    let wind = winds
        .iter()
        .find(|m| (m.direction_rad - 45f64.to_radians()).abs() < 1e-9)
        .expect("MWV after the garbage not published");
    assert!((wind.speed_mps - 10.0 * 1852.0 / 3600.0).abs() < 1e-9, "{wind:?}");
    // Nothing rejected was published: no heading of 274.07° (all its lines were bad), no wind of 400°.
    assert!(
        !t.heading.snapshot().iter().any(|m| (m.heading_rad - 274.07f64.to_radians()).abs() < 1e-6),
        "a rejected HDT was published"
    );

    // No topic carries a non-finite number.
    let non_finite = t.non_finite();
    assert!(non_finite.is_empty(), "non-finite values published: {non_finite:?}");
    eprintln!("messages per topic: {:?}", t.counts());

    // /diagnostics: per-reason counters of this input.
    let name = format!("sensor_bridge: input {uri}");
    let total: u64 = expected_counts.values().sum();
    let total_s = total.to_string();
    let diag = diagnostics.wait_for(Duration::from_secs(5), |d| {
        diag_statuses(d, &name).last().is_some_and(|s| diag_value(s, "rejected") == Some(total_s.as_str()))
    });
    let last = diag_statuses(&diag, &name).last().cloned().unwrap_or_else(|| panic!("no diagnostics status {name:?}"));
    assert_eq!(diag_value(&last, "rejected"), Some(total_s.as_str()), "{last:?}");
    for (reason, n) in &expected_counts {
        assert_eq!(
            diag_value(&last, &format!("rejected.{reason}")),
            Some(n.to_string().as_str()),
            "rejected.{reason} in {:?}",
            last.values
        );
    }
    for r in last.values.iter().filter_map(|kv| kv.key.strip_prefix("rejected.")) {
        assert!(expected_counts.contains_key(r), "unexpected counter rejected.{r}: {:?}", last.values);
    }
    eprintln!("diagnostics of {name}: level {} {:?}: {:?}", last.level, last.message, last.values);
    // The log names the bad lines, rate-limited per reason.
    let log = bridge.log_plain();
    for reason in expected_counts.keys() {
        assert!(log.contains(&format!("reason={reason}")), "no log line for reason {reason}");
    }

    let status = bridge.stop(Duration::from_secs(5));
    assert!(matches!(status, Some(s) if s.success()), "{status:?}");
}

/// The finiteness check above must be able to fail.
#[test]
fn the_non_finite_check_sees_nan_and_infinity() {
    let mut h = usv_msgs::usv::Heading::default();
    assert!(non_finite_fields(&h).is_empty());
    h.heading_rad = f64::NAN;
    h.rate_of_turn_radps = f64::INFINITY;
    assert_eq!(non_finite_fields(&h), vec![".heading_rad".to_owned(), ".rate_of_turn_radps".to_owned()]);
    let mut f = usv_msgs::sensor_msgs::NavSatFix::default();
    f.position_covariance[4] = f64::NEG_INFINITY;
    assert_eq!(non_finite_fields(&f), vec![".position_covariance[4]".to_owned()]);
}
