//! Freshness end to end: a heading sensor that goes silent is marked stale on
//! `sensors/health` (reliable, transient local) once `health.stale_time_s`
//! has passed, the input shows at level ERROR on /diagnostics, and both are
//! fresh again when data resumes. A subscriber that joins late still gets
//! the latest health report at once (transient local): that test slows the
//! reports down to one per 3 s, so that "at once" cannot be the next report.

use std::net::UdpSocket;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::diagnostic_msgs::DiagnosticStatus;
use usv_msgs::topics;
use usv_msgs::usv::{SensorHealth, SensorStream};
use usv_nav_tests::*;

const STALE_S: f64 = 1.0;

fn entry<'a>(list: &'a [SensorStream], name: &str) -> &'a SensorStream {
    list.iter().find(|s| s.name == name).unwrap_or_else(|| panic!("no health entry {name} in {list:?}"))
}

/// Sends HDT at 10 Hz from a thread while `on` is set.
struct Feeder {
    on: Arc<AtomicBool>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Feeder {
    fn start(port: u16) -> Feeder {
        let on = Arc::new(AtomicBool::new(true));
        let stop = Arc::new(AtomicBool::new(false));
        let (o, s) = (on.clone(), stop.clone());
        let thread = std::thread::spawn(move || {
            let tx = UdpSocket::bind("127.0.0.1:0").expect("udp");
            let line = format!("{}\r\n", nmea("HEHDT,90.00,T"));
            while !s.load(Ordering::Relaxed) {
                if o.load(Ordering::Relaxed) {
                    let _ = tx.send_to(line.as_bytes(), ("127.0.0.1", port));
                }
                std::thread::sleep(Duration::from_millis(100));
            }
        });
        Feeder { on, stop, thread: Some(thread) }
    }

    fn set(&self, on: bool) {
        self.on.store(on, Ordering::SeqCst);
    }
}

impl Drop for Feeder {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn after(h: &SensorHealth, t: Time) -> bool {
    h.header.stamp.seconds_since(t) > 0.0
}

#[test]
fn a_silent_input_goes_stale_after_the_stale_time_and_recovers() {
    let dir = test_dir("stale_input");
    let domain = unique_domain();
    let port = free_udp_port();
    let uri = format!("udp://127.0.0.1:{port}");
    let params = dir.join("sensor_bridge.yaml");
    std::fs::write(
        &params,
        format!("sensor_bridge:\n  ros__parameters:\n    health:\n      stale_time_s: {STALE_S}\n"),
    )
    .expect("params");

    let health = Listener::start(topics::SENSORS_HEALTH, domain, "/usv");
    let headings = Listener::start(topics::SENSORS_HEADING, domain, "/usv");
    let diagnostics = Listener::start(topics::DIAGNOSTICS, domain, "/usv");
    let mut bridge = NodeProcess::start_env(
        "sensor-bridge",
        &["--params-file", params.to_str().unwrap(), "--input", &uri],
        domain,
        &dir,
        &[],
    );
    let input_status = format!("sensor_bridge: input {uri}");
    let heading = topics::SENSORS_HEADING.name;

    // Feeding: input and heading fresh.
    let feeder = Feeder::start(port);
    let fresh = |h: &SensorHealth| !entry(&h.inputs, &uri).stale && !entry(&h.streams, heading).stale;
    let got = health.wait_for(Duration::from_secs(10), |h| h.iter().any(fresh) && headings.count() > 0);
    assert!(got.iter().any(fresh), "never fresh while fed: {:?}", got.last());
    std::thread::sleep(Duration::from_millis(1500));

    // Silence.
    feeder.set(false);
    let t_stop = usv_node::clock::now();
    let stale = |h: &SensorHealth| after(h, t_stop) && entry(&h.inputs, &uri).stale && entry(&h.streams, heading).stale;
    let got = health.wait_for(Duration::from_secs(5), |h| h.iter().any(stale));
    let first_stale = got
        .iter()
        .find(|h| stale(h))
        .cloned()
        .unwrap_or_else(|| panic!("not stale 5 s after the heading stopped: {:?}", got.last()));
    let hs = entry(&first_stale.streams, heading);
    assert!(hs.age_s > STALE_S && hs.received_count > 0, "{hs:?}");
    let last_heading = hs.last_received;
    // Not before its time: every report up to stale_time after the last heading says fresh.
    for h in &got {
        let s = entry(&h.streams, heading);
        if s.last_received == last_heading {
            let age = h.header.stamp.seconds_since(last_heading);
            assert!((s.age_s - age).abs() < 1e-6, "age_s {} vs stamp − last_received {age}", s.age_s);
            assert_eq!(s.stale, age > STALE_S, "stale at age {age:.3} s: {s:?}");
        }
    }
    // Diagnostics: the input at ERROR, the heading stream named as stale.
    let d = diagnostics.wait_for(Duration::from_secs(5), |d| {
        diag_statuses(d, &input_status).last().is_some_and(|s| s.level == DiagnosticStatus::ERROR)
    });
    let last = diag_statuses(&d, &input_status).last().cloned().unwrap_or_else(|| panic!("no status {input_status:?}"));
    assert_eq!(last.level, DiagnosticStatus::ERROR, "{last:?}");
    assert!(last.message.starts_with("no good data for"), "{last:?}");
    let streams = diag_statuses(&d, "sensor_bridge: streams").last().cloned().expect("streams status");
    assert!(streams.level == DiagnosticStatus::WARN && streams.message.contains(heading), "{streams:?}");

    // Resumed: fresh again, OK again.
    feeder.set(true);
    let t_resume = usv_node::clock::now();
    let fresh_again = |h: &SensorHealth| after(h, t_resume) && fresh(h);
    let got = health.wait_for(Duration::from_secs(5), |h| h.iter().any(fresh_again));
    assert!(got.iter().any(fresh_again), "not fresh again after resuming: {:?}", got.last());
    let d = diagnostics.wait_for(Duration::from_secs(5), |d| {
        diag_statuses(d, &input_status).last().is_some_and(|s| s.level == DiagnosticStatus::OK)
    });
    let last = diag_statuses(&d, &input_status).last().cloned().unwrap();
    assert_eq!((last.level, last.message.as_str()), (DiagnosticStatus::OK, "receiving"), "{last:?}");

    drop(feeder);
    assert!(bridge.alive());
    let status = bridge.stop(Duration::from_secs(5));
    assert!(matches!(status, Some(s) if s.success()), "{status:?}");
}

/// Runs a bridge with one health report per `period` s, lets an early
/// Listener see two reports, then starts a late Listener and returns the
/// latest report published before it joined and what the late Listener got
/// before the next report was due.
fn late_join(tag: &str) -> (SensorHealth, Vec<SensorHealth>, String) {
    let dir = test_dir(tag);
    let domain = unique_domain();
    let port = free_udp_port();
    let uri = format!("udp://127.0.0.1:{port}");
    let period = 3.0;
    let params = dir.join("sensor_bridge.yaml");
    std::fs::write(&params, format!("sensor_bridge:\n  ros__parameters:\n    health_period_s: {period}\n    health:\n      stale_time_s: {STALE_S}\n")).expect("params");

    let early = Listener::start(topics::SENSORS_HEALTH, domain, "/usv");
    let mut bridge = NodeProcess::start_env(
        "sensor-bridge",
        &["--params-file", params.to_str().unwrap(), "--input", &uri],
        domain,
        &dir,
        &[],
    );
    let _feeder = Feeder::start(port);
    // Two reports (at about 3 s and 6 s), the second with the heading counted.
    let got = early.wait_for(Duration::from_secs(10), |h| h.len() >= 2);
    assert!(got.len() >= 2, "{} health reports in 10 s with a {period} s period", got.len());
    let latest = got.last().unwrap().clone();
    let t_join = Instant::now();
    let joined = usv_node::clock::now();
    assert!(
        joined.seconds_since(latest.header.stamp) < period - 1.0,
        "too late to tell the latched report from the next one"
    );

    let late = Listener::start(topics::SENSORS_HEALTH, domain, "/usv");
    let next_due = period - joined.seconds_since(latest.header.stamp);
    let wait = Duration::from_secs_f64((next_due - 0.3).max(0.5));
    late.wait_for(wait, |h| !h.is_empty());
    // Whatever else the writer re-sends comes in the same burst.
    std::thread::sleep(Duration::from_millis(200).min(wait));
    let got_late: Vec<SensorHealth> =
        late.snapshot().into_iter().filter(|h| h.header.stamp <= latest.header.stamp).collect();
    eprintln!(
        "late joiner: {} report(s) from before it joined, within {:.2} s",
        got_late.len(),
        t_join.elapsed().as_secs_f64()
    );
    assert!(bridge.alive());
    let status = bridge.stop(Duration::from_secs(5));
    assert!(matches!(status, Some(s) if s.success()), "{status:?}");
    (latest, got_late, uri)
}

#[test]
fn a_late_joiner_gets_the_latest_health_report_at_once() {
    let (latest, got_late, uri) = late_join("stale_input_late");
    assert!(
        !got_late.is_empty(),
        "a late joiner got nothing on sensors/health before the next report was due: not transient local"
    );
    let stamps: Vec<Time> = got_late.iter().map(|h| h.header.stamp).collect();
    assert!(
        stamps.contains(&latest.header.stamp),
        "the late joiner did not get the latest report ({:?}); got {stamps:?}",
        latest.header.stamp
    );
    // A consumer that keeps the last report it received holds the latest one.
    assert_eq!(
        got_late.last(),
        Some(&latest),
        "the last report the late joiner received is not the latest: {stamps:?}"
    );
    assert!(stamps.windows(2).all(|w| w[0] < w[1]), "re-sent reports out of order: {stamps:?}");
    assert!(entry(&latest.streams, topics::SENSORS_HEADING.name).received_count > 0, "{latest:?}");
    assert!(entry(&latest.inputs, &uri).received_count > 0, "{latest:?}");
}

/// sensors/health is depth 1: a late joiner should get the latest report
/// only. RustDDS 0.15.1 re-sends the writer's whole transient-local history
/// (shared/spec/dds-notes.md: "up to ~8192 old samples ... regardless of
/// KeepLast depth"), so after hours of running a late shore post gets
/// thousands of old reports in one burst.
#[test]
#[ignore = "dependency limitation, not a node bug: RustDDS 0.15.1 re-sends the whole transient-local history to a late joiner regardless of KeepLast depth 1 (shared/spec/dds-notes.md)"]
fn a_late_joiner_gets_only_the_latest_health_report() {
    let (latest, got_late, _) = late_join("stale_input_depth1");
    let stamps: Vec<Time> = got_late.iter().map(|h| h.header.stamp).collect();
    assert_eq!(
        stamps,
        vec![latest.header.stamp],
        "a depth-1 transient-local topic re-sent more than the latest report"
    );
}
