//! The ship file: the example loads, impossible files are rejected naming
//! the field, tables interpolate to the draught.

mod common;

use approx::assert_abs_diff_eq;
use planner_engine::ship::{EngineOrder, Manoeuvre, Ship, ShipError};
use planner_engine::turn::turning_circle;

fn example_text() -> String {
    std::fs::read_to_string(common::crate_dir().join("ships/example_container_2100teu.yaml")).unwrap_or_default()
}

#[test]
fn the_example_ship_loads_and_interpolates() {
    let ship = common::example_ship();
    assert_eq!(ship.draught_range_m(), (6.5, 10.5));
    let loaded = ship.at_draught(10.5).unwrap_or_else(|e| panic!("{e}"));
    let ballast = ship.at_draught(6.5).unwrap_or_else(|e| panic!("{e}"));
    let mid = ship.at_draught(8.5).unwrap_or_else(|e| panic!("{e}"));
    let v = 8.18;
    let r10 = 10f64.to_radians();
    let ml = loaded.turn_model(r10, v).unwrap_or_else(|e| panic!("{e}"));
    let mb = ballast.turn_model(r10, v).unwrap_or_else(|e| panic!("{e}"));
    let mm = mid.turn_model(r10, v).unwrap_or_else(|e| panic!("{e}"));
    // Halfway in draught: halfway in curvature and lag.
    assert_abs_diff_eq!(mm.a_omega_rad_s, 0.5 * (ml.a_omega_rad_s + mb.a_omega_rad_s), epsilon = 1e-12);
    assert_abs_diff_eq!(mm.t1_s * v, 0.5 * (ml.t1_s + mb.t1_s) * v, epsilon = 1e-9);
    // The loaded 10° row reproduces the scaled S175 circle it was fitted to.
    let c = turning_circle(&ml, v);
    println!("loaded 10°: {c:?}");
    assert_abs_diff_eq!(c.advance_m, 1020.0, epsilon = 3.0);
    assert_abs_diff_eq!(c.tactical_diameter_m, 1499.0, epsilon = 3.0);
    // Speed-free geometry: the same circle at half the speed.
    let slow = loaded.turn_model(r10, v / 2.0).unwrap_or_else(|e| panic!("{e}"));
    assert_abs_diff_eq!(turning_circle(&slow, v / 2.0).tactical_diameter_m, c.tactical_diameter_m, epsilon = 1e-6);
    // Between tabulated rudder angles: in between.
    let m7 = loaded.turn_model(7.5f64.to_radians(), v).unwrap_or_else(|e| panic!("{e}"));
    let m5 = loaded.turn_model(5f64.to_radians(), v).unwrap_or_else(|e| panic!("{e}"));
    assert!(m5.a_omega_rad_s < m7.a_omega_rad_s && m7.a_omega_rad_s < ml.a_omega_rad_s);
    // Outside the table: an error that says what the plan needs.
    match loaded.turn_model(20f64.to_radians(), v) {
        Err(ShipError::Invalid { field, reason, .. }) => {
            assert!(field.contains("turning.rudder") && reason.contains("20.0°"), "{field}: {reason}")
        }
        other => panic!("{other:?}"),
    }
    // Braking interpolated; IMO crash-stop reach ≤ 15 L holds for the example.
    let b = mid.braking(Manoeuvre::SLOW_AHEAD_TO_HALF_ASTERN).unwrap_or_else(|e| panic!("{e}"));
    assert_abs_diff_eq!(b.distance_m, 0.5 * (620.0 + 465.0), epsilon = 1e-9);
    let crash = loaded
        .braking(Manoeuvre { from: EngineOrder::FullAhead, to: EngineOrder::FullAstern })
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(crash.distance_m <= 15.0 * 183.0);
    assert!(loaded.braking(Manoeuvre { from: EngineOrder::HalfAhead, to: EngineOrder::Stop }).is_err());
    // Draught outside the tables is refused, not extrapolated.
    assert!(ship.at_draught(11.0).is_err() && ship.at_draught(6.0).is_err() && ship.at_draught(f64::NAN).is_err());
    // Speed loss (seed 001 eq. 2–6) at the loaded draught.
    let phi = loaded.hull_rudder_factor();
    println!(
        "Φ loaded {phi:.3}, V̄(10°) {:.3}, V̄(15°) {:.3}",
        loaded.steady_speed_ratio(r10),
        loaded.steady_speed_ratio(15f64.to_radians())
    );
    assert!((3.0..4.5).contains(&phi));
}

