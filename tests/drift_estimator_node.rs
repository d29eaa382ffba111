//! The current estimate end to end on real DDS: scripted sensors (heading
//! 000°, 10 kn through the water by the log, a current of 1 kn setting 090°
//! in the GNSS velocity) go through the sensor bridge and the CG reducer to
//! the drift estimator, which must find the current; when the log falls
//! silent, it must say the current is no longer observable.

use std::net::UdpSocket;
use std::time::{Duration, Instant};
use usv_msgs::topics;
use usv_msgs::usv::CurrentEstimate;
use usv_nav_tests::*;

const KN: f64 = 1852.0 / 3600.0;

fn utc(t: f64) -> String {
    format!("{:02}{:02}{:05.2}", (t / 3600.0) as u32 % 24, (t / 60.0) as u32 % 60, t % 60.0)
}

#[test]
fn scripted_sensors_give_the_current_and_a_silent_log_makes_it_unobservable() {
    let dir = test_dir("drift_estimator_node");
    let domain = unique_domain();
    let port = 20000 + domain * 10 + 5;
    let estimates = Listener::start(topics::NAV_DRIFT, domain, "/usv");
    let _estimator = NodeProcess::start("drift-estimator", &[], domain, &dir);
    let _reducer = NodeProcess::start("cg-reducer", &[], domain, &dir);
    let input = format!("udp://127.0.0.1:{port}");
    let _bridge = NodeProcess::start("sensor-bridge", &["--input", &input], domain, &dir);
    let tx = UdpSocket::bind("127.0.0.1:0").expect("udp");

    // Ground velocity = water velocity (10 kn north) + current (1 kn east).
    let (vn, ve) = (10.0 * KN, 1.0 * KN);
    let sog_kn = (vn * vn + ve * ve).sqrt() / KN;
    let cog_deg = ve.atan2(vn).to_degrees();
    let send_cycle = |i: usize, with_log: bool| {
        let t = 36_000.0 + i as f64 * 0.2;
        let lat_min = 10.0 + i as f64 * 0.2 * vn / 1852.0;
        let mut lines = vec![nmea("HEHDT,000.0,T"), nmea("TIROT,0.0,A")];
        if with_log {
            lines.push(nmea("VWVHW,000.0,T,,M,10.00,N,18.52,K"));
        }
        lines.push(nmea(&format!(
            "GPGGA,{},4610.{:06.0},N,03040.0000,E,1,10,0.8,5.0,M,30.0,M,,",
            utc(t),
            lat_min * 1e4 - 100_000.0
        )));
        lines.push(nmea(&format!(
            "GPRMC,{},A,4610.{:06.0},N,03040.0000,E,{sog_kn:.3},{cog_deg:.2},131226,,,A",
            utc(t),
            lat_min * 1e4 - 100_000.0
        )));
        for l in lines {
            let _ = tx.send_to(format!("{l}\r\n").as_bytes(), ("127.0.0.1", port));
        }
    };

    // With the log: the current becomes observable and converges.
    let start = Instant::now();
    let mut i = 0;
    while start.elapsed() < Duration::from_secs(40) {
        send_cycle(i, true);
        i += 1;
        std::thread::sleep(Duration::from_millis(200));
        let snap = estimates.snapshot();
        if snap.iter().rev().take(5).filter(|e| e.observable).count() == 5 && i > 50 {
            break;
        }
    }
    let last: CurrentEstimate = estimates.snapshot().last().cloned().expect("no nav/drift arrived");
    assert!(last.initialised && last.observable, "{last:?}");
    let err_n = last.current_north_mps - 0.0;
    let err_e = last.current_east_mps - ve;
    let sigma = last.drift_sigma_mps;
    assert!(
        err_n.hypot(err_e) < 3.0 * sigma + 0.05,
        "current estimate {:.3} N {:.3} E m/s (±{sigma:.3}) vs the true 0 N {ve:.3} E",
        last.current_north_mps,
        last.current_east_mps
    );
    assert!((last.set_rad.to_degrees() - 90.0).abs() < 10.0, "set {}°", last.set_rad.to_degrees());
    assert!(last.drift_angle_valid && (last.drift_angle_rad.to_degrees() - cog_deg).abs() < 0.5);
    for e in estimates.snapshot() {
        assert!(non_finite_fields(&e).is_empty(), "non-finite field in {e:?}");
    }

    // The log falls silent: the current is no longer observable.
    let before = estimates.count();
    let silent = Instant::now();
    while silent.elapsed() < Duration::from_secs(15) {
        send_cycle(i, false);
        i += 1;
        std::thread::sleep(Duration::from_millis(200));
        if estimates.snapshot().iter().skip(before).any(|e| !e.observable) {
            break;
        }
    }
    // A few more cycles, so that the uncertainty has time to grow.
    for _ in 0..10 {
        send_cycle(i, false);
        i += 1;
        std::thread::sleep(Duration::from_millis(200));
    }
    let all = estimates.snapshot();
    let first = before
        + all[before..]
            .iter()
            .position(|e| !e.observable)
            .expect("the estimator kept claiming an observable current without a log");
    let held: Vec<&CurrentEstimate> = all[first..].iter().take_while(|e| !e.observable).collect();
    assert!(held.len() >= 5, "the estimate must stay unobservable while the log is silent");
    for w in held.windows(2) {
        assert!(w[1].drift_sigma_mps >= w[0].drift_sigma_mps, "the uncertainty must not shrink without a log");
    }
    let (from, to) = (all[first - 1].drift_sigma_mps, held.last().map_or(0.0, |e| e.drift_sigma_mps));
    assert!(to > from, "the uncertainty did not grow without a log: {from} -> {to}");
}
