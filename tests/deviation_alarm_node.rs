//! The deviation alarm on real DDS: the planner publishes a plan, a CG far
//! from the plan's point for the present time raises the `deviation` alarm on
//! alarms/state (seed 001 eq. 14-19), and an acknowledgement on alarms/ack
//! (the post in command's, as vessel-link passes it on) moves it to
//! active-acknowledged, naming who acknowledged. A condition of another
//! monitor on alarms/conditions joins the same list and is cleared, and the
//! list is re-sent with the stamp of its last change.

use std::time::{Duration, Instant};
use usv_msgs::topics;
use usv_msgs::usv::{AlarmAck, Alert, AlertCondition, AlertList, CgState};
use usv_nav_tests::*;

fn alert<'a>(lists: &'a [AlertList], id: &str) -> Option<&'a Alert> {
    lists.last().and_then(|l| l.alerts.iter().find(|a| a.id == id))
}

#[test]
fn a_cg_off_the_plan_raises_the_deviation_alarm_and_an_ack_acknowledges_it() {
    let dir = test_dir("deviation_alarm_node");
    let domain = unique_domain();
    let params = dir.join("planner.yaml");
    std::fs::write(
        &params,
        format!(
            "planner:\n  ros__parameters:\n    ship_file: {}\n    route_file: {}\n    draught_m: 10.0\n    plan_id: gulf\n",
            repo_root().join("nodes/planner/engine/ships/example_container_2100teu.yaml").display(),
            repo_root().join("launch-scripts/params/default/routes/odesa-gulf.csv").display()
        ),
    )
    .expect("params");
    let _planner = NodeProcess::start("planner", &["--params-file", params.to_str().unwrap_or_default()], domain, &dir);
    let _alarm = NodeProcess::start("deviation-alarm", &[], domain, &dir);
    let lists = Listener::start(topics::ALARMS_STATE, domain, "/usv");
    let cg_pub = TestPublisher::start(topics::NAV_CG, domain, "/usv");
    let ack_pub = TestPublisher::start(topics::ALARMS_ACK, domain, "/usv");

    // The route starts at 46°25'N 31°05'E; the ship is 0.01° (about 1.1 km) south of it.
    let cg_at = |now: usv_msgs::builtin_interfaces::Time| CgState {
        header: usv_msgs::std_msgs::Header::new(now, "cg"),
        latitude_rad: (46.0 + 25.0 / 60.0 - 0.01f64).to_radians(),
        longitude_rad: (31.0 + 5.0 / 60.0f64).to_radians(),
        fix_status: 0,
        heading_rad: 226f64.to_radians(),
        course_over_ground_rad: 226f64.to_radians(),
        speed_over_ground_mps: 6.17,
        velocity_valid: true,
        ..CgState::default()
    };
    let start = Instant::now();
    let mut raised = None;
    while start.elapsed() < Duration::from_secs(30) {
        cg_pub.publish(cg_at(usv_node::clock::now()));
        std::thread::sleep(Duration::from_millis(200));
        let snap = lists.snapshot();
        if let Some(a) = alert(&snap, "deviation").filter(|a| a.state == Alert::STATE_ACTIVE_UNACKNOWLEDGED) {
            raised = Some((a.clone(), snap.last().cloned()));
            break;
        }
    }
    let (deviation, list) = raised.expect("no active deviation alarm on alarms/state");
    let list = list.expect("list");
    assert_eq!((list.plan_id.as_str(), list.plan_revision), ("gulf", 1), "alerts checked against the wrong plan");
    assert_eq!(deviation.kind, Alert::KIND_DEVIATION);
    assert_eq!(deviation.priority, Alert::PRIORITY_ALARM);
    assert!(deviation.value > 900.0 && deviation.value.is_finite(), "deviation {} m", deviation.value);
    assert!(deviation.value > deviation.limit, "value {} not above its limit {}", deviation.value, deviation.limit);

    // The operator acknowledges from shore.
    let acked_at = Instant::now();
    let mut acknowledged = None;
    let mut seq = 0;
    while acked_at.elapsed() < Duration::from_secs(20) {
        seq += 1;
        ack_pub.publish(AlarmAck {
            header: usv_msgs::std_msgs::Header::new(usv_node::clock::now(), ""),
            alert_id: "deviation".into(),
            by: "shore post test-1".into(),
            seq,
            action: AlarmAck::ACTION_ACKNOWLEDGE,
        });
        cg_pub.publish(cg_at(usv_node::clock::now()));
        std::thread::sleep(Duration::from_millis(300));
        if let Some(a) = alert(&lists.snapshot(), "deviation").filter(|a| a.state == Alert::STATE_ACTIVE_ACKNOWLEDGED) {
            acknowledged = Some(a.clone());
            break;
        }
    }
    let acked = acknowledged.expect("the acknowledgement did not reach the alarm");
    assert_eq!(acked.acknowledged_by, "shore post test-1");
    for l in lists.snapshot() {
        for a in &l.alerts {
            assert!(a.value.is_finite() && a.limit.is_finite(), "non-finite value in {a:?}");
        }
    }
}

