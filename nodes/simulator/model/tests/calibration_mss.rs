//! The model against Fossen's MSS Mariner (`mariner.m`, the nonlinear
//! Chislett–Strøm-Tejsen model): turning circle, zig-zags, IMO criteria.
//!
//! Reference figures: what MSS's `turncircle('mariner', …)` and
//! `zigzag('mariner', …)` print for ExTurnCircle.m / ExZigZag.m (Euler,
//! h = 0.1 s), kept in `vessel_sim_model::ship::mariner`. Those runs start at
//! rest in the model's own axes, and the MSS Mariner is asymmetric (its
//! Y0/N0 propeller terms yaw it 8° to starboard before the 35° port order at
//! 100 s), so MSS's printed figures carry that drift. For context only, the
//! tables also show the same MSS model re-measured by the IMO definitions
//! from its trimmed straight course (rudder −1.11°), computed with a
//! transcription of mariner.m — not a published figure, not asserted on.
//!
//! Run with `--nocapture` to see the tables. Tolerances and the gaps they
//! guard are explained next to each assertion and in README.md.

use vessel_sim_model::manoeuvres::imo_msc137;
use vessel_sim_model::ship::mariner;
use vessel_sim_model::{ManoeuvreOptions, ShipParams, TurningCircle, ZigZag, turning_circle, zigzag};

/// MSS from its trimmed straight course, IMO definitions (transcription of
/// mariner.m, Euler h = 0.1 s): (port turn, starboard turn).
const TRIMMED_ADVANCE_M: (f64, f64) = (596.0, 573.0);
const TRIMMED_TRANSFER_M: (f64, f64) = (440.0, 420.0);
const TRIMMED_TACTICAL_M: (f64, f64) = (1070.0, 1029.0);
/// … zig-zag overshoots [deg], (first to starboard, first to port): 10/10 first, second; 20/20 first, second.
const TRIMMED_ZZ10_DEG: ((f64, f64), (f64, f64)) = ((5.01, 4.53), (3.54, 6.23));
const TRIMMED_ZZ20_DEG: ((f64, f64), (f64, f64)) = ((7.89, 6.37), (6.78, 7.35));

fn mariner_turn() -> TurningCircle {
    let ship = ShipParams::mariner();
    match turning_circle(&ship, 35f64.to_radians(), &ManoeuvreOptions::TURNING_CIRCLE) {
        Ok(t) => t,
        Err(e) => panic!("turning circle failed: {e}"),
    }
}

fn mariner_zigzag(deg: f64) -> ZigZag {
    let ship = ShipParams::mariner();
    match zigzag(&ship, deg.to_radians(), deg.to_radians(), &ManoeuvreOptions::ZIGZAG) {
        Ok(z) => z,
        Err(e) => panic!("zig-zag {deg}/{deg} failed: {e}"),
    }
}

fn rel(model: f64, mss: f64) -> f64 {
    (model - mss) / mss
}

