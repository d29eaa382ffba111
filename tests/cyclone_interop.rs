//! An independent DDS implementation (Eclipse Cyclone DDS, through the PyPI
//! `cyclonedds` package) subscribes to `nav/cg/fix` by its ROS 2 type name
//! `sensor_msgs/msg/NavSatFix` and must receive what the Rust nodes publish,
//! with the same values a Rust subscriber sees.

use std::net::UdpSocket;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use usv_msgs::topics;
use usv_nav_tests::*;

#[test]
fn cyclone_dds_reads_cg_fixes_by_ros_type_name() {
    let dir = test_dir("cyclone_interop");
    let domain = unique_domain();
    let port = 20000 + domain * 10 + 1;

    let rust_view = Listener::start(topics::NAV_CG_FIX, domain, "/usv");
    let _reducer = NodeProcess::start("cg-reducer", &[], domain, &dir);
    let input = format!("udp://127.0.0.1:{port}");
    let _bridge = NodeProcess::start("sensor-bridge", &["--input", &input], domain, &dir);

    let script = repo_root().join("tests/py/cyclone_listen.py");
    let mut cyclone = Command::new(python())
        .arg(&script)
        .args(["--topic", "rt/usv/nav/cg/fix", "--type", "sensor_msgs/msg/NavSatFix"])
        .args(["--domain", &domain.to_string(), "--count", "10", "--timeout", "60"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("python cyclone listener");

    let tx = UdpSocket::bind("127.0.0.1:0").expect("udp");
    let text = std::fs::read_to_string(test_data("gpsd/daemon/skytraq-PX1172RH_DS.log")).expect("hemi.log");
    let lines: Vec<&str> = text.lines().filter(|l| l.starts_with('$')).collect();
    let deadline = Instant::now() + Duration::from_secs(60);
    'feed: while Instant::now() < deadline {
        for line in &lines {
            let _ = tx.send_to(format!("{line}\r\n").as_bytes(), ("127.0.0.1", port));
            std::thread::sleep(Duration::from_millis(2));
            if let Ok(Some(_)) = cyclone.try_wait() {
                break 'feed;
            }
        }
    }
    let out = cyclone.wait_with_output().expect("cyclone listener output");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "cyclone listener failed: {}\n{stdout}", String::from_utf8_lossy(&out.stderr));

    let samples: Vec<serde_json::Value> = stdout.lines().filter_map(|l| serde_json::from_str(l).ok()).collect();
    assert!(samples.len() >= 10, "cyclone received {} samples", samples.len());
    let rust = rust_view.snapshot();
    let mut matched = 0;
    for s in &samples {
        let lat = s["latitude"].as_f64().expect("latitude");
        let lon = s["longitude"].as_f64().expect("longitude");
        assert!((44.06..44.08).contains(&lat) && (-121.32..-121.30).contains(&lon), "{s}");
        let sec = s["header"]["stamp"]["sec"].as_i64().expect("sec");
        let nsec = s["header"]["stamp"]["nanosec"].as_i64().expect("nanosec");
        if let Some(r) =
            rust.iter().find(|r| i64::from(r.header.stamp.sec) == sec && i64::from(r.header.stamp.nanosec) == nsec)
        {
            matched += 1;
            assert_eq!(r.latitude, lat, "Cyclone and RustDDS disagree on the latitude");
            assert_eq!(r.longitude, lon);
            assert_eq!(r.altitude, s["altitude"].as_f64().expect("altitude"));
            assert_eq!(s["header"]["frame_id"].as_str(), Some(r.header.frame_id.as_str()));
            let cov: Vec<f64> =
                s["position_covariance"].as_array().expect("cov").iter().filter_map(|v| v.as_f64()).collect();
            assert_eq!(cov, r.position_covariance.to_vec());
        }
    }
    assert!(matched >= 5, "only {matched} Cyclone samples matched a Rust sample by stamp");
}
