//! The shore link cut and restored, between two networks: the vessel (its
//! whole graph and the simulated ship, in one network namespace) and a shore
//! post (in another), joined by a veth pair that this test makes
//! ([`VethPair`]). Every participant uses loopback and its veth address, as a
//! vessel computer's nodes would (the veth measurements of
//! tests/veth_link.rs: on the veth address alone, traffic inside the vessel
//! stops while the link is down). Real time.
//!
//! Post A takes command and engages track control; the link is cut
//! (`ip link set … down` on both ends) for [`CUT`] — shorter than RustDDS's
//! 50 s participant lease, past which it does not resume on its own (see
//! veth_link.rs and the README); vessel-link must enter its minimal risk
//! condition (here heading hold) within its link timeout (10 s) and raise
//! link_lost; after the restore A must be resynchronised (the plan, the alert
//! list, the mode) before its next command is sent, see the minimal risk
//! condition in force and link_lost in the list, acknowledge it and resume
//! track control. What happened on the vessel is read back from a bag
//! recorded inside the vessel's namespace.

use std::path::Path;
use std::time::{Duration, SystemTime, UNIX_EPOCH};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::usv::{AlertList, CommandResult, ControlStatus, ShoreHeartbeat, VesselHeartbeat};
use usv_nav_tests::*;
use vessel_bag::BagReader;
use vessel_bag::voyage::decode_cdr;

const CUT: Duration = Duration::from_secs(25);
const LINK_TIMEOUT_S: f64 = 10.0;
const MRC_POST: &str = "vessel-link (minimal risk)";

fn now() -> f64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64())
}

fn secs(t: Time) -> f64 {
    t.as_secs_f64()
}

struct Recorded {
    statuses: Vec<ControlStatus>,
    alerts: Vec<AlertList>,
    results: Vec<CommandResult>,
    shore_heartbeats: Vec<(f64, ShoreHeartbeat)>,
    vessel_heartbeats: Vec<VesselHeartbeat>,
}

