//! Modes, commands, safe approach, bumpless changes, limits and losses, with
//! scripted inputs (no ship dynamics: the closed-loop tests are in
//! closed_loop.rs).

mod common;

use approx::assert_abs_diff_eq;
use common::*;
use proptest::prelude::*;
use track_controller_engine::{Input, Mode, OnHeadingLost, Params};
use usv_msgs::usv::{ControlCommand, ControlStatus, TrajectorySegment};
use usv_navmath::angle::ssa;
use usv_navmath::rhumb::rhumb_direct;
use usv_navmath::{Ellipsoid, GeoPoint};

const SPEED: f64 = 8.0;

/// A 12 km leg north, then a 60° turn to starboard onto a 12 km leg.
fn two_legs() -> usv_msgs::usv::Trajectory {
    planned(&[(0.0, 12_000.0), (60.0, 12_000.0)], SPEED, 30.0)
}

/// A point `along_m` north of the origin and `xte_m` east of it (on the first leg: + = starboard).
fn on_first_leg(along_m: f64, xte_m: f64) -> GeoPoint {
    let ell = Ellipsoid::WGS84;
    let p = rhumb_direct(&ell, &origin(), 0.0, along_m).unwrap();
    if xte_m == 0.0 {
        p
    } else {
        rhumb_direct(&ell, &p, xte_m.signum() * std::f64::consts::FRAC_PI_2, xte_m.abs()).unwrap()
    }
}

/// Feeds a fresh CG and gyro at `pos` with `heading_rad` at time `t`.
fn sense(e: &mut track_controller_engine::Engine, t: f64, pos: &GeoPoint, heading_rad: f64) {
    let at = time(t);
    assert!(feed(e, Input::Cg(Box::new(cg(at, pos, heading_rad, 0.0, heading_rad, SPEED))), t).rejected.is_empty());
    assert!(feed(e, Input::Heading(gyro(at, heading_rad, 0.0)), t).rejected.is_empty());
    assert!(feed(e, Input::WaterSpeed(log(at, SPEED, None)), t).rejected.is_empty());
}

fn engaged(params: Params, xte_m: f64) -> track_controller_engine::Engine {
    let mut e = engine(params);
    feed(&mut e, Input::Plan(Box::new(two_legs())), 0.0);
    sense(&mut e, 100.0, &on_first_leg(800.0, xte_m), 0.0);
    let o = feed(&mut e, Input::Command(command(ControlCommand::MODE_TRACK)), 100.0);
    assert_eq!(e.mode(), Mode::Track, "{:?}", o.events);
    e
}

#[test]
fn starts_stopped_with_the_rudder_amidships_and_no_heading_order() {
    let mut e = engine(Params::default());
    let o = feed(&mut e, Input::Tick, 0.0);
    assert_eq!(e.mode(), Mode::Stop);
    assert_eq!(o.rudder.as_ref().map(|r| r.rudder_rad), Some(0.0));
    assert_eq!(o.heading.as_ref().map(|h| h.valid), Some(false));
    let s = o.status.expect("status at the first tick");
    assert_eq!(s.mode, ControlStatus::MODE_STOP);
    assert_eq!(s.position_source, ControlStatus::POSITION_NONE);
}

