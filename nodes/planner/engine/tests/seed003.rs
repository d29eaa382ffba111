//! Seed 003's table (methods.md §6): observed turns of "Oxford" (rows 1–2)
//! and "Sheila Ann" (rows 3–5) against the two-phase model.

use approx::assert_abs_diff_eq;
use planner_engine::turn::{ArcSpeed, TurnModel, integrate_track, turn_report};

/// (ΔK_exp °, aω °/s, T1 s, T2 s, paper Δt1 s, Δt2 s, τ s, ΔK1 °, ΔK2 °)
type Row = (f64, f64, f64, f64, f64, f64, f64, f64, f64);
const TABLE: [Row; 5] = [
    (28.0, 0.88, 9.61, 1.69, 37.0, 8.0, 45.0, 24.0, 4.0),
    (35.0, 1.28, 8.89, 1.54, 34.0, 8.0, 42.0, 30.0, 5.0),
    (41.0, 0.19, 12.0, 4.0, 225.0, 13.0, 238.0, 40.0, 2.0),
    (64.0, 0.17, 12.0, 4.0, 380.0, 13.0, 393.0, 62.0, 2.0),
    (62.0, 0.24, 12.0, 4.0, 265.0, 13.0, 278.0, 60.0, 2.0),
];

/// τ of the superposition model as methods.md §6 quotes it.
const TAU_METHODS: [f64; 5] = [47.0, 41.3, 237.5, 398.2, 280.1];

#[test]
fn all_five_rows_tau_within_5_percent_dk1_within_1_5_degrees() {
    for (i, &(dk, aw, t1, t2, _dt1, _dt2, tau, dk1, dk2)) in TABLE.iter().enumerate() {
        let r = turn_report(aw, t1, t2, dk, 10.0).expect("row solves");
        println!(
            "row {}: Δt1 {:.1} s, Δt2 {:.1} s, τ {:.1} s (paper {tau}), ΔK1 {:.2}° (paper {dk1}), ΔK2 {:.2}° (paper {dk2})",
            i + 1,
            r.dt1_s,
            r.dt2_s,
            r.tau_s,
            r.dk1_deg,
            r.dk2_deg
        );
        assert!((r.tau_s - tau).abs() <= 0.05 * tau, "row {}: τ {} vs {tau}", i + 1, r.tau_s);
        assert!((r.dk1_deg - dk1).abs() <= 1.5, "row {}: ΔK1 {} vs {dk1}", i + 1, r.dk1_deg);
        // The paper rounds ΔK2 to whole degrees.
        assert!((r.dk2_deg - dk2).abs() <= 1.0, "row {}: ΔK2 {} vs {dk2}", i + 1, r.dk2_deg);
        assert_abs_diff_eq!(r.dk1_deg + r.dk2_deg, dk, epsilon = 1e-9);
        assert_abs_diff_eq!(r.tau_s, TAU_METHODS[i], epsilon = 0.05);
    }
}

#[test]
fn the_turn_ends_with_zero_rate_of_turn_on_the_new_course() {
    for &(dk, aw, t1, t2, ..) in &TABLE {
        for sign in [1.0, -1.0] {
            let m = TurnModel::new(aw.to_radians(), t1, t2).expect("valid model");
            let turn = m.solve(sign * dk.to_radians()).expect("solves");
            assert_abs_diff_eq!(turn.rate(turn.tau_s() - 1e-9), 0.0, epsilon = 1e-9);
            assert_abs_diff_eq!(turn.heading(turn.tau_s()), sign * dk.to_radians(), epsilon = 1e-9);
            // The rate never reverses during the turn: the heading grows monotonically.
            let n = 400;
            let mut last = 0.0;
            for k in 1..=n {
                let h = turn.heading(turn.tau_s() * k as f64 / n as f64) * sign;
                assert!(h >= last - 1e-12);
                last = h;
            }
        }
    }
}

#[test]
fn simpson_track_agrees_with_a_fine_reference_integral() {
    // Row 1 at 10 m/s: the track end by Simpson with h ≤ 1 s against a
    // midpoint sum with h = 1 ms.
    let m = TurnModel::new(0.88f64.to_radians(), 9.61, 1.69).expect("valid model");
    let turn = m.solve(28f64.to_radians()).expect("solves");
    let track = integrate_track(&turn, &ArcSpeed::constant(10.0), 0.0, 0.0).expect("integrates");
    let end = track.end();
    let (mut x, mut y) = (0.0, 0.0);
    let h = 1e-3;
    let n = (turn.tau_s() / h).ceil() as usize;
    let h = turn.tau_s() / n as f64;
    for k in 0..n {
        let psi = turn.heading((k as f64 + 0.5) * h);
        x += 10.0 * psi.cos() * h;
        y += 10.0 * psi.sin() * h;
    }
    assert_abs_diff_eq!(end.x_m, x, epsilon = 1e-3);
    assert_abs_diff_eq!(end.y_m, y, epsilon = 1e-3);
}

#[test]
fn turn_calculator_rejects_nonsense() {
    assert!(turn_report(0.0, 10.0, 2.0, 30.0, 10.0).is_err());
    assert!(turn_report(0.5, 2.0, 10.0, 30.0, 10.0).is_err(), "T1 must be the larger");
    assert!(turn_report(0.5, 10.0, 10.0, 30.0, 10.0).is_err());
    assert!(turn_report(0.5, 10.0, 2.0, f64::NAN, 10.0).is_err());
    assert!(turn_report(0.5, 10.0, 2.0, 30.0, 0.0).is_err());
    assert!(turn_report(0.5, 10.0, 2.0, 200.0, 10.0).is_err());
}
