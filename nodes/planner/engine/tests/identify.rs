//! `planner identify` (src/identify): the seed 003 model and the first-order
//! Nomoto model fitted to recordings.
//!
//! (a) data made by the seed 003 model itself, with noise: the parameters
//!     fall within their 95 % intervals (coverage over ten noise seeds);
//! (b) the simulated ship (vessel-sim-model: second-order Nomoto, Norrbin,
//!     steering gear, sensor noise, a current): parameters and responses
//!     recovered, IMO figures as the simulator's own manoeuvre runner gives;
//! (c) seed 003's table (methods.md §6): the identified models give the
//!     table's τ within 5 %;
//! (d) poor excitation refused, with the reason;
//! and the ship file's turning table updated in place.

use planner_engine::identify::ship_edit::update_turning_table;
use planner_engine::identify::{
    FitSource, HeadingSample, IdentifySettings, ManoeuvreKind, ModelOrder, PositionSample, Record, RudderFit,
    RudderSource, SpeedSource, identify,
};
use planner_engine::turn::TurnModel;
use vessel_sim_model::rng::{Gaussian, SplitMix64};
use vessel_sim_model::{
    Current, Environment, InitialState, Inputs, ManoeuvreOptions, NoiseSigmas, SensorConfig, Sensors, ShipParams,
    SteadyTurn, TurnSpeedLoss, TurningRow, Vessel,
};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// A record made by the linear model with gain `unit.a_omega_rad_s` per
/// radian of rudder and time constants T1, T2, for ideal rudder steps
/// `(time, new level)`: superposition of seed 003's ω1 and K(t).
fn synthetic(unit: &TurnModel, steps: &[(f64, f64)], end_s: f64, rot_sigma: f64, seed: u64) -> Record {
    let dt = 0.5;
    let mut noise = Gaussian::new(SplitMix64::new(seed));
    let (mut heading, mut rudder, mut speed) = (Vec::new(), Vec::new(), Vec::new());
    let mut t = 0.0;
    while t <= end_s {
        let (mut r, mut psi, mut level, mut prev) = (0.0, 0.3, 0.0, 0.0);
        for &(ts, d) in steps {
            if ts <= t {
                level = d;
            }
            r += (d - prev) * unit.step_rate(t - ts);
            psi += (d - prev) * unit.step_heading(t - ts);
            prev = d;
        }
        heading.push(HeadingSample {
            t_s: t,
            heading_rad: (psi + noise.sample(0.1 * DEG)).rem_euclid(std::f64::consts::TAU),
            rate_of_turn_radps: Some(r + noise.sample(rot_sigma)),
        });
        rudder.push((t, level));
        speed.push((t, 6.0 + noise.sample(0.05)));
        t += dt;
    }
    Record {
        heading,
        rudder,
        rudder_source: RudderSource::Order,
        speed,
        speed_source: SpeedSource::ThroughWater,
        transverse_speed: Vec::new(),
        positions: Vec::new(),
    }
}

fn turn_at(fits: &[RudderFit], deg: f64) -> &RudderFit {
    match fits.iter().find(|f| (f.rudder_rad / DEG - deg).abs() < 0.5) {
        Some(f) => f,
        None => panic!("no fit at {deg}°: {fits:#?}"),
    }
}

fn within(value: f64, truth: f64, half: Option<f64>) -> bool {
    half.is_some_and(|h| (value - truth).abs() <= h)
}