#[test]
fn turning_circle_35_against_mss() {
    let t = mariner_turn();
    // MSS's steady rate of turn: its steady speed over its steady radius (0.601°/s).
    let mss_rate_deg_s = (mariner::STEADY_SPEED_35_MPS / mariner::MSS_STEADY_RADIUS_M).to_degrees();
    let mut out =
        String::from("\nMariner 35° turning circle     model    MSS printed   model−MSS   MSS trimmed (port, stbd)\n");
    for (name, model, mss, trimmed) in [
        ("advance [m]", t.advance_m, mariner::MSS_ADVANCE_M, Some(TRIMMED_ADVANCE_M)),
        ("transfer [m]", t.transfer_m, mariner::MSS_TRANSFER_M, Some(TRIMMED_TRANSFER_M)),
        ("tactical diameter [m]", t.tactical_diameter_m, mariner::MSS_TACTICAL_DIAMETER_M, Some(TRIMMED_TACTICAL_M)),
        ("steady radius [m]", t.steady_radius_m, mariner::MSS_STEADY_RADIUS_M, None),
        ("steady speed [m/s]", t.steady_speed_mps, mariner::STEADY_SPEED_35_MPS, None),
        ("speed at 180° [m/s]", t.speed_at_180_mps, mariner::STEADY_SPEED_35_MPS, None),
        ("steady rate [deg/s]", t.steady_rate_radps.to_degrees(), mss_rate_deg_s, None),
        ("steady drift angle [deg]", t.steady_drift_angle_rad.to_degrees(), mariner::STEADY_DRIFT_35_DEG, None),
    ] {
        let trimmed = trimmed.map(|(p, s)| format!("{p:.0}, {s:.0}")).unwrap_or_default();
        out += &format!("  {name:<26} {model:>8.2} {mss:>10.2} {:>+10.1} %   {trimmed}\n", 100.0 * rel(model, mss));
    }
    out += &format!(
        "  time to 90° / 180° [s]     {:>8.1} / {:.1}   MSS trimmed: 121.5 / 268.3 (port), 116.5 / 258.6 (stbd)\n",
        t.time_to_90_s, t.time_to_180_s
    );
    eprintln!("{out}");

    // Calibrated figures (α from U0/R, the loss from MSS's steady speed, cβ
    // from its drift angle): these check the harness and the speed-scaled
    // steady state, 2 % is the harness's resolution plus cβ's effect on R.
    assert!(rel(t.steady_radius_m, mariner::MSS_STEADY_RADIUS_M).abs() < 0.02);
    assert!(rel(t.steady_speed_mps, mariner::STEADY_SPEED_35_MPS).abs() < 0.02);
    assert!((t.steady_drift_angle_rad.to_degrees() - mariner::STEADY_DRIFT_35_DEG).abs() < 0.2);
    assert!(rel(t.steady_rate_radps.to_degrees(), mss_rate_deg_s).abs() < 0.02);
    // Predicted: the speed is nearly steady by 180° in both models.
    assert!(rel(t.speed_at_180_mps, mariner::STEADY_SPEED_35_MPS).abs() < 0.03);
    // Predicted: advance within 10 % of MSS's printed figure (measured −1 %;
    // against the trimmed MSS the model is 13–17 % long, see README).
    assert!(rel(t.advance_m, mariner::MSS_ADVANCE_M).abs() < 0.10);
    // Predicted, a known gap: the Nomoto–Norrbin yaw builds up more slowly
    // than MSS's after hard over (90° in 139 s against 117–122 s), so the
    // tactical diameter is long: +11 % on the printed figure (+7 %/+11 % on
    // the trimmed). Asserted as 0…+15 %: within 15 %, and on the long side.
    let td = rel(t.tactical_diameter_m, mariner::MSS_TACTICAL_DIAMETER_M);
    assert!((0.0..0.15).contains(&td), "tactical diameter {:.1} %", 100.0 * td);
    // Not matched: transfer +29 % on the printed figure (+14 %/+19 % on the
    // trimmed; the printed one is the most affected by MSS's pre-execute
    // yaw). Guarded so that a change of the model that moves the gap must
    // update the README: +20…+35 %.
    let tr = rel(t.transfer_m, mariner::MSS_TRANSFER_M);
    assert!((0.20..0.35).contains(&tr), "transfer gap {:.1} %", 100.0 * tr);
}