#[test]
fn a_condition_on_alarms_conditions_joins_the_alert_list_and_is_cleared() {
    let dir = test_dir("deviation_alarm_node_condition");
    let domain = unique_domain();
    let params = dir.join("alarm.yaml");
    // Re-sends 1 s apart, so that the test sees them without waiting 5 s each; no
    // "no plan / no CG" alerts of the alarm's own (no planner here) to change the list meanwhile.
    std::fs::write(
        &params,
        "deviation_alarm:\n  ros__parameters:\n    republish_period_s: 1.0\n    startup_grace_s: 600.0\n",
    )
    .expect("params");
    let _alarm =
        NodeProcess::start("deviation-alarm", &["--params-file", params.to_str().unwrap_or_default()], domain, &dir);
    let lists = Listener::start(topics::ALARMS_STATE, domain, "/usv");
    let cond_pub = TestPublisher::start(topics::ALARMS_CONDITIONS, domain, "/usv");
    let condition = |active: bool| AlertCondition {
        header: usv_msgs::std_msgs::Header::new(usv_node::clock::now(), ""),
        source: "vessel_link".into(),
        id: "link_lost".into(),
        kind: Alert::KIND_LINK_LOST,
        priority: Alert::PRIORITY_ALARM,
        active,
        text: "Link lost: no heartbeat from the post in command".into(),
        value: 12.0,
        limit: 10.0,
    };

    // The source re-sends its active condition every few seconds; here faster, until it is seen.
    let start = Instant::now();
    let mut raised = None;
    while start.elapsed() < Duration::from_secs(30) {
        cond_pub.publish(condition(true));
        std::thread::sleep(Duration::from_millis(300));
        if let Some(a) = alert(&lists.snapshot(), "link_lost") {
            raised = Some(a.clone());
            break;
        }
    }
    let a = raised.expect("the condition did not reach alarms/state");
    assert_eq!(
        (a.kind, a.priority, a.base_priority),
        (Alert::KIND_LINK_LOST, Alert::PRIORITY_ALARM, Alert::PRIORITY_ALARM)
    );
    assert_eq!(a.state, Alert::STATE_ACTIVE_UNACKNOWLEDGED);
    assert_eq!((a.text.as_str(), a.value, a.limit), ("Link lost: no heartbeat from the post in command", 12.0, 10.0));

    // Unchanged, the list is re-sent with the stamp of its change, not of sending.
    let raised_list = lists.snapshot().last().cloned().expect("list");
    let n = lists.count();
    let resent = lists.wait_for(Duration::from_secs(10), |l| l.len() >= n + 2);
    assert!(resent.len() >= n + 2, "the list was not re-sent: {} then {}", n, resent.len());
    for l in &resent[n..] {
        assert_eq!(l, &raised_list, "a re-sent list differs from the change it repeats (stamp or content)");
    }

    // The source clears it: active-unacknowledged → rectified-unacknowledged, still in the list.
    let cleared_at = Instant::now();
    let mut rectified = None;
    while cleared_at.elapsed() < Duration::from_secs(20) {
        cond_pub.publish(condition(false));
        std::thread::sleep(Duration::from_millis(300));
        if let Some(a) =
            alert(&lists.snapshot(), "link_lost").filter(|a| a.state == Alert::STATE_RECTIFIED_UNACKNOWLEDGED)
        {
            rectified = Some(a.clone());
            break;
        }
    }
    assert!(rectified.is_some(), "the clear did not reach alarms/state");

    // The post in command acknowledges it: back to normal, out of the list.
    let ack_pub = TestPublisher::start(topics::ALARMS_ACK, domain, "/usv");
    let acked_at = Instant::now();
    let mut seq = 0;
    let mut gone = false;
    while acked_at.elapsed() < Duration::from_secs(20) {
        seq += 1;
        ack_pub.publish(AlarmAck {
            header: usv_msgs::std_msgs::Header::new(usv_node::clock::now(), ""),
            alert_id: "link_lost".into(),
            by: "shore post test-1".into(),
            seq,
            action: AlarmAck::ACTION_ACKNOWLEDGE,
        });
        std::thread::sleep(Duration::from_millis(300));
        if lists.snapshot().last().is_some_and(|l| {
            l.header.stamp > raised_list.header.stamp && alert(std::slice::from_ref(l), "link_lost").is_none()
        }) {
            gone = true;
            break;
        }
    }
    assert!(gone, "link_lost still in the list after clear and acknowledgement");
}