#[test]
fn track_is_refused_until_the_approach_is_safe() {
    let mut e = engine(Params::default());
    let o = feed(&mut e, Input::Command(command(ControlCommand::MODE_TRACK)), 1.0);
    assert_eq!(e.mode(), Mode::Stop);
    assert!(e.mode_reason().contains("no plan"), "{}", e.mode_reason());
    assert!(o.events.iter().any(|t| t.contains("refused")), "{:?}", o.events);

    feed(&mut e, Input::Plan(Box::new(two_legs())), 2.0);
    feed(&mut e, Input::Command(command(ControlCommand::MODE_TRACK)), 3.0);
    assert!(e.mode_reason().contains("GNSS"), "{}", e.mode_reason());

    // 350 m off a leg whose approach limit is 200 m.
    sense(&mut e, 10.0, &on_first_leg(800.0, 350.0), 0.0);
    feed(&mut e, Input::Command(command(ControlCommand::MODE_TRACK)), 10.0);
    assert_eq!(e.mode(), Mode::Stop);
    assert!(e.mode_reason().contains("XTE"), "{}", e.mode_reason());

    // On the line but heading across it.
    sense(&mut e, 11.0, &on_first_leg(800.0, 0.0), 90f64.to_radians());
    feed(&mut e, Input::Command(command(ControlCommand::MODE_TRACK)), 11.0);
    assert!(e.mode_reason().contains("heading"), "{}", e.mode_reason());

    // Too close to the wheel-over point of the 60° turn.
    let turn = two_legs().turns[0].clone();
    let wo = GeoPoint::new(turn.wheel_over_latitude_rad, turn.wheel_over_longitude_rad, 0.0);
    let near = rhumb_direct(&Ellipsoid::WGS84, &wo, std::f64::consts::PI, 100.0).unwrap();
    sense(&mut e, 12.0, &near, 0.0);
    feed(&mut e, Input::Command(command(ControlCommand::MODE_TRACK)), 12.0);
    assert!(e.mode_reason().contains("wheel-over"), "{}", e.mode_reason());

    // A plan other than the approved one.
    sense(&mut e, 13.0, &on_first_leg(800.0, 20.0), 0.0);
    let mut c = command(ControlCommand::MODE_TRACK);
    c.plan_id = "test-plan".into();
    c.plan_revision = 7;
    feed(&mut e, Input::Command(c.clone()), 13.0);
    assert!(e.mode_reason().contains("approved"), "{}", e.mode_reason());

    c.plan_revision = 1;
    feed(&mut e, Input::Command(c), 13.0);
    assert_eq!(e.mode(), Mode::Track);
    assert_eq!(e.mode_reason(), "");
}

#[test]
fn status_tells_where_on_the_plan_the_ship_is_and_steers_back_to_port_when_to_starboard() {
    let mut e = engaged(Params::default(), 20.0);
    let o = feed(&mut e, Input::Tick, 100.2);
    let s = o.status.expect("status after the mode change");
    assert_eq!(s.mode, ControlStatus::MODE_TRACK);
    assert!(s.track_valid);
    assert_eq!(s.segment_kind, TrajectorySegment::KIND_LEG);
    assert_eq!(s.position_source, ControlStatus::POSITION_GNSS);
    assert_abs_diff_eq!(s.xte_m, 20.0, epsilon = 0.05);
    assert_abs_diff_eq!(s.along_track_m, 800.0, epsilon = 1.0);
    // 800 m at 8 m/s from the plan's start: the plan point now (t = 100.2 s) is 801.6 m on.
    assert_abs_diff_eq!(s.time_ahead_s, -0.2, epsilon = 0.2);
    let wo_along = s.along_track_m + s.distance_to_wheel_over_m;
    assert!(wo_along > 10_000.0 && wo_along < 12_000.0, "wheel-over {wo_along} m along");
    assert_abs_diff_eq!(s.time_to_wheel_over_s, s.distance_to_wheel_over_m / SPEED, epsilon = 1e-6);
    assert!(s.cross_track_correction_rad < 0.0, "to starboard of the line → steer to port");
    let h = o.heading.expect("heading order");
    assert!(h.valid);
    assert!(ssa(h.heading_rad) < 0.0, "heading order {}° should be to port of 000°", h.heading_rad.to_degrees());
    let r = o.rudder.expect("rudder order");
    assert!(r.rudder_rad <= 0.0, "port rudder (or amidships at the first tick), got {}", r.rudder_rad);
}

