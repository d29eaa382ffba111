//! The node processes at start-up, as an operator meets them: a misspelt
//! parameter key or an out-of-range value stops the node at once with a
//! message naming the file and the parameter; the printed defaults are a
//! parameter file the node starts with (and runs until SIGTERM, exiting 0);
//! a ROS_DOMAIN_ID no RTPS port mapping allows is refused; `--interface`
//! lists exactly the topics of the topic table the node uses.

use std::path::{Path, PathBuf};
use std::time::Duration;
use usv_msgs::topics;
use usv_nav_tests::*;

const NODES: [(&str, &str); 2] = [("sensor-bridge", "sensor_bridge"), ("cg-reducer", "cg_reducer")];

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("params file");
    p
}

fn section(node: &str, body: &str) -> String {
    let body: String = body.lines().map(|l| format!("    {l}\n")).collect();
    format!("{node}:\n  ros__parameters:\n{body}")
}

/// Runs `bin --params-file FILE` and expects a quick non-zero exit whose
/// stderr names the file and every needle. Returns stderr.
fn refused(bin: &str, file: &Path, needles: &[&str]) -> String {
    let domain = unique_domain().to_string();
    let (status, _out, err) = run_to_exit(
        bin,
        &["--params-file", file.to_str().unwrap()],
        &[("ROS_DOMAIN_ID", &domain)],
        Duration::from_secs(10),
    );
    let status = status.unwrap_or_else(|| panic!("{bin} with {} still ran after 10 s", file.display()));
    assert!(!status.success() && status.code().is_some(), "{bin} with {}: exit {status:?}\n{err}", file.display());
    assert!(
        err.contains(&file.display().to_string()),
        "{bin}: the message does not name the file {}:\n{err}",
        file.display()
    );
    for n in needles {
        assert!(err.contains(n), "{bin}: the message does not name `{n}`:\n{err}");
    }
    assert!(!err.contains("joined DDS"), "{bin} joined DDS before refusing its parameters:\n{err}");
    err
}

#[test]
fn an_unknown_parameter_key_stops_the_node_naming_file_and_key() {
    let dir = test_dir("startup_unknown_key");
    // A misspelt top-level key and a misspelt key inside a section, for each node.
    let cases = [
        ("sensor-bridge", section("sensor_bridge", "health_periode_s: 1.0"), "health_periode_s"),
        ("sensor-bridge", section("sensor_bridge", "heading:\n  gyro_eror_rad: 0.01"), "gyro_eror_rad"),
        ("sensor-bridge", section("/usv/sensor_bridge", "framing:\n  max_line_lenght: 300"), "max_line_lenght"),
        ("cg-reducer", section("cg_reducer", "antena:\n  position_m: [1.0, 2.0, 3.0]"), "antena"),
        ("cg-reducer", section("cg_reducer", "antenna:\n  positon_m: [1.0, 2.0, 3.0]"), "positon_m"),
    ];
    for (i, (bin, text, key)) in cases.iter().enumerate() {
        let file = write(&dir, &format!("unknown{i}.yaml"), text);
        let err = refused(bin, &file, &[key, "unknown field"]);
        eprintln!("{bin}: {}", err.lines().last().unwrap_or(""));
    }
}

/// The README promises a message "that names the file and the parameter";
/// for a key inside a section the parameter is the dotted name, as
/// cg-reducer gives it (`antenna.positon_m`); and for a misspelt node-level
/// key the expected keys include the node's own (`inputs`, `health_period_s`,
/// `diagnostics_period_s`), not only the engine's sections.
#[test]
fn an_unknown_key_is_named_with_its_section_and_the_keys_expected_there() {
    let dir = test_dir("startup_unknown_nested_key");
    let file = write(&dir, "nested.yaml", &section("sensor_bridge", "heading:\n  gyro_eror_rad: 0.01"));
    let err = refused("sensor-bridge", &file, &["gyro_eror_rad"]);
    assert!(err.contains("parameter `heading.gyro_eror_rad`"), "the section of the unknown key is not named:\n{err}");
    let file = write(&dir, "top.yaml", &section("sensor_bridge", "health_periode_s: 1.0"));
    let err = refused("sensor-bridge", &file, &["health_periode_s"]);
    assert!(
        err.contains("`health_period_s`") && err.contains("`inputs`"),
        "the node's own keys are not among those expected:\n{err}"
    );
}

#[test]
fn an_out_of_range_value_stops_the_node_naming_the_parameter() {
    let dir = test_dir("startup_out_of_range");
    let cases: [(&str, String, &[&str]); 6] = [
        ("sensor-bridge", section("sensor_bridge", "health_period_s: 100.0"), &["health_period_s", "100"]),
        (
            "sensor-bridge",
            section("sensor_bridge", "heading:\n  gyro_error_rad: 2.0"),
            &["heading.gyro_error_rad", "2"],
        ),
        ("sensor-bridge", section("sensor_bridge", "health:\n  stale_time_s: -1.0"), &["health.stale_time_s"]),
        (
            "sensor-bridge",
            section("sensor_bridge", "inputs: ['ftp://10.0.0.5:21']"),
            &["inputs[0]", "ftp://10.0.0.5:21"],
        ),
        ("cg-reducer", section("cg_reducer", "max_heading_age_s: 100.0"), &["max_heading_age_s", "100"]),
        ("cg-reducer", section("cg_reducer", "diagnostics_period_s: 0.0"), &["diagnostics_period_s"]),
    ];
    for (i, (bin, text, needles)) in cases.iter().enumerate() {
        let file = write(&dir, &format!("range{i}.yaml"), text);
        let err = refused(bin, &file, needles);
        eprintln!("{bin}: {}", err.lines().rfind(|l| !l.trim().is_empty()).unwrap_or(""));
    }
}

