//! The avoidance proposals, checked against an independent brute-force
//! simulation: the own ship's heading from the planner's two-phase turn
//! (`TwoPhaseTurn::heading`), its track integrated at 20 Hz, the target
//! straight, the least distance over the next hour. The proposed alteration
//! must open the CPA to D_min in that simulation and one 0.5° smaller must
//! not; the same for the speed (2 % of the speed less reduction must not).

mod common;

use common::*;
use nalgebra::Vector2;
use planner_engine::turn::TurnModel;
use traffic_monitor_engine::{Advice, Engine, Input, Params};

/// Least distance and its time over an hour: own ship from the origin on
/// `course` at `v`, turning by `alteration` at once (0: straight on), target
/// from `r0` at `vt`.
fn brute_force_turn(
    p: &Params,
    course: f64,
    v: f64,
    alteration: f64,
    r0: Vector2<f64>,
    vt: Vector2<f64>,
) -> (f64, f64) {
    let tp = &p.advice.turning;
    let model = TurnModel::new(tp.a_omega_rad_s, tp.t1_s, tp.t2_s).expect("model").at_speed(tp.reference_speed_mps, v);
    let turn = (alteration != 0.0).then(|| model.solve(alteration).expect("turn"));
    let heading = |t: f64| course + turn.map_or(0.0, |x| x.heading(t));
    simulate(|t| (heading(t), v), r0, vt)
}

fn brute_force_speed(p: &Params, course: f64, v0: f64, v1: f64, r0: Vector2<f64>, vt: Vector2<f64>) -> (f64, f64) {
    let tc = p.advice.speed_time_constant_s;
    simulate(|t| (course, v1 + (v0 - v1) * (-t / tc).exp()), r0, vt)
}

fn simulate(motion: impl Fn(f64) -> (f64, f64), r0: Vector2<f64>, vt: Vector2<f64>) -> (f64, f64) {
    let dt = 0.05;
    let mut own = Vector2::zeros();
    let mut best = (r0.norm(), 0.0);
    for i in 0..(3600.0 / dt) as usize {
        let t = i as f64 * dt;
        let (h, v) = motion(t + 0.5 * dt);
        own += Vector2::new(h.cos(), h.sin()) * v * dt;
        let d = (r0 + vt * (t + dt) - own).norm();
        if d < best.0 {
            best = (d, t + dt);
        }
    }
    best
}

fn advise(own: &Mover, targets: &[(u32, Mover)]) -> (Params, Vec<Advice>) {
    let p = Params::default();
    let plane = Plane::at_deg(0.0, 0.0);
    let mut e = Engine::new(p.clone()).expect("valid");
    e.step(Input::OwnShip(Box::new(cg(&plane, own, 0.0))), t(0.0));
    for (mmsi, m) in targets {
        e.step(Input::Ais(Box::new(ais(&plane, *mmsi, m, 0.0))), t(0.0));
    }
    let out = e.step(Input::Tick, t(0.0));
    (p, advice(&out).into_iter().cloned().collect())
}

#[test]
fn crossing_from_starboard_proposals_open_the_cpa_and_no_less_does() {
    // Own ship north at 12 kn; target 2 nm north, 2 nm east, west at 12 kn:
    // r = (2, 2) nm, w = (−12, −12) kn → CPA 0 at TCPA = 48/288 h = 10 min.
    let own = Mover::nm(0.0, 0.0, 0.0, 12.0);
    let tg = Mover::nm(2.0, 2.0, 270.0, 12.0);
    let (p, advice) = advise(&own, &[(8001, tg)]);
    assert_eq!(advice.len(), 1);
    let a = &advice[0];
    println!("{}", a.text);
    assert!(a.manoeuvre_needed && a.present.distance_m < 1.0);
    assert!((a.present.time_s.unwrap() - 600.0).abs() < 0.5);
    let d_min = p.cpa_limit_m;
    let v = 12.0 * KN;
    for (side, alt) in [("starboard", &a.starboard), ("port", &a.port)] {
        let alt = alt.as_ref().unwrap_or_else(|| panic!("a {side} alteration"));
        let x = alt.alteration_rad;
        assert_eq!(x > 0.0, side == "starboard");
        let (d, when) = brute_force_turn(&p, 0.0, v, x, tg.p0, tg.v);
        assert!(d >= d_min - 1.0, "{side} {:.2}°: brute force CPA {d:.1} m at {when:.0} s", x.to_degrees());
        assert!((d - alt.cpa.distance_m).abs() < 2.0, "{side}: engine {} m, brute force {d} m", alt.cpa.distance_m);
        let less = x - x.signum() * 0.5f64.to_radians();
        let (d_less, _) = brute_force_turn(&p, 0.0, v, less, tg.p0, tg.v);
        assert!(d_less < d_min, "{side}: {:.2}° less already gives {d_less:.1} m", 0.5);
        // The turn's duration is the planner's τ at 12 kn.
        let tp = &p.advice.turning;
        let model = TurnModel::new(tp.a_omega_rad_s, tp.t1_s, tp.t2_s).unwrap().at_speed(tp.reference_speed_mps, v);
        assert!((alt.turn_time_s - model.solve(x).unwrap().tau_s()).abs() < 1e-6);
        assert!(alt.advance_m > 0.0 && alt.transfer_m > 0.0);
        assert!(alt.conflicts.is_empty());
    }
    // Slowing down lets the target pass ahead.
    let s = a.speed.as_ref().expect("a speed reduction");
    let (d, _) = brute_force_speed(&p, 0.0, v, s.new_speed_mps, tg.p0, tg.v);
    assert!(d >= d_min - 1.0, "to {:.2} kn: brute force CPA {d:.1} m", s.new_speed_mps / KN);
    let (d_less, _) = brute_force_speed(&p, 0.0, v, s.new_speed_mps + 0.02 * v, tg.p0, tg.v);
    assert!(d_less < d_min, "2 % less reduction already gives {d_less:.1} m");
}

