//! A closed-loop voyage through the whole graph, every part its own process on
//! loopback DDS: vessel-sim (the example container ship in a 0.8 kn cross
//! current, GNSS dropout for 15 s) → sensor bridge → CG reducer → drift
//! estimator → planner → track controller → deviation alarm, with
//! vessel-bag recording every topic. A shore post (shore-post, through
//! vessel-link) takes command and engages track control, and stays on the
//! link for the voyage. Real time, about 65 s.
//!
//! Must hold: track control engaged and kept (dead reckoning through the
//! dropout, no fallback); the CG within the route's 50 m limit all the way;
//! the rudder orders finite, within their limits and rate; position lost and
//! dead reckoning alerts raised during the dropout and rectified after it;
//! no track_control alarm; and the bag holds the voyage (info counts).

use std::time::{Duration, Instant};
use usv_msgs::topics;
use usv_msgs::usv::{Alert, AlertList, ControlStatus, RudderOrder};
use usv_nav_tests::*;
use usv_navmath::GeoPoint;

fn active(lists: &[AlertList], id: &str) -> bool {
    lists.last().is_some_and(|l| {
        l.alerts
            .iter()
            .any(|a| a.id == id && a.state != Alert::STATE_NORMAL && a.state != Alert::STATE_RECTIFIED_UNACKNOWLEDGED)
    })
}

fn ever(lists: &[AlertList], id: &str) -> bool {
    lists.iter().any(|l| l.alerts.iter().any(|a| a.id == id && a.state != Alert::STATE_NORMAL))
}

