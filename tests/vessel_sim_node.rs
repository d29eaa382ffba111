//! The simulated ship end to end on real DDS, every node its own process:
//! `vessel-sim` (the example container ship from the planner's ship file,
//! calm water, straight ahead at 16 kn, steered by control/rudder_order)
//! sends its NMEA over UDP to `sensor-bridge`, `cg-reducer` turns it into
//! nav/cg. A test publisher orders 10° starboard rudder on
//! control/rudder_order. nav/cg must arrive and move at the scenario's
//! speed, the heading must increase (a turn to starboard) at the rate this
//! ship turns, the simulator must report the order fresh and the rudder at
//! 10° on /diagnostics, and the scheduled GNSS dropout must make
//! sensors/health report the GNSS fix stale and nav/cg stop.
//!
//! A second test runs the binary alone: it paces in real time, sends one
//! sentence per datagram, stops by itself at `--duration`, prints its
//! example scenario, and refuses a bad scenario naming the file and key.

use std::net::UdpSocket;
use std::time::{Duration, Instant};
use usv_msgs::diagnostic_msgs::DiagnosticArray;
use usv_msgs::topics;
use usv_msgs::usv::{CgState, RudderOrder, SensorHealth};
use usv_nav_tests::*;
use usv_navmath::angle::ssa;
use usv_navmath::geodetic::ned_between;
use usv_navmath::{Ellipsoid, GeoPoint};

const KN: f64 = 1852.0 / 3600.0;
const SPEED_KN: f64 = 16.0;
const D: f64 = std::f64::consts::PI / 180.0;
/// The scheduled GNSS dropout (simulation time).
const DROPOUT_AT_S: f64 = 20.0;
const DROPOUT_S: f64 = 5.0;

fn position(c: &CgState) -> GeoPoint {
    GeoPoint::new(c.latitude_rad, c.longitude_rad, 0.0)
}

fn gnss_fix_stale(h: &SensorHealth) -> Option<bool> {
    h.streams.iter().find(|s| s.name == topics::SENSORS_GNSS_FIX.name).map(|s| s.stale)
}