#[test]
fn head_on_proposals_are_symmetric_and_slowing_does_not_help() {
    // Own ship north at 12 kn; target 4 nm dead ahead, south at 12 kn:
    // TCPA = 4/24 h = 10 min, CPA 0. A stopped ship is run down just the same.
    let own = Mover::nm(0.0, 0.0, 0.0, 12.0);
    let tg = Mover::nm(4.0, 0.0, 180.0, 12.0);
    let (p, advice) = advise(&own, &[(8002, tg)]);
    let a = &advice[0];
    println!("{}", a.text);
    let (s, q) = (a.starboard.as_ref().expect("starboard"), a.port.as_ref().expect("port"));
    assert!((s.alteration_rad + q.alteration_rad).abs() < 0.01f64.to_radians());
    assert!(a.speed.is_none(), "{:?}", a.speed);
    let (d, _) = brute_force_turn(&p, 0.0, 12.0 * KN, s.alteration_rad, tg.p0, tg.v);
    assert!(d >= p.cpa_limit_m - 1.0);
}

#[test]
fn proposals_name_the_targets_they_would_run_into() {
    // The crossing above, and a ship stopped 1.6 nm north-east of it... of
    // the own ship at (1.3, 1.6) nm: 1.6 nm off the present track (not
    // dangerous), but in the way of a turn to starboard.
    let own = Mover::nm(0.0, 0.0, 0.0, 12.0);
    let tg = Mover::nm(2.0, 2.0, 270.0, 12.0);
    let block = Mover::nm(1.3, 1.6, 0.0, 0.0);
    let (_, advice) = advise(&own, &[(8001, tg), (8003, block)]);
    assert_eq!(advice.len(), 1, "only the crossing ship is dangerous");
    let a = &advice[0];
    println!("{}", a.text);
    assert_eq!(a.starboard.as_ref().map(|s| s.conflicts.clone()), Some(vec![8003]));
    assert_eq!(a.port.as_ref().map(|s| s.conflicts.clone()), Some(vec![]));
}

#[test]
fn no_course_proposal_without_steerage_way() {
    // Own ship at 0.5 kn (below 1 kn): no turn is proposed.
    let own = Mover::nm(0.0, 0.0, 0.0, 0.5);
    let tg = Mover::nm(1.0, 0.0, 180.0, 10.0);
    let (_, advice) = advise(&own, &[(8004, tg)]);
    let a = &advice[0];
    assert!(a.starboard.is_none() && a.port.is_none() && a.text.contains("too slow to steer"), "{}", a.text);
}

#[test]
fn in_the_hysteresis_band_no_manoeuvre_is_needed() {
    // Head-on with a 1800 m offset (CPA < D_min: dangerous), then the target
    // reports a track passing 1900 m off: still dangerous by the hysteresis
    // (clears at 2037.2 m), but standing on passes beyond D_min.
    let plane = Plane::at_deg(0.0, 0.0);
    let mut e = Engine::new(Params::default()).expect("valid");
    let own = Mover::nm(0.0, 0.0, 0.0, 10.0);
    e.step(Input::OwnShip(Box::new(cg(&plane, &own, 0.0))), t(0.0));
    let tg = Mover { p0: Vector2::new(3.0 * NM, 1800.0), v: Vector2::new(-10.0 * KN, 0.0) };
    e.step(Input::Ais(Box::new(ais(&plane, 8005, &tg, 0.0))), t(0.0));
    assert!(advice(&e.step(Input::Tick, t(0.0)))[0].manoeuvre_needed);
    let tg = Mover { p0: Vector2::new(tg.at(1.0).x, 1900.0), v: tg.v };
    e.step(Input::OwnShip(Box::new(cg(&plane, &own, 1.0))), t(1.0));
    e.step(Input::Ais(Box::new(ais(&plane, 8005, &Mover { p0: tg.p0 - tg.v, v: tg.v }, 1.0))), t(1.0));
    let out = e.step(Input::Tick, t(1.0));
    assert!(target(&out, 8005).is_some_and(|t| t.dangerous));
    let a = advice(&out)[0].clone();
    assert!(!a.manoeuvre_needed && a.starboard.is_none() && a.speed.is_none(), "{}", a.text);
}
