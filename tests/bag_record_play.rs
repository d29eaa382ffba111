//! vessel-bag on real DDS: the recorder (a process) records what test
//! publishers send on nav/cg, alarms/state (latched) and /diagnostics, is
//! stopped with SIGTERM, and leaves a bag that
//!   (a) the independent Python readers (rosbags Reader and AnyReader, mcap +
//!       mcap-ros2-support; tests/py/bag_check.py) decode to the values sent,
//!   (b) `vessel-bag info` counts right,
//!   (c) `vessel-bag play` puts back on DDS, where a listener receives the
//!       same messages.
//! And a bag written by the rosbags writer plays too.

use serde_json::Value;
use std::path::Path;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use usv_msgs::std_msgs::Header;
use usv_msgs::topics;
use usv_msgs::usv::{Alert, AlertList, CgState};
use usv_nav_tests::*;

fn header(sec: i32, nanosec: u32, frame: &str) -> Header {
    Header { stamp: Time { sec, nanosec }, frame_id: frame.into() }
}

fn cg(i: u32) -> CgState {
    CgState {
        header: header(1_767_225_600 + i as i32, 125_000_000, "cg"),
        seq: i,
        latitude_rad: 0.808_123_456_789 + f64::from(i) * 1e-7,
        longitude_rad: 0.539_876_543_21,
        altitude_m: 12.25,
        position_covariance: [0.5, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 2.0],
        position_covariance_type: 2,
        heading_rad: 1.0 + f64::from(i) * 0.01,
        rate_of_turn_valid: true,
        speed_over_ground_mps: 7.5,
        velocity_valid: true,
        ..CgState::default()
    }
}

fn alert_list() -> AlertList {
    AlertList {
        header: header(1_767_225_601, 0, ""),
        plan_id: "north-then-60".into(),
        plan_revision: 4,
        alerts: vec![Alert {
            id: "xte".into(),
            kind: Alert::KIND_CROSS_TRACK,
            priority: Alert::PRIORITY_ALARM,
            text: "XTE 41 m to starboard".into(),
            value: 41.25,
            limit: 30.0,
            ..Alert::default()
        }],
    }
}

fn diagnostics(i: u32) -> DiagnosticArray {
    DiagnosticArray {
        header: header(1_767_225_602, i, ""),
        status: vec![DiagnosticStatus {
            level: 0,
            name: "bag_test: publisher".into(),
            message: format!("round {i}"),
            hardware_id: String::new(),
            values: vec![KeyValue::new("round", i)],
        }],
    }
}

fn now_ns() -> u64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map(|d| d.as_nanos() as u64).unwrap_or(0)
}

