//! The GNSS against dead reckoning from the log and the gyro (IMO
//! MSC.74(69) Annex 2): a 200 m jump caught at any age of the dead
//! reckoning, a steady 1 kn current known to nav/drift not alarmed over
//! 10 min (and alarmed when the dead reckoning is not told of it, at the
//! hand-worked time), the limit's growth, the antenna's lever arm through a
//! turn, and the dead reckoning stopped and restarted with the log.

mod common;

use common::*;
use safety_monitor_engine::{Engine, ID_POSITION_DISAGREEMENT, Input, Output, Params};
use usv_msgs::usv::Alert;
use usv_navmath::units::KNOT_MPS;

/// A ship in the tangent plane: the heading turns at `rate_radps`, the
/// water speed is constant, the current is `current_ne`. Once a second the
/// sensors report (gyro, log, nav/drift, GNSS at the fix point with ±1 m
/// of noise and the jump if any), the engine ticks, and the truth moves on
/// by one second with the velocity of that second — the piecewise constant
/// velocity the sampled sensors can give the dead reckoning.
struct Sim {
    plane: Plane,
    engine: Engine,
    ne: (f64, f64),
    heading_rad: f64,
    rate_radps: f64,
    speed_mps: f64,
    current_ne: (f64, f64),
    current_sigma_mps: f64,
    /// The fixes' point in the body frame (x fwd, y stbd) [m].
    fix_point: (f64, f64),
    /// From, until [s], offset (north, east) [m].
    jump: Option<(f64, f64, (f64, f64))>,
    log_silent: Option<(f64, f64)>,
    noise: u32,
    /// The time of the next second [s].
    clock: f64,
}

impl Sim {
    fn new(params: Params, heading_deg: f64, speed_kn: f64, current_set_deg: f64, current_kn: f64) -> Sim {
        let (s, c) = current_set_deg.to_radians().sin_cos();
        Sim {
            plane: Plane::at_deg(46.3, 30.9),
            engine: Engine::new(params).expect("valid"),
            ne: (0.0, 0.0),
            heading_rad: heading_deg.to_radians(),
            rate_radps: 0.0,
            speed_mps: speed_kn * KNOT_MPS,
            current_ne: (current_kn * KNOT_MPS * c, current_kn * KNOT_MPS * s),
            current_sigma_mps: 0.05,
            fix_point: (0.0, 0.0),
            jump: None,
            log_silent: None,
            noise: 7,
            clock: 0.0,
        }
    }

    fn noise(&mut self) -> f64 {
        self.noise = self.noise.wrapping_mul(1_103_515_245).wrapping_add(12345);
        2.0 * (f64::from((self.noise >> 16) & 0x7fff) / 32767.0 - 0.5)
    }

    /// One second: its time and every output of it.
    fn second(&mut self) -> (f64, Vec<Output>) {
        let s = self.clock;
        self.clock += 1.0;
        let h = self.heading_rad;
        let mut out = self.engine.step(Input::Heading(gyro(s, usv_navmath::angle::wrap_2pi(h))), t(s));
        if self.log_silent.is_none_or(|(a, b)| s < a || s >= b) {
            out.extend(self.engine.step(Input::WaterSpeed(log(s, self.speed_mps)), t(s)));
        }
        let (cn, ce) = self.current_ne;
        let set = ce.atan2(cn);
        out.extend(
            self.engine.step(Input::Current(Box::new(current(s, set, cn.hypot(ce), self.current_sigma_mps))), t(s)),
        );
        let (x, y) = self.fix_point;
        let mut n = self.ne.0 + x * h.cos() - y * h.sin();
        let mut e = self.ne.1 + x * h.sin() + y * h.cos();
        if let Some((a, b, (dn, de))) = self.jump
            && s >= a
            && s < b
        {
            n += dn;
            e += de;
        }
        let (nn, ne) = (self.noise(), self.noise());
        let p = self.plane.geo(n + nn, e + ne);
        out.extend(self.engine.step(Input::Fix(Box::new(fix(s, &p, 2.0, 2.0))), t(s)));
        out.extend(self.engine.step(Input::Tick, t(s)));
        // The truth moves on.
        self.ne.0 += self.speed_mps * h.cos() + cn;
        self.ne.1 += self.speed_mps * h.sin() + ce;
        self.heading_rad += self.rate_radps;
        (s, out)
    }