#[test]
fn a_seed_003_model_with_noise_is_recovered_within_its_intervals() {
    // Oxford, seed 003 row 1: aω = 0.88°/s (taken at 10° rudder), T1 = 9.61 s,
    // T2 = 1.69 s; a starboard and a port turn, gyro ROT noise 0.02°/s.
    let beta = 10.0 * DEG;
    let unit = TurnModel { a_omega_rad_s: 0.88 * DEG / beta, t1_s: 9.61, t2_s: 1.69 };
    let steps = [(60.0, beta), (180.0, 0.0), (300.0, -beta), (420.0, 0.0)];
    let (mut hits, runs) = ([0usize; 3], 10u64);
    for seed in 0..runs {
        let rec = synthetic(&unit, &steps, 540.0, 0.02 * DEG, seed);
        let id = identify(&rec, &IdentifySettings::default()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(id.manoeuvres.len(), 2);
        let f = turn_at(&id.turns, 10.0);
        assert_eq!(f.order, Some(ModelOrder::Second), "{f:#?}");
        let s = f.second.unwrap_or_else(|| panic!("second order"));
        let truth = [0.88 * DEG, 9.61, 1.69];
        for (i, (e, t)) in [s.a_omega_rad_s, s.t1_s, s.t2_s].iter().zip(truth).enumerate() {
            hits[i] += usize::from(within(e.value, t, e.half_width_95));
        }
        println!(
            "seed {seed}: aω {:.5} ± {:.5}°/s, T1 {:.3} ± {:.3} s, T2 {:.3} ± {:.3} s",
            s.a_omega_rad_s.value / DEG,
            s.a_omega_rad_s.half_width_95.unwrap_or(0.0) / DEG,
            s.t1_s.value,
            s.t1_s.half_width_95.unwrap_or(0.0),
            s.t2_s.value,
            s.t2_s.half_width_95.unwrap_or(0.0)
        );
        if seed == 0 {
            println!("{}", planner_engine::identify::report::format_identification(&id));
            // Tight enough to plan with: aω to 1 %, T1 to 5 %, T2 to 15 %.
            assert!(s.a_omega_rad_s.relative() < 0.01, "{:?}", s.a_omega_rad_s);
            assert!(s.t1_s.relative() < 0.05, "{:?}", s.t1_s);
            assert!(s.t2_s.relative() < 0.15, "{:?}", s.t2_s);
        }
    }
    println!("95 % intervals holding the truth over {runs} seeds (aω, T1, T2): {hits:?}");
    // Binomial(10, 0.95): 8 or more with probability 0.99.
    assert!(hits.iter().all(|&h| h >= 8), "{hits:?}");
}

#[test]
fn c_seed_003_table_tau_reproduced_within_5_percent() {
    // (ΔK °, aω °/s, T1 s, T2 s, paper τ s) of methods.md §6.
    let table = [
        (28.0, 0.88, 9.61, 1.69, 45.0),
        (35.0, 1.28, 8.89, 1.54, 42.0),
        (41.0, 0.19, 12.0, 4.0, 238.0),
        (64.0, 0.17, 12.0, 4.0, 393.0),
        (62.0, 0.24, 12.0, 4.0, 278.0),
    ];
    let beta = 10.0 * DEG;
    for (row, &(dk, aw, t1, t2, tau_paper)) in table.iter().enumerate() {
        // The observed turn: rudder β, counter-rudder −β for Δt2, midships.
        let truth = TurnModel { a_omega_rad_s: aw * DEG, t1_s: t1, t2_s: t2 };
        let turn = truth.solve(dk * DEG).unwrap_or_else(|e| panic!("{e}"));
        let unit = TurnModel { a_omega_rad_s: aw * DEG / beta, t1_s: t1, t2_s: t2 };
        let t0 = 60.0;
        let steps = [(t0, beta), (t0 + turn.dt1_s, -beta), (t0 + turn.tau_s(), 0.0)];
        let rec = synthetic(&unit, &steps, t0 + turn.tau_s() + 120.0, 0.01 * DEG, 100 + row as u64);
        let id = identify(&rec, &IdentifySettings::default()).unwrap_or_else(|e| panic!("row {}: {e}", row + 1));
        assert_eq!(id.manoeuvres[0].kind, ManoeuvreKind::TwoPhaseTurn);
        let f = turn_at(&id.turns, 10.0);
        let m = f.model.unwrap_or_else(|| panic!("row {}: {f:#?}", row + 1));
        let tau = m.solve(dk * DEG).unwrap_or_else(|e| panic!("{e}")).tau_s();
        println!(
            "row {}: aω {:.4}°/s T1 {:.2} s T2 {:.2} s ({:?}): τ {tau:.1} s (model {:.1} s, paper {tau_paper} s)",
            row + 1,
            m.a_omega_rad_s / DEG,
            m.t1_s,
            m.t2_s,
            f.order,
            turn.tau_s()
        );
        assert!((tau - tau_paper).abs() <= 0.05 * tau_paper, "row {}: τ {tau} vs {tau_paper}", row + 1);
        assert!((tau - turn.tau_s()).abs() <= 0.02 * turn.tau_s(), "row {}: τ {tau} vs {}", row + 1, turn.tau_s());
    }
}

fn refused(fits: &[RudderFit]) -> String {
    fits.iter().filter_map(|f| f.refused.clone()).collect::<Vec<_>>().join("; ")
}

#[test]
fn d_poor_excitation_is_refused_with_the_reason() {
    let beta = 10.0 * DEG;
    let unit = TurnModel { a_omega_rad_s: 0.088, t1_s: 9.61, t2_s: 1.69 };
    let s = IdentifySettings::default();

    // A 2° rudder step.
    let rec = synthetic(&unit, &[(60.0, 2.0 * DEG), (180.0, 0.0)], 300.0, 0.01 * DEG, 1);
    let e = identify(&rec, &s).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("rudder step of 2.0° is below the 3.0°"), "{e}");

    // Rudder held 6 s.
    let rec = synthetic(&unit, &[(60.0, beta), (66.0, 0.0)], 300.0, 0.01 * DEG, 2);
    let id = identify(&rec, &s).unwrap_or_else(|e| panic!("{e}"));
    let why = id.manoeuvres[0].skipped.clone().unwrap_or_default();
    assert!(why.contains("held 6.0 s") && why.contains("too short"), "{why}");
    assert!(id.turns.is_empty());

    // Held 40 s on a ship with T1 + T2 = 36 s: the steady rate is not reached.
    let slow = TurnModel { a_omega_rad_s: 0.03, t1_s: 30.0, t2_s: 6.0 };
    let rec = synthetic(&slow, &[(60.0, beta), (100.0, 0.0)], 400.0, 0.01 * DEG, 3);
    let id = identify(&rec, &s).unwrap_or_else(|e| panic!("{e}"));
    let why = refused(&id.turns);
    assert!(why.contains("steady rate of turn was not reached"), "{why}");

    // A turn buried in noise: 0.03°/s steady against 0.15°/s of ROT noise.
    let weak = TurnModel { a_omega_rad_s: 0.03 * DEG / beta, t1_s: 9.61, t2_s: 1.69 };
    let rec = synthetic(&weak, &[(60.0, beta), (180.0, 0.0)], 300.0, 0.15 * DEG, 4);
    let id = identify(&rec, &s).unwrap_or_else(|e| panic!("{e}"));
    let why = refused(&id.turns);
    assert!(why.contains("not determined") || why.contains("times the residual noise"), "{why}");

    // The rate of turn signed the other way.
    let mut rec = synthetic(&unit, &[(60.0, beta), (180.0, 0.0)], 300.0, 0.01 * DEG, 5);
    for h in rec.heading.iter_mut() {
        h.rate_of_turn_radps = h.rate_of_turn_radps.map(|r| -r);
        h.heading_rad = (-h.heading_rad).rem_euclid(std::f64::consts::TAU);
    }
    let id = identify(&rec, &s).unwrap_or_else(|e| panic!("{e}"));
    assert!(refused(&id.turns).contains("against the rudder"), "{}", refused(&id.turns));

    // No straight approach: the ship is already turning at the first order.
    let rec = synthetic(&unit, &[(0.0, beta), (20.0, 0.0), (25.0, beta), (150.0, 0.0)], 300.0, 0.01 * DEG, 6);
    let e = identify(&rec, &s).err().map(|e| e.to_string()).unwrap_or_default();
    assert!(e.contains("not from a steady straight course") || e.contains("straight approach"), "{e}");

    // Speed falling by half in the turn.
    let mut rec = synthetic(&unit, &[(60.0, beta), (180.0, 0.0)], 300.0, 0.01 * DEG, 7);
    for (t, u) in rec.speed.iter_mut() {
        if *t > 60.0 {
            *u *= (1.0 - (*t - 60.0) / 120.0).max(0.5);
        }
    }
    let id = identify(&rec, &s).unwrap_or_else(|e| panic!("{e}"));
    let why = id.manoeuvres[0].skipped.clone().unwrap_or_default();
    assert!(why.contains("speed changed by up to 5"), "{why}");

    // T2 of 0.3 s under 0.5 s sampling and noise: not separable, first order.
    let fast = TurnModel { a_omega_rad_s: 0.088, t1_s: 20.0, t2_s: 0.3 };
    let rec = synthetic(&fast, &[(60.0, beta), (200.0, 0.0), (320.0, -beta), (460.0, 0.0)], 580.0, 0.05 * DEG, 8);
    let id = identify(&rec, &s).unwrap_or_else(|e| panic!("{e}"));
    let f = turn_at(&id.turns, 10.0);
    match &f.order {
        Some(ModelOrder::First { why }) => assert!(why.contains("T2"), "{why}"),
        other => panic!("expected the first-order fallback, got {other:?}: {f:#?}"),
    }
    // The first-order T is T1 + T2 of the data's model, nearly.
    let t = f.first.map(|p| p.t_s.value).unwrap_or(0.0);
    assert!((t - 20.3).abs() < 0.5, "T = {t}");
    let m = f.model.unwrap_or_else(|| panic!("a model"));
    assert!((m.t1_s + m.t2_s - t).abs() < 1e-9 && (m.t2_s / m.t1_s - 0.2).abs() < 1e-12);

    // Fewer manoeuvres than asked.
    let rec = synthetic(&unit, &[(60.0, beta), (180.0, 0.0)], 300.0, 0.01 * DEG, 9);
    let id = identify(&rec, &IdentifySettings { min_manoeuvres: 2, ..IdentifySettings::default() })
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(refused(&id.turns).contains("fewer than the 2 asked"), "{}", refused(&id.turns));

    // Not enough data at all.
    let mut rec = synthetic(&unit, &[(60.0, beta)], 300.0, 0.01 * DEG, 10);
    rec.rudder.truncate(3);
    assert!(identify(&rec, &s).is_err());
}