/// Runs tests/py/bag_check.py and returns its report.
fn bag_check(mode: &str, bag: &Path, report: &Path) -> Value {
    let out = std::process::Command::new(python())
        .arg(repo_root().join("tests/py/bag_check.py"))
        .arg(mode)
        .arg("--bag")
        .arg(bag)
        .arg("--msg-dir")
        .arg(repo_root().join("msgs/msg"))
        .arg("--report")
        .arg(report)
        .output()
        .expect("python");
    let text = std::fs::read_to_string(report).unwrap_or_default();
    let v: Value = serde_json::from_str(&text).unwrap_or(Value::Null);
    assert!(
        out.status.success() && v["fatal"].is_null(),
        "bag_check.py {mode} failed ({:?}):\n{}\n{}\nreport: {text}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    v
}

fn wait_matched(what: &str, count: impl Fn() -> usize) {
    assert!(wait_until(Duration::from_secs(30), || count() > 0), "{what}: the recorder's reader never matched");
}

#[test]
fn records_what_is_published_and_plays_it_back() {
    let dir = test_dir("bag_record_play");
    let domain = unique_domain();
    let bag = dir.join("voyage");
    let bag_s = bag.to_str().expect("utf-8 path").to_owned();

    let cg_pub = TestPublisher::start(topics::NAV_CG, domain, "/usv");
    let alarm_pub = TestPublisher::start(topics::ALARMS_STATE, domain, "/usv");
    let diag_pub = TestPublisher::start(topics::DIAGNOSTICS, domain, "/usv");
    // Every topic of the table (the default), as on a ship.
    let mut recorder = NodeProcess::start_env("vessel-bag", &["record", "--output", &bag_s], domain, &dir, &[]);
    wait_matched("nav/cg", || cg_pub.subscription_count());
    wait_matched("alarms/state", || alarm_pub.subscription_count());
    wait_matched("/diagnostics", || diag_pub.subscription_count());
    // Both ends must have matched: a best-effort writer that knows the
    // recorder's reader sends before that reader knows the writer, and the
    // reader drops samples of a writer it has not matched yet.
    for topic in ["/usv/nav/cg", "/usv/alarms/state", "/diagnostics"] {
        assert!(
            recorder.wait_for_log(&format!("publisher matched topic={topic} "), 1, Duration::from_secs(30)),
            "the recorder never matched the publisher of {topic}:\n{}",
            recorder.log_plain()
        );
    }

    let t_start = now_ns();
    alarm_pub.publish(alert_list());
    for i in 0..10 {
        cg_pub.publish(cg(i));
        if i % 4 == 0 {
            diag_pub.publish(diagnostics(i / 4));
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    // Reliable samples in flight, and the recorder's flush.
    std::thread::sleep(Duration::from_millis(1500));
    let t_end = now_ns();
    let status = recorder.stop(Duration::from_secs(15));
    let log = recorder.log_text();
    assert!(status.is_some_and(|s| s.success()), "recorder did not stop cleanly on SIGTERM: {status:?}\n{log}");
    assert!(log.contains("recorded 14 messages"), "{log}");
    assert!(bag.join("metadata.yaml").is_file() && bag.join("voyage_0.mcap").is_file());

    // (a) Independent readers.
    let report = bag_check("read", &bag, &dir.join("read.json"));
    assert_eq!(report["errors"], serde_json::json!([]), "{report}");
    assert_eq!(report["metadata_count"], 14, "metadata.yaml");
    assert_eq!(report["reader_count"], 14, "rosbags Reader read fewer messages than metadata.yaml lists");
    assert_eq!(report["raw_equal"], true, "rosbags and mcap read different bytes");
    let headers = report["headers"].as_array().expect("headers");
    assert!(headers.iter().all(|h| h == "00010000"), "encapsulation headers: {headers:?}");
    for reader in ["rosbags_msgfiles", "anyreader", "mcap_ros2"] {
        let r = &report["readers"][reader];
        let cgs = r["/usv/nav/cg"].as_array().unwrap_or_else(|| panic!("{reader}: no /usv/nav/cg: {r}"));
        assert_eq!(cgs.len(), 10, "{reader}");
        for (i, m) in cgs.iter().enumerate() {
            let want = cg(i as u32);
            assert_eq!(m["seq"], want.seq, "{reader}");
            assert_eq!(m["latitude_rad"].as_f64(), Some(want.latitude_rad), "{reader} #{i}");
            assert_eq!(m["heading_rad"].as_f64(), Some(want.heading_rad), "{reader} #{i}");
            assert_eq!(m["position_covariance"][8].as_f64(), Some(2.0), "{reader} #{i}");
            assert_eq!(m["header"]["stamp"]["sec"], want.header.stamp.sec, "{reader} #{i}");
            assert_eq!(m["header"]["frame_id"], "cg", "{reader} #{i}");
            assert_eq!(m["velocity_valid"], true, "{reader} #{i}");
        }
        let alerts = r["/usv/alarms/state"].as_array().unwrap_or_else(|| panic!("{reader}: no alarms: {r}"));
        assert_eq!(alerts.len(), 1, "{reader}");
        assert_eq!(alerts[0]["plan_id"], "north-then-60", "{reader}");
        assert_eq!(alerts[0]["plan_revision"], 4, "{reader}");
        assert_eq!(alerts[0]["alerts"][0]["id"], "xte", "{reader}");
        assert_eq!(alerts[0]["alerts"][0]["value"].as_f64(), Some(41.25), "{reader}");
        let diags = r["/diagnostics"].as_array().unwrap_or_else(|| panic!("{reader}: no diagnostics: {r}"));
        assert_eq!(diags.len(), 3, "{reader}");
        for (i, d) in diags.iter().enumerate() {
            assert_eq!(d["status"][0]["message"], format!("round {i}"), "{reader}");
            assert_eq!(d["status"][0]["values"][0]["key"], "round", "{reader}");
        }
    }
    // Log time = receive time, publish time = the publisher's source time: both
    // within the test, the publish time first.
    for (topic, times) in report["times"].as_object().expect("times") {
        for t in times.as_array().expect("times") {
            let (log_t, pub_t) = (t[0].as_u64().unwrap_or(0), t[1].as_u64().unwrap_or(0));
            assert!(t_start <= pub_t && pub_t <= log_t && log_t <= t_end, "{topic}: publish {pub_t}, log {log_t}");
        }
    }

    // (b) info.
    let (status, out, err) = run_to_exit("vessel-bag", &["info", &bag_s], &[], Duration::from_secs(20));
    assert!(status.is_some_and(|s| s.success()), "info: {err}");
    assert!(out.contains("Messages:          14"), "{out}");
    for line in [
        "Topic: /usv/nav/cg | Type: usv_msgs/msg/CgState | Count: 10 | Serialization Format: cdr | QoS: best_effort, volatile, keep_last 10",
        "Topic: /usv/alarms/state | Type: usv_msgs/msg/AlertList | Count: 1 | Serialization Format: cdr | QoS: reliable, transient_local, keep_last 1",
        "Topic: /diagnostics | Type: diagnostic_msgs/msg/DiagnosticArray | Count: 3 | Serialization Format: cdr | QoS: reliable, volatile, keep_last 10",
        "Topic: /usv/plan/trajectory | Type: usv_msgs/msg/Trajectory | Count: 0 |",
    ] {
        assert!(out.contains(line), "info lacks {line:?}:\n{out}");
    }

    // (c) play, with the test publishers gone (the latched alert list would
    // otherwise come from them too).
    drop((cg_pub, alarm_pub, diag_pub));
    let cgs = Listener::start(topics::NAV_CG, domain, "/usv");
    let alerts = Listener::start(topics::ALARMS_STATE, domain, "/usv");
    let diags = Listener::start(topics::DIAGNOSTICS, domain, "/usv");
    let started = Instant::now();
    let domain_s = domain.to_string();
    let (status, out, err) = run_to_exit(
        "vessel-bag",
        &["play", &bag_s, "--rate", "2", "--wait-for-subscribers", "20", "--delay", "0.5"],
        &[("ROS_DOMAIN_ID", &domain_s)],
        Duration::from_secs(60),
    );
    assert!(status.is_some_and(|s| s.success()), "play: {out}\n{err}");
    assert!(out.contains("played 14 messages"), "{out}\n{err}");
    let got = cgs.wait_for(Duration::from_secs(10), |m| m.len() >= 10);
    assert_eq!(got, (0..10).map(cg).collect::<Vec<_>>(), "nav/cg played back");
    assert_eq!(alerts.wait_for(Duration::from_secs(10), |m| !m.is_empty()), vec![alert_list()]);
    assert_eq!(diags.wait_for(Duration::from_secs(10), |m| m.len() >= 3), (0..3).map(diagnostics).collect::<Vec<_>>());
    // The recorded timing, halved: the messages span ~0.45 s in the bag
    // (--wait-for-subscribers: the writer has matched the listener; --delay:
    // the listener's reader has had time to match the writer too, as a best
    // effort reader drops samples of a writer it does not know yet).
    assert!(started.elapsed() >= Duration::from_millis(200), "played faster than the recorded timing");
}

/// Runs bag_check.py write (with --compress when asked) and returns the bag directory.
fn rosbags_bag(dir: &Path, name: &str, compress: bool) -> String {
    let bag = dir.join(name);
    let report = dir.join(format!("{name}.json"));
    let mut cmd = std::process::Command::new(python());
    cmd.arg(repo_root().join("tests/py/bag_check.py")).arg("write").arg("--bag").arg(&bag);
    cmd.arg("--msg-dir").arg(repo_root().join("msgs/msg")).arg("--report").arg(&report);
    if compress {
        cmd.arg("--compress");
    }
    let out = cmd.output().expect("python");
    assert!(out.status.success(), "bag_check.py write: {}", String::from_utf8_lossy(&out.stderr));
    bag.to_str().expect("utf-8 path").to_owned()
}

#[test]
fn plays_a_bag_written_by_rosbags() {
    let dir = test_dir("bag_play_rosbags");
    let domain = unique_domain();
    // Uncompressed, and with zstd-compressed chunks (the default of rosbag2's
    // MCAP plugin): both must read the same.
    for compress in [false, true] {
        let bag_s = rosbags_bag(&dir, if compress { "zstd" } else { "plain" }, compress);
        let (status, out, err) = run_to_exit("vessel-bag", &["info", &bag_s], &[], Duration::from_secs(20));
        assert!(status.is_some_and(|s| s.success()), "info: {err}");
        assert!(out.contains("Messages:          7"), "{out}");
        assert!(out.contains("Topic: /usv/nav/cg | Type: usv_msgs/msg/CgState | Count: 5 |"), "{out}");
        assert!(out.contains("Topic: /usv/alarms/state | Type: usv_msgs/msg/AlertList | Count: 1 |"), "{out}");
        assert!(out.contains("QoS: not recorded"), "{out}");
    }
    let bag_s = dir.join("zstd").to_str().expect("utf-8 path").to_owned();

    let cgs = Listener::start(topics::NAV_CG, domain, "/usv");
    let alerts = Listener::start(topics::ALARMS_STATE, domain, "/usv");
    let diags = Listener::start(topics::DIAGNOSTICS, domain, "/usv");
    let domain_s = domain.to_string();
    let (status, out, err) = run_to_exit(
        "vessel-bag",
        &["play", &bag_s, "--wait-for-subscribers", "20", "--delay", "0.5"],
        &[("ROS_DOMAIN_ID", &domain_s)],
        Duration::from_secs(60),
    );
    assert!(status.is_some_and(|s| s.success()), "play: {out}\n{err}");
    // No QoS in a rosbags bag: the topic table's.
    assert!(out.contains("QoS from topic table"), "{out}");
    let got = cgs.wait_for(Duration::from_secs(10), |m| m.len() >= 5);
    assert_eq!(got.iter().map(|m| m.seq).collect::<Vec<_>>(), vec![0, 1, 2, 3, 4], "{got:?}");
    for (i, m) in got.iter().enumerate() {
        assert_eq!(m.heading_rad, 1.5 + i as f64 * 0.01);
        assert_eq!(m.latitude_rad, 0.81 + i as f64 * 1e-6);
        assert_eq!(m.position_covariance[8], 8.0);
        assert_eq!(m.header.frame_id, "cg");
        assert!(m.rate_of_turn_valid);
    }
    let a = alerts.wait_for(Duration::from_secs(10), |m| !m.is_empty());
    assert_eq!(a.len(), 1, "{a:?}");
    assert_eq!((a[0].plan_id.as_str(), a[0].plan_revision), ("from-rosbags", 7));
    assert_eq!((a[0].alerts[0].id.as_str(), a[0].alerts[0].value, a[0].alerts[0].escalated), ("xte", 41.5, true));
    let d = diags.wait_for(Duration::from_secs(10), |m| !m.is_empty());
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0].status[0].name, "rosbags_writer");
    assert_eq!(d[0].status[0].values[0].value, "v");
}
