//! The sensor bridge's inputs end to end, one process on real DDS per test:
//! a TCP client that reassembles lines split anywhere and reconnects when
//! its server goes away; an IEC 61162-450 multicast group with TAG blocks
//! whose checksum is verified; recorded logs replayed fast (every line
//! framed and published) and at their own pace; and a serial port (a
//! pseudo-terminal pair).
//!
//! Best-effort and volatile topics deliver nothing before discovery has
//! matched the endpoints, so every test first feeds until the Listeners see
//! data, and only then sends what it checks.

use std::io::{BufRead, Read, Write};
use std::net::{Ipv4Addr, TcpListener, TcpStream, UdpSocket};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::sensor_msgs::NavSatFix;
use usv_msgs::topics;
use usv_msgs::usv::{Heading, NmeaSentence};
use usv_nav_tests::*;

/// A GGA of epoch `time` (hhmmss.ss) at `lat` (ddmm.mmm N) and `lon`
/// (dddmm.mmm E), quality 1, HDOP 0.9, 545.4 m MSL, geoid separation 46.9 m.
fn gga(time: &str, lat: &str, lon: &str) -> String {
    nmea(&format!("GPGGA,{time},{lat},N,{lon},E,1,08,0.9,545.4,M,46.9,M,,"))
}

fn hdt(deg: f64) -> String {
    nmea(&format!("HEHDT,{deg:.2},T"))
}

/// `ddmm.mmm` to degrees, the independent way.
fn ddmm(text: &str, deg_digits: usize) -> f64 {
    text[..deg_digits].parse::<f64>().unwrap() + text[deg_digits..].parse::<f64>().unwrap() / 60.0
}

fn has_heading(h: &[Heading], deg: f64) -> bool {
    h.iter().any(|m| (m.heading_rad - deg.to_radians()).abs() < 1e-9)
}

fn has_fix(f: &[NavSatFix], lat: f64, lon: f64) -> bool {
    f.iter().any(|m| (m.latitude - lat).abs() < 1e-9 && (m.longitude - lon).abs() < 1e-9)
}

fn nmea_of<'a>(all: &'a [NmeaSentence], sentence: &str) -> Vec<&'a NmeaSentence> {
    all.iter().filter(|n| n.sentence == sentence).collect()
}

/// Accepts one connection within `timeout`.
fn accept(server: &TcpListener, timeout: Duration) -> Option<TcpStream> {
    server.set_nonblocking(true).expect("nonblocking");
    let deadline = Instant::now() + timeout;
    while Instant::now() < deadline {
        match server.accept() {
            Ok((s, _)) => {
                s.set_nonblocking(false).expect("blocking");
                s.set_nodelay(true).expect("nodelay");
                return Some(s);
            }
            Err(_) => std::thread::sleep(Duration::from_millis(20)),
        }
    }
    None
}

/// Writes `lines` (each with CR/LF) as many small TCP segments: every line is
/// cut after its `$`, in its middle, between `*` and the first checksum digit,
/// between the two digits and between CR and LF; the LF and the next line's
/// first bytes travel together.
fn write_split(stream: &mut TcpStream, lines: &[String]) {
    let mut bytes = Vec::new();
    let mut cuts = Vec::new();
    for l in lines {
        let start = bytes.len();
        let star = l.find('*').expect("checksum");
        bytes.extend_from_slice(l.as_bytes());
        bytes.extend_from_slice(b"\r\n");
        let end = bytes.len();
        cuts.extend([start + 1, start + l.len() / 2, start + star + 1, start + star + 2, end - 1]);
    }
    cuts.sort_unstable();
    cuts.dedup();
    let mut from = 0;
    for cut in cuts.into_iter().chain([bytes.len()]) {
        if cut > from {
            stream.write_all(&bytes[from..cut]).expect("tcp write");
            stream.flush().expect("flush");
            std::thread::sleep(Duration::from_millis(4));
            from = cut;
        }
    }
}