#[test]
fn rudder_orders_respect_the_rate_limit_and_manual_changes_are_bumpless() {
    let p = Params::default();
    let rate = p.rudder_rate_limit_radps;
    let mut e = engine(p.clone());
    sense(&mut e, 0.0, &origin(), 0.0);
    feed(&mut e, Input::Tick, 0.0);
    let mut c = command(ControlCommand::MODE_MANUAL);
    c.rudder_rad = 20f64.to_radians();
    feed(&mut e, Input::Command(c), 0.0);
    let mut last = 0.0;
    for k in 1..=60 {
        let t = 0.2 * f64::from(k);
        sense(&mut e, t, &origin(), 0.0);
        let r = feed(&mut e, Input::Tick, t).rudder.unwrap().rudder_rad;
        assert!(r - last <= rate * 0.2 + 1e-12, "step {} > rate limit", r - last);
        last = r;
    }
    assert_abs_diff_eq!(last, 20f64.to_radians(), epsilon = 1e-9);

    // Manual 20° → heading hold: the first order continues from 20°, the
    // PID takes over from there.
    feed(&mut e, Input::Command(command(ControlCommand::MODE_HEADING)), 12.0);
    assert_eq!(e.mode(), Mode::Heading);
    sense(&mut e, 12.2, &origin(), 0.0);
    let first = feed(&mut e, Input::Tick, 12.2).rudder.unwrap().rudder_rad;
    assert!((first - last).abs() <= rate * 0.2 + 1e-12, "jump {} → {}", last, first);
}

#[test]
fn heading_hold_slews_the_order_at_the_rate_limit() {
    let p = Params::default();
    let mut e = engine(p.clone());
    sense(&mut e, 0.0, &origin(), 0.0);
    let mut c = command(ControlCommand::MODE_HEADING);
    c.heading_rad = 30f64.to_radians();
    feed(&mut e, Input::Command(c), 0.0);
    feed(&mut e, Input::Tick, 0.0);
    sense(&mut e, 1.0, &origin(), 0.0);
    let h = feed(&mut e, Input::Tick, 1.0).heading.unwrap();
    assert!(h.valid);
    assert_abs_diff_eq!(h.heading_rad, p.heading_order_rate_limit_radps * 1.0, epsilon = 1e-9);
    assert!(h.rate_of_turn_radps > 0.0);
}

#[test]
fn heading_lost_holds_the_rudder_and_alarms() {
    for (choice, expect_deg) in [(OnHeadingLost::HoldLast, 5.0), (OnHeadingLost::Amidships, 0.0)] {
        let mut e = engine(Params { on_heading_lost: choice, ..Params::default() });
        sense(&mut e, 0.0, &origin(), 0.0);
        let mut c = command(ControlCommand::MODE_MANUAL);
        c.rudder_rad = 5f64.to_radians();
        feed(&mut e, Input::Command(c), 0.0);
        for k in 0..=20 {
            sense(&mut e, 0.2 * f64::from(k), &origin(), 0.0);
            feed(&mut e, Input::Tick, 0.2 * f64::from(k));
        }
        feed(&mut e, Input::Command(command(ControlCommand::MODE_HEADING)), 4.0);
        assert_eq!(e.mode(), Mode::Heading);
        // The gyro stops; the heading times out after 2 s.
        let mut o = Orders::default();
        let mut events = Vec::new();
        for k in 1..100 {
            o = feed(&mut e, Input::Tick, 4.0 + 0.2 * f64::from(k));
            events.extend(o.events.clone());
        }
        assert_eq!(e.mode(), Mode::Manual, "{choice:?}");
        assert!(events.iter().any(|t| t.starts_with("Alarm: heading lost")), "{events:?}");
        assert_abs_diff_eq!(o.rudder.unwrap().rudder_rad.to_degrees(), expect_deg, epsilon = 0.5);
        assert!(!o.heading.unwrap().valid);
    }
}

