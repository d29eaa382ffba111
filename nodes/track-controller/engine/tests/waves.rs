//! The wave filter in the loop: the controller engine steering the
//! simulated example container ship (vessel-sim-model, as closed_loop.rs)
//! with wave-induced yaw of 1.5° RMS at an 8 s encounter period on the gyro,
//! the rate of turn and nav/cg's heading, on a straight leg and through the
//! planner's 60° turn — with and without `wave_filter.enabled`, and in calm
//! water with it on and off.
//!
//! Figures per run (after the first 300 s, which the filter uses to learn the sea):
//! rudder activity Σ|Δδ| of the rudder order per minute, rudder order RMS,
//! XTE RMS and max (the true CG against the plan), heading error RMS (the
//! heading order against the ship's true low-frequency heading).
//!
//! The GNSS position noise wanders (0.5 m, 60 s Gauss–Markov, as vessel-sim
//! has it by default and receivers do): white position noise goes through
//! the cross-track term into the rudder at ~100°/min whatever the heading
//! path does, and would hide what the wave filter changes.
//!
//! Run with `--nocapture` for the table.

mod common;

use common::*;
use track_controller_engine::{Engine, Input, Mode, Params};
use usv_msgs::usv::{CgState, ControlCommand, Trajectory};
use usv_navmath::Ellipsoid;
use usv_navmath::angle::ssa;
use vessel_sim_model::{
    Environment, InitialState, Inputs, NoiseSigmas, SensorConfig, Sensors, Vessel, WaveYaw, WaveYawSpec,
};

/// The sea of the issue: 1.5° RMS wave yaw at an 8 s encounter period.
fn sea() -> WaveYaw {
    WaveYaw::new(WaveYawSpec { rms_rad: 1.5f64.to_radians(), peak_period_s: 8.0, damping: 0.1, seed: 8 }).expect("sea")
}

/// A lower, longer sea: 0.5° RMS at 12 s.
fn swell() -> WaveYaw {
    WaveYaw::new(WaveYawSpec { rms_rad: 0.5f64.to_radians(), peak_period_s: 12.0, damping: 0.1, seed: 9 })
        .expect("swell")
}

#[derive(Debug, Clone, Copy)]
struct Figures {
    rudder_activity_deg_per_min: f64,
    rudder_rms_deg: f64,
    xte_rms_m: f64,
    xte_max_m: f64,
    heading_error_rms_deg: f64,
    /// The filter's encounter frequency at the end [rad/s] (NaN when off).
    frequency_radps: f64,
}

