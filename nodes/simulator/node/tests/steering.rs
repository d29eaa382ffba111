//! Orders as a steering gear and an autopilot take them, and the
//! simulator's bookkeeping: stale orders held, bad orders ignored, the
//! autopilot on control/heading_order, catch-up after a stall, the end of
//! the scenario, determinism.

mod common;

use common::*;
use usv_msgs::usv::HeadingOrder;
use usv_navmath::angle::ssa;
use vessel_sim::SimInputs;
use vessel_sim::steering::OrderState;

const D: f64 = std::f64::consts::PI / 180.0;

fn mariner(extra: &str) -> String {
    format!("ship: mariner\nstart: {{lat_deg: 46.3, lon_deg: 30.9, heading_deg: 0, speed_kn: 15}}\n{NO_NOISE}{extra}")
}

fn orders(rads: &[f64]) -> SimInputs {
    SimInputs { rudder_orders: rads.iter().map(|&r| rudder(r)).collect(), ..SimInputs::default() }
}

#[test]
fn the_gear_follows_the_last_valid_order_at_its_rate_and_holds_a_stale_one() {
    let mut sim = simulator(&mariner("order_timeout_s: 2.0\n"));
    let s = step(&mut sim, &SimInputs::default(), 0.0).status;
    assert_eq!((s.order_state, s.rudder_order_rad), (OrderState::None, 0.0));
    // Two orders in one cycle: the last one counts.
    let o = step(&mut sim, &orders(&[-5.0 * D, 10.0 * D]), 0.1);
    assert_eq!(o.status.rudder_order_rad, 10.0 * D);
    assert_eq!(o.status.order_state, OrderState::Fresh);
    // The Mariner's gear: 5°/s, then a 1 s lag: 10° is reached in a few seconds, not at once.
    assert!(o.truth.rudder_rad > 0.0 && o.truth.rudder_rad <= 0.5 * D + 1e-12, "{}", o.truth.rudder_rad);
    let o = (2..=19).map(|n| step(&mut sim, &SimInputs::default(), n as f64 * 0.1)).last();
    let o = o.unwrap_or_else(|| panic!("no step"));
    assert_eq!(o.status.order_state, OrderState::Fresh, "1.8 s old");
    let o = step(&mut sim, &SimInputs::default(), 2.2);
    assert_eq!(o.status.order_state, OrderState::Stale, "2.1 s old");
    assert!((o.status.order_age_s.unwrap_or(0.0) - 2.1).abs() < 1e-9);
    let o = step(&mut sim, &SimInputs::default(), 8.0);
    assert_eq!(o.status.rudder_order_rad, 10.0 * D, "a stale order is held, not centred");
    assert!((o.truth.rudder_rad - 10.0 * D).abs() < 0.1 * D);
    // A fresh order ends the staleness.
    let o = step(&mut sim, &orders(&[0.0]), 8.1);
    assert_eq!((o.status.order_state, o.status.rudder_order_rad), (OrderState::Fresh, 0.0));
}

#[test]
fn nan_and_out_of_range_orders_are_ignored_and_counted() {
    let mut sim = simulator(&mariner(""));
    step(&mut sim, &orders(&[5.0 * D]), 0.1);
    let o = step(&mut sim, &orders(&[f64::NAN, 36.0 * D, f64::NEG_INFINITY, -40.0 * D]), 0.2);
    assert_eq!(o.status.rudder_order_rad, 5.0 * D);
    assert_eq!((o.status.orders_accepted, o.status.orders_rejected), (1, 4));
    // Hard over itself is an order.
    let o = step(&mut sim, &orders(&[-35.0 * D]), 0.3);
    assert_eq!(o.status.rudder_order_rad, -35.0 * D);
    // Heading orders are not obeyed when steering by rudder order.
    let h = HeadingOrder { valid: true, heading_rad: 1.0, rudder_limit_rad: 0.3, ..HeadingOrder::default() };
    let o = step(&mut sim, &SimInputs { heading_orders: vec![h], ..SimInputs::default() }, 0.4);
    assert_eq!((o.status.rudder_order_rad, o.status.orders_rejected), (-35.0 * D, 5));
}

#[test]
fn the_autopilot_turns_to_the_ordered_heading_and_holds_it() {
    let mut sim = simulator(&mariner("steering: heading_order\n"));
    let order =
        HeadingOrder { valid: true, heading_rad: 30.0 * D, rudder_limit_rad: 20.0 * D, ..HeadingOrder::default() };
    let mut max_heading = 0.0f64;
    let mut max_rudder = 0.0f64;
    for n in 0..=6000 {
        let t = n as f64 * 0.1;
        // At the track controller's 5 Hz.
        let inputs =
            SimInputs { heading_orders: if n % 2 == 0 { vec![order.clone()] } else { vec![] }, ..SimInputs::default() };
        let o = step(&mut sim, &inputs, t);
        max_heading = max_heading.max(ssa(o.truth.heading_rad));
        max_rudder = max_rudder.max(o.status.rudder_order_rad.abs());
        assert_eq!(o.status.order_state, OrderState::Fresh, "t = {t}");
        assert_eq!(o.status.heading_target_rad, Some(30.0 * D));
    }
    let h = ssa(sim.state().heading_rad);
    println!("autopilot 0° → 30°: after 600 s {:.2}°, overshoot {:.2}°", h / D, (max_heading - 30.0 * D) / D);
    assert!((h - 30.0 * D).abs() < 0.2 * D, "{}", h / D);
    assert!(max_heading < 33.0 * D, "overshoot {}°", max_heading / D - 30.0);
    assert!(max_rudder <= 20.0 * D + 1e-12, "the order's rudder limit");
    // Rudder orders are not obeyed by an autopilot ship; a not-valid heading order is not followed.
    let not_valid = HeadingOrder { valid: false, heading_rad: 300.0 * D, ..order.clone() };
    let o = step(&mut sim, &SimInputs { rudder_orders: vec![rudder(0.3)], heading_orders: vec![not_valid] }, 600.1);
    assert_eq!(o.status.heading_target_rad, Some(30.0 * D));
    assert_eq!(o.status.orders_rejected, 2);
}

