//! The loop around the plan on real DDS, every node its own process: sensor
//! bridge, CG reducer, drift estimator, planner, track controller and
//! deviation alarm. A scripted ship sails the planned leg 40 m to starboard of
//! it (NMEA over UDP into the bridge); track control is engaged on
//! control/command (the controller's own input). The controller must steer back to port with XTE, lag and
//! the next wheel-over in control/status, the alarm must raise the XTE alarm
//! with the same XTE (one function, one sign); when the GNSS goes silent the
//! controller must dead-reckon and the alarm must raise position lost; a stop
//! from the shore post (`shore-post --exec`, through vessel-link) must bring
//! the rudder back amidships, and a track command for another plan must be
//! refused by the controller, the reason shown on shore.

use std::net::UdpSocket;
use std::time::{Duration, Instant};
use usv_msgs::topics;
use usv_msgs::usv::{AlertList, ControlCommand, ControlStatus, HeadingOrder, RudderOrder, TrackDeviation, Trajectory};
use usv_nav_tests::*;
use usv_navmath::angle::ssa;
use usv_navmath::rhumb::rhumb_direct;
use usv_navmath::{Ellipsoid, GeoPoint};

const KN: f64 = 1852.0 / 3600.0;
const OFFSET_M: f64 = 40.0;

fn nmea_lat(lat_deg: f64) -> String {
    let a = lat_deg.abs();
    format!("{:02}{:08.5},{}", a.trunc(), (a - a.trunc()) * 60.0, if lat_deg >= 0.0 { 'N' } else { 'S' })
}

fn nmea_lon(lon_deg: f64) -> String {
    let a = lon_deg.abs();
    format!("{:03}{:08.5},{}", a.trunc(), (a - a.trunc()) * 60.0, if lon_deg >= 0.0 { 'E' } else { 'W' })
}

fn utc(t: f64) -> String {
    let day = t.rem_euclid(86_400.0);
    format!("{:02}{:02}{:05.2}", (day / 3600.0) as u32, (day / 60.0) as u32 % 60, day % 60.0)
}

fn alert_state(lists: &[AlertList], id: &str) -> Option<u8> {
    lists.last().and_then(|l| l.alerts.iter().find(|a| a.id == id)).map(|a| a.state)
}