fn read(dir: &Path) -> Recorded {
    let bag = BagReader::open(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let (all, _errors) = bag.messages_by_time();
    let mut r = Recorded {
        statuses: vec![],
        alerts: vec![],
        results: vec![],
        shore_heartbeats: vec![],
        vessel_heartbeats: vec![],
    };
    let name = |t: &str| format!("/usv/{t}");
    for m in all {
        let t = m.channel.topic.as_str();
        let log_s = m.log_time_ns as f64 * 1e-9;
        if t == name("control/status") {
            r.statuses.extend(decode_cdr::<ControlStatus>(&m.data).ok());
        } else if t == name("alarms/state") {
            r.alerts.extend(decode_cdr::<AlertList>(&m.data).ok());
        } else if t == name("vessel/command_result") {
            r.results.extend(decode_cdr::<CommandResult>(&m.data).ok());
        } else if t == name("shore/heartbeat") {
            r.shore_heartbeats.extend(decode_cdr::<ShoreHeartbeat>(&m.data).ok().map(|h| (log_s, h)));
        } else if t == name("vessel/heartbeat") {
            r.vessel_heartbeats.extend(decode_cdr::<VesselHeartbeat>(&m.data).ok());
        }
    }
    r
}

#[test]
fn link_loss_enters_the_minimal_risk_condition_and_the_post_resynchronises() {
    let Some(pair) = VethPair::create_or_skip("shore_link") else { return };
    let dir = test_dir("shore_link");
    let domain = unique_domain();
    let vessel_dds = format!("127.0.0.1,{}", VethPair::VESSEL_ADDR);
    let shore_dds = format!("127.0.0.1,{}", VethPair::SHORE_ADDR);
    let params = repo_root().join("tests/scenarios/params/sea-trial");
    let link_params = dir.join("vessel_link.yaml");
    std::fs::write(
        &link_params,
        format!(
            "vessel_link:\n  ros__parameters:\n    link_timeout_s: {LINK_TIMEOUT_S}\n    minimal_risk_condition: heading_hold\n"
        ),
    )
    .expect("params");
    let port = free_udp_port();
    let input = format!("udp://127.0.0.1:{port}");
    let in_vessel = |bin: &str, args: &[&str]| {
        NodeProcess::start_in(
            Some(pair.vessel()),
            bin,
            args,
            domain,
            &dir,
            &[("USV_DDS_INTERFACES", vessel_dds.as_str())],
        )
    };
    let p = |node: &str| params.join(format!("{node}.yaml")).to_str().expect("UTF-8").to_owned();
    let bag_dir = dir.join("vessel-bag");
    let bag = bag_dir.to_str().expect("UTF-8").to_owned();
    let mut record_args = vec!["record".to_owned(), "--output".to_owned(), bag];
    for t in [
        "control/status",
        "alarms/state",
        "vessel/command_result",
        "vessel/heartbeat",
        "shore/heartbeat",
        "control/command",
    ] {
        record_args.extend(["--topic".to_owned(), t.to_owned()]);
    }
    let record_args: Vec<&str> = record_args.iter().map(String::as_str).collect();
    let lp = link_params.to_str().expect("UTF-8").to_owned();
    let mut vessel = vec![
        in_vessel("vessel-bag", &record_args),
        in_vessel("sensor-bridge", &["--params-file", &p("sensor_bridge"), "--input", &input]),
        in_vessel("cg-reducer", &["--params-file", &p("cg_reducer")]),
        in_vessel("drift-estimator", &["--params-file", &p("drift_estimator")]),
        in_vessel("planner", &["--params-file", &p("planner")]),
        in_vessel("track-controller", &["--params-file", &p("track_controller")]),
        in_vessel("deviation-alarm", &["--params-file", &p("deviation_alarm")]),
        in_vessel("vessel-link", &["--params-file", &lp]),
    ];
    std::thread::sleep(Duration::from_secs(2));
    let scenario = repo_root().join("tests/scenarios/calm.yaml");
    let output = format!("udp://127.0.0.1:{port}");
    vessel.push(in_vessel("vessel-sim", &["--scenario", scenario.to_str().expect("UTF-8"), "--output", &output]));

    // Post A, on shore: engages, and after the outage acknowledges link_lost
    // and resumes track control. Its commands wait for resynchronisation.
    let script = "take; retry 60 mode track; timeout 120; wait-mode heading; wait-alert link_lost active rectified; \
                  timeout 30; ack link_lost; mode track";
    let post = NodeProcess::start_in(
        Some(pair.shore()),
        "shore-post",
        &["--post-id", "A", "--exec", script, "--stay", "--plain", "0"],
        domain,
        &dir,
        &[("USV_DDS_INTERFACES", shore_dds.as_str())],
    );
    assert!(
        post.wait_for_log("ok: mode track on the plan in force: track by A", 1, Duration::from_secs(90)),
        "track control not engaged from shore:\n{}",
        post.log_plain()
    );
    std::thread::sleep(Duration::from_secs(3));

    let cut_at = now();
    pair.cut();
    assert!(!pair.link_is_up());
    std::thread::sleep(CUT);
    let restored_at = now();
    pair.restore();
    assert!(
        post.wait_for_log("ok: mode track on the plan in force: track by A", 2, Duration::from_secs(90)),
        "track control not resumed after the outage:\n{}",
        post.log_plain()
    );
    let resumed_at = now();
    std::thread::sleep(Duration::from_secs(2));
    drop(post);
    for n in vessel.iter_mut() {
        assert!(n.alive(), "{} died:\n{}", n.name, n.log_plain());
    }
    // The recorder first, so its bag is closed.
    vessel[0].stop(Duration::from_secs(20));
    let rec = read(&bag_dir);

    // The minimal risk condition: heading hold by vessel-link itself, within
    // the link timeout (plus one heartbeat period and a second of slack)
    // after the last heartbeat before the cut.
    let mrc = rec
        .statuses
        .iter()
        .find(|s| s.mode == ControlStatus::MODE_HEADING && s.commanded_by == MRC_POST)
        .unwrap_or_else(|| panic!("no heading hold by {MRC_POST} in control/status"));
    let mrc_after_s = secs(mrc.header.stamp) - cut_at;
    let last_before_cut =
        rec.shore_heartbeats.iter().map(|(_, h)| secs(h.header.stamp)).filter(|t| *t <= cut_at).fold(0.0, f64::max);
    println!(
        "shore link: cut {:.0} s; minimal risk condition {mrc_after_s:.1} s after the cut ({:.1} s after the last \
         shore heartbeat); track control again {:.1} s after the restore",
        CUT.as_secs_f64(),
        secs(mrc.header.stamp) - last_before_cut,
        resumed_at - restored_at
    );
    assert!(
        mrc_after_s > LINK_TIMEOUT_S - 2.0 && secs(mrc.header.stamp) - last_before_cut <= LINK_TIMEOUT_S + 2.0,
        "minimal risk condition {mrc_after_s:.1} s after the cut (link timeout {LINK_TIMEOUT_S} s)"
    );
    let lost = rec
        .vessel_heartbeats
        .iter()
        .find(|h| h.link_state == VesselHeartbeat::LINK_LOST)
        .expect("a vessel heartbeat with the link lost");
    assert!(lost.minimal_risk_active && lost.command_holder == "A", "{lost:?}");
    // link_lost raised in the alert list while the link was down.
    let raised = rec
        .alerts
        .iter()
        .flat_map(|l| l.alerts.iter())
        .find(|a| a.id == "link_lost")
        .expect("link_lost in the alert list");
    let raised_s = secs(raised.raised_at);
    assert!(raised_s > cut_at && raised_s < restored_at, "link_lost raised at {:.1} s of the cut", raised_s - cut_at);

    // After the restore: A's first accepted command came only after a
    // heartbeat in which A said it held the vessel's state again, and the
    // vessel obeyed it (track by A; the minimal risk condition over).
    let first_after = rec
        .results
        .iter()
        .find(|r| r.post_id == "A" && r.accepted && secs(r.header.stamp) > restored_at)
        .expect("a command of A accepted after the restore");
    let synced_before = rec.shore_heartbeats.iter().any(|(_, h)| {
        h.post_id == "A"
            && h.synchronised
            && secs(h.header.stamp) > restored_at
            && secs(h.header.stamp) <= secs(first_after.header.stamp)
    });
    assert!(synced_before, "A commanded before saying it was resynchronised: {first_after:?}");
    let refused: Vec<&CommandResult> = rec.results.iter().filter(|r| r.post_id == "A" && !r.accepted).collect();
    assert!(refused.is_empty(), "A was refused: {refused:?}");
    let last = rec.statuses.last().expect("status");
    assert_eq!((last.mode, last.commanded_by.as_str()), (ControlStatus::MODE_TRACK, "A"), "{last:?}");
    // Acknowledged after it was rectified: out of the vessel's list.
    let ack = rec.results.iter().find(|r| r.post_id == "A" && r.topic == CommandResult::TOPIC_ALARM_ACK && r.accepted);
    assert!(ack.is_some(), "A's acknowledgement of link_lost was not accepted");
    let still = rec.alerts.last().and_then(|l| l.alerts.iter().find(|a| a.id == "link_lost"));
    assert!(still.is_none(), "link_lost still in the list after A's acknowledgement: {still:?}");
}