    /// Runs `seconds` more; the ticks at which the disagreement was raised
    /// and cleared, and the largest distance reported.
    fn run(&mut self, seconds: u32) -> (Vec<f64>, Vec<f64>, f64) {
        let (mut raised, mut cleared, mut worst) = (Vec::new(), Vec::new(), 0.0f64);
        for _ in 0..seconds {
            let (s, out) = self.second();
            if let Some(d) = status(&out).position.dead_reckoning.as_ref().and_then(|d| d.disagreement_m) {
                worst = worst.max(d);
            }
            for c in of(&out, ID_POSITION_DISAGREEMENT) {
                assert_eq!((c.kind, c.priority), (Alert::KIND_POSITION_DISAGREEMENT, Alert::PRIORITY_ALARM));
                match (c.active, raised.len() > cleared.len()) {
                    (true, false) => raised.push(s),
                    (false, true) => cleared.push(s),
                    _ => {}
                }
            }
        }
        (raised, cleared, worst)
    }
}

/// The r95 of the test fixes (σ = 2 m each axis) [m].
const FIX_R95_M: f64 = 2.0 * 2.447_746_830_680_816;

#[test]
fn a_known_steady_current_does_not_alarm_over_ten_minutes_of_dead_reckoning() {
    // 10 kn heading 045°, 1 kn of current setting 135° that nav/drift knows
    // (σ 0.05 m/s each axis); the dead reckoning runs 10 min without a
    // restart. Its limit after 600 s: base 20 + 2 × 4.895 (the two fixes'
    // r95) + 600 × (0.1029 (log: 2 % of 5.144 m/s = 0.2 kn) + 5.144 × 1°
    // (0.0898) + 0.1224 (2.4477 × 0.05, the current's r95)) = 29.79 +
    // 600 × 0.3151 = 218.83 m.
    let mut p = Params::default();
    p.dead_reckoning.restart_interval_s = 900.0;
    let mut sim = Sim::new(p, 45.0, 10.0, 135.0, 1.0);
    let (raised, _, worst) = sim.run(601);
    assert!(raised.is_empty(), "{raised:?}");
    // The dead reckoning is the truth: what is left is the fixes' noise
    // (±1 m each axis, at the restart and now) and the 0.6 m by which a
    // straight line in the plane parts from a constant course on the
    // ellipsoid over 3.2 km at 46° N.
    assert!(worst < 4.0, "{worst}");
    let out = sim.engine.step(Input::Tick, t(600.0));
    let dr = status(&out).position.dead_reckoning.clone().expect("running");
    assert!(dr.current_used);
    assert!((dr.age_s - 600.0).abs() < 1e-9);
    let rate = 0.2 * KNOT_MPS + 10.0 * KNOT_MPS * 1f64.to_radians() + 0.05 * 2.447_746_830_680_816;
    let want = 20.0 + 2.0 * FIX_R95_M + 600.0 * rate;
    assert!((want - 218.83).abs() < 0.01);
    assert!((dr.limit_m.expect("compared") - want).abs() < 1e-6, "{dr:?}");
}

#[test]
fn the_same_current_unknown_to_the_dead_reckoning_alarms_when_its_drift_outgrows_the_limit() {
    // The same ship, nav/drift not used, 0.1 m/s of unknown current
    // allowed for: the dead reckoning falls behind by the 1 kn current,
    // 0.5144 m/s × t, while the limit grows from 29.79 m at 0.1029 + 0.0898
    // + 0.1 = 0.2927 m/s: they meet at t = 29.79 / (0.5144 − 0.2927) =
    // 134.4 s. With ±1.4 m of fix noise: raised within 128–141 s.
    let mut p = Params::default();
    p.dead_reckoning.use_current_estimate = false;
    p.dead_reckoning.unknown_current_mps = 0.1;
    p.dead_reckoning.restart_interval_s = 900.0;
    let mut sim = Sim::new(p, 45.0, 10.0, 135.0, 1.0);
    let (raised, _, _) = sim.run(301);
    assert_eq!(raised.len(), 1, "{raised:?}");
    assert!((128.0..=141.0).contains(&raised[0]), "{raised:?}");
}