#[test]
fn five_nodes_close_the_loop_around_the_plan_with_orders_and_alerts() {
    let dir = test_dir("track_controller_node");
    let domain = unique_domain();
    let ell = Ellipsoid::WGS84;

    // Route: 12 km north, then 60° to starboard (slowing to 8 kn for the
    // braking at the end); 30 m limits (the XTE alarm at 40 m off).
    let (_, planner_params, _) = write_route_and_planner(
        &dir,
        GeoPoint::from_degrees(46.30, 30.90, 0.0),
        &[(0.0, 12_000.0, 15.5), (60.0, 12_000.0, 8.0)],
        30.0,
        "north-then-60",
    );

    let plans = Listener::start(topics::PLAN_TRAJECTORY, domain, "/usv");
    let statuses = Listener::start(topics::CONTROL_STATUS, domain, "/usv");
    let rudders = Listener::start(topics::CONTROL_RUDDER_ORDER, domain, "/usv");
    let headings = Listener::start(topics::CONTROL_HEADING_ORDER, domain, "/usv");
    let alerts = Listener::start(topics::ALARMS_STATE, domain, "/usv");
    let deviations = Listener::start(topics::ALARMS_DEVIATION, domain, "/usv");
    let shore = TestPublisher::start(topics::CONTROL_COMMAND, domain, "/usv");

    let port = free_udp_port();
    let input = format!("udp://127.0.0.1:{port}");
    let pp = planner_params.to_str().unwrap_or_default().to_owned();
    let mut nodes = vec![
        NodeProcess::start("planner", &["--params-file", &pp], domain, &dir),
        NodeProcess::start("track-controller", &[], domain, &dir),
        NodeProcess::start("deviation-alarm", &[], domain, &dir),
        NodeProcess::start("drift-estimator", &[], domain, &dir),
        NodeProcess::start("cg-reducer", &[], domain, &dir),
        NodeProcess::start("sensor-bridge", &["--input", &input], domain, &dir),
        NodeProcess::start("vessel-link", &[], domain, &dir),
    ];

    let plan_msg: Trajectory = plans
        .wait_for(Duration::from_secs(30), |p| !p.is_empty())
        .last()
        .cloned()
        .expect("the planner published no plan");
    let plan = usv_plan::Plan::from_msg(&ell, &plan_msg).expect("a plan the controller can follow");
    let speed = plan_msg.segments[0].points[0].speed_mps;
    assert!((speed - 15.5 * KN).abs() < 0.05, "planned speed {speed}");

    // The scripted ship: on the plan point for the present time, OFFSET_M to starboard (east), heading 000.
    let tx = UdpSocket::bind("127.0.0.1:0").expect("udp");
    let send = |with_gnss: bool| {
        let now = usv_node::clock::now();
        let tau = now.seconds_since(plan_msg.start_time).max(0.0);
        let on_plan = plan.at(&ell, tau).expect("plan point").pos;
        let p = rhumb_direct(&ell, &on_plan, std::f64::consts::FRAC_PI_2, OFFSET_M).expect("offset");
        let t = now.as_secs_f64();
        let mut lines = vec![
            nmea("HEHDT,000.0,T"),
            nmea("TIROT,0.0,A"),
            nmea(&format!("VWVHW,000.0,T,,M,{:.2},N,{:.2},K", speed / KN, speed * 3.6)),
        ];
        if with_gnss {
            let (lat, lon) = (nmea_lat(p.lat_rad.to_degrees()), nmea_lon(p.lon_rad.to_degrees()));
            lines.push(nmea(&format!("GPGGA,{},{lat},{lon},1,12,0.7,5.0,M,30.0,M,,", utc(t))));
            lines.push(nmea(&format!("GPRMC,{},A,{lat},{lon},{:.2},0.0,131226,,,A", utc(t), speed / KN)));
        }
        for l in lines {
            let _ = tx.send_to(format!("{l}\r\n").as_bytes(), ("127.0.0.1", port));
        }
    };
    let run = |seconds: f64, with_gnss: bool, until: &dyn Fn() -> bool| {
        let start = Instant::now();
        while start.elapsed().as_secs_f64() < seconds {
            send(with_gnss);
            std::thread::sleep(Duration::from_millis(200));
            if until() {
                return true;
            }
        }
        false
    };

    // Wait for the controller to see the position, then engage track control from shore.
    let has_position = || {
        statuses.snapshot().last().is_some_and(|s: &ControlStatus| s.position_source == ControlStatus::POSITION_GNSS)
    };
    assert!(
        run(30.0, true, &has_position),
        "the controller never reported a GNSS position: {:?}",
        statuses.snapshot().last()
    );
    let engage = ControlCommand {
        post_id: "shore post test".into(),
        mode: ControlCommand::MODE_TRACK,
        heading_rad: f64::NAN,
        plan_id: "north-then-60".into(),
        plan_revision: plan_msg.revision,
        ..ControlCommand::default()
    };
    let in_track = || statuses.snapshot().last().is_some_and(|s| s.mode == ControlStatus::MODE_TRACK);
    let mut engaged = false;
    for _ in 0..10 {
        shore.publish(engage.clone());
        if run(2.0, true, &in_track) {
            engaged = true;
            break;
        }
    }
    assert!(engaged, "track control not engaged: {:?}", statuses.snapshot().last());

    // Steering back to port, and the alarm agrees about the XTE.
    let xte_alarm = || alert_state(&alerts.snapshot(), "xte").is_some();
    run(10.0, true, &|| false);
    assert!(run(20.0, true, &xte_alarm), "no XTE alert on alarms/state");
    let s = statuses.snapshot().last().cloned().expect("status");
    assert_eq!(s.mode, ControlStatus::MODE_TRACK, "{s:?}");
    assert_eq!(s.commanded_by, "shore post test");
    assert_eq!((s.plan_id.as_str(), s.plan_revision), ("north-then-60", plan_msg.revision));
    assert!(s.track_valid && s.segment_kind == 0, "{s:?}");
    assert!((s.xte_m - OFFSET_M).abs() < 3.0, "status XTE {} m, ship {OFFSET_M} m to starboard", s.xte_m);
    assert!(s.cross_track_correction_rad < 0.0, "{s:?}");
    assert!(s.distance_to_wheel_over_m > 0.0 && s.time_to_wheel_over_s > 0.0, "{s:?}");
    assert!(s.time_ahead_s.abs() < 5.0, "the ship keeps the plan's time: {}", s.time_ahead_s);
    let d: TrackDeviation = deviations.snapshot().last().cloned().expect("alarms/deviation");
    assert!(d.track_valid);
    assert!((d.xte_m - s.xte_m).abs() < 1.0, "alarm XTE {} vs controller XTE {}", d.xte_m, s.xte_m);
    assert!((d.distance_m - OFFSET_M).abs() < 5.0, "seed 001 displacement {} m", d.distance_m);
    let h: HeadingOrder = headings.snapshot().last().cloned().expect("heading order");
    assert!(
        h.valid && ssa(h.heading_rad) < -0.01,
        "heading order {}° should be to port of 000°",
        h.heading_rad.to_degrees()
    );
    let r: Vec<RudderOrder> = rudders.snapshot();
    let last_r = r.last().expect("rudder orders").rudder_rad;
    assert!(last_r < 0.0, "port rudder expected, got {}°", last_r.to_degrees());
    for o in &r {
        assert!(o.rudder_rad.is_finite() && o.rudder_rad.abs() <= o.rudder_limit_rad + 1e-9, "{o:?}");
    }
    for w in r.windows(2) {
        let dt = w[1].header.stamp.seconds_since(w[0].header.stamp).max(0.0);
        assert!(
            (w[1].rudder_rad - w[0].rudder_rad).abs() <= w[1].rudder_rate_limit_radps * (dt + 0.05) + 1e-9,
            "rudder jump {:?} → {:?}",
            w[0],
            w[1]
        );
    }

    // GNSS silent: dead reckoning in the controller, position lost in the alarm.
    let dr = || statuses.snapshot().last().is_some_and(|s| s.position_source == ControlStatus::POSITION_DEAD_RECKONING);
    assert!(run(15.0, false, &dr), "no dead reckoning: {:?}", statuses.snapshot().last());
    assert!(run(15.0, false, &|| alert_state(&alerts.snapshot(), "position_lost").is_some()), "no position_lost alert");
    assert!(
        run(10.0, false, &|| alert_state(&alerts.snapshot(), "dead_reckoning").is_some()),
        "the alarm did not raise dead_reckoning from control/status"
    );
    assert_eq!(statuses.snapshot().last().map(|s| s.mode), Some(ControlStatus::MODE_TRACK), "DR keeps track control");

    // Stop from the shore post: it takes command and orders stop, through vessel-link.
    let shore_post = |script: &str| {
        let domain = domain.to_string();
        let script = script.to_owned();
        std::thread::spawn(move || {
            let args = ["--post-id", "shore post test", "--exec", &script];
            run_to_exit("shore-post", &args, &[("ROS_DOMAIN_ID", domain.as_str())], Duration::from_secs(60))
        })
    };
    let stopping = shore_post("take; mode stop");
    while !stopping.is_finished() {
        send(true);
        std::thread::sleep(Duration::from_millis(200));
    }
    let (status, out, err) = stopping.join().expect("shore-post thread");
    assert_eq!(status.and_then(|s| s.code()), Some(0), "shore-post take; mode stop: {out}{err}");
    assert!(out.contains("ok: take command: shore post test holds command"), "{out}");
    assert!(out.contains("ok: mode stop: stop by shore post test"), "{out}");
    let stopped =
        || rudders.snapshot().last().is_some_and(|r| r.mode == ControlStatus::MODE_STOP && r.rudder_rad == 0.0);
    assert!(run(15.0, true, &stopped), "rudder not amidships after stop: {:?}", rudders.snapshot().last());

    // Track on a plan other than the one in force: vessel-link passes it on
    // (the post holds command: a new process of the same post, whose
    // sequences start again), the controller refuses it, the post says why.
    let refusing = shore_post("mode track some-other-plan");
    while !refusing.is_finished() {
        send(true);
        std::thread::sleep(Duration::from_millis(200));
    }
    let (status, out, err) = refusing.join().expect("shore-post thread");
    assert_eq!(status.and_then(|s| s.code()), Some(1), "shore-post mode track: {out}{err}");
    assert!(out.contains("refused by the track controller: track refused") && out.contains("some-other-plan"), "{out}");
    for s in statuses.snapshot() {
        assert!(non_finite_fields(&s).is_empty(), "{s:?}");
    }
    for n in &mut nodes {
        assert!(n.alive(), "a node died:\n{}", n.log_text());
    }
}
