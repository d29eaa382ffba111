//! Latency of the sensor path across processes: a sentence sent over UDP to
//! the sensor bridge process, a `nav/cg` sample out of the CG reducer process,
//! received here — against a raw UDP echo through one other process, measured
//! the same way in the same run. These machines are shared and noisy, so the
//! figure that means something is the ratio of medians, not the microseconds.
//!
//!   launch-scripts/bench.sh            (release build, in a network namespace)
//!   USV_BENCH_SAMPLES=2000 launch-scripts/bench.sh
//!
//! Hops: DDS path = bench → UDP → bridge → DDS → reducer → DDS → bench;
//! baseline = bench → UDP → echo → UDP → bench.

use std::net::UdpSocket;
use std::time::{Duration, Instant};
use usv_msgs::topics;
use usv_nav_tests::*;

const RATE_HZ: f64 = 50.0;

fn samples() -> usize {
    std::env::var("USV_BENCH_SAMPLES").ok().and_then(|s| s.parse().ok()).unwrap_or(500)
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn summary(name: &str, mut lat_us: Vec<f64>, sent: usize) -> f64 {
    lat_us.sort_by(f64::total_cmp);
    let med = percentile(&lat_us, 0.5);
    println!(
        "{name:<28} n={:>5}/{sent:<5} median {:>8.1} µs   p90 {:>8.1} µs   p99 {:>9.1} µs",
        lat_us.len(),
        med,
        percentile(&lat_us, 0.9),
        percentile(&lat_us, 0.99)
    );
    med
}

/// The echo process of the baseline: this same binary, started with
/// USV_BENCH_ECHO=PORT, returns every datagram to its sender.
fn run_echo(port: u16) {
    let Ok(sock) = UdpSocket::bind(("127.0.0.1", port)) else { return };
    let _ = sock.set_read_timeout(Some(Duration::from_secs(30)));
    let mut buf = [0u8; 2048];
    while let Ok((n, from)) = sock.recv_from(&mut buf) {
        if &buf[..n] == b"quit" {
            return;
        }
        let _ = sock.send_to(&buf[..n], from);
    }
}

fn udp_echo_baseline(n: usize, port: u16) -> Vec<f64> {
    let exe = std::env::current_exe().expect("current exe");
    let mut echo =
        std::process::Command::new(exe).env("USV_BENCH_ECHO", port.to_string()).spawn().expect("echo process");
    std::thread::sleep(Duration::from_millis(300));
    let sock = UdpSocket::bind("127.0.0.1:0").expect("udp");
    sock.set_read_timeout(Some(Duration::from_millis(200))).expect("timeout");
    let mut out = Vec::with_capacity(n);
    let mut buf = [0u8; 2048];
    let period = Duration::from_secs_f64(1.0 / RATE_HZ);
    for i in 0..n {
        let line = nmea(&format!("GPGGA,120000.00,4210.{:04},N,07100.0000,W,1,08,0.9,10.0,M,-33.0,M,,", i % 10000));
        let t0 = Instant::now();
        let _ = sock.send_to(line.as_bytes(), ("127.0.0.1", port));
        if let Ok(_n) = sock.recv(&mut buf) {
            out.push(t0.elapsed().as_secs_f64() * 1e6);
        }
        std::thread::sleep(period.saturating_sub(t0.elapsed()));
    }
    let _ = sock.send_to(b"quit", ("127.0.0.1", port));
    let _ = echo.wait();
    out
}

fn dds_path(n: usize, port: u16) -> (Vec<f64>, usize) {
    let dir = test_dir("bench_latency");
    let domain = unique_domain();
    let cg = Listener::start(topics::NAV_CG, domain, "/usv");
    let _reducer = NodeProcess::start("cg-reducer", &[], domain, &dir);
    let input = format!("udp://127.0.0.1:{port}");
    let _bridge = NodeProcess::start("sensor-bridge", &["--input", &input], domain, &dir);
    let sock = UdpSocket::bind("127.0.0.1:0").expect("udp");
    let send = |i: usize| {
        // Each sample's index is carried in its latitude (1e-4 minute apart),
        // so the CG sample that comes back names the sentence it came from.
        // Its UTC time is unique too: the bridge publishes an epoch only once.
        let hdt = nmea("GPHDT,090.00,T");
        let t = i as f64 * 0.01;
        let utc = format!("{:02}{:02}{:05.2}", (t / 3600.0) as u32 % 24, (t / 60.0) as u32 % 60, t % 60.0);
        let gga =
            nmea(&format!("GPGGA,{utc},42{:07.4},N,07100.0000,W,1,08,0.9,10.0,M,-33.0,M,,", 10.0 + i as f64 * 1e-4));
        let _ = sock.send_to(format!("{hdt}\r\n").as_bytes(), ("127.0.0.1", port));
        let t0 = Instant::now();
        let _ = sock.send_to(format!("{gga}\r\n").as_bytes(), ("127.0.0.1", port));
        t0
    };
    // Warm up until discovery has matched the endpoints.
    let warm = Instant::now();
    let mut i = 0;
    while cg.count() < 20 && warm.elapsed() < Duration::from_secs(30) {
        send(50_000 + i % 1000);
        i += 1;
        std::thread::sleep(Duration::from_millis(20));
    }
    let before = cg.count();
    let period = Duration::from_secs_f64(1.0 / RATE_HZ);
    let mut sent_at = Vec::with_capacity(n);
    for i in 0..n {
        let t0 = send(i);
        sent_at.push(t0);
        std::thread::sleep(period.saturating_sub(t0.elapsed()));
    }
    std::thread::sleep(Duration::from_millis(500));
    let mut lat = Vec::new();
    for (at, msg) in cg.snapshot_timed().into_iter().skip(before) {
        let minutes = (msg.latitude_rad.to_degrees() - 42.0) * 60.0;
        let idx = ((minutes - 10.0) / 1e-4).round();
        if (0.0..n as f64).contains(&idx) {
            let t0 = sent_at[idx as usize];
            lat.push(at.saturating_duration_since(t0).as_secs_f64() * 1e6);
        }
    }
    (lat, n)
}

fn main() {
    if let Ok(port) = std::env::var("USV_BENCH_ECHO") {
        run_echo(port.parse().unwrap_or(0));
        return;
    }
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    require_isolated_dds();
    let n = samples();
    let port = 21000 + (std::process::id() % 1000) as u16;
    println!("sensor sentence → nav/cg latency, {n} samples at {RATE_HZ} Hz per path");
    let (dds, sent) = dds_path(n, port);
    let base = udp_echo_baseline(n, port + 1);
    let dds_med = summary("UDP → bridge → reducer (DDS)", dds, sent);
    let base_med = summary("raw UDP echo (baseline)", base, n);
    println!("ratio of medians (DDS path / raw UDP echo): {:.2}", dds_med / base_med);
}
