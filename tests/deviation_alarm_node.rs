//! The deviation alarm on real DDS: the planner publishes a plan, a CG far
//! from the plan's point for the present time raises the `deviation` alarm on
//! alarms/state (seed 001 eq. 14-19), and an operator's acknowledgement on
//! shore/alarm_ack moves it to active-acknowledged, naming who acknowledged.

use std::time::{Duration, Instant};
use usv_msgs::topics;
use usv_msgs::usv::{AlarmAck, Alert, AlertList, CgState};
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
    let ack_pub = TestPublisher::start(topics::SHORE_ALARM_ACK, domain, "/usv");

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
    while acked_at.elapsed() < Duration::from_secs(20) {
        ack_pub.publish(AlarmAck {
            header: usv_msgs::std_msgs::Header::new(usv_node::clock::now(), ""),
            alert_id: "deviation".into(),
            by: "shore post test-1".into(),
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
