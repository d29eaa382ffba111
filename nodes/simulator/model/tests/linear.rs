//! The linear Nomoto model (α = 0) against its closed-form responses,
//! including the planner's two-pole turn model of seed 003.

use usv_navmath::GeoPoint;
use vessel_sim_model::{Environment, InitialState, Inputs, RudderParams, ShipParams, Vessel};

fn run(ship: ShipParams, rudder0_rad: f64, order_rad: f64, dt: f64, t_end: f64, mut check: impl FnMut(f64, f64, f64)) {
    let initial = InitialState {
        rudder_rad: rudder0_rad,
        ..InitialState::new(GeoPoint::from_degrees(54.0, 12.0, 0.0), 0.0, ship.reference_speed_mps)
    };
    let mut v = match Vessel::new(ship, initial, Environment::default()) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    };
    let n = (t_end / dt).round() as usize;
    for _ in 0..n {
        match v.step(&Inputs::rudder(order_rad), dt) {
            Ok(s) => check(s.time_s, s.yaw_rate_radps, s.heading_unwrapped_rad),
            Err(e) => panic!("{e}"),
        }
    }
}

#[test]
fn two_pole_step_response_is_the_planners_closed_form() {
    // ω(t) = Kδ·[1 − (T1·e^(−t/T1) − T2·e^(−t/T2))/(T1 − T2)]
    // ψ(t) = Kδ·{t − [T1²(1 − e^(−t/T1)) − T2²(1 − e^(−t/T2))]/(T1 − T2)}
    for (k, t1, t2, deg) in [(0.185, 118.0, 7.8, 5.0), (0.5, 10.0, 2.0, -20.0), (0.05, 300.0, 40.0, 35.0)] {
        let ship = ShipParams::from_nomoto(100.0, 6.0, k, t1, t2, 0.0);
        let d = f64::to_radians(deg);
        let kd = k * d;
        let mut worst: f64 = 0.0;
        run(ship, d, d, 0.1, 600.0, |t, r, psi| {
            let (e1, e2) = ((-t / t1).exp(), (-t / t2).exp());
            let omega = kd * (1.0 - (t1 * e1 - t2 * e2) / (t1 - t2));
            let heading = kd * (t - (t1 * t1 * (1.0 - e1) - t2 * t2 * (1.0 - e2)) / (t1 - t2));
            // Relative to the steady rate Kδ, and to ω itself once it has grown.
            assert!((r - omega).abs() <= 1e-6 * kd.abs(), "K={k} t={t}: {r} vs {omega}");
            if t >= 10.0 {
                worst = worst.max(((r - omega) / omega).abs());
            }
            assert!((psi - heading).abs() <= 1e-6 * kd.abs() * t.max(1.0), "ψ at t={t}: {psi} vs {heading}");
        });
        eprintln!("K = {k}, T1 = {t1}, T2 = {t2}: worst relative error of ω for t ≥ 10 s: {worst:.1e}");
        assert!(worst < 1e-6, "relative error {worst}");
    }
}

#[test]
fn first_order_step_response() {
    // T2 = T3 = 0: r = Kδ·(1 − e^(−t/T)).
    let (k, t1) = (0.2, 40.0);
    let ship = ShipParams::from_nomoto(80.0, 5.0, k, t1, 0.0, 0.0);
    let d = 10f64.to_radians();
    run(ship, d, d, 0.1, 300.0, |t, r, _| {
        let want = k * d * (1.0 - (-t / t1).exp());
        assert!((r - want).abs() <= 1e-7 * k * d, "t={t}: {r} vs {want}");
    });
}

#[test]
fn rudder_ramp_with_t3_lead() {
    // δ = ρ·t from a rate-limited gear: the input K·(δ + T3·δ̇) = K·ρ·(t + T3), so
    // r = Kρ·[t − (T1+T2) + (T1²e^(−t/T1) − T2²e^(−t/T2))/(T1 − T2)]
    //   + Kρ·T3·[1 − (T1e^(−t/T1) − T2e^(−t/T2))/(T1 − T2)].
    let (k, t1, t2, t3) = (0.185, 118.0, 7.8, 18.5);
    let rho = 0.5f64.to_radians();
    let rudder = RudderParams { max_angle_rad: 35f64.to_radians(), max_rate_radps: rho, time_constant_s: 0.0 };
    let ship = ShipParams::from_nomoto(160.93, 7.7175, k, t1, t2, t3).with_rudder(rudder);
    run(ship, 0.0, 35f64.to_radians(), 0.1, 60.0, |t, r, _| {
        let (e1, e2) = ((-t / t1).exp(), (-t / t2).exp());
        let ramp = t - (t1 + t2) + (t1 * t1 * e1 - t2 * t2 * e2) / (t1 - t2);
        let step = 1.0 - (t1 * e1 - t2 * e2) / (t1 - t2);
        let want = k * rho * (ramp + t3 * step);
        assert!((r - want).abs() <= 1e-6 * want.abs().max(1e-6), "t={t}: {r} vs {want}");
    });
}
