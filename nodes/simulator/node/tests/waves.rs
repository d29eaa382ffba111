//! The scenario's `waves`: the heading and rate of turn on the NMEA output
//! (HDT, ROT) carry a wave yaw whose RMS and spectral peak are the
//! scenario's; the built-in autopilot sees it too; the track does not.

mod common;

use common::*;
use std::f64::consts::TAU;
use usv_navmath::angle::ssa;

fn scenario_text(waves: &str, steering: &str) -> String {
    format!(
        "ship: mariner\nstart: {{lat_deg: 46.3, lon_deg: 30.9, heading_deg: 90, speed_kn: 15}}\n{NO_NOISE}\
         steering: {steering}\n{waves}seed: 21\n"
    )
}

/// The first field of a sentence of type `ty` in `line`, as a number.
fn field(line: &str, ty: &str) -> Option<f64> {
    (line.starts_with('$') && kind(line) == ty).then(|| line.split(',').nth(1)?.parse().ok())?
}

/// Frequency [rad/s] of the largest band-averaged periodogram value (±0.04
/// rad/s Daniell window) of `x` sampled every `dt_s`, between 0.2 and 2.5 rad/s.
fn spectral_peak_radps(x: &[f64], dt_s: f64) -> f64 {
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
    let mut best = (0.0, f64::NEG_INFINITY);
    for i in 20..grid.len() - 20 {
        let p: f64 = power[i - 20..=i + 20].iter().sum();
        if p > best.1 {
            best = (grid[i], p);
        }
    }
    best.0
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt()
}

#[test]
fn hdt_and_rot_carry_the_wave_yaw_of_the_scenario() {
    let waves = "waves: { yaw_rms_deg: 1.5, period_s: 8.0, damping: 0.1 }\n";
    let mut sim = simulator(&scenario_text(waves, "rudder_order"));
    let outs = run(&mut sim, 1800.0, None);
    let (mut yaw_deg, mut rot_deg_min) = (Vec::new(), Vec::new());
    for o in &outs {
        // No rudder: the Mariner (a symmetric model here) goes straight on 090°.
        assert!((o.truth.heading_rad.to_degrees() - 90.0).abs() < 1e-9);
        for l in &o.lines {
            if let Some(h) = field(l, "HDT") {
                yaw_deg.push(ssa((h - 90.0).to_radians()).to_degrees());
            }
            if let Some(r) = field(l, "ROT") {
                rot_deg_min.push(r);
            }
        }
    }
    assert_eq!(yaw_deg.len(), 18_001);
    let measured = rms(&yaw_deg);
    // HDT's 0.01° resolution is nothing against 1.5°; half an hour of a
    // process with a 13 s correlation time scatters by ~4 %.
    assert!((measured - 1.5).abs() < 0.075, "HDT wave yaw RMS {measured:.3}° vs 1.5°");
    let w0 = TAU / 8.0;
    // The periodogram on every 5th sample (2 Hz: Nyquist 6.3 rad/s, far above the band).
    let decimated: Vec<f64> = yaw_deg.iter().step_by(5).copied().collect();
    let peak = spectral_peak_radps(&decimated, 0.5);
    println!("HDT: wave yaw {measured:.3}° RMS (1.5° asked), spectral peak {peak:.3} rad/s (ω₀ = {w0:.3})");
    assert!((peak - w0).abs() < 0.05 * w0, "peak {peak:.3} vs {w0:.3} rad/s");
    // ROT is the rate of that yaw: about ω₀·1.5° = 1.18°/s = 70.7°/min RMS.
    let rot = rms(&rot_deg_min) / 60.0;
    assert!((rot / (w0 * 1.5) - 1.1).abs() < 0.15, "ROT {rot:.3}°/s RMS");
    // And the track is the low-frequency motion: the same, to the bit, as in calm water.
    let mut calm = simulator(&scenario_text("", "rudder_order"));
    let calm_outs = run(&mut calm, 1800.0, None);
    assert!(outs.iter().zip(&calm_outs).all(|(a, b)| a.truth.position == b.truth.position));
}

#[test]
fn the_built_in_autopilot_sees_the_wave_yaw() {
    let waves = "waves: { yaw_rms_deg: 1.5, period_s: 8.0 }\n";
    let rudder_rms = |text: &str| {
        let mut sim = simulator(text);
        let outs = run(&mut sim, 600.0, None);
        rms(&outs.iter().map(|o| o.status.rudder_order_rad.to_degrees()).collect::<Vec<_>>())
    };
    let calm = rudder_rms(&scenario_text("", "heading_order"));
    let rough = rudder_rms(&scenario_text(waves, "heading_order"));
    println!("built-in autopilot rudder order RMS: calm {calm:.3}°, 1.5° wave yaw {rough:.2}°");
    assert!(calm < 0.01, "{calm}");
    assert!(rough > 2.0, "{rough}");
}