#[test]
fn tcp_input_reassembles_split_lines_and_reconnects_after_the_server_goes_away() {
    let dir = test_dir("bridge_tcp");
    let domain = unique_domain();
    let server = TcpListener::bind("127.0.0.1:0").expect("tcp server");
    let port = server.local_addr().unwrap().port();
    let uri = format!("tcp://127.0.0.1:{port}");

    let headings = Listener::start(topics::SENSORS_HEADING, domain, "/usv");
    let fixes = Listener::start(topics::SENSORS_GNSS_FIX, domain, "/usv");
    let raw = Listener::start(topics::SENSORS_NMEA, domain, "/usv");
    let bridge = NodeProcess::start_env("sensor-bridge", &["--input", &uri], domain, &dir, &[]);

    let mut conn = accept(&server, Duration::from_secs(10)).expect("the bridge never connected to the TCP server");
    // Until discovery has matched: whole lines, new epochs each time.
    let mut second = 0;
    let matched = wait_until(Duration::from_secs(15), || {
        second += 1;
        let lines =
            format!("{}\r\n{}\r\n", hdt(10.0), gga(&format!("1000{:02}.00", second % 60), "4807.038", "01131.000"));
        conn.write_all(lines.as_bytes()).expect("tcp write");
        std::thread::sleep(Duration::from_millis(100));
        headings.count() > 0 && fixes.count() > 0 && raw.count() > 0
    });
    assert!(matched, "no heading/fix/nmea arrived over TCP within 15 s");

    // Lines split at odd places.
    let batch = [hdt(274.07), gga("123519.00", "4807.038", "01131.000"), hdt(275.5)];
    write_split(&mut conn, &batch);
    let (lat, lon) = (ddmm("4807.038", 2), ddmm("01131.000", 3));
    let h = headings.wait_for(Duration::from_secs(5), |h| has_heading(h, 274.07) && has_heading(h, 275.5));
    assert!(
        has_heading(&h, 274.07) && has_heading(&h, 275.5),
        "split HDT lines not decoded; got {:?}",
        h.iter().map(|m| m.heading_rad.to_degrees()).collect::<Vec<_>>()
    );
    let f = fixes.wait_for(Duration::from_secs(5), |f| has_fix(f, lat, lon));
    let fix = f.iter().find(|m| (m.latitude - lat).abs() < 1e-9).expect("split GGA not decoded into a fix");
    assert!((fix.longitude - lon).abs() < 1e-9 && (fix.altitude - (545.4 + 46.9)).abs() < 1e-6, "{fix:?}");
    let n = raw.wait_for(Duration::from_secs(5), |n| batch.iter().all(|l| !nmea_of(n, l).is_empty()));
    for line in &batch {
        let got = nmea_of(&n, line);
        assert_eq!(
            got.len(),
            1,
            "{line} framed {} times whole (split lines must be reassembled exactly once)",
            got.len()
        );
        assert_eq!(got[0].disposition, NmeaSentence::DISPOSITION_DECODED, "{line}: {:?}", got[0]);
        assert!(got[0].reason.is_empty() && got[0].source == uri, "{:?}", got[0]);
    }
    let bad: Vec<&NmeaSentence> = n.iter().filter(|m| m.disposition == NmeaSentence::DISPOSITION_REJECTED).collect();
    assert!(bad.is_empty(), "a split produced a bad fragment: {bad:?}");

    // The server goes away in the middle of a line, and comes back later on the same port.
    conn.write_all(b"$HEHDT,99").expect("partial line");
    conn.flush().unwrap();
    std::thread::sleep(Duration::from_millis(100));
    drop(conn);
    drop(server);
    assert!(
        bridge.wait_for_log("TCP peer closed the connection", 1, Duration::from_secs(5)),
        "bridge did not notice the close:\n{}",
        bridge.log_plain()
    );
    std::thread::sleep(Duration::from_millis(1500)); // reconnect attempts are refused meanwhile
    let server = TcpListener::bind(("127.0.0.1", port)).expect("listen again on the same port");
    let t_listen = Instant::now();
    let mut conn = accept(&server, Duration::from_secs(12)).expect("the bridge did not reconnect within 12 s");
    eprintln!("reconnected {:.2} s after the server listened again", t_listen.elapsed().as_secs_f64());
    assert!(bridge.wait_for_log("TCP input connected", 2, Duration::from_secs(2)), "{}", bridge.log_plain());

    let after = [hdt(123.4), gga("123600.00", "5230.500", "01322.250")];
    let (lat2, lon2) = (ddmm("5230.500", 2), ddmm("01322.250", 3));
    let flowing = wait_until(Duration::from_secs(8), || {
        let text: String = after.iter().map(|l| format!("{l}\r\n")).collect();
        conn.write_all(text.as_bytes()).expect("tcp write");
        std::thread::sleep(Duration::from_millis(200));
        has_heading(&headings.snapshot(), 123.4) && has_fix(&fixes.snapshot(), lat2, lon2)
    });
    assert!(flowing, "no data after the reconnect");
    // The line cut off by the close is reported, and does not spoil the first line of the new connection.
    let n = raw.wait_for(Duration::from_secs(3), |n| n.iter().any(|m| m.sentence == "$HEHDT,99"));
    let cut = n
        .iter()
        .find(|m| m.sentence == "$HEHDT,99")
        .expect("the line cut off by the close was not reported on sensors/nmea");
    assert_eq!((cut.disposition, cut.reason.as_str()), (NmeaSentence::DISPOSITION_REJECTED, "truncated"), "{cut:?}");
    let first_after = nmea_of(&n, &after[0]);
    assert!(
        !first_after.is_empty() && first_after[0].disposition == NmeaSentence::DISPOSITION_DECODED,
        "{first_after:?}"
    );
    // seq counts framed lines of the input with no gap, across the reconnect.
    let mut seqs: Vec<u32> = n.iter().map(|m| m.seq).collect();
    seqs.sort_unstable();
    // (Reliable after matching: no line may be missing between the first seen and the last.)
    assert!(seqs.windows(2).all(|w| w[1] == w[0] + 1), "sensors/nmea seq has gaps across the reconnect: {seqs:?}");
    drop(bridge);
}