#[test]
fn a_200_m_jump_is_caught_at_any_age_of_the_dead_reckoning() {
    // 12 kn, default parameters: restarted every 300 s from an agreeing
    // fix, so the limit is at most 29.79 + 300 × (0.1235 + 0.1077 + 0.1224)
    // = 135.9 m when the jump comes just before a restart. A jump of 200 m
    // to the north-east for 60 s is alarmed at the tick it comes and
    // cleared at the tick it ends, at every DR age tried.
    for jump_at in [30.0, 150.0, 299.0, 590.0] {
        let mut sim = Sim::new(Params::default(), 80.0, 12.0, 200.0, 0.8);
        let d = 200.0 / 2f64.sqrt();
        sim.jump = Some((jump_at, jump_at + 60.0, (d, d)));
        let (raised, cleared, worst) = sim.run(721);
        assert_eq!((raised, cleared), (vec![jump_at], vec![jump_at + 60.0]), "jump at {jump_at}");
        assert!((198.0..=202.0).contains(&worst), "{worst}");
    }
}

#[test]
fn no_restart_from_a_disagreeing_fix() {
    // The jump lasts 400 s, past the 300 s restart: the dead reckoning is
    // not restarted from the jumped fixes, and its age grows through.
    let mut sim = Sim::new(Params::default(), 0.0, 12.0, 90.0, 0.5);
    sim.jump = Some((100.0, 500.0, (0.0, 200.0)));
    let restarts_before = {
        sim.run(100);
        sim.engine.counters().dead_reckoning_restarts
    };
    let mut ages = Vec::new();
    for _ in 100..500 {
        let (_, out) = sim.second();
        ages.push(status(&out).position.dead_reckoning.as_ref().expect("running").age_s);
    }
    assert_eq!(sim.engine.counters().dead_reckoning_restarts, restarts_before);
    assert!(ages.windows(2).all(|w| w[1] > w[0]));
    assert!(ages[ages.len() - 1] > 400.0);
}

#[test]
fn the_antennas_lever_arm_is_taken_through_a_turn() {
    // Fixes of an antenna 38 m aft of the CG and 2.5 m to starboard (the
    // demo vessel's), the ship turning 90° at 0.5°/s. With the lever arm
    // in the parameters the dead reckoning of the CG agrees with the fixes
    // to their noise; without it the antenna swings 2 × 38 × sin 45° = 54 m
    // about the CG over the turn and the distance shows it.
    let run = |with_lever: bool| {
        let mut p = Params::default();
        p.dead_reckoning.restart_interval_s = 900.0;
        if with_lever {
            p.dead_reckoning.fix_point_body_m = [-38.0, 2.5, -24.0];
        }
        let mut sim = Sim::new(p, 0.0, 10.0, 0.0, 0.0);
        sim.fix_point = (-38.0, 2.5);
        let straight = sim.run(10).2;
        sim.rate_radps = 0.5f64.to_radians();
        let turning = sim.run(180).2;
        sim.rate_radps = 0.0;
        straight.max(turning).max(sim.run(60).2)
    };
    let with = run(true);
    let without = run(false);
    assert!(with < 3.0, "{with}");
    assert!(without > 50.0, "{without}");
}

#[test]
fn the_dead_reckoning_stops_without_the_log_and_restarts_with_it() {
    let mut sim = Sim::new(Params::default(), 0.0, 10.0, 0.0, 0.0);
    sim.log_silent = Some((50.0, 80.0));
    let mut events = Vec::new();
    let mut running = Vec::new();
    for _ in 0..=120 {
        let (s, out) = sim.second();
        for o in &out {
            if let Output::Event { text, .. } = o {
                events.push((s, text.clone()));
            }
        }
        running.push(status(&out).position.dead_reckoning.is_some());
        assert!(of(&out, ID_POSITION_DISAGREEMENT).is_empty(), "at {s}");
    }
    // Started with the first fix; the last log at t = 49, stopped when it is
    // older than 5 s (t = 55); back with the log at t = 80.
    assert!(running[0] && running[54] && !running[55] && !running[79] && running[80] && running[120]);
    assert!(events.iter().any(|(s, e)| *s == 55.0 && e.contains("dead reckoning stopped")), "{events:?}");
    assert_eq!(sim.engine.counters().dead_reckoning_restarts, 2);
}