#[test]
fn without_an_order_the_autopilot_holds_the_start_heading_and_reports_none() {
    let mut sim = simulator(&mariner("steering: heading_order\ncurrent: {set_deg: 90, drift_kn: 2}\n"));
    let outs = run(&mut sim, 120.0, None);
    let last = outs.last().map(|o| o.status.clone()).unwrap_or_else(|| panic!("no output"));
    assert_eq!(last.order_state, OrderState::None);
    assert!(ssa(sim.state().heading_rad).abs() < 0.5 * D);
}

#[test]
fn a_stall_skips_old_epochs_instead_of_sending_a_burst() {
    let mut sim = simulator(&mariner(""));
    step(&mut sim, &SimInputs::default(), 0.0);
    let o = step(&mut sim, &SimInputs::default(), 30.0);
    let hdt = o.lines.iter().filter(|l| kind(l) == "HDT").count();
    // The last MAX_CATCH_UP_S (1 s) of epochs, not 300.
    assert_eq!(hdt, 11, "{hdt}");
    assert!((o.truth.time_s - 30.0).abs() < 1e-12, "the ship itself is simulated all the way");
}

#[test]
fn the_scenario_ends_at_its_duration() {
    let mut sim = simulator(&mariner("duration_s: 5\n"));
    let outs = run(&mut sim, 5.0, None);
    assert!(outs.last().is_some_and(|o| o.status.finished));
    let o = step(&mut sim, &SimInputs::default(), 9.0);
    assert!(o.lines.is_empty() && o.status.finished && (o.truth.time_s - 5.0).abs() < 1e-12);
}

#[test]
fn the_same_seed_gives_the_same_run_and_another_seed_another() {
    let noisy = |seed: u64| {
        let text = "ship: mariner\nstart: {lat_deg: 46.3, lon_deg: 30.9, heading_deg: 0, speed_kn: 15}\n\
                    faults: [{at_s: 1, duration_s: 2, kind: garbage, lines_per_s: 10}]\n";
        let mut sim = simulator(&format!("{text}seed: {seed}\n"));
        run(&mut sim, 5.0, Some(0.1)).into_iter().flat_map(|o| o.lines).collect::<Vec<_>>()
    };
    assert_eq!(noisy(7), noisy(7));
    assert_ne!(noisy(7), noisy(8));
}

#[test]
fn the_example_ship_turns_to_starboard_under_10_degrees_at_a_plausible_rate() {
    // What the end-to-end test (tests/vessel_sim_node.rs) expects of the
    // example container ship at 16 kn.
    let text = "ship_file: ../../../planner/engine/ships/example_container_2100teu.yaml\ndraught_m: 10\n\
                start: {lat_deg: 46.3, lon_deg: 30.9, heading_deg: 0, speed_kn: 16}\n";
    let mut sim = simulator(&format!("{text}{NO_NOISE}"));
    let outs = run(&mut sim, 60.0, Some(10.0 * D));
    let at = |t: f64| outs.iter().find(|o| (o.truth.time_s - t).abs() < 1e-6).map(|o| o.truth);
    for t in [5.0, 10.0, 15.0, 20.0, 30.0, 60.0] {
        let s = at(t).unwrap_or_else(|| panic!("no state at {t}"));
        println!(
            "t = {t:>4} s: heading {:6.2}°, rate {:.3}°/s, speed {:.2} kn",
            s.heading_rad / D,
            s.yaw_rate_radps / D,
            s.surge_mps / usv_navmath::units::KNOT_MPS
        );
    }
    let s20 = at(20.0).unwrap_or_else(|| panic!("no state at 20 s"));
    assert!(s20.heading_rad > 1.0 * D && s20.heading_rad < 5.0 * D, "{}", s20.heading_rad / D);
    assert!(s20.yaw_rate_radps > 0.1 * D && s20.yaw_rate_radps < 0.5 * D, "{}", s20.yaw_rate_radps / D);
    let s60 = at(60.0).unwrap_or_else(|| panic!("no state at 60 s"));
    // The steady 10° rate at 16 kn: the ship file's 0.64°/s at 15.9 kn, scaled with the speed (0.65°/s).
    assert!(s60.yaw_rate_radps > 0.4 * D && s60.yaw_rate_radps < 0.7 * D, "{}", s60.yaw_rate_radps / D);
}