/// `UdPbC\0` + TAG block `\s:GP0001,n:<n>*hh\` + sentence + CR/LF.
fn udpbc(n: u32, sentence: &str, corrupt_tag_checksum: bool) -> (Vec<u8>, String) {
    let tag = format!("s:GP0001,n:{n}");
    let mut sum = tag.bytes().fold(0u8, |a, b| a ^ b);
    if corrupt_tag_checksum {
        sum ^= 0x5a;
    }
    let line = format!("\\{tag}*{sum:02X}\\{sentence}");
    let mut d = b"UdPbC\0".to_vec();
    d.extend_from_slice(line.as_bytes());
    d.extend_from_slice(b"\r\n");
    (d, line)
}

#[test]
fn iec_61162_450_multicast_datagrams_are_decoded_and_bad_tag_blocks_rejected() {
    let dir = test_dir("bridge_multicast");
    let domain = unique_domain();
    let group = Ipv4Addr::new(239, 192, 0, 1);
    let port = free_udp_port();
    let uri = format!("udp://{group}:{port}?iface=127.0.0.1");

    let headings = Listener::start(topics::SENSORS_HEADING, domain, "/usv");
    let raw = Listener::start(topics::SENSORS_NMEA, domain, "/usv");
    let diagnostics = Listener::start(topics::DIAGNOSTICS, domain, "/usv");
    let mut bridge = NodeProcess::start_env("sensor-bridge", &["--input", &uri], domain, &dir, &[]);
    assert!(bridge.wait_for_log("listening for UDP sentences", 1, Duration::from_secs(10)), "{}", bridge.log_plain());
    // A second listener on the same group and port (a recorder, say) must
    // coexist: another bridge, on a domain of its own.
    let domain2 = unique_domain();
    let headings2 = Listener::start(topics::SENSORS_HEADING, domain2, "/usv");
    let mut bridge2 =
        NodeProcess::start_env("sensor-bridge", &["--input", &uri], domain2, &dir, &[("USV_TEST_TAG", "second")]);

    // Bound to loopback, the sender's multicast leaves by lo (Linux routes a
    // multicast from a local source address by that address's interface);
    // TTL 1 and a loopback-only namespace keep it on this machine.
    let tx = UdpSocket::bind("127.0.0.1:0").expect("udp");
    tx.set_multicast_ttl_v4(1).expect("ttl");
    tx.set_multicast_loop_v4(true).expect("loop");
    let mut n = 0;
    let matched = wait_until(Duration::from_secs(15), || {
        n += 1;
        let (d, _) = udpbc(n, &hdt(10.0), false);
        tx.send_to(&d, (group, port)).expect("multicast send (no route to the group on lo?)");
        std::thread::sleep(Duration::from_millis(100));
        headings.count() > 0 && raw.count() > 0 && headings2.count() > 0
    });
    assert!(
        headings.count() > 0 && raw.count() > 0,
        "nothing arrived from the multicast group within 15 s:\n{}",
        bridge.log_plain()
    );
    assert!(matched, "the second bridge on the same group received nothing:\n{}", bridge2.log_plain());

    let (good, good_line) = udpbc(1000, &hdt(201.5), false);
    let (bad, bad_line) = udpbc(1001, &hdt(99.9), true);
    let mut unsupported = b"RaUdP\0".to_vec();
    unsupported.extend_from_slice(&[1, 2, 3, 4]);
    for d in [&good, &bad, &unsupported] {
        tx.send_to(d, (group, port)).expect("send");
    }
    let h = headings.wait_for(Duration::from_secs(5), |h| has_heading(h, 201.5));
    assert!(has_heading(&h, 201.5), "the TAG-blocked HDT was not decoded");
    assert!(
        has_heading(&headings2.wait_for(Duration::from_secs(5), |h| has_heading(h, 201.5)), 201.5),
        "the second bridge missed the datagram"
    );
    let all = raw.wait_for(Duration::from_secs(5), |n| {
        n.iter().any(|m| m.sentence == bad_line) && n.iter().any(|m| m.reason == "unsupported_datagram")
    });
    let g = nmea_of(&all, &good_line);
    assert!(
        g.len() == 1 && g[0].disposition == NmeaSentence::DISPOSITION_DECODED && g[0].source == uri,
        "good datagram: {g:?}"
    );
    let b = nmea_of(&all, &bad_line);
    assert_eq!(b.len(), 1, "bad TAG block not reported: {bad_line}");
    assert_eq!(
        (b[0].disposition, b[0].reason.as_str()),
        (NmeaSentence::DISPOSITION_REJECTED, "bad_tag_block"),
        "{:?}",
        b[0]
    );
    assert!(
        all.iter().any(|m| m.reason == "unsupported_datagram" && m.disposition == NmeaSentence::DISPOSITION_REJECTED),
        "RaUdP datagram not reported"
    );
    // Nothing from the rejected line reached sensors/heading.
    std::thread::sleep(Duration::from_millis(300));
    assert!(!has_heading(&headings.snapshot(), 99.9), "a sentence behind a bad TAG block was published");

    // The counters on /diagnostics.
    let name = format!("sensor_bridge: input {uri}");
    let diag = diagnostics.wait_for(Duration::from_secs(5), |d| {
        diag_statuses(d, &name).last().is_some_and(|s| {
            diag_value(s, "rejected.bad_tag_block") == Some("1")
                && diag_value(s, "rejected.unsupported_datagram") == Some("1")
        })
    });
    let last = diag_statuses(&diag, &name).last().cloned().unwrap_or_else(|| panic!("no diagnostics named {name:?}"));
    assert_eq!(diag_value(&last, "rejected.bad_tag_block"), Some("1"), "{last:?}");
    assert_eq!(diag_value(&last, "rejected.unsupported_datagram"), Some("1"), "{last:?}");
    assert_eq!(diag_value(&last, "rejected"), Some("2"), "{last:?}");
    assert!(bridge.alive() && bridge2.alive());
}

