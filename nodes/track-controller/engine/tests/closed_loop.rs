//! The controller engine in a loop with a simulated ship (vessel-sim-model:
//! second-order Nomoto with Norrbin's term, rudder servo with rate limit,
//! current), against plans made by the real planner for the same ship.
//!
//! The ship: the planner's example 2 100 TEU container ship at its reference
//! speed (15.9 kn). The simulator's Nomoto model is fitted to the ship file's
//! 5° and 15° turning rows (K and Norrbin's α from the two steady rates, T1,
//! T2 from the file, T3 = 0), so at 10° it turns about 3 % faster than the
//! planner's 10° row assumes — the controller has to cope with a model that
//! is not the plan's, as on a real ship.
//!
//! Laws compared in the same loop, with the same heading PID and rudder limits:
//! - `seed 001`: the controller without nav/drift (drift-angle correction,
//!   cross-track term, integral);
//! - `seed 001 + ff`: with the real drift estimator engine in the loop as
//!   feed-forward;
//! - `LOS`: pure line of sight, ψ_d = χ − atan(XTE/Δ) with the same Δ, the
//!   baseline of simulation.md, which keeps a steady offset Δ·tan β in a cross current.
//!
//! Run with `--nocapture` to see the comparison tables.

mod common;

use common::*;
use drift_estimator_engine::{DriftEstimator, DriftEstimatorParams};
use track_controller_engine::steering::{HeadingError, HeadingPid, RudderLimiter};
use track_controller_engine::{ArcControl, Engine, Input, Params};
use usv_msgs::usv::{CgState, ControlCommand, CurrentEstimate, Trajectory};
use usv_navmath::angle::wrap_2pi;
use usv_navmath::{Ellipsoid, GeoPoint};
use vessel_sim_model::{
    Current, Environment, InitialState, Inputs, NoiseSigmas, SensorConfig, Sensors, SetDrift, Vessel,
};

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Law {
    Seed001,
    Seed001FeedForward,
    Los,
}

impl Law {
    fn name(self) -> &'static str {
        match self {
            Law::Seed001 => "seed 001",
            Law::Seed001FeedForward => "seed 001 + ff",
            Law::Los => "LOS",
        }
    }
}

/// One sample of a run.
#[derive(Debug, Clone, Copy)]
struct Sample {
    t_s: f64,
    /// XTE against the planned CG track (+ starboard), by the one function.
    xte_m: f64,
    rudder_rad: f64,
    segment_kind: u8,
    /// The engine is in track mode (not past the end of the plan, where it
    /// holds the last heading and the XTE is no longer its business).
    tracking: bool,
}

struct Loop {
    law: Law,
    vessel: Vessel,
    sensors: Sensors,
    engine: Engine,
    estimator: DriftEstimator,
    plan: usv_plan::Plan,
    los_pid: HeadingPid,
    los_limiter: RudderLimiter,
    rudder_order: f64,
    /// Gyro heading and rate for the LOS baseline's PID.
    los_heading: (f64, f64),
    /// Along-track distance of the last abeam point [m].
    along_m: f64,
    samples: Vec<Sample>,
    /// The engine's last control/status.
    status: Option<usv_msgs::usv::ControlStatus>,
    t: f64,
}

fn estimate_msg(e: &drift_estimator_engine::DriftEstimate) -> CurrentEstimate {
    CurrentEstimate {
        header: header(e.stamp),
        initialised: e.initialised,
        observable: e.observable,
        current_north_mps: e.current_north_mps,
        current_east_mps: e.current_east_mps,
        set_rad: e.set_rad,
        drift_mps: e.drift_mps,
        leeway_rad: e.leeway_rad,
        leeway_valid: e.leeway_valid,
        ..CurrentEstimate::default()
    }
}

impl Loop {
    fn new(law: Law, plan_msg: &Trajectory, current: Current, start: GeoPoint, heading_rad: f64, seed: u64) -> Loop {
        Loop::with_params(law, plan_msg, current, start, heading_rad, seed, controller_params())
    }