#[test]
fn zigzags_against_mss() {
    let z10 = mariner_zigzag(10.0);
    let z20 = mariner_zigzag(20.0);
    let mut out = String::from(
        "\nMariner zig-zag overshoots [deg]   model   MSS printed   model−MSS   MSS trimmed (stbd first, port first)\n",
    );
    for (name, model, mss, trimmed) in [
        (
            "10/10 first",
            z10.first_overshoot_rad,
            mariner::MSS_ZIGZAG_10_FIRST_DEG,
            (TRIMMED_ZZ10_DEG.0.0, TRIMMED_ZZ10_DEG.1.0),
        ),
        (
            "10/10 second",
            z10.second_overshoot_rad,
            mariner::MSS_ZIGZAG_10_SECOND_DEG,
            (TRIMMED_ZZ10_DEG.0.1, TRIMMED_ZZ10_DEG.1.1),
        ),
        (
            "20/20 first",
            z20.first_overshoot_rad,
            mariner::MSS_ZIGZAG_20_FIRST_DEG,
            (TRIMMED_ZZ20_DEG.0.0, TRIMMED_ZZ20_DEG.1.0),
        ),
        (
            "20/20 second",
            z20.second_overshoot_rad,
            mariner::MSS_ZIGZAG_20_SECOND_DEG,
            (TRIMMED_ZZ20_DEG.0.1, TRIMMED_ZZ20_DEG.1.1),
        ),
    ] {
        let m = model.to_degrees();
        out +=
            &format!("  {name:<31} {m:>6.2} {mss:>10.2} {:>+10.2}°    {:.2}, {:.2}\n", m - mss, trimmed.0, trimmed.1);
    }
    out += &format!(
        "  time to first reversal [s]      {:>6.1} (10/10), {:.1} (20/20); MSS (transcription) 29.0, 33.6\n",
        z10.time_to_first_reversal_s, z20.time_to_first_reversal_s
    );
    eprintln!("{out}");

    let gap = |model: f64, mss_deg: f64| model.to_degrees() - mss_deg;
    // 10°/10°: within 2° (measured −1.8° and −1.5°), under-predicted.
    for g in [gap(z10.first_overshoot_rad, 5.0), gap(z10.second_overshoot_rad, 4.5)] {
        assert!((-2.0..0.0).contains(&g), "10/10 overshoot gap {g:.2}°");
    }
    // 20°/20°: not matched. Norrbin's α, calibrated on the 35° steady turn,
    // over-damps the yaw at 20° (and the model has no sway–yaw coupling), so
    // it under-predicts by 4.1° and 2.8°: guarded as −5°…−2°.
    for g in [gap(z20.first_overshoot_rad, 7.9), gap(z20.second_overshoot_rad, 6.4)] {
        assert!((-5.0..-2.0).contains(&g), "20/20 overshoot gap {g:.2}°");
    }
    // The ordering MSS shows holds: 20/20 overshoots more than 10/10, and
    // the second overshoot is smaller than the first.
    assert!(z20.first_overshoot_rad > z10.first_overshoot_rad);
    assert!(z10.second_overshoot_rad < z10.first_overshoot_rad);
    assert!(z20.second_overshoot_rad < z20.first_overshoot_rad);
}

#[test]
fn imo_msc137_criteria_reproduce_mss_verdicts() {
    let ship = ShipParams::mariner();
    let t = mariner_turn();
    let z10 = mariner_zigzag(10.0);
    let z20 = mariner_zigzag(20.0);
    let l = ship.length_m;
    let checks = imo_msc137(l, ship.reference_speed_mps, &t, &z10, &z20);
    let mut out = String::from("\nIMO MSC.137(76) for the Mariner (L = 160.93 m, L/V = 20.9 s)\n");
    for c in &checks {
        let (v, lim) = if c.name.contains("[rad]") {
            (format!("{:.2}°", c.value.to_degrees()), format!("{:.2}°", c.limit.to_degrees()))
        } else {
            (format!("{:.0} m = {:.2} L", c.value, c.value / l), format!("{:.2} L", c.limit / l))
        };
        out += &format!("  {:<36} {v:>18}  limit {lim:>8}  {}\n", c.name, if c.pass { "pass" } else { "FAIL" });
    }
    out += &format!(
        "  MSS printed: advance {:.2} L (pass), tactical diameter {:.2} L (FAIL)\n",
        mariner::MSS_ADVANCE_M / l,
        mariner::MSS_TACTICAL_DIAMETER_M / l
    );
    eprintln!("{out}");
    // The MSS Mariner passes the advance criterion (4.22 L) and fails the
    // tactical diameter (6.38 L ≥ 5 L); the model reproduces both verdicts.
    assert!(checks[0].pass, "advance {:.2} L", t.advance_m / l);
    assert!(!checks[1].pass, "tactical diameter {:.2} L", t.tactical_diameter_m / l);
    assert!(mariner::MSS_ADVANCE_M <= 4.5 * l && mariner::MSS_TACTICAL_DIAMETER_M > 5.0 * l);
    // Initial turning and yaw checking pass by a wide margin in both.
    assert!(checks[2..].iter().all(|c| c.pass));
}