#[test]
fn a_voyage_in_a_cross_current_with_a_gnss_dropout_stays_on_track() {
    let dir = test_dir("voyage");
    let domain = unique_domain();
    let ship_file = example_ship_file();

    // A 6 km leg to the north-east and on; 12 kn (8 kn on the last leg, for the braking); 50 m limits.
    let start = GeoPoint::from_degrees(46.30, 30.90, 0.0);
    let (route, planner_params, _) =
        write_route_and_planner(&dir, start, &[(45.0, 6_000.0, 12.0), (90.0, 6_000.0, 8.0)], 50.0, "voyage");
    let port = free_udp_port();
    // Current setting 315° across the 045° leg (to port), from the start.
    std::fs::write(
        dir.join("scenario.yaml"),
        format!(
            "ship_file: {}\ndraught_m: 10.0\nroute_file: {}\nstart: {{ speed_kn: 12.0 }}\n\
             current: {{ set_deg: 315.0, drift_kn: 0.8 }}\n\
             faults:\n  - {{ at_s: 30, duration_s: 15, kind: gnss_dropout }}\n\
             steering: rudder_order\nduration_s: 300\nseed: 3\noutput: udp://127.0.0.1:{port}\n",
            ship_file.display(),
            route.display()
        ),
    )
    .expect("scenario");

    let statuses = Listener::start(topics::CONTROL_STATUS, domain, "/usv");
    let rudders = Listener::start(topics::CONTROL_RUDDER_ORDER, domain, "/usv");
    let alerts = Listener::start(topics::ALARMS_STATE, domain, "/usv");
    let plans = Listener::start(topics::PLAN_TRAJECTORY, domain, "/usv");
    let bag_dir = dir.join("bag");
    let bag = bag_dir.to_str().unwrap_or_default().to_owned();
    let mut recorder = NodeProcess::start("vessel-bag", &["record", "--output", &bag], domain, &dir);
    let pp = planner_params.to_str().unwrap_or_default().to_owned();
    let controller_params =
        repo_root().join("launch-scripts/params/default/track_controller.yaml").to_str().unwrap_or_default().to_owned();
    let input = format!("udp://127.0.0.1:{port}");
    let mut nodes = vec![
        NodeProcess::start("planner", &["--params-file", &pp], domain, &dir),
        // Tuned for the example ship, as the demo runs it.
        NodeProcess::start("track-controller", &["--params-file", &controller_params], domain, &dir),
        NodeProcess::start("deviation-alarm", &[], domain, &dir),
        NodeProcess::start("drift-estimator", &[], domain, &dir),
        NodeProcess::start("cg-reducer", &[], domain, &dir),
        NodeProcess::start("sensor-bridge", &["--input", &input], domain, &dir),
        NodeProcess::start("vessel-link", &[], domain, &dir),
    ];
    plans.wait_for(Duration::from_secs(30), |p| !p.is_empty());
    let scenario = dir.join("scenario.yaml").to_str().unwrap_or_default().to_owned();
    let mut sim = NodeProcess::start("vessel-sim", &["--scenario", &scenario], domain, &dir);
    let started = Instant::now();

    // Engage from shore; the approach checks refuse until the position is fresh.
    let shore = NodeProcess::start(
        "shore-post",
        &["--post-id", "voyage test", "--exec", "take; retry 30 mode track", "--stay", "--plain", "0"],
        domain,
        &dir,
    );
    let engaged = shore.wait_for_log("ok: mode track", 1, Duration::from_secs(45));
    assert!(engaged, "track control never engaged: {:?}\n{}", statuses.snapshot().last(), shore.log_plain());
    let engaged_at = started.elapsed().as_secs_f64();

    // Sail past the dropout (30–45 s of sim time) and 20 s beyond.
    let until = Duration::from_secs(65);
    let mut worst_xte: f64 = 0.0;
    let mut saw_dr = false;
    while started.elapsed() < until {
        std::thread::sleep(Duration::from_millis(500));
        if let Some(s) = statuses.snapshot().last() {
            assert_eq!(s.mode, ControlStatus::MODE_TRACK, "left track control at {:?}: {s:?}", started.elapsed());
            if s.track_valid {
                worst_xte = worst_xte.max(s.xte_m.abs());
            }
            saw_dr |= s.position_source == ControlStatus::POSITION_DEAD_RECKONING;
        }
        assert!(sim.alive(), "vessel-sim died:\n{}", sim.log_text());
    }
    let lists = alerts.snapshot();
    let last = statuses.snapshot().last().cloned().expect("status");
    println!(
        "voyage: engaged {engaged_at:.0} s after the start, worst |XTE| {worst_xte:.1} m, final XTE {:+.1} m, \
         drift correction {:+.2}°, feed-forward {:+.2}°",
        last.xte_m,
        last.drift_correction_rad.to_degrees(),
        last.feed_forward_rad.to_degrees()
    );
    assert!(worst_xte < 50.0, "the CG left the 50 m corridor: {worst_xte:.1} m");
    assert!(saw_dr, "no dead reckoning reported during the GNSS dropout");
    assert_eq!(last.position_source, ControlStatus::POSITION_GNSS, "GNSS not regained: {last:?}");
    assert!(ever(&lists, "position_lost") && ever(&lists, "dead_reckoning"), "dropout alerts missing");
    assert!(!active(&lists, "position_lost") && !active(&lists, "dead_reckoning"), "dropout alerts not rectified");
    assert!(!ever(&lists, "track_control"), "the controller fell back: {:?}", lists.last());
    let orders: Vec<RudderOrder> = rudders.snapshot();
    assert!(orders.len() > 200, "{} rudder orders", orders.len());
    for w in orders.windows(2) {
        let o = &w[1];
        assert!(o.rudder_rad.is_finite() && o.rudder_rad.abs() <= o.rudder_limit_rad + 1e-9, "{o:?}");
        let dt = o.header.stamp.seconds_since(w[0].header.stamp).max(0.0);
        assert!((o.rudder_rad - w[0].rudder_rad).abs() <= o.rudder_rate_limit_radps * (dt + 0.05) + 1e-9, "{w:?}");
    }

    // The bag holds the voyage.
    sim.stop(Duration::from_secs(5));
    recorder.stop(Duration::from_secs(10));
    let (status, info, err) = run_to_exit("vessel-bag", &["info", &bag], &[], Duration::from_secs(20));
    assert_eq!(status.and_then(|s| s.code()), Some(0), "vessel-bag info: {info}{err}");
    for topic in
        ["/usv/nav/cg", "/usv/control/rudder_order", "/usv/control/status", "/usv/alarms/state", "/usv/sensors/nmea"]
    {
        let key = format!("Topic: {topic} |");
        let line = info.lines().find(|l| l.contains(&key)).unwrap_or_else(|| panic!("{topic} not in the bag:\n{info}"));
        let count: u64 = line
            .split("Count: ")
            .nth(1)
            .and_then(|r| r.split(|c: char| !c.is_ascii_digit()).next())
            .and_then(|n| n.parse().ok())
            .unwrap_or(0);
        assert!(count > 0, "{topic} empty in the bag: {line}");
    }
    for n in &mut nodes {
        assert!(n.alive(), "a node died:\n{}", n.log_text());
    }
}