    fn with_params(
        law: Law,
        plan_msg: &Trajectory,
        current: Current,
        start: GeoPoint,
        heading_rad: f64,
        seed: u64,
        params: Params,
    ) -> Loop {
        let ship = sim_ship();
        let vessel = Vessel::new(
            ship,
            InitialState::new(start, heading_rad, SPEED),
            Environment { current, ..Environment::default() },
        )
        .expect("vessel");
        let noise = NoiseSigmas {
            gnss_horizontal_m: 0.5,
            gnss_velocity_mps: 0.05,
            heading_rad: 0.1f64.to_radians(),
            rate_of_turn_radps: 0.01f64.to_radians(),
            water_speed_mps: 0.05,
            ..NoiseSigmas::default()
        };
        let sensors = Sensors::new(SensorConfig { noise, seed, ..SensorConfig::default() }).expect("sensors");
        let gains = params.heading_gains();
        let mut engine = Engine::new(params.clone()).expect("engine");
        engine.step(Input::Plan(Box::new(plan_msg.clone())), time(0.0));
        let plan = usv_plan::Plan::from_msg(&Ellipsoid::WGS84, plan_msg).expect("plan");
        let mut l = Loop {
            law,
            vessel,
            sensors,
            engine,
            estimator: DriftEstimator::new(DriftEstimatorParams::default()).expect("estimator"),
            plan,
            los_pid: HeadingPid::new(gains),
            los_limiter: RudderLimiter::new(params.rudder_rate_limit_radps),
            rudder_order: 0.0,
            los_heading: (heading_rad, 0.0),
            along_m: 0.0,
            samples: Vec::new(),
            status: None,
            t: 0.0,
        };
        l.sense();
        if law != Law::Los {
            let mut c = command(ControlCommand::MODE_TRACK);
            c.plan_id = plan_msg.plan_id.clone();
            let out = sort(l.engine.step(Input::Command(c), time(0.0)));
            assert_eq!(l.engine.mode(), track_controller_engine::Mode::Track, "{:?}", out.events);
        }
        l
    }

    /// The sensors to the engine (and to the estimator); returns the CG fix.
    fn sense(&mut self) -> GeoPoint {
        let s = *self.vessel.state();
        let r = self.sensors.read(&s);
        let at = time(self.t);
        let cg_msg = CgState {
            velocity_valid: true,
            ..cg(at, &r.gnss.position, r.heading_rad, r.rate_of_turn_radps, r.gnss.cog_rad, r.gnss.sog_mps)
        };
        let log_msg = log(at, r.water_speed_longitudinal_mps, Some(r.water_speed_transverse_mps));
        let gyro_msg = gyro(at, r.heading_rad, r.rate_of_turn_radps);
        if self.law == Law::Seed001FeedForward {
            use drift_estimator_engine::Input as E;
            self.estimator.step(E::WaterSpeed(log_msg.clone()), at);
            if let Some(est) = self.estimator.step(E::Cg(cg_msg.clone()), at) {
                self.engine.step(Input::Drift(Box::new(estimate_msg(&est))), at);
            }
        }
        for input in [Input::Cg(Box::new(cg_msg)), Input::Heading(gyro_msg), Input::WaterSpeed(log_msg)] {
            let out = sort(self.engine.step(input, at));
            assert!(out.rejected.is_empty(), "{:?}", out.rejected);
        }
        self.los_heading = (r.heading_rad, r.rate_of_turn_radps);
        r.gnss.position
    }

    fn step(&mut self) {
        let fix = self.sense();
        let at = time(self.t);
        let ell = Ellipsoid::WGS84;
        let ab = self.plan.abeam_along(&ell, &fix, self.along_m - 300.0, self.along_m + 1500.0).expect("abeam");
        self.along_m = ab.along_m;
        self.rudder_order = match self.law {
            Law::Los => {
                let params = controller_params();
                let lookahead = (SPEED * params.observation_interval_s).max(params.min_lookahead_m);
                let order = wrap_2pi(ab.track.course_rad - (ab.track.xte_m / lookahead).atan());
                let (h, r) = self.los_heading;
                let e = HeadingError::new(order, h, r, 0.0);
                let target = self.los_pid.update(e, DT, params.rudder_limit_rad);
                self.los_limiter.apply(target, params.rudder_limit_rad, DT)
            }
            _ => {
                let o = sort(self.engine.step(Input::Tick, at));
                if o.status.is_some() {
                    self.status = o.status;
                }
                o.rudder.expect("rudder order").rudder_rad
            }
        };
        let truth = self.vessel.state().position;
        let xte = self
            .plan
            .abeam_along(&ell, &truth, ab.along_m - 500.0, ab.along_m + 500.0)
            .map_or(f64::NAN, |a| a.track.xte_m);
        let tracking = self.law == Law::Los || self.engine.mode() == track_controller_engine::Mode::Track;
        self.samples.push(Sample {
            t_s: self.t,
            xte_m: xte,
            rudder_rad: self.rudder_order,
            segment_kind: ab.segment_kind,
            tracking,
        });
        self.vessel.step(&Inputs::rudder(self.rudder_order), DT).expect("sim step");
        self.t += DT;
    }