/// Seed 001 eq. 3–6 checked against KVLCC2 (simulation.md: speed falls to
/// 0.43·U₀ at 180° with 35° rudder, MMG). KVLCC2 full scale: Lpp 320 m, B 58 m,
/// d 20.8 m; rudder 112.6 m², span 15.77 m (the L7 model's A_R 0.0539 m²,
/// H_R 0.345 m scaled ×320/7); stern cut-up assumed 3 % of L·d (σk = 0.97).
/// With S̄p as the fraction of eq. 5 the formula gives 0.44; read as the
/// percentage the seed's text says, 0.26.
#[test]
fn speed_loss_formula_matches_kvlcc2_with_the_fraction() {
    let yaml = "name: KVLCC2\nlength_pp_m: 320.0\nbeam_m: 58.0\nrudder: { area_m2: 112.6, height_m: 15.77 }\n\
        stern_cutup_area_m2: 199.7\nservice_speed_kn: 15.5\n\
        loaded: { draught_m: 20.8, block_coefficient: 0.81, windage_area_m2: 3000, turning: { reference_speed_kn: 15.5, rudder: [ { rudder_deg: 35, a_omega_deg_s: 0.3, t1_s: 100, t2_s: 10 } ] } }\n\
        ballast: { draught_m: 10.0, block_coefficient: 0.78, windage_area_m2: 5000, turning: { reference_speed_kn: 15.5, rudder: [ { rudder_deg: 35, a_omega_deg_s: 0.3, t1_s: 100, t2_s: 10 } ] } }\n";
    let ship = Ship::from_yaml(yaml, "kvlcc2.yaml").unwrap_or_else(|e| panic!("{e}"));
    let at = ship.at_draught(20.8).unwrap_or_else(|e| panic!("{e}"));
    let v = at.steady_speed_ratio(35f64.to_radians());
    println!("KVLCC2 Φ {:.3}, V̄(35°) {v:.3} (MMG 0.43)", at.hull_rudder_factor());
    assert_abs_diff_eq!(v, 0.43, epsilon = 0.03);
    // The percentage reading, for the record.
    let lt = 320.0 * 20.8;
    let sigma: f64 = 1.0 - 199.7 / lt;
    let phi_pct = (320.0 / 58.0) * sigma * sigma / (100.0 * 112.6 / lt + 15.77f64.powi(2) / 112.6).sqrt();
    let v_pct = 1.0 - 0.056 * 35.0 / phi_pct;
    assert!((v_pct - 0.43).abs() > 0.1, "{v_pct}");
}

#[test]
fn a_row_given_only_as_a_turning_circle_is_fitted() {
    let text = example_text().replace(
        "- { rudder_deg: 15, a_omega_deg_s: 0.9082, t1_s: 30.81, t2_s: 6.162 }",
        "- { rudder_deg: 15, advance_m: 800.0, transfer_m: 560.0, tactical_diameter_m: 1090.0 }",
    );
    assert!(text.contains("advance_m: 800.0"));
    let ship = Ship::from_yaml(&text, "circle.yaml").unwrap_or_else(|e| panic!("{e}"));
    let m =
        ship.at_draught(10.5).and_then(|a| a.turn_model(15f64.to_radians(), 8.18)).unwrap_or_else(|e| panic!("{e}"));
    let c = turning_circle(&m, 8.18);
    assert_abs_diff_eq!(c.advance_m, 800.0, epsilon = 2.0);
    assert_abs_diff_eq!(c.tactical_diameter_m, 1090.0, epsilon = 2.0);
}