/// Sails `plan` for `t_end_s` and measures from `from_s` on.
fn sail(plan_msg: &Trajectory, waves: Option<WaveYaw>, filter: bool, t_end_s: f64, from_s: f64) -> Figures {
    let mut params: Params = controller_params();
    params.wave_filter.enabled = filter;
    let ell = Ellipsoid::WGS84;
    let mut vessel = Vessel::new(
        sim_ship(),
        // Both routes start northbound, the ship on the line at the plan's speed.
        InitialState::new(origin(), 0.0, SPEED),
        Environment { waves, ..Environment::default() },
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
    let config = SensorConfig { noise, seed: 5, gnss_position_correlation_s: 60.0, ..SensorConfig::default() };
    let mut sensors = Sensors::new(config).expect("sensors");
    let mut engine = Engine::new(params.clone()).expect("engine");
    engine.step(Input::Plan(Box::new(plan_msg.clone())), time(0.0));
    let plan = usv_plan::Plan::from_msg(&ell, plan_msg).expect("plan");
    let mut along_m = 0.0;
    let (mut activity, mut rudder2, mut xte2, mut xte_max, mut heading2, mut n) = (0.0, 0.0, 0.0, 0.0f64, 0.0, 0.0);
    let mut last_rudder: Option<f64> = None;
    let mut t = 0.0;
    while t < t_end_s {
        let at = time(t);
        let r = sensors.read(vessel.state());
        let cg_msg = CgState {
            velocity_valid: true,
            ..cg(at, &r.gnss.position, r.heading_rad, r.rate_of_turn_radps, r.gnss.cog_rad, r.gnss.sog_mps)
        };
        let inputs = [
            Input::Cg(Box::new(cg_msg)),
            Input::Heading(gyro(at, r.heading_rad, r.rate_of_turn_radps)),
            Input::WaterSpeed(log(at, r.water_speed_longitudinal_mps, Some(r.water_speed_transverse_mps))),
        ];
        for input in inputs {
            let o = sort(engine.step(input, at));
            assert!(o.rejected.is_empty(), "{:?}", o.rejected);
        }
        if t == 0.0 {
            let mut c = command(ControlCommand::MODE_TRACK);
            c.plan_id = plan_msg.plan_id.clone();
            let o = sort(engine.step(Input::Command(c), at));
            assert_eq!(engine.mode(), Mode::Track, "{:?}", o.events);
        }
        let o = sort(engine.step(Input::Tick, at));
        assert!(o.rejected.is_empty(), "{:?}", o.rejected);
        let rudder = o.rudder.expect("rudder order").rudder_rad;
        assert!(rudder.is_finite() && rudder.abs() <= params.rudder_limit_rad + 1e-12);
        let order = o.heading.expect("heading order");
        let truth = *vessel.state();
        let ab = plan.abeam_along(&ell, &truth.position, along_m - 300.0, along_m + 1500.0).expect("abeam");
        along_m = ab.along_m;
        if t >= from_s {
            if let Some(last) = last_rudder {
                activity += (rudder - last).abs();
            }
            rudder2 += rudder * rudder;
            xte2 += ab.track.xte_m * ab.track.xte_m;
            xte_max = xte_max.max(ab.track.xte_m.abs());
            let e = ssa(order.heading_rad - truth.heading_rad);
            heading2 += e * e;
            n += 1.0;
            last_rudder = Some(rudder);
        }
        vessel.step(&Inputs::rudder(rudder), DT).expect("sim step");
        t += DT;
    }
    let minutes = n * DT / 60.0;
    Figures {
        rudder_activity_deg_per_min: activity.to_degrees() / minutes,
        rudder_rms_deg: (rudder2 / n).sqrt().to_degrees(),
        xte_rms_m: (xte2 / n).sqrt(),
        xte_max_m: xte_max,
        heading_error_rms_deg: (heading2 / n).sqrt().to_degrees(),
        frequency_radps: engine.wave_estimate().map_or(f64::NAN, |e| e.frequency_radps),
    }
}

fn row(case: &str, sea: &str, filter: bool, f: &Figures) {
    println!(
        "{case:<12} {sea:<16} {:<7} {:>14.1} {:>10.2} {:>9.2} {:>9.2} {:>13.3} {:>8.3}",
        if filter { "on" } else { "off" },
        f.rudder_activity_deg_per_min,
        f.rudder_rms_deg,
        f.xte_rms_m,
        f.xte_max_m,
        f.heading_error_rms_deg,
        f.frequency_radps
    );
}

#[test]
fn the_wave_filter_calms_the_rudder_without_losing_the_track() {
    let straight = planned(&[(0.0, 30_000.0)], SPEED, 30.0);
    let turn = planned(&[(0.0, 6_000.0), (60.0, 8_000.0)], SPEED, 30.0);
    println!(
        "{:<12} {:<16} {:<7} {:>14} {:>10} {:>9} {:>9} {:>13} {:>8}",
        "case", "sea", "filter", "Σ|Δδ| °/min", "δ RMS °", "XTE RMS", "XTE max", "ψ err RMS °", "ω̂ rad/s"
    );
    let mut failures = Vec::new();
    for (case, plan, t_end, sea_name, waves, w0) in [
        ("straight", &straight, 1800.0, "1.5° RMS, 8 s", sea(), 0.785),
        ("60° turn", &turn, 2000.0, "1.5° RMS, 8 s", sea(), 0.785),
        ("straight", &straight, 1800.0, "0.5° RMS, 12 s", swell(), 0.524),
    ] {
        let rough_off = sail(plan, Some(waves.clone()), false, t_end, 300.0);
        let rough_on = sail(plan, Some(waves), true, t_end, 300.0);
        let calm_off = sail(plan, None, false, t_end, 300.0);
        let calm_on = sail(plan, None, true, t_end, 300.0);
        row(case, sea_name, false, &rough_off);
        row(case, sea_name, true, &rough_on);
        row(case, "calm", false, &calm_off);
        row(case, "calm", true, &calm_on);
        let cut = 1.0 - rough_on.rudder_activity_deg_per_min / rough_off.rudder_activity_deg_per_min;
        println!("{case}, {sea_name}: the filter cuts the rudder activity by {:.0} %", 100.0 * cut);
        let name = format!("{case}, {sea_name}");
        // The rudder no longer chases the waves. Without the filter it is at
        // its 20° limit most of the time (so even its Σ|Δδ| is low); with it,
        // the waves add at most 30 % to the rudder activity of calm water
        // (which is the gyro's and the GNSS's noise), and in the issue's
        // sea the activity falls by 40 % at least.
        if rough_on.rudder_activity_deg_per_min > 1.3 * calm_on.rudder_activity_deg_per_min
            || rough_on.rudder_rms_deg > 0.5 * rough_off.rudder_rms_deg
            || (w0 == 0.785 && cut < 0.4)
        {
            failures.push(format!("{name}: activity cut {:.0} %, {rough_on:?} vs {rough_off:?}", 100.0 * cut));
        }
        // ... and the track is not worse for it: no worse than without the
        // filter, and within 0.6 m (RMS) of the same run in calm water.
        if rough_on.xte_rms_m > rough_off.xte_rms_m || rough_on.xte_rms_m > calm_on.xte_rms_m + 0.6 {
            failures.push(format!(
                "{name}: XTE RMS {:.2} m, {:.2} m without, {:.2} m calm",
                rough_on.xte_rms_m, rough_off.xte_rms_m, calm_on.xte_rms_m
            ));
        }
        // It has learnt the sea.
        if (rough_on.frequency_radps - w0).abs() > 0.05 * w0 {
            failures.push(format!("{name}: encounter frequency {:.3} rad/s", rough_on.frequency_radps));
        }
        // In calm water the filter loses nothing: XTE at most 10 % + 0.2 m
        // (RMS), 10 % + 0.3 m (max) more, and the rudder no busier.
        if calm_on.xte_rms_m > 1.1 * calm_off.xte_rms_m + 0.2
            || calm_on.xte_max_m > 1.1 * calm_off.xte_max_m + 0.3
            || calm_on.rudder_activity_deg_per_min > calm_off.rudder_activity_deg_per_min
        {
            failures.push(format!("{name}, calm: {calm_on:?} vs {calm_off:?}"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