// ---------------------------------------------------------------------------
// (b) the simulator.

/// What the simulated run gives: the record twice (rudder from the order
/// and from the angle indicator), and the true states.
struct SimRun {
    by_order: Record,
    by_feedback: Record,
}

/// Runs `ship` at 0.1 s steps, reading every instrument at 2 Hz, with the
/// rudder order from `order(t, heading change since start, rate)`.
fn run_sim(
    ship: &ShipParams,
    current: Current,
    seed: u64,
    duration_s: f64,
    mut order: impl FnMut(f64, f64, f64) -> f64,
) -> SimRun {
    let start = InitialState::new(usv_navmath::GeoPoint::from_degrees(46.3, 30.7, 0.0), 0.5, ship.reference_speed_mps);
    let env = Environment { current, ..Environment::default() };
    let mut v = Vessel::new(ship.clone(), start, env).unwrap_or_else(|e| panic!("{e}"));
    let mut sensors = Sensors::new(SensorConfig { noise: NoiseSigmas::typical(), seed, ..SensorConfig::default() })
        .unwrap_or_else(|e| panic!("{e}"));
    let mut rec = Record {
        heading: Vec::new(),
        rudder: Vec::new(),
        rudder_source: RudderSource::Order,
        speed: Vec::new(),
        speed_source: SpeedSource::ThroughWater,
        transverse_speed: Vec::new(),
        positions: Vec::new(),
    };
    let mut feedback = Vec::new();
    let psi0 = v.state().heading_unwrapped_rad;
    let steps = (duration_s / 0.1).round() as usize;
    for k in 0..=steps {
        let s = *v.state();
        let o = order(s.time_s, s.heading_unwrapped_rad - psi0, s.yaw_rate_radps);
        if k % 5 == 0 {
            let r = sensors.read(&s);
            rec.heading.push(HeadingSample {
                t_s: s.time_s,
                heading_rad: r.heading_rad,
                rate_of_turn_radps: Some(r.rate_of_turn_radps),
            });
            rec.rudder.push((s.time_s, o));
            feedback.push((s.time_s, r.rudder_angle_rad));
            rec.speed.push((s.time_s, r.water_speed_longitudinal_mps));
            rec.transverse_speed.push((s.time_s, r.water_speed_transverse_mps));
            rec.positions.push(PositionSample { t_s: s.time_s, position: r.gnss.position });
        }
        if k < steps {
            v.step(&Inputs::rudder(o), 0.1).unwrap_or_else(|e| panic!("{e}"));
        }
    }
    let by_feedback = Record { rudder: feedback, rudder_source: RudderSource::Feedback, ..rec.clone() };
    SimRun { by_order: rec, by_feedback }
}