    fn run_until(&mut self, t_end: f64) {
        while self.t < t_end {
            self.step();
        }
    }
}

/// Figures of one run after a disturbance at `from_s`.
#[derive(Debug, Clone, Copy)]
struct Figures {
    peak_m: f64,
    /// Mean XTE over the last `tail_s` seconds.
    steady_m: f64,
    /// Last time |XTE| exceeded `allowed_m`, seconds after `from_s` (0 = never).
    settled_after_s: f64,
}

fn figures(samples: &[Sample], from_s: f64, tail_s: f64, allowed_m: f64) -> Figures {
    let after: Vec<&Sample> = samples.iter().filter(|s| s.t_s >= from_s).collect();
    let end = samples.last().map_or(0.0, |s| s.t_s);
    let tail: Vec<f64> = after.iter().filter(|s| s.t_s >= end - tail_s).map(|s| s.xte_m).collect();
    Figures {
        peak_m: after.iter().map(|s| s.xte_m.abs()).fold(0.0, f64::max),
        steady_m: tail.iter().sum::<f64>() / tail.len().max(1) as f64,
        settled_after_s: after.iter().filter(|s| s.xte_m.abs() > allowed_m).map(|s| s.t_s - from_s).fold(0.0, f64::max),
    }
}

/// A step of 0.5 m/s cross current (setting east across a northbound leg) at
/// t = 300 s, the ship on the line at the plan's speed until then.
#[test]
fn after_a_step_in_cross_current_the_cg_returns_within_two_observation_intervals() {
    let plan = planned(&[(0.0, 30_000.0)], SPEED, 30.0);
    let allowed_m = 10.0; // seed 001's worked example
    let step_at = 300.0;
    let params = controller_params();
    let two_intervals = 2.0 * params.observation_interval_s;
    let current = Current::Step {
        at_s: step_at,
        before: SetDrift { set_rad: 0.0, drift_mps: 0.0 },
        after: SetDrift { set_rad: 90f64.to_radians(), drift_mps: 0.5 },
    };
    let lookahead = (SPEED * params.observation_interval_s).max(params.min_lookahead_m);
    let beta = (0.5 / SPEED).atan();
    let ship = sim_ship();
    println!(
        "ship: K = {:.4} 1/s, T1 = {:.2} s, T2 = {:.2} s, Norrbin α = {:.0} s²; PID on K, T = {:.1} s: {:?}",
        ship.nomoto.k_per_s,
        ship.nomoto.t1_s,
        ship.nomoto.t2_s,
        ship.nomoto.norrbin_alpha_s2,
        params.nomoto_time_constant_s,
        params.heading_gains()
    );
    println!(
        "cross-current step 0.5 m/s at t = {step_at} s, U = {SPEED:.2} m/s, Δt_obs = {} s, Δ = {lookahead:.0} m",
        params.observation_interval_s
    );
    println!("{:<14} {:>10} {:>12} {:>22}", "law", "peak |XTE|", "steady XTE", "last |XTE| > 10 m at");
    let mut results = Vec::new();
    for law in [Law::Seed001, Law::Seed001FeedForward, Law::Los] {
        let mut l = Loop::new(law, &plan, current.clone(), origin(), 0.0, 7);
        l.run_until(1500.0);
        let f = figures(&l.samples, step_at, 300.0, allowed_m);
        println!("{:<14} {:>8.2} m {:>10.2} m {:>18.0} s after", law.name(), f.peak_m, f.steady_m, f.settled_after_s);
        if law == Law::Seed001 {
            // The seed's sign: set to starboard (γ > 0) → steer to port of the
            // track course (−γ); the printed "+γ" would steer with the drift.
            let st = l.status.clone().expect("status");
            let beta = (0.5 / SPEED).atan();
            assert!((st.drift_angle_rad - beta).abs() < 0.3 * beta, "measured γ {} vs {beta}", st.drift_angle_rad);
            assert!((st.drift_correction_rad + st.drift_angle_rad).abs() < 1e-9, "{st:?}");
            assert!(st.heading_order_rad > std::f64::consts::PI, "the order must be to port of 000°: {st:?}");
        }
        for s in &l.samples {
            assert!(s.rudder_rad.is_finite() && s.rudder_rad.abs() <= params.rudder_limit_rad + 1e-9);
        }
        results.push((law, f));
    }
    println!("LOS theory: steady offset Δ·tan β = {:.2} m", lookahead * beta.tan());
    for (law, f) in &results {
        match law {
            Law::Los => {
                // The baseline keeps its offset, to starboard (down-current).
                assert!((f.steady_m - lookahead * beta.tan()).abs() < 0.25 * lookahead * beta.tan(), "{f:?}");
                assert!(f.steady_m > allowed_m, "LOS should not meet 10 m here: {f:?}");
            }
            _ => {
                assert!(
                    f.settled_after_s <= two_intervals,
                    "{}: |XTE| > {allowed_m} m until {:.0} s after the step",
                    law.name(),
                    f.settled_after_s
                );
                assert!(f.steady_m.abs() < 1.0, "{}: steady XTE {:.2} m", law.name(), f.steady_m);
            }
        }
    }
}

