//! A scripted session of shore posts against the running graph: vessel-sim →
//! sensor bridge → CG reducer → drift estimator → planner → track
//! controller → deviation alarm, with vessel-link between them and the
//! shore, every part its own process on loopback DDS and on the simulator's
//! /clock (release build, 4 times real time).
//!
//! Post A takes command and engages track control; during a GNSS dropout the
//! alarm raises position_lost, A sees it and acknowledges it, and the
//! vessel's alert list shows it acknowledged by A; A changes to heading hold
//! and back to track — both bumpless (the heading order does not jump, the
//! rudder does not swing); post B's commands and its attempt to take command
//! are refused with the reason, and counted in vessel-link's diagnostics;
//! A hands command over to B, B accepts, commands and sends a route, which
//! the planner plans as the next revision; A is then refused.

use std::path::PathBuf;
use std::time::Duration;
use usv_msgs::topics;
use usv_msgs::usv::{Alert, AlertList, ControlStatus, HeadingOrder, RudderOrder, VesselHeartbeat};
use usv_nav_tests::*;
use usv_navmath::angle::ssa;

const RATE: &str = "4";
const PARAMS: &str = "tests/scenarios/params/sea-trial";

fn release_bin(name: &str) -> String {
    let dir = std::env::var_os("USV_RELEASE_BIN_DIR").map(PathBuf::from).unwrap_or_else(|| {
        std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| repo_root().join("target"))
            .join("release")
    });
    let p = dir.join(name);
    assert!(
        p.exists(),
        "{} not built: this test runs the release binaries (`cargo build --release --workspace --bins`; \
         launch-scripts/test-all.sh does it)",
        p.display()
    );
    p.to_str().expect("UTF-8 path").to_owned()
}

fn params(node: &str) -> Vec<String> {
    let f = repo_root().join(PARAMS).join(format!("{node}.yaml"));
    let mut v = vec!["--use-sim-time".to_owned()];
    if f.exists() {
        v.extend(["--params-file".to_owned(), f.to_str().expect("UTF-8").to_owned()]);
    }
    v
}

/// One shore-post run to its end: (exit code, what it printed).
fn shore_post(post: &str, script: &str, domain: u16) -> (Option<i32>, String) {
    let bin = release_bin("shore-post");
    let d = domain.to_string();
    let (status, out, err) = run_to_exit(
        &bin,
        &["--use-sim-time", "--post-id", post, "--exec", script],
        &[("ROS_DOMAIN_ID", d.as_str())],
        Duration::from_secs(60),
    );
    (status.and_then(|s| s.code()), format!("{out}\n--- stderr:\n{}", strip_ansi(&err)))
}

fn alert<'a>(lists: &'a [AlertList], id: &str) -> Option<&'a Alert> {
    lists.last().and_then(|l| l.alerts.iter().find(|a| a.id == id))
}