/// The test programme: 10° to starboard and to port, a 20° turning circle to
/// starboard, a 10°/10° zig-zag, each from a steady straight course.
fn programme() -> impl FnMut(f64, f64, f64) -> f64 {
    let mut zz_order = 0.0f64;
    let mut zz_psi0 = None;
    let mut reversals = 0;
    move |t, psi, r| match t {
        t if t < 120.0 => 0.0,
        t if t < 270.0 => 10.0 * DEG,
        t if t < 470.0 => 0.0,
        t if t < 620.0 => -10.0 * DEG,
        t if t < 820.0 => 0.0,
        t if t < 970.0 => 20.0 * DEG,
        t if t < 1170.0 => 0.0,
        _ => {
            // The zig-zag switching logic of MSS and of the IMO test.
            let p0 = *zz_psi0.get_or_insert(psi);
            let d = psi - p0;
            if reversals == 0 && zz_order == 0.0 {
                zz_order = 10.0 * DEG;
            }
            if reversals < 4 {
                if (zz_order > 0.0 && d >= 10.0 * DEG && r > 0.0) || (zz_order < 0.0 && d <= -10.0 * DEG && r < 0.0) {
                    zz_order = -zz_order;
                    reversals += 1;
                }
                if reversals == 4 {
                    zz_order = 0.0;
                }
            }
            zz_order
        }
    }
}