#[test]
fn impossible_ship_files_name_the_field() {
    let base = example_text();
    // (replace this, with that, expected field, expected words in the reason)
    let cases: [(&str, &str, &str, &str); 16] = [
        ("length_pp_m: 183.0", "length_pp_m: -183.0", "length_pp_m", "positive"),
        ("beam_m: 32.2", "beam_m: 3.2", "beam_m", "L/B"),
        ("  draught_m: 6.5", "  draught_m: 11.5", "ballast.draught_m", "less than the loaded"),
        ("block_coefficient: 0.66", "block_coefficient: 1.3", "loaded.block_coefficient", "0.3..1.0"),
        ("area_m2: 35.0", "area_m2: 300.0", "rudder.area_m2", "not a rudder"),
        ("stern_cutup_area_m2: 77.0", "stern_cutup_area_m2: 5000.0", "stern_cutup_area_m2", "σk"),
        ("t1_s: 30.81, t2_s: 6.162 }", "t1_s: 6.0, t2_s: 30.0 }", "loaded.turning.rudder[0].t1_s", "T1"),
        ("a_omega_deg_s: 0.3570,", "a_omega_deg_s: 0.0,", "loaded.turning.rudder[0].a_omega_deg_s", "rate of turn"),
        (
            "- { rudder_deg: 5, a_omega_deg_s: 0.3570",
            "- { rudder_deg: 12, a_omega_deg_s: 0.3570",
            "loaded.turning.rudder[1].rudder_deg",
            "increasing",
        ),
        ("a_omega_deg_s: 0.9082", "a_omega_deg_s: 0.5", "loaded.turning.rudder[2]", "tighter"),
        (
            "tactical_diameter_m: 1499.0",
            "tactical_diameter_m: 2600.0",
            "loaded.turning.rudder[1].tactical_diameter_m",
            "25 %",
        ),
        ("transfer_m: 676.0", "transfer_m: 1600.0", "loaded.turning.rudder[1].transfer_m", "less than the tactical"),
        (
            "distance_m: 620.0, time_s: 250.0",
            "distance_m: 1620.0, time_s: 250.0",
            "loaded.braking[2].distance_m",
            "initial speed",
        ),
        (
            "{ from: slow_ahead, to: half_astern, initial_speed_kn: 8.0",
            "{ from: stop, to: half_astern, initial_speed_kn: 8.0",
            "loaded.braking[2].to",
            "standard",
        ),
        (
            "{ from: slow_ahead, to: stop, initial_speed_kn: 8.0",
            "{ from: slow_ahead, to: half_astern, initial_speed_kn: 8.0",
            "loaded.braking[4].from",
            "twice",
        ),
        ("reference_speed_kn: 15.9", "reference_speed_kn: 0", "loaded.turning.reference_speed_kn", "trial speed"),
    ];
    for (from, to, field, words) in cases {
        assert!(base.contains(from), "example lacks {from:?}");
        let text = base.replacen(from, to, 1);
        match Ship::from_yaml(&text, "bad.yaml") {
            Err(ShipError::Invalid { file, field: f, reason }) => {
                assert_eq!(file, "bad.yaml");
                assert_eq!(f, field, "{to}: {reason}");
                assert!(reason.contains(words), "{to}: {reason}");
            }
            other => panic!("{to}: {other:?}"),
        }
    }
    // Shape errors from serde: unknown key, wrong type, missing key.
    for (from, to, words) in [
        ("beam_m: 32.2", "beam_m: 32.2\nbeem_m: 32.2", "beem_m"),
        ("beam_m: 32.2", "beam_m: wide", "beam_m"),
        ("service_speed_kn: 20.8\n", "", "service_speed_kn"),
        ("from: slow_ahead, to: half_astern", "from: slow_ahaed, to: half_astern", "slow_ahaed"),
    ] {
        let text = base.replacen(from, to, 1);
        match Ship::from_yaml(&text, "bad.yaml") {
            Err(ShipError::Format { message, .. }) => assert!(message.contains(words), "{message}"),
            other => panic!("{to}: {other:?}"),
        }
    }
}