/// The lines the bridge frames from a log: its non-empty lines, when no line
/// holds a second sentence start (`$`, `!`, `\`) after its first character.
fn framed_lines(text: &str) -> Vec<String> {
    let lines: Vec<String> = text
        .split('\n')
        .map(|l| l.trim_end_matches('\r'))
        .filter(|l| !l.trim().is_empty())
        .map(str::to_owned)
        .collect();
    for l in &lines {
        assert!(!l[1..].contains(['$', '!', '\\']), "this log cannot be counted by lines: {l}");
    }
    lines
}

fn mkfifo(path: &std::path::Path) {
    let ok = Command::new("mkfifo").arg(path).status().map(|s| s.success()).unwrap_or(false);
    assert!(ok, "mkfifo {} failed", path.display());
}

/// Waits until a probe over UDP shows on sensors/nmea (the Listener is then
/// matched with the bridge's writer, which is reliable: nothing later is lost).
fn probe_until_matched(raw: &Listener<NmeaSentence>, probe_port: u16, bridge: &NodeProcess) {
    let tx = UdpSocket::bind("127.0.0.1:0").expect("udp");
    let matched = wait_until(Duration::from_secs(15), || {
        let _ = tx.send_to(format!("{}\r\n", hdt(1.0)).as_bytes(), ("127.0.0.1", probe_port));
        std::thread::sleep(Duration::from_millis(100));
        raw.count() > 0
    });
    assert!(matched, "sensors/nmea never matched:\n{}", bridge.log_plain());
}