/// A 60° turn to starboard planned by the planner; the controller starts the
/// planned rudder at the wheel-over point and corrects it by ±5° per observation.
#[test]
fn follows_a_60_degree_turn_without_overshooting_the_next_leg() {
    let plan = planned(&[(0.0, 6_000.0), (60.0, 8_000.0)], SPEED, 30.0);
    let allowed_m = 30.0; // the route's limit on both legs
    let turn = plan.turns[0].clone();
    println!(
        "60° turn: planned rudder {:.0}°, wheel-over {:.0} m before WP1, Δt1 {:.0} s, Δt2 {:.0} s",
        turn.rudder_rad.to_degrees(),
        turn.wheel_over_distance_m,
        turn.dt1_s,
        turn.dt2_s
    );
    println!(
        "{:<16} {:<14} {:<10} {:>13} {:>15} {:>13}",
        "arc rule", "law", "current", "max |XTE| arc", "max |XTE| leg 2", "mean leg 2"
    );
    let cross = Current::Constant { set_rad: 135f64.to_radians(), drift_mps: 0.3 };
    let mut failures = Vec::new();
    for arc in [ArcControl::Feedback, ArcControl::Seed001] {
        for (law, current, current_name) in [
            (Law::Seed001, Current::None, "none"),
            (Law::Seed001FeedForward, cross.clone(), "0.3 m/s SE"),
            (Law::Seed001, cross.clone(), "0.3 m/s SE"),
        ] {
            let params = Params { arc_control: arc, ..controller_params() };
            let mut l = Loop::with_params(law, &plan, current, origin(), 0.0, 11, params);
            l.run_until(2000.0);
            let arc_samples: Vec<&Sample> = l.samples.iter().filter(|s| s.segment_kind == 1).collect();
            assert!(!arc_samples.is_empty(), "the ship never reached the arc");
            let t_end_arc = arc_samples.last().map_or(0.0, |s| s.t_s);
            // Leg 2 until the end of the plan (at about 1830 s: past it the
            // controller holds the last heading and the line is not followed).
            let leg2: Vec<&Sample> = l.samples.iter().filter(|s| s.t_s > t_end_arc && s.tracking).collect();
            assert!(leg2.len() > 4000, "leg 2 sailed for {} s only", leg2.len() as f64 * DT);
            let max_arc = arc_samples.iter().map(|s| s.xte_m.abs()).fold(0.0, f64::max);
            let max_leg2 = leg2.iter().map(|s| s.xte_m.abs()).fold(0.0, f64::max);
            let tail = &leg2[leg2.len().saturating_sub(1500)..];
            let mean = tail.iter().map(|s| s.xte_m).sum::<f64>() / tail.len().max(1) as f64;
            let rule = match arc {
                ArcControl::Feedback => "feedback",
                ArcControl::Seed001 => "seed 001 ±5°",
                ArcControl::Los => "LOS",
            };
            println!(
                "{rule:<16} {:<14} {current_name:<10} {max_arc:>11.2} m {max_leg2:>13.2} m {mean:>11.2} m",
                law.name()
            );
            // The default (feedback) must keep the plan's limits; the seed's
            // own rule is shown beside it for comparison.
            if arc == ArcControl::Feedback && (max_arc > allowed_m || max_leg2 > allowed_m || mean.abs() > 5.0) {
                failures.push(format!(
                    "{rule}, {}, {current_name}: arc {max_arc:.1} m, leg 2 {max_leg2:.1} m, mean {mean:.1} m",
                    law.name()
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