#[test]
fn position_lost_dead_reckons_for_two_minutes_then_holds_heading() {
    let mut e = engaged(Params::default(), 0.0);
    let start = on_first_leg(800.0, 0.0);
    let mut statuses = Vec::new();
    let mut events = Vec::new();
    // GNSS gone from t = 100 s; gyro and log go on, no current estimate.
    for k in 1..=800 {
        let t = 100.0 + 0.2 * f64::from(k);
        let at = time(t);
        feed(&mut e, Input::Heading(gyro(at, 0.0, 0.0)), t);
        feed(&mut e, Input::WaterSpeed(log(at, SPEED, None)), t);
        let o = feed(&mut e, Input::Tick, t);
        events.extend(o.events);
        if let Some(s) = o.status {
            statuses.push((t, s));
        }
    }
    let dr: Vec<_> =
        statuses.iter().filter(|(_, s)| s.position_source == ControlStatus::POSITION_DEAD_RECKONING).collect();
    let (t_first, _) = dr.first().expect("dead reckoning reported");
    let (t_last, last) = dr.last().unwrap();
    assert!(*t_first <= 103.5, "DR from {t_first}");
    assert!(*t_last >= 219.0 && *t_last <= 220.5, "DR until {t_last}");
    // Heading 000 at 8 m/s for last.dead_reckoning_s seconds: that far north.
    assert_eq!(last.mode, ControlStatus::MODE_TRACK);
    let expected_along = 800.0 + SPEED * last.dead_reckoning_s;
    assert_abs_diff_eq!(last.along_track_m, expected_along, epsilon = 0.5);
    let _ = start;
    assert_eq!(e.mode(), Mode::Heading);
    assert!(e.mode_reason().contains("dead reckoning"), "{}", e.mode_reason());
    assert!(events.iter().any(|t| t.starts_with("Warning: position lost: dead reckoning")), "{events:?}");
    assert!(events.iter().any(|t| t.starts_with("Alarm: position lost for more than 120 s")), "{events:?}");
}

#[test]
fn a_new_plan_far_away_drops_to_heading_hold_with_the_reason() {
    let mut e = engaged(Params::default(), 0.0);
    let mut other = planned(&[(90.0, 8_000.0)], SPEED, 30.0);
    other.revision = 2;
    let o = feed(&mut e, Input::Plan(Box::new(other)), 100.5);
    assert_eq!(e.mode(), Mode::Heading);
    assert!(e.mode_reason().contains("revision 2 not safe to join"), "{}", e.mode_reason());
    assert!(o.events.iter().any(|t| t.contains("not safe to join")));
}