#[test]
fn recorded_log_replayed_fast_publishes_every_framed_line_and_finishes() {
    let dir = test_dir("bridge_file_fast");
    let domain = unique_domain();
    let recording = test_data("gpsd/daemon/skytraq-PX1172RH_DS.log");
    let text = std::fs::read_to_string(&recording).expect("recording");
    let expected = framed_lines(&text);
    // The bridge cannot be told to wait for a subscriber, and sensors/nmea is
    // volatile: the same recording is also replayed through a named pipe the
    // test writes only once sensors/nmea is matched, so every line can be counted.
    let fifo = dir.join("replay.fifo");
    mkfifo(&fifo);
    let file_uri = format!("file:{}?pace=fast", recording.display());
    let fifo_uri = format!("file:{}?pace=fast", fifo.display());
    let probe_port = free_udp_port();
    let probe_uri = format!("udp://127.0.0.1:{probe_port}");

    let raw = Listener::start(topics::SENSORS_NMEA, domain, "/usv");
    let diagnostics = Listener::start(topics::DIAGNOSTICS, domain, "/usv");
    let mut bridge = NodeProcess::start_env(
        "sensor-bridge",
        &["--input", &file_uri, "--input", &fifo_uri, "--input", &probe_uri],
        domain,
        &dir,
        &[],
    );
    probe_until_matched(&raw, probe_port, &bridge);

    let t0 = Instant::now();
    {
        let mut w = std::fs::OpenOptions::new().write(true).open(&fifo).expect("open fifo for writing");
        w.write_all(text.as_bytes()).expect("write fifo");
    }
    let from_fifo = |n: &[NmeaSentence]| n.iter().filter(|m| m.source == fifo_uri).count();
    raw.wait_for(Duration::from_secs(15), |n| from_fifo(n) >= expected.len());
    assert!(
        bridge.wait_for_log(&format!("input finished input={fifo_uri}"), 1, Duration::from_secs(5)),
        "no `input finished` for the pipe:\n{}",
        bridge.log_plain()
    );
    std::thread::sleep(Duration::from_millis(500)); // anything extra would show now
    let got: Vec<NmeaSentence> = raw.snapshot().into_iter().filter(|m| m.source == fifo_uri).collect();
    eprintln!("{} lines replayed fast in {:.2} s", got.len(), t0.elapsed().as_secs_f64());
    assert_eq!(got.len(), expected.len(), "sensors/nmea samples vs non-empty lines of {}", recording.display());
    let max_line = 256; // framing.max_line_length default: longer lines are cut there (and rejected too_long)
    for (i, (m, line)) in got.iter().zip(&expected).enumerate() {
        assert_eq!(m.seq as usize, i, "seq of line {i}");
        let want: String = line.chars().take(max_line).collect();
        assert_eq!(m.sentence, want, "line {i}");
        if line.len() > max_line {
            assert_eq!(m.reason, "too_long", "line {i}");
        }
    }
    // Position and heading sentences of this receiver are all decoded (ZDA,
    // GSA, PSTI, ... are ignored; the JSON lines gpsd logged are rejected).
    for m in &got {
        if ["GGA", "HDT", "THS"].iter().any(|t| m.sentence.get(3..6) == Some(t)) {
            assert_eq!(m.disposition, NmeaSentence::DISPOSITION_DECODED, "{m:?}");
        }
    }
    let count = |d: u8| got.iter().filter(|m| m.disposition == d).count().to_string();
    let by_disposition = [
        ("decoded", count(NmeaSentence::DISPOSITION_DECODED)),
        ("ignored", count(NmeaSentence::DISPOSITION_IGNORED)),
        ("rejected", count(NmeaSentence::DISPOSITION_REJECTED)),
        ("pending", count(NmeaSentence::DISPOSITION_PENDING)),
    ];
    eprintln!("dispositions: {by_disposition:?}");

    // The regular file, read at start-up before anyone listened: its counters and its end.
    assert!(
        bridge.wait_for_log(&format!("input finished input={file_uri}"), 1, Duration::from_secs(5)),
        "no `input finished` for the file:\n{}",
        bridge.log_plain()
    );
    let name = format!("sensor_bridge: input {file_uri}");
    let want = expected.len().to_string();
    let diag = diagnostics.wait_for(Duration::from_secs(5), |d| {
        diag_statuses(d, &name).last().is_some_and(|s| diag_value(s, "lines") == Some(want.as_str()))
    });
    let last = diag_statuses(&diag, &name).last().cloned().unwrap_or_else(|| panic!("no diagnostics named {name:?}"));
    assert_eq!(diag_value(&last, "lines"), Some(want.as_str()), "{last:?}");
    let sum: u64 = ["decoded", "ignored", "rejected", "pending"]
        .iter()
        .map(|k| diag_value(&last, k).and_then(|v| v.parse::<u64>().ok()).unwrap_or(0))
        .sum();
    assert_eq!(sum, expected.len() as u64, "decoded + ignored + rejected + pending: {last:?}");
    // The pipe's counters agree with what was seen on sensors/nmea.
    let pipe = diag_statuses(&diagnostics.snapshot(), &format!("sensor_bridge: input {fifo_uri}"))
        .last()
        .cloned()
        .expect("pipe diagnostics");
    assert_eq!(diag_value(&pipe, "lines"), Some(want.as_str()), "{pipe:?}");
    for (key, n) in &by_disposition {
        assert_eq!(diag_value(&pipe, key), Some(n.as_str()), "{key}: {pipe:?}");
    }
    drop(raw);
    assert!(bridge.alive(), "the bridge must keep running after its file inputs finished");
    let status = bridge.stop(Duration::from_secs(5));
    assert!(matches!(status, Some(s) if s.success()), "{status:?}");
}