#[test]
fn the_simulated_ship_answers_the_rudder_through_bridge_and_reducer_and_its_gnss_drops_out() {
    let dir = test_dir("vessel_sim_node");
    let domain = unique_domain();
    let port = free_udp_port();
    let ship = repo_root().join("nodes/planner/engine/ships/example_container_2100teu.yaml");
    let scenario = dir.join("scenario.yaml");
    std::fs::write(
        &scenario,
        format!(
            "ship_file: {}\ndraught_m: 10.0\n\
             start: {{lat_deg: 46.30, lon_deg: 30.90, heading_deg: 0.0, speed_kn: {SPEED_KN}}}\n\
             noise: {{gnss_horizontal_m: 0.3, gnss_correlation_s: 0, heading_deg: 0.05}}\n\
             steering: rudder_order\n\
             faults: [{{at_s: {DROPOUT_AT_S}, duration_s: {DROPOUT_S}, kind: gnss_dropout}}]\n\
             duration_s: 60\nseed: 3\noutput: udp://127.0.0.1:{port}\n",
            ship.display()
        ),
    )
    .expect("scenario");
    let bridge_params = dir.join("sensor_bridge.yaml");
    std::fs::write(&bridge_params, "sensor_bridge:\n  ros__parameters:\n    health:\n      stale_time_s: 1.0\n")
        .expect("bridge params");

    let cgs = Listener::start(topics::NAV_CG, domain, "/usv");
    let health = Listener::start(topics::SENSORS_HEALTH, domain, "/usv");
    let diagnostics = Listener::start(topics::DIAGNOSTICS, domain, "/usv");
    let orders = TestPublisher::start(topics::CONTROL_RUDDER_ORDER, domain, "/usv");

    let input = format!("udp://127.0.0.1:{port}");
    let bp = bridge_params.to_str().unwrap_or_default().to_owned();
    let sc = scenario.to_str().unwrap_or_default().to_owned();
    let mut nodes = vec![
        NodeProcess::start("sensor-bridge", &["--params-file", &bp, "--input", &input], domain, &dir),
        NodeProcess::start("cg-reducer", &[], domain, &dir),
    ];
    // Simulation time 0 is now, or up to a second later (the simulator
    // starts on a whole second of UTC): the waits below allow for that.
    let sim_start = Instant::now();
    nodes.push(NodeProcess::start("vessel-sim", &["--scenario", &sc], domain, &dir));
    let sim_time = || sim_start.elapsed().as_secs_f64();

    // The track controller's order: 10° starboard, at its 5 Hz, from the start.
    let order = RudderOrder { rudder_rad: 10.0 * D, rudder_limit_rad: 20.0 * D, ..RudderOrder::default() };
    let steer_until = |t_s: f64, done: &dyn Fn() -> bool| {
        while sim_time() < t_s {
            orders.publish(order.clone());
            if done() {
                return true;
            }
            std::thread::sleep(Duration::from_millis(200));
        }
        done()
    };

    // nav/cg arrives.
    assert!(steer_until(15.0, &|| cgs.count() >= 10), "no nav/cg from the simulated ship");

    // Straight at the scenario speed while the rudder is only starting to bite (the first 6 s of fixes).
    steer_until(sim_time() + 6.0, &|| false);
    let first: Vec<CgState> = cgs.snapshot();
    let (a, b) = (&first[0], &first[first.len() - 1]);
    let run_m = ned_between(&Ellipsoid::WGS84, &position(a), &position(b));
    let run_m = run_m.x.hypot(run_m.y);
    // By the GNSS epochs (one nav/cg per GGA, 5 Hz; seq counts them), and by
    // the receive stamps (which carry the pacing's jitter on a loaded machine).
    let epochs_s = f64::from(b.seq - a.seq) * 0.2;
    let stamps_s = b.header.stamp.seconds_since(a.header.stamp);
    let (by_epochs_kn, by_stamps_kn) = (run_m / epochs_s / KN, run_m / stamps_s / KN);
    println!(
        "straight: {by_epochs_kn:.2} kn over {epochs_s:.1} s of GNSS epochs ({by_stamps_kn:.2} kn by receive time, \
         {} fixes), scenario {SPEED_KN} kn",
        first.len()
    );
    assert!(epochs_s > 4.0 && (by_epochs_kn - SPEED_KN).abs() < 0.4, "{by_epochs_kn:.2} kn, scenario {SPEED_KN} kn");
    assert!((by_stamps_kn - SPEED_KN).abs() < 1.5, "paced at {by_stamps_kn:.2} kn of receive time");
    // The reducer publishes from the first GGA; the first RMC/VTG of the
    // simulator's epoch may come a datagram later, so the very first fixes
    // may carry no velocity yet (seen on CI: seq 0). After that, every one does.
    let no_velocity_yet = first.iter().take_while(|c| !c.velocity_valid).count();
    assert!(no_velocity_yet <= 2, "{no_velocity_yet} fixes without velocity at the start: {:?}", first[0]);
    for c in &first[no_velocity_yet..] {
        assert!(c.velocity_valid && (c.speed_over_ground_mps / KN - SPEED_KN).abs() < 0.5, "SOG {c:?}");
        assert!(ssa(c.course_over_ground_rad).abs() < 2.0 * D, "COG {}°", c.course_over_ground_rad / D);
    }

    // Turning to starboard: by 18 s the ship has turned by degrees, at the
    // rate this ship turns under 10° (tests/steering.rs of vessel-sim: 1.9°
    // and 0.24°/s at 20 s without noise; the steady rate is 0.65°/s).
    steer_until(18.0, &|| false);
    let all: Vec<CgState> = cgs.snapshot();
    let last = all.last().cloned().expect("nav/cg");
    let turned_deg = ssa(last.heading_rad - a.heading_rad) / D;
    assert!(turned_deg > 0.5 && turned_deg < 6.0, "turned {turned_deg:.2}° to starboard by t = 18 s");
    assert!(last.rate_of_turn_valid, "{last:?}");
    let rot_deg_s = last.rate_of_turn_radps / D;
    println!("turning: {turned_deg:.2}° to starboard by t = 18 s, rate of turn {rot_deg_s:.3}°/s on nav/cg");
    assert!(rot_deg_s > 0.05 && rot_deg_s < 0.65, "rate of turn {rot_deg_s:.3}°/s");
    // The heading increases monotonically, but for the gyro's noise.
    let mut max_heading = ssa(a.heading_rad);
    for c in &all {
        assert!(ssa(c.heading_rad) > max_heading - 0.3 * D, "heading went back to port: {c:?}");
        max_heading = max_heading.max(ssa(c.heading_rad));
    }

    // The simulator says it follows the order.
    let sim_status = || diag_statuses(&diagnostics.snapshot(), "vessel_sim: simulation").last().cloned();
    let s = sim_status().expect("no /diagnostics of vessel_sim");
    assert_eq!(diag_value(&s, "order_state"), Some("fresh"), "{s:?}");
    assert_eq!(diag_value(&s, "steering"), Some("rudder_order"));
    let rudder_deg: f64 = diag_value(&s, "rudder_deg").and_then(|v| v.parse().ok()).unwrap_or(f64::NAN);
    assert!((rudder_deg - 10.0).abs() < 0.05, "rudder {rudder_deg}°");
    assert_eq!(diag_value(&s, "faults_active"), Some("none"));

    // The GNSS dropout: sensors/health says the fix is stale, nav/cg stops,
    // and the simulator reports the fault.
    let health_before = health.count();
    let stale = steer_until(DROPOUT_AT_S + 5.5, &|| {
        health.snapshot().iter().skip(health_before).any(|h| gnss_fix_stale(h) == Some(true))
    });
    assert!(stale, "sensors/health never said the GNSS fix is stale: {:?}", health.snapshot().last());
    let cg_during = cgs.count();
    steer_until(DROPOUT_AT_S + DROPOUT_S - 0.5, &|| false);
    assert_eq!(cgs.count(), cg_during, "nav/cg went on without GNSS");
    let s = sim_status().expect("vessel_sim /diagnostics");
    assert_eq!(diag_value(&s, "faults_active"), Some("gnss_dropout"), "{s:?}");
    assert_eq!(s.level, usv_msgs::diagnostic_msgs::DiagnosticStatus::WARN);

    // And back after it.
    assert!(steer_until(DROPOUT_AT_S + DROPOUT_S + 5.0, &|| cgs.count() > cg_during + 5), "nav/cg did not come back");
    let h: Vec<SensorHealth> = health.snapshot();
    assert_eq!(h.last().and_then(gnss_fix_stale), Some(false), "{:?}", h.last());
    let arrays: Vec<DiagnosticArray> = diagnostics.snapshot();
    assert!(!arrays.is_empty());
    for c in cgs.snapshot() {
        assert!(non_finite_fields(&c).is_empty(), "{c:?}");
    }
    for n in &mut nodes {
        assert!(n.alive(), "{} died:\n{}", n.name, n.log_text());
    }
}

