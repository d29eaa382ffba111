//! Wave-induced yaw as the instruments see it: the heading's high-frequency
//! part has the RMS and the spectral peak of the sea that was asked for; the
//! ship's track (the low-frequency motion) is not changed by it.

use std::f64::consts::TAU;
use usv_navmath::Ellipsoid;
use usv_navmath::GeoPoint;
use usv_navmath::angle::ssa;
use usv_navmath::geodetic::ned_between;
use vessel_sim_model::sensors::antenna_velocity_ne;
use vessel_sim_model::{
    Environment, InitialState, Inputs, NoiseSigmas, SensorConfig, Sensors, ShipParams, Vessel, WaveYaw, WaveYawSpec,
};

fn sea(rms_deg: f64, period_s: f64, seed: u64) -> WaveYaw {
    WaveYaw::new(WaveYawSpec { rms_rad: rms_deg.to_radians(), peak_period_s: period_s, damping: 0.1, seed })
        .unwrap_or_else(|e| panic!("{e}"))
}

fn vessel(waves: Option<WaveYaw>) -> Vessel {
    let ship = ShipParams::mariner();
    let start = InitialState::new(GeoPoint::from_degrees(46.3, 30.7, 0.0), 0.7, ship.reference_speed_mps);
    Vessel::new(ship, start, Environment { waves, ..Environment::default() }).unwrap_or_else(|e| panic!("{e}"))
}

/// The frequency [rad/s] of the largest band-averaged periodogram value of
/// `x` (sampled every `dt_s`) between 0.2 and 2.5 rad/s: the periodogram on a
/// 0.002 rad/s grid, averaged over ±0.04 rad/s (a Daniell window: a single
/// periodogram ordinate of a random process scatters by 100 %).
pub fn spectral_peak_radps(x: &[f64], dt_s: f64) -> f64 {
    let grid: Vec<f64> = (0..=1150).map(|k| 0.2 + 0.002 * k as f64).collect();
    let power: Vec<f64> = grid
        .iter()
        .map(|&w| {
            let (mut re, mut im) = (0.0, 0.0);
            for (k, v) in x.iter().enumerate() {
                let (s, c) = (w * k as f64 * dt_s).sin_cos();
                re += v * c;
                im -= v * s;
            }
            re * re + im * im
        })
        .collect();
    let half = 20;
    let mut best = (0.0, f64::NEG_INFINITY);
    for i in half..grid.len() - half {
        let p: f64 = power[i - half..=i + half].iter().sum();
        if p > best.1 {
            best = (grid[i], p);
        }
    }
    best.0
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

#[test]
fn the_gyro_sees_the_wave_yaw_with_the_requested_rms_and_peak() {
    // 1.5° RMS at an 8 s encounter period, and a longer sea of 12 s; 1 h at 2 Hz.
    for (rms_deg, period_s, seed) in [(1.5, 8.0, 1), (0.8, 12.0, 2)] {
        let mut v = vessel(Some(sea(rms_deg, period_s, seed)));
        let noise = NoiseSigmas { heading_rad: 0.1f64.to_radians(), ..NoiseSigmas::NONE };
        let mut gyro = Sensors::new(SensorConfig { noise, seed: 5, ..SensorConfig::default() }).expect("sensors");
        let dt = 0.5;
        let (mut hf, mut rate_hf) = (Vec::new(), Vec::new());
        for _ in 0..7200 {
            let s = v.step(&Inputs::rudder(0.0), dt).expect("step");
            let r = gyro.read(&s);
            // The ship goes straight: the low-frequency heading is the start heading.
            assert!((s.heading_rad - 0.7).abs() < 1e-12);
            hf.push(ssa(r.heading_rad - s.heading_rad));
            rate_hf.push(r.rate_of_turn_radps - s.yaw_rate_radps);
        }
        let measured = rms(&hf).to_degrees();
        // Noise 0.1° adds √(1.5² + 0.1²) − 1.5 = 0.003°; a one-hour record of a
        // process with a 13 s correlation time scatters by ~3 %.
        assert!((measured - rms_deg).abs() < 0.05 * rms_deg, "{period_s} s: RMS {measured:.3}° vs {rms_deg}°");
        let w0 = TAU / period_s;
        let peak = spectral_peak_radps(&hf, dt);
        println!("sea {rms_deg}° RMS, {period_s} s: measured {measured:.3}° RMS, peak {peak:.3} rad/s (ω₀ {w0:.3})");
        assert!((peak - w0).abs() < 0.05 * w0, "peak {peak:.3} rad/s vs ω₀ = {w0:.3}");
        // The rate of turn carries the wave yaw's rate: about ω₀ times the yaw.
        let ratio = rms(&rate_hf) / rms(&hf) / w0;
        assert!((0.95..1.25).contains(&ratio), "rate RMS / (ω₀·yaw RMS) = {ratio:.3}");
    }
}

#[test]
fn waves_do_not_move_the_track_but_swing_an_antenna_off_the_cg() {
    let mut calm = vessel(None);
    let mut rough = vessel(Some(sea(2.0, 8.0, 3)));
    for k in 0..600 {
        let rudder = if k < 300 { 0.1 } else { -0.05 };
        let a = calm.step(&Inputs::rudder(rudder), 0.5).expect("step");
        let b = rough.step(&Inputs::rudder(rudder), 0.5).expect("step");
        // The same low-frequency motion, to the bit.
        assert_eq!((a.position, a.heading_rad, a.yaw_rate_radps), (b.position, b.heading_rad, b.yaw_rate_radps));
        assert_eq!((a.wave_yaw_rad, a.wave_yaw_rate_radps), (0.0, 0.0));
        assert!((b.total_heading_rad() - (b.heading_rad + b.wave_yaw_rad).rem_euclid(TAU)).abs() < 1e-12);
    }
    // An antenna 50 m forward sees r_w × arm across the hull.
    let s = *rough.state();
    let arm = nalgebra::Vector3::new(50.0, 0.0, 0.0);
    let (vn, ve) = antenna_velocity_ne(&s, &arm);
    let psi = s.total_heading_rad();
    let across = -vn * psi.sin() + ve * psi.cos();
    let cg_across = -s.ground_north_mps * psi.sin() + s.ground_east_mps * psi.cos();
    assert!((across - cg_across - 50.0 * s.total_yaw_rate_radps()).abs() < 1e-9);
    let moved = ned_between(&Ellipsoid::WGS84, &calm.state().position, &s.position).norm();
    assert_eq!(moved, 0.0);
}