#[test]
fn recorded_log_replayed_at_its_own_pace_takes_its_logged_time() {
    let dir = test_dir("bridge_file_pace");
    let domain = unique_domain();
    // GGA times 1 s apart, each followed by an untimed HDT that goes with it.
    let gga_log: Vec<String> =
        (0..4).flat_map(|k| [gga(&format!("1200{k:02}.00"), "4807.038", "01131.000"), hdt(10.0 + k as f64)]).collect();
    // TAG block `c:` UNIX times 1 s apart.
    let tag_log: Vec<String> = (0..4)
        .map(|k| {
            let tag = format!("c:{}", 1_765_000_000 + k);
            let sum = tag.bytes().fold(0u8, |a, b| a ^ b);
            format!("\\{tag}*{sum:02X}\\{}", hdt(200.0 + k as f64))
        })
        .collect();
    let (fifo_a, fifo_b) = (dir.join("gga.fifo"), dir.join("tag.fifo"));
    mkfifo(&fifo_a);
    mkfifo(&fifo_b);
    let uri_a = format!("file:{}?pace=log", fifo_a.display());
    let uri_b = format!("file:{}?pace=log", fifo_b.display());
    let probe_port = free_udp_port();
    let probe_uri = format!("udp://127.0.0.1:{probe_port}");

    let raw = Listener::start(topics::SENSORS_NMEA, domain, "/usv");
    let bridge = NodeProcess::start_env(
        "sensor-bridge",
        &["--input", &uri_a, "--input", &uri_b, "--input", &probe_uri],
        domain,
        &dir,
        &[],
    );
    probe_until_matched(&raw, probe_port, &bridge);

    let t0 = Instant::now();
    let stamp0 = usv_node::clock::now();
    for (fifo, lines) in [(&fifo_a, &gga_log), (&fifo_b, &tag_log)] {
        let mut w = std::fs::OpenOptions::new().write(true).open(fifo).expect("open fifo");
        let text: String = lines.iter().map(|l| format!("{l}\r\n")).collect();
        w.write_all(text.as_bytes()).expect("write fifo");
    }
    let done = |n: &[NmeaSentence]| {
        n.iter().filter(|m| m.source == uri_a).count() >= gga_log.len()
            && n.iter().filter(|m| m.source == uri_b).count() >= tag_log.len()
    };
    let all = raw.wait_for(Duration::from_secs(12), done);
    assert!(done(&all), "not every paced line arrived within 12 s");
    let arrivals = raw.snapshot_timed();

    for (uri, lines, step) in [(&uri_a, &gga_log, 2usize), (&uri_b, &tag_log, 1usize)] {
        let got: Vec<(Instant, NmeaSentence)> = arrivals.iter().filter(|(_, m)| &m.source == uri).cloned().collect();
        assert_eq!(got.len(), lines.len(), "{uri}");
        for ((_, m), l) in got.iter().zip(lines.iter()) {
            assert_eq!(&m.sentence, l);
            assert_eq!(m.disposition, NmeaSentence::DISPOSITION_DECODED, "{m:?}");
        }
        let first: Time = got[0].1.header.stamp;
        // Timed line k is due k seconds after the first (tolerance for clock granularity only).
        for (i, (_, m)) in got.iter().enumerate() {
            let k = (i / step) as f64;
            let since = m.header.stamp.seconds_since(first);
            assert!(since >= k - 0.02, "{uri}: line {i} received {since:.3} s after the first, due after {k} s");
        }
        let n_timed = lines.len() / step;
        let span = got.last().unwrap().1.header.stamp.seconds_since(first);
        let last_arrival = got.last().unwrap().0.duration_since(t0).as_secs_f64();
        let last_stamp = got.last().unwrap().1.header.stamp.seconds_since(stamp0);
        eprintln!(
            "{uri}: first to last line {span:.3} s (bridge stamps); last line here {last_arrival:.3} s after writing"
        );
        let want = (n_timed - 1) as f64;
        assert!(span >= want - 0.02, "{uri}: replay took {span:.3} s, its log spans {want} s");
        assert!(last_arrival >= want - 0.1 && last_stamp >= want - 0.1, "{uri}: last line after {last_arrival:.3} s");
    }
    assert!(bridge.wait_for_log("input finished", 2, Duration::from_secs(3)), "{}", bridge.log_plain());
}