#[test]
fn shore_posts_watch_acknowledge_command_and_hand_over() {
    let dir = test_dir("shore_post_session");
    let domain = unique_domain();
    let port = free_udp_port();
    let input = format!("udp://127.0.0.1:{port}");

    let statuses = Listener::start(topics::CONTROL_STATUS, domain, "/usv");
    let alerts = Listener::start(topics::ALARMS_STATE, domain, "/usv");
    let headings = Listener::start(topics::CONTROL_HEADING_ORDER, domain, "/usv");
    let rudders = Listener::start(topics::CONTROL_RUDDER_ORDER, domain, "/usv");
    let heartbeats = Listener::start(topics::VESSEL_HEARTBEAT, domain, "/usv");
    let diagnostics = Listener::start(topics::DIAGNOSTICS, domain, "/usv");

    let start = |bin: &str, node: &str, extra: &[&str]| {
        let mut args = params(node);
        args.extend(extra.iter().map(|s| (*s).to_owned()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        NodeProcess::start(&release_bin(bin), &args, domain, &dir)
    };
    let mut nodes = vec![
        start("sensor-bridge", "sensor_bridge", &["--input", &input]),
        start("cg-reducer", "cg_reducer", &[]),
        start("drift-estimator", "drift_estimator", &[]),
        start("planner", "planner", &[]),
        start("track-controller", "track_controller", &[]),
        start("deviation-alarm", "deviation_alarm", &[]),
        start("vessel-link", "vessel_link", &[]),
    ];
    std::thread::sleep(Duration::from_secs(2));
    let scenario = repo_root().join("tests/scenarios/shore-session.yaml");
    let output = format!("udp://127.0.0.1:{port}");
    let mut sim = NodeProcess::start(
        &release_bin("vessel-sim"),
        &[
            "--scenario",
            scenario.to_str().expect("UTF-8"),
            "--output",
            &output,
            "--rate",
            RATE,
            "--real-time-until-track",
        ],
        domain,
        &dir,
    );

    // Post A: take command, engage, acknowledge the dropout's alert when it
    // comes, heading hold and back, then offer command to B. It stays on
    // the link (its heartbeat) until the end.
    let script_a = "take; retry 60 mode track; timeout 300; wait-alert position_lost active; timeout 20; ack position_lost; \
                    wait 20; mode heading; wait 30; mode track; wait 10; retry 30 handover B";
    let d = domain.to_string();
    let a = NodeProcess::start_env(
        &release_bin("shore-post"),
        &["--use-sim-time", "--post-id", "A", "--exec", script_a, "--stay", "--plain", "0"],
        domain,
        &dir,
        &[("ROS_DOMAIN_ID", d.as_str())],
    );
    let wait_a = |needle: &str, secs: u64| {
        assert!(
            a.wait_for_log(needle, 1, Duration::from_secs(secs)),
            "post A never printed {needle:?}:\n{}\nlast status: {:?}",
            a.log_plain(),
            statuses.snapshot().last()
        );
    };
    wait_a("ok: mode track on the plan in force: track by A", 90);
    assert!(
        wait_until(Duration::from_secs(10), || heartbeats
            .snapshot()
            .last()
            .is_some_and(|h: &VesselHeartbeat| h.command_holder == "A")),
        "the vessel heartbeat does not name A: {:?}",
        heartbeats.snapshot().last()
    );

    // B is refused while A holds command: commanding, and taking command.
    let (code, out) = shore_post("B", "mode stop", domain);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("FAILED: mode stop: refused by the vessel: B does not hold command (A does)"), "{out}");
    let (code, out) = shore_post("B", "take", domain);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("refused by the vessel: A holds command: it must hand over"), "{out}");
    assert_eq!(statuses.snapshot().last().map(|s| s.mode), Some(ControlStatus::MODE_TRACK), "B changed the mode");

    // The alert: raised on the vessel, seen by A, acknowledged by A, and the
    // vessel's list says so.
    wait_a("ok: acknowledge position_lost: position_lost is active, acknowledged", 120);
    let acked = alert(&alerts.snapshot(), "position_lost").cloned().expect("position_lost in the vessel's list");
    assert_eq!(acked.acknowledged_by, "A", "{acked:?}");
    assert!(
        matches!(acked.state, Alert::STATE_ACTIVE_ACKNOWLEDGED | Alert::STATE_NORMAL),
        "state {} on the vessel",
        acked.state
    );

    // Heading hold from track, then track again: bumpless both ways.
    wait_a("ok: mode heading hold on the present heading", 60);
    wait_a("ok: mode track on the plan in force", 60);
    let orders: Vec<HeadingOrder> = headings.snapshot();
    let jumps: Vec<f64> = orders
        .windows(2)
        .filter(|w| w[0].valid && w[1].valid)
        .map(|w| ssa(w[1].heading_rad - w[0].heading_rad).abs())
        .collect();
    let worst_jump = jumps.iter().copied().fold(0.0, f64::max);
    let rudder: Vec<RudderOrder> = rudders.snapshot();
    let worst_rudder = rudder.iter().map(|r| r.rudder_rad.abs()).fold(0.0, f64::max);
    println!(
        "session: {} heading orders, largest step {:.2}°; |rudder| max {:.1}°",
        orders.len(),
        worst_jump.to_degrees(),
        worst_rudder.to_degrees(),
    );
    assert!(worst_jump < 3f64.to_radians(), "the heading order jumped {:.1}°", worst_jump.to_degrees());
    assert!(worst_rudder < 15f64.to_radians(), "the rudder swung to {:.1}°", worst_rudder.to_degrees());

    // Handover: B comes on the link (an offer needs its heartbeat), A
    // offers, B accepts and commands; A is refused after.
    // Then B sends a route (the sea-trial route again, renamed): the planner
    // plans it as the next revision of the plan.
    let route = dir.join("sea-trial-b.csv");
    std::fs::copy(repo_root().join("tests/scenarios/routes/sea-trial.csv"), &route).expect("route");
    let script_b = format!("retry 120 accept; mode heading; route \"{}\"", route.display());
    let b = NodeProcess::start_env(
        &release_bin("shore-post"),
        &["--use-sim-time", "--post-id", "B", "--exec", &script_b, "--stay", "--plain", "0"],
        domain,
        &dir,
        &[("ROS_DOMAIN_ID", d.as_str()), ("USV_TEST_TAG", "B")],
    );
    wait_a("ok: hand over command to B: command offered to B", 60);
    assert!(
        b.wait_for_log("ok: accept command: B holds command (from A)", 1, Duration::from_secs(60)),
        "B did not get command:\n{}",
        b.log_plain()
    );
    assert!(b.wait_for_log("ok: mode heading hold", 1, Duration::from_secs(60)), "B's command:\n{}", b.log_plain());
    assert!(
        b.wait_for_log(
            "ok: send route sea-trial-b (4 waypoints): planned: sea-trial revision 2",
            1,
            Duration::from_secs(60)
        ),
        "B's route:\n{}",
        b.log_plain()
    );
    assert!(
        wait_until(Duration::from_secs(10), || heartbeats.snapshot().last().is_some_and(|h| h.command_holder == "B")),
        "the vessel heartbeat does not name B"
    );
    // A's own process ends (two processes of one post would share its
    // sequences); A again, from a new process, is refused.
    drop(a);
    let (code, out) = shore_post("A", "mode track", domain);
    assert_eq!(code, Some(1), "{out}");
    assert!(out.contains("A does not hold command (B does)"), "{out}");

    // Every refusal is on the vessel's diagnostics.
    let refused = || {
        diagnostics
            .snapshot()
            .iter()
            .rev()
            .flat_map(|d| d.status.iter())
            .find(|s| s.name.ends_with("vessel_link: link"))
            .and_then(|s| s.values.iter().find(|kv| kv.key == "refused").and_then(|kv| kv.value.parse::<u64>().ok()))
    };
    assert!(
        wait_until(Duration::from_secs(10), || refused().is_some_and(|n| n >= 3)),
        "refusals counted: {:?}",
        refused()
    );

    for n in &mut nodes {
        assert!(n.alive(), "{} died:\n{}", n.name, n.log_plain());
    }
    assert!(sim.alive() || sim.log_plain().contains("scenario done"), "vessel-sim died:\n{}", sim.log_plain());
    drop(b);
}