#[test]
fn the_binary_paces_in_real_time_sends_a_sentence_per_datagram_and_stops_at_its_duration() {
    let dir = test_dir("vessel_sim_cli");
    let rx = UdpSocket::bind("127.0.0.1:0").expect("udp");
    rx.set_read_timeout(Some(Duration::from_millis(200))).expect("timeout");
    let port = rx.local_addr().map(|a| a.port()).expect("port");
    let calm = repo_root().join("launch-scripts/scenarios/calm.yaml");
    let output = format!("udp://127.0.0.1:{port}");
    let args = ["--scenario", calm.to_str().unwrap_or_default(), "--output", &output, "--duration", "3"];
    let mut sim = NodeProcess::start("vessel-sim", &args, unique_domain(), &dir);
    let started = Instant::now();
    let mut datagrams: Vec<(f64, String)> = Vec::new();
    let mut buf = [0u8; 2048];
    while sim.alive() && started.elapsed() < Duration::from_secs(15) {
        if let Ok(n) = rx.recv(&mut buf) {
            datagrams.push((started.elapsed().as_secs_f64(), String::from_utf8_lossy(&buf[..n]).into_owned()));
        }
    }
    let ran_s = started.elapsed().as_secs_f64();
    assert!(!sim.alive(), "vessel-sim did not stop at --duration 3");
    assert_eq!(sim.stop(Duration::from_secs(1)).and_then(|s| s.code()), Some(0), "{}", sim.log_text());
    // One sentence per datagram, CR/LF terminated, checksum right.
    for (_, d) in &datagrams {
        let line = d.strip_suffix("\r\n").unwrap_or_else(|| panic!("no CR/LF: {d:?}"));
        assert!(!line.contains('\n') && line.starts_with('$'), "{d:?}");
        let (body, sum) = line[1..].split_once('*').unwrap_or_else(|| panic!("no checksum: {line}"));
        assert_eq!(nmea(body), line);
        assert_eq!(sum.len(), 2);
    }
    let gga: Vec<f64> = datagrams.iter().filter(|(_, d)| d.starts_with("$GPGGA")).map(|(t, _)| *t).collect();
    // 5 Hz for 3 s of simulation, epochs 0 … 3 s; real time, not as fast as possible.
    println!(
        "{} datagrams, {} GGA over {:.2} s; process ran {ran_s:.2} s",
        datagrams.len(),
        gga.len(),
        gga.last().unwrap_or(&0.0) - gga.first().unwrap_or(&0.0)
    );
    assert!((14..=16).contains(&gga.len()), "{} GGA", gga.len());
    let span = gga.last().unwrap_or(&0.0) - gga.first().unwrap_or(&0.0);
    assert!((2.5..3.5).contains(&span), "GGA over {span:.2} s of real time");

    // --print-example prints a scenario that loads (with the ship it names) …
    let (status, example, _) = run_to_exit("vessel-sim", &["--print-example"], &[], Duration::from_secs(10));
    assert_eq!(status.and_then(|s| s.code()), Some(0));
    assert!(example.contains("faults:") && example.contains("rates_hz:"), "{example}");
    // … and a misspelt key stops the simulator at start, naming file and key.
    let bad = dir.join("bad.yaml");
    std::fs::write(&bad, example.replace("drift_kn: 0.8", "drift_knots: 0.8")).expect("bad scenario");
    let (status, _, err) =
        run_to_exit("vessel-sim", &["--scenario", bad.to_str().unwrap_or_default()], &[], Duration::from_secs(10));
    assert_eq!(status.and_then(|s| s.code()), Some(1), "{err}");
    assert!(err.contains("bad.yaml") && err.contains("current") && err.contains("drift_knots"), "{err}");
}