/// A pseudo-terminal pair made by the venv's Python: the slave's name comes
/// back on stdout (and as a symlink at `link`); bytes written to the child's
/// stdin come out of the slave.
struct Pty {
    child: std::process::Child,
    stdin: std::process::ChildStdin,
}

const PTY_SCRIPT: &str = r#"
import os, sys, tty
m, s = os.openpty()
tty.setraw(s)
name = os.ttyname(s)
link = sys.argv[1]
if os.path.lexists(link):
    os.unlink(link)
os.symlink(name, link)
print(name, flush=True)
while True:
    data = os.read(0, 4096)
    if not data:
        break
    os.write(m, data)
"#;

impl Pty {
    fn open(link: &std::path::Path) -> Result<(Pty, String), String> {
        let py = std::env::var_os("USV_PYTHON").map(std::path::PathBuf::from).unwrap_or_else(|| "python3".into());
        let mut child = Command::new(&py)
            .args(["-c", PTY_SCRIPT])
            .arg(link)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot run {}: {e}", py.display()))?;
        let stdin = child.stdin.take().ok_or("no stdin")?;
        let mut out = std::io::BufReader::new(child.stdout.take().ok_or("no stdout")?);
        let mut name = String::new();
        if out.read_line(&mut name).unwrap_or(0) == 0 {
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                let _ = e.read_to_string(&mut err);
            }
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("no pseudo-terminal: {err}"));
        }
        Ok((Pty { child, stdin }, name.trim().to_owned()))
    }

    fn write(&mut self, bytes: &[u8]) {
        self.stdin.write_all(bytes).expect("pty write");
        self.stdin.flush().expect("pty flush");
    }
}