/// The example patrol vessel's loaded 10° row as the simulated ship
/// (linear: α = 0, T3 = 0): aω = 1.5589°/s at 8 kn, T1 = 12.72 s, T2 = 2.544 s.
fn linear_patrol_vessel() -> ShipParams {
    ShipParams::from_nomoto(38.0, 8.0 * 1852.0 / 3600.0, 1.5589 / 10.0, 12.72, 2.544, 0.0)
}

#[test]
fn b_simulated_ship_with_noise_and_current_is_recovered() {
    let ship = linear_patrol_vessel();
    let run = run_sim(&ship, Current::Constant { set_rad: 60.0 * DEG, drift_mps: 0.5 }, 7, 1500.0, programme());
    let settings = IdentifySettings { length_m: Some(38.0), ..IdentifySettings::default() };

    // Driven by the rudder angle indicator the model is the simulator's own.
    let id = identify(&run.by_feedback, &settings).unwrap_or_else(|e| panic!("{e}"));
    println!("{}", planner_engine::identify::report::format_identification(&id));
    let kinds: Vec<ManoeuvreKind> = id.manoeuvres.iter().map(|m| m.kind).collect();
    assert_eq!(kinds, [ManoeuvreKind::Turn, ManoeuvreKind::Turn, ManoeuvreKind::Turn, ManoeuvreKind::ZigZag]);
    let f10 = turn_at(&id.turns, 10.0);
    assert_eq!(f10.order, Some(ModelOrder::Second), "{f10:#?}");
    let s = f10.second.unwrap_or_else(|| panic!("second order"));
    let (aw, t1, t2) = (s.a_omega_rad_s.value / DEG, s.t1_s.value, s.t2_s.value);
    println!("10° from the indicator: aω {aw:.4}°/s, T1 {t1:.2} s, T2 {t2:.3} s (truth 1.5589, 12.72, 2.544)");
    assert!((aw - 1.5589).abs() < 0.01 * 1.5589, "aω {aw}");
    assert!((t1 - 12.72).abs() < 0.05 * 12.72, "T1 {t1}");
    assert!((t2 - 2.544).abs() < 0.2 * 2.544, "T2 {t2}");
    // 20°: the linear ship turns twice as fast.
    let f20 = turn_at(&id.turns, 20.0);
    let m20 = f20.model.unwrap_or_else(|| panic!("{f20:#?}"));
    assert!((m20.a_omega_rad_s / DEG - 3.1178).abs() < 0.02 * 3.1178, "{m20:?}");
    // The zig-zag: the second order is recovered from it too; the first
    // order is the best one-pole fit of a two-pole ship at the zig-zag's
    // frequencies, with K and T both some 12 % above the two-pole K and
    // T1 + T2 (the structure differs, so the coefficients do).
    let z = turn_at(&id.zigzags, 10.0);
    assert_eq!(z.source, FitSource::ZigZags);
    let zs = z.second.unwrap_or_else(|| panic!("{z:#?}"));
    assert!((zs.k_per_s.value - 0.15589).abs() < 0.02 * 0.15589, "K {:?}", zs.k_per_s);
    assert!((zs.t1_s.value - 12.72).abs() < 0.05 * 12.72, "T1 {:?}", zs.t1_s);
    let p = z.first.unwrap_or_else(|| panic!("{z:#?}"));
    println!("zig-zag first order: K {:.4} 1/s, T {:.2} s", p.k_per_s.value, p.t_s.value);
    assert!((p.k_per_s.value - 0.15589).abs() < 0.2 * 0.15589, "K {:?}", p.k_per_s);
    assert!((p.t_s.value - 15.26).abs() < 0.2 * 15.26, "T {:?}", p.t_s);

    // MSC.137(76) figures against the simulator's own runner (still water,
    // no noise): the current is taken out of the positions.
    let tc = vessel_sim_model::turning_circle(&ship, 20.0 * DEG, &ManoeuvreOptions::TURNING_CIRCLE)
        .unwrap_or_else(|e| panic!("{e}"));
    let ours = id
        .msc
        .turning_circles
        .iter()
        .find(|c| (c.rudder_rad / DEG - 20.0).abs() < 0.5)
        .unwrap_or_else(|| panic!("{:#?}", id.msc));
    let td = ours.tactical_diameter_m.unwrap_or(0.0);
    println!(
        "20° circle: advance {:.1} m (simulator {:.1}), tactical diameter {td:.1} m (simulator {:.1})",
        ours.advance_m, tc.advance_m, tc.tactical_diameter_m
    );
    assert!((ours.advance_m - tc.advance_m).abs() < 0.03 * tc.advance_m);
    assert!((td - tc.tactical_diameter_m).abs() < 0.03 * tc.tactical_diameter_m);
    let zz = vessel_sim_model::zigzag(&ship, 10.0 * DEG, 10.0 * DEG, &ManoeuvreOptions::ZIGZAG)
        .unwrap_or_else(|e| panic!("{e}"));
    let oz = id.msc.zigzags.first().unwrap_or_else(|| panic!("{:#?}", id.msc));
    let second = oz.second_overshoot_rad.unwrap_or(f64::NAN);
    println!(
        "10/10 overshoots {:.2}°, {:.2}° (simulator {:.2}°, {:.2}°)",
        oz.first_overshoot_rad / DEG,
        second / DEG,
        zz.first_overshoot_rad / DEG,
        zz.second_overshoot_rad / DEG
    );
    assert!((oz.first_overshoot_rad - zz.first_overshoot_rad).abs() < 0.3 * DEG);
    assert!((second - zz.second_overshoot_rad).abs() < 0.3 * DEG);
    assert!(!id.msc.criteria.is_empty() && id.msc.criteria.iter().all(|c| c.value.is_finite()));

    // Driven by the order, the steering gear's lag (10° at 2.33°/s) is in
    // the model: the lag T1 + T2 grows by about half the ramp, and the
    // model's response to the order step is the ship's.
    let id = identify(&run.by_order, &settings).unwrap_or_else(|e| panic!("{e}"));
    let m = turn_at(&id.turns, 10.0).model.unwrap_or_else(|| panic!("{:#?}", id.turns));
    let ramp = 10.0 / 2.33;
    println!("10° from the order: aω {:.4}°/s, T1 {:.2} s, T2 {:.2} s", m.a_omega_rad_s / DEG, m.t1_s, m.t2_s);
    assert!((m.t1_s + m.t2_s - (12.72 + 2.544 + 0.5 * ramp)).abs() < 1.0, "{m:?}");
    assert!((m.a_omega_rad_s / DEG - 1.5589).abs() < 0.01 * 1.5589);
}