#[test]
fn garbage_inputs_are_refused_and_never_reach_the_rudder() {
    let mut e = engaged(Params::default(), 0.0);
    let at = time(100.2);
    let mut bad = cg(at, &on_first_leg(900.0, 0.0), f64::NAN, 0.0, 0.0, SPEED);
    bad.latitude_rad = f64::NAN;
    assert_eq!(feed(&mut e, Input::Cg(Box::new(bad)), 100.2).rejected.len(), 1);
    assert_eq!(feed(&mut e, Input::Heading(gyro(at, f64::INFINITY, 0.0)), 100.2).rejected.len(), 1);
    assert_eq!(feed(&mut e, Input::WaterSpeed(log(at, f64::NAN, None)), 100.2).rejected.len(), 1);
    let mut d = drift(at, f64::NAN, 0.0, 0.0);
    assert_eq!(feed(&mut e, Input::Drift(Box::new(d.clone())), 100.2).rejected.len(), 1);
    d.current_north_mps = 0.0;
    d.initialised = false;
    assert!(feed(&mut e, Input::Drift(Box::new(d)), 100.2).rejected.is_empty(), "no estimate yet is not an error");
    let future = cg(time(200.0), &on_first_leg(900.0, 0.0), 0.0, 0.0, 0.0, SPEED);
    assert_eq!(feed(&mut e, Input::Cg(Box::new(future)), 100.2).rejected.len(), 1);
    let mut c = command(ControlCommand::MODE_MANUAL);
    c.rudder_rad = f64::NAN;
    feed(&mut e, Input::Command(c), 100.2);
    assert_eq!(e.mode(), Mode::Track, "a NaN manual order is refused");
    let mut c = command(42);
    c.rudder_rad = 0.0;
    assert_eq!(feed(&mut e, Input::Command(c), 100.2).rejected.len(), 1);
    let r = feed(&mut e, Input::Tick, 100.4).rudder.unwrap();
    assert!(r.rudder_rad.is_finite());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Whatever arrives, in whatever order, the orders are finite and within limits.
    #[test]
    fn orders_are_always_finite_and_limited(
        steps in proptest::collection::vec((0u8..8, any::<f64>(), any::<f64>(), -300.0f64..300.0), 1..200)
    ) {
        let p = Params::default();
        let mut e = engine(p.clone());
        feed(&mut e, Input::Plan(Box::new(two_legs())), 0.0);
        let mut t = 1.0;
        let mut last = 0.0;
        for (kind, a, b, xte) in steps {
            t += 0.2;
            let at = time(t);
            let input = match kind {
                0 => Input::Cg(Box::new(cg(at, &on_first_leg(800.0 + 8.0 * t, xte), a, b, a, b))),
                1 => Input::Heading(gyro(at, a, b)),
                2 => Input::WaterSpeed(log(at, a, Some(b))),
                3 => Input::Drift(Box::new(drift(at, a, b, 0.0))),
                4 => {
                    let mut c = command((a.abs() as u64 % 5) as u8);
                    c.rudder_rad = b;
                    c.heading_rad = a;
                    Input::Command(c)
                }
                5 => Input::Cg(Box::new(cg(at, &on_first_leg(800.0 + 8.0 * t, xte), 0.1, 0.0, 0.1, 8.0))),
                6 => Input::Heading(gyro(at, 0.05, 0.0)),
                _ => Input::Tick,
            };
            e.step(input, at);
            let o = feed(&mut e, Input::Tick, t);
            let r = o.rudder.unwrap();
            prop_assert!(r.rudder_rad.is_finite());
            prop_assert!(r.rudder_rad.abs() <= p.hard_over_rad + 1e-12);
            prop_assert!((r.rudder_rad - last).abs() <= p.rudder_rate_limit_radps * 1.0 + 1e-9);
            last = r.rudder_rad;
            let h = o.heading.unwrap();
            prop_assert!(h.heading_rad.is_finite() && h.rate_of_turn_radps.is_finite());
        }
    }
}

#[test]
fn dead_reckoning_keeps_the_last_observable_current_for_the_position_and_the_feed_forward() {
    // The gyro below holds 000 whatever the rudder does, which no ship does:
    // the wave filter's Nomoto model rightly doubts it and puts a few tenths
    // of a degree into the heading it steers on for a minute. What is judged
    // here is the dead reckoning, on the heading as read.
    let mut params = Params::default();
    params.wave_filter.enabled = false;
    let mut e = engaged(params, 0.0);
    // 0.5 m/s setting east across the northbound leg, observable while the GNSS is there.
    feed(&mut e, Input::Drift(Box::new(drift(time(100.0), 0.0, 0.5, 0.0))), 100.0);
    let mut last = None;
    for k in 1..=300 {
        let t = 100.0 + 0.2 * f64::from(k);
        let at = time(t);
        feed(&mut e, Input::Heading(gyro(at, 0.0, 0.0)), t);
        feed(&mut e, Input::WaterSpeed(log(at, SPEED, None)), t);
        // Without fixes the estimator calls the current unobservable.
        let mut blind = drift(at, 0.0, 0.5, 0.0);
        blind.observable = false;
        feed(&mut e, Input::Drift(Box::new(blind)), t);
        if let Some(s) = feed(&mut e, Input::Tick, t).status {
            last = Some(s);
        }
    }
    let s = last.expect("status");
    assert_eq!(s.position_source, ControlStatus::POSITION_DEAD_RECKONING);
    // Heading 000 at 8 m/s plus 0.5 m/s east for dead_reckoning_s seconds.
    assert_abs_diff_eq!(s.xte_m, 0.5 * s.dead_reckoning_s, epsilon = 0.5);
    assert_abs_diff_eq!(s.feed_forward_rad, -(0.5f64 / SPEED).asin(), epsilon = 1e-3);
}