#[test]
fn printed_defaults_are_a_parameter_file_the_node_runs_with_until_sigterm() {
    let dir = test_dir("startup_defaults");
    for (bin, node) in NODES {
        let domain = unique_domain();
        let (status, out, err) = run_to_exit(bin, &["--print-defaults"], &[], Duration::from_secs(10));
        assert!(matches!(status, Some(s) if s.success()), "{bin} --print-defaults: {status:?}\n{err}");
        assert!(out.starts_with(&format!("{node}:\n  ros__parameters:\n")), "{bin} --print-defaults:\n{out}");
        assert!(!err.contains("joined DDS"), "--print-defaults must not join DDS:\n{err}");
        let file = write(&dir, &format!("{node}.yaml"), &out);

        let mut p = NodeProcess::start_env(bin, &["--params-file", file.to_str().unwrap()], domain, &dir, &[]);
        assert!(
            p.wait_for_log("joined DDS", 1, Duration::from_secs(10)),
            "{bin} did not start with its printed defaults:\n{}",
            p.log_plain()
        );
        std::thread::sleep(Duration::from_millis(1500));
        assert!(p.alive(), "{bin} stopped by itself:\n{}", p.log_plain());
        let log = p.log_plain();
        assert!(!log.contains("no section for this node"), "{bin} did not find its section:\n{log}");
        assert!(!log.contains(" ERROR "), "{bin} logged an error:\n{log}");
        let status = p.stop(Duration::from_secs(8));
        assert!(
            matches!(status, Some(s) if s.code() == Some(0)),
            "{bin}: SIGTERM should end it with status 0, got {status:?}\n{}",
            p.log_plain()
        );
        assert!(p.log_plain().contains("shutting down"), "{bin}: {}", p.log_plain());
    }
}

#[test]
fn an_invalid_ros_domain_id_is_refused() {
    for (bin, _) in NODES {
        for id in ["999", "233", "abc", "-1"] {
            // (The bridge gets an input that binds nothing of note, should it start.)
            let args: &[&str] = if bin == "sensor-bridge" { &["--input", "udp://127.0.0.1:0"] } else { &[] };
            let (status, _out, err) = run_to_exit(bin, args, &[("ROS_DOMAIN_ID", id)], Duration::from_secs(10));
            let status = status.unwrap_or_else(|| panic!("{bin} ran on ROS_DOMAIN_ID={id}"));
            assert!(!status.success(), "{bin} accepted ROS_DOMAIN_ID={id}");
            assert!(
                err.contains("ROS_DOMAIN_ID") && err.contains(id) && err.contains("0..=232"),
                "{bin} ROS_DOMAIN_ID={id}:\n{err}"
            );
            assert!(!err.contains("joined DDS"), "{err}");
        }
    }
}

/// (name, type, QoS) per line of one section of `--interface`.
fn section_topics(text: &str, header: &str) -> Vec<(String, String, String)> {
    let mut lines = text.lines().skip_while(|l| *l != header).skip(1);
    let mut out = Vec::new();
    for l in lines.by_ref() {
        if !l.starts_with("  ") {
            break;
        }
        let f: Vec<&str> = l.split_whitespace().collect();
        if f == ["(nothing)"] {
            continue;
        }
        assert!(f.len() >= 3, "line `{l}`");
        out.push((f[0].to_owned(), f[1].to_owned(), f[2..].join(" ")));
    }
    out
}

fn table_entry(name: &str) -> (String, String, String) {
    let t = topics::all()
        .into_iter()
        .find(|t| t.name == name)
        .unwrap_or_else(|| panic!("{name} is not in the topic table"));
    (
        t.name.to_owned(),
        t.message.ros_name(),
        format!("{:?}/{:?}/depth {}", t.qos.reliability, t.qos.durability, t.qos.depth),
    )
}

#[test]
fn interface_lists_the_topics_of_the_table() {
    let bridge_pub: Vec<&str> =
        topics::all().iter().map(|t| t.name).filter(|n| n.starts_with("sensors/")).chain(["/diagnostics"]).collect();
    let expected: [(&str, &str, Vec<&str>, Vec<&str>); 2] = [
        ("sensor-bridge", "sensor_bridge", vec![], bridge_pub),
        (
            "cg-reducer",
            "cg_reducer",
            vec!["sensors/gnss/fix", "sensors/heading", "sensors/gnss/velocity"],
            vec!["nav/cg", "nav/cg/fix", "/diagnostics"],
        ),
    ];
    for (bin, node, subs, pubs) in expected {
        let (status, out, err) = run_to_exit(bin, &["--interface"], &[], Duration::from_secs(10));
        assert!(matches!(status, Some(s) if s.success()), "{bin} --interface: {status:?}\n{err}");
        assert!(!err.contains("joined DDS"), "--interface must not join DDS:\n{err}");
        assert_eq!(out.lines().next(), Some(node), "{out}");
        let got_subs = section_topics(&out, "subscribes:");
        let got_pubs = section_topics(&out, "publishes:");
        let want_subs: Vec<_> = subs.iter().map(|n| table_entry(n)).collect();
        let want_pubs: Vec<_> = pubs.iter().map(|n| table_entry(n)).collect();
        assert_eq!(got_subs, want_subs, "{bin} subscribes:\n{out}");
        assert_eq!(got_pubs, want_pubs, "{bin} publishes:\n{out}");
        if subs.is_empty() {
            assert!(out.contains("subscribes:\n  (nothing)\n"), "{out}");
        }
    }
}