#[test]
fn b_norrbin_ship_the_response_is_matched_not_the_coefficients() {
    // The patrol vessel as vessel-sim builds it from the ship file: 5° row
    // (aω 0.8649°/s, T1 12.72 s, T2 2.544 s) and 15° steady rate 2.2004°/s
    // fitted with Norrbin's α, 16 % speed loss at 10°. Not the seed 003
    // structure: the linear model per rudder angle is an approximation.
    let u0 = 8.0 * 1852.0 / 3600.0;
    let ship = ShipParams::from_turning_rows(
        38.0,
        u0,
        TurningRow { rudder_rad: 5.0 * DEG, steady_rate_radps: 0.8649 * DEG, t1_s: 12.72, t2_s: 2.544 },
        SteadyTurn { rudder_rad: 15.0 * DEG, steady_rate_radps: 2.2004 * DEG },
        TurnSpeedLoss { rudder_rad: 10.0 * DEG, steady_rate_radps: 1.5589 * DEG, speed_ratio: 0.84 },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let run = run_sim(&ship, Current::Constant { set_rad: 200.0 * DEG, drift_mps: 0.4 }, 11, 1170.0, programme());
    let id = identify(&run.by_order, &IdentifySettings::default()).unwrap_or_else(|e| panic!("{e}"));
    let f = turn_at(&id.turns, 10.0);
    let m = f.model.unwrap_or_else(|| panic!("{f:#?}"));
    // The simulator's steady rate at 10° at U0 (speed-scaled, the same radius
    // at the speed it keeps in the turn).
    let truth = ship.nomoto.steady_rate_radps(10.0 * DEG);
    println!(
        "10°: aω {:.4}°/s (simulator {:.4}°/s), T1 {:.2} s, T2 {:.2} s, {:?}",
        m.a_omega_rad_s / DEG,
        truth / DEG,
        m.t1_s,
        m.t2_s,
        f.order
    );
    assert!((m.a_omega_rad_s - truth).abs() < 0.03 * truth);
    // Responses: the identified model's rate for the order step against the
    // simulator's noise-free rate over the first 90 s of a 10° turn.
    let start = InitialState::new(usv_navmath::GeoPoint::from_degrees(46.3, 30.7, 0.0), 0.0, u0);
    let mut v = Vessel::new(ship.clone(), start, Environment::default()).unwrap_or_else(|e| panic!("{e}"));
    let (mut se, mut ss) = (0.0, 0.0);
    for k in 1..=900 {
        let s = v.step(&Inputs::rudder(10.0 * DEG), 0.1).unwrap_or_else(|e| panic!("{e}"));
        // Our model at the ship's speed then (speed-scaled like the fit).
        let model = m.at_speed(f.reference_speed_mps, s.surge_mps);
        let t = k as f64 * 0.1;
        let r_model = model.step_rate(t);
        se += (r_model - s.yaw_rate_radps).powi(2);
        ss += s.yaw_rate_radps.powi(2);
    }
    let rel = (se / ss).sqrt();
    println!("rate of turn in a 10° turn: model vs simulator RMS difference {:.1} % of the rate", 100.0 * rel);
    assert!(rel < 0.05, "{rel}");
}

// ---------------------------------------------------------------------------
// The ship file.

#[test]
fn ship_file_turning_table_updated_in_place() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("ships/example_patrol_vessel_42m.yaml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{e}"));
    let ship = linear_patrol_vessel();
    // A slightly different ship: 10 % quicker to turn at 10°.
    let mut ship = ship;
    ship.nomoto.k_per_s *= 1.1;
    let run = run_sim(&ship, Current::None, 3, 820.0, programme());
    let id = identify(&run.by_feedback, &IdentifySettings::default()).unwrap_or_else(|e| panic!("{e}"));
    let rows = id.table_rows();
    assert_eq!(rows.len(), 1, "{rows:?}");
    let up = update_turning_table(&text, "patrol.yaml", 2.8, &rows, "test bag").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(up.condition, "loaded");
    println!("{}", up.changes.join("\n"));
    // Only the 10° row of the loaded table changed.
    let (old, new): (Vec<&str>, Vec<&str>) = (text.lines().collect(), up.text.lines().collect());
    let removed: Vec<&&str> = old.iter().filter(|l| !new.contains(l)).collect();
    let added: Vec<&&str> = new.iter().filter(|l| !old.contains(l)).collect();
    assert_eq!(removed.len(), 4, "{removed:#?}"); // the comment and the 10° row, two lines each
    assert!(removed.iter().any(|l| l.contains("rudder_deg: 10")));
    assert_eq!(added.len(), 2, "{added:#?}");
    assert!(added[0].trim_start().starts_with("# planner identify, test bag"));
    let back = planner_engine::Ship::from_yaml(&up.text, "patrol.yaml").unwrap_or_else(|e| panic!("{e}"));
    let at = back.at_draught(2.8).unwrap_or_else(|e| panic!("{e}"));
    let m = at.turn_model(10.0 * DEG, 8.0 * 1852.0 / 3600.0).unwrap_or_else(|e| panic!("{e}"));
    assert!((m.a_omega_rad_s / DEG - 1.1 * 1.5589).abs() < 0.02 * 1.5589, "{m:?}");
    let ballast = planner_engine::Ship::from_yaml(&text, "p").unwrap_or_else(|e| panic!("{e}")).raw.ballast;
    assert_eq!(back.raw.ballast, ballast);
    // A draught between the two tables is refused, saying why.
    let e = update_turning_table(&text, "patrol.yaml", 2.72, &rows, "test bag").err().map(|e| e.to_string());
    assert!(e.unwrap_or_default().contains("neither the loaded draught"));
}