impl Drop for Pty {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn serial_input_reads_a_pseudo_terminal() {
    let dir = test_dir("bridge_serial");
    let domain = unique_domain();
    let link = dir.join("ttyGNSS");
    let (mut pty, slave) = match Pty::open(&link) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("SKIPPED serial_input_reads_a_pseudo_terminal: cannot make a pseudo-terminal pair here ({e})");
            return;
        }
    };
    eprintln!("pseudo-terminal {slave} linked at {}", link.display());
    let uri = format!("serial:{}?baud=4800", link.display());

    let headings = Listener::start(topics::SENSORS_HEADING, domain, "/usv");
    let fixes = Listener::start(topics::SENSORS_GNSS_FIX, domain, "/usv");
    let raw = Listener::start(topics::SENSORS_NMEA, domain, "/usv");
    let mut bridge = NodeProcess::start_env("sensor-bridge", &["--input", &uri], domain, &dir, &[]);
    assert!(
        bridge.wait_for_log("serial input open", 1, Duration::from_secs(10)),
        "the bridge did not open {}:\n{}",
        link.display(),
        bridge.log_plain()
    );

    let mut second = 0;
    let matched = wait_until(Duration::from_secs(15), || {
        second += 1;
        pty.write(
            format!("{}\r\n{}\r\n", hdt(10.0), gga(&format!("0800{:02}.00", second % 60), "4807.038", "01131.000"))
                .as_bytes(),
        );
        std::thread::sleep(Duration::from_millis(100));
        headings.count() > 0 && fixes.count() > 0 && raw.count() > 0
    });
    assert!(matched, "nothing arrived from the serial input within 15 s:\n{}", bridge.log_plain());

    let lines = [hdt(301.25), gga("090000.00", "6012.345", "02456.789")];
    let text: String = lines.iter().map(|l| format!("{l}\r\n")).collect();
    pty.write(text.as_bytes());
    let (lat, lon) = (ddmm("6012.345", 2), ddmm("02456.789", 3));
    let h = headings.wait_for(Duration::from_secs(5), |h| has_heading(h, 301.25));
    assert!(has_heading(&h, 301.25), "HDT over the serial port not decoded");
    let f = fixes.wait_for(Duration::from_secs(5), |f| has_fix(f, lat, lon));
    assert!(has_fix(&f, lat, lon), "GGA over the serial port not decoded");
    let n = raw.wait_for(Duration::from_secs(5), |n| lines.iter().all(|l| !nmea_of(n, l).is_empty()));
    for l in &lines {
        let m = nmea_of(&n, l);
        assert!(
            m.len() == 1 && m[0].source == uri && m[0].disposition == NmeaSentence::DISPOSITION_DECODED,
            "{l}: {m:?}"
        );
    }
    assert!(bridge.alive());
}