// ---------------------------------------------------------------------------
// (e) what the planner does with it.

/// Sails the simulated `ship` through one planned turn (seed 003, the
/// planner's two-phase rudder programme from `model`): straight on 000° to
/// the wheel-over point, rudder β for Δt1, −β for Δt2, midships for a
/// minute. Returns (lateral offset from the new leg, heading error) a minute
/// after the planned end of the turn \[m, rad\].
fn sail_planned_turn(ship: &ShipParams, model: &TurnModel, turn_rad: f64, rudder_rad: f64) -> (f64, f64) {
    use planner_engine::turn::{ArcSpeed, integrate_track, place_turn};
    let u = ship.reference_speed_mps;
    let turn = model.solve(turn_rad).unwrap_or_else(|e| panic!("{e}"));
    let track = integrate_track(&turn, &ArcSpeed::constant(u), 0.0, rudder_rad).unwrap_or_else(|e| panic!("{e}"));
    let end = track.end();
    let place = place_turn(end.x_m, end.y_m, turn_rad);
    let origin = usv_navmath::GeoPoint::from_degrees(46.3, 30.7, 0.0);
    let wp_north = 800.0;
    let mut v = Vessel::new(ship.clone(), InitialState::new(origin, 0.0, u), Environment::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let ell = usv_navmath::Ellipsoid::WGS84;
    let ne = |v: &Vessel| {
        let d = usv_navmath::geodetic::ned_between(&ell, &origin, &v.state().position);
        (d.x, d.y)
    };
    while ne(&v).0 < wp_north - place.wheel_over_distance_m {
        v.step(&Inputs::rudder(0.0), 0.05).unwrap_or_else(|e| panic!("{e}"));
    }
    let t0 = v.state().time_s;
    let sign = turn_rad.signum();
    while v.state().time_s < t0 + turn.tau_s() + 60.0 {
        let t = v.state().time_s - t0;
        let order = if t < turn.dt1_s {
            sign * rudder_rad
        } else if t < turn.tau_s() {
            -sign * rudder_rad
        } else {
            0.0
        };
        v.step(&Inputs::rudder(order), 0.05).unwrap_or_else(|e| panic!("{e}"));
    }
    let (n, e) = ne(&v);
    let (s, c) = turn_rad.sin_cos();
    let offset = -(n - wp_north) * s + e * c;
    let heading_error = usv_navmath::angle::wrap_pi(v.state().heading_rad - turn_rad);
    (offset, heading_error)
}

#[test]
fn e_the_identified_model_puts_the_ship_on_the_new_leg_a_wrong_one_does_not() {
    // The true ship turns 10 % quicker than the example file says.
    let mut ship = linear_patrol_vessel();
    ship.nomoto.k_per_s *= 1.1;
    let run = run_sim(&ship, Current::None, 21, 820.0, programme());
    // Identified from the order: the planner orders steps, the gear's lag
    // belongs in its model.
    let id = identify(&run.by_order, &IdentifySettings::default()).unwrap_or_else(|e| panic!("{e}"));
    let identified = turn_at(&id.turns, 10.0).model.unwrap_or_else(|| panic!("{:#?}", id.turns));
    let beta = 10.0 * DEG;
    // The example file's 10° row as it stands, and a deliberately wrong one
    // (30 % less rate of turn, half as much lag again).
    let file = TurnModel { a_omega_rad_s: 1.5589 * DEG, t1_s: 12.72, t2_s: 2.544 };
    let wrong = TurnModel { a_omega_rad_s: 0.7 * 1.5589 * DEG, t1_s: 1.5 * 12.72, t2_s: 1.5 * 2.544 };
    for turn_deg in [45.0, -45.0] {
        let turn = turn_deg * DEG;
        let (oi, hi) = sail_planned_turn(&ship, &identified, turn, beta);
        let (of, hf) = sail_planned_turn(&ship, &file, turn, beta);
        let (ow, hw) = sail_planned_turn(&ship, &wrong, turn, beta);
        println!(
            "{turn_deg}° turn, a minute after the planned end: identified {oi:+.1} m / {:+.2}°, file {of:+.1} m / \
             {:+.2}°, wrong {ow:+.1} m / {:+.2}°",
            hi / DEG,
            hf / DEG,
            hw / DEG
        );
        assert!(oi.abs() < 5.0 && hi.abs() < 1.0 * DEG, "identified: {oi} m, {} °", hi / DEG);
        assert!(oi.abs() < of.abs() && oi.abs() < ow.abs());
        assert!(hi.abs() < hf.abs() && hi.abs() < hw.abs());
    }
}
