//! Physics sanity: kinematics in current, leeway sign, antenna geometry,
//! sensor noise, robustness against bad input.

use nalgebra::Vector3;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::sync::Arc;
use usv_navmath::frames::lever_arm_ned;
use usv_navmath::geodetic::{ned_between, offset_ned};
use usv_navmath::rhumb::rhumb_inverse;
use usv_navmath::{Ellipsoid, GeoPoint};
use vessel_sim_model::sensors::{antenna_position, antenna_velocity_ne};
use vessel_sim_model::{
    Current, Environment, InitialState, Inputs, NoiseSigmas, SensorConfig, SensorReadings, Sensors, SetDrift,
    ShipParams, StepError, TrueWind, Vessel, VesselState, Wind,
};

const WGS84: Ellipsoid = Ellipsoid::WGS84;

fn start() -> GeoPoint {
    GeoPoint::from_degrees(46.3, 30.7, 0.0)
}

fn vessel(ship: ShipParams, heading_rad: f64, env: Environment) -> Vessel {
    let speed = ship.reference_speed_mps;
    match Vessel::new(ship, InitialState::new(start(), heading_rad, speed), env) {
        Ok(v) => v,
        Err(e) => panic!("vessel: {e}"),
    }
}

fn step(v: &mut Vessel, inputs: &Inputs, dt: f64) -> VesselState {
    match v.step(inputs, dt) {
        Ok(s) => s,
        Err(e) => panic!("step: {e}"),
    }
}

fn sensors(config: SensorConfig) -> Sensors {
    match Sensors::new(config) {
        Ok(s) => s,
        Err(e) => panic!("sensors: {e}"),
    }
}

#[test]
fn straight_run_in_constant_current_is_the_velocity_triangle() {
    let heading = 30f64.to_radians();
    let (set, drift) = (120f64.to_radians(), 1.3);
    let env =
        Environment { current: Current::Constant { set_rad: set, drift_mps: drift }, wind: Wind::None, waves: None };
    let ship = ShipParams::mariner();
    let u = ship.reference_speed_mps;
    let mut v = vessel(ship, heading, env);
    let p0 = v.state().position;
    let mut s = *v.state();
    for _ in 0..6000 {
        s = step(&mut v, &Inputs::rudder(0.0), 0.1);
    }
    // Along and across the heading: U + c·cos(set − ψ), c·sin(set − ψ).
    let along = u + drift * (set - heading).cos();
    let cross = drift * (set - heading).sin();
    let cog = heading + cross.atan2(along);
    let sog = along.hypot(cross);
    assert!((s.course_over_ground_rad() - cog).abs() < 1e-12, "COG {} vs {cog}", s.course_over_ground_rad());
    assert!((s.speed_over_ground_mps() - sog).abs() < 1e-12);
    assert_eq!(s.heading_rad, heading);
    assert_eq!(s.surge_mps, u);
    // The track made good over 600 s is one rhumb line of that course and length.
    let leg = rhumb_inverse(&WGS84, &p0, &s.position);
    assert!((leg.course_rad - cog).abs() < 1e-9, "track {} vs {cog}", leg.course_rad);
    // 6000 rhumb steps accumulate ~1 µm of rounding over 4.7 km.
    assert!((leg.distance_m - sog * 600.0).abs() < 1e-5, "distance {} vs {}", leg.distance_m, sog * 600.0);
    assert!((s.time_s - 600.0).abs() < 1e-9);
}

#[test]
fn current_step_and_field_take_effect_when_and_where_given() {
    let step_current = Current::Step {
        at_s: 5.0,
        before: SetDrift { set_rad: 0.0, drift_mps: 0.0 },
        after: SetDrift { set_rad: FRAC_PI_2, drift_mps: 2.0 },
    };
    let mut v =
        vessel(ShipParams::mariner(), 0.0, Environment { current: step_current, wind: Wind::None, waves: None });
    let s = step(&mut v, &Inputs::rudder(0.0), 4.0);
    assert_eq!(s.current_east_mps, 0.0);
    let s = step(&mut v, &Inputs::rudder(0.0), 1.0);
    assert!((s.current_east_mps - 2.0).abs() < 1e-12);
    // A field east of 30.7°E only: the ship heading east enters it.
    let lon_edge = 30.705f64.to_radians();
    let field =
        Current::Field(Arc::new(move |_t, p: &GeoPoint| if p.lon_rad > lon_edge { (-1.0, 0.0) } else { (0.0, 0.0) }));
    let mut v = vessel(ShipParams::mariner(), FRAC_PI_2, Environment { current: field, wind: Wind::None, waves: None });
    let mut entered = None;
    for i in 0..1000 {
        let s = step(&mut v, &Inputs::rudder(0.0), 0.1);
        if s.current_north_mps < 0.0 {
            entered = Some((i, s));
            break;
        }
    }
    let Some((_, s)) = entered else { panic!("never entered the current field") };
    assert!(s.position.lon_rad > lon_edge);
    assert!(s.course_over_ground_rad() > FRAC_PI_2, "set to the south");
}

#[test]
fn wind_from_port_sets_to_starboard_by_matusevich() {
    let ship = ShipParams::mariner();
    let u = ship.reference_speed_mps;
    let kw = ship.leeway.coefficient_rad;
    let w = 12.0;
    // Heading north, true wind from the west (port beam).
    let env =
        Environment { current: Current::None, wind: Wind::Constant { from_rad: 1.5 * PI, speed_mps: w }, waves: None };
    let mut v = vessel(ship.clone(), 0.0, env);
    let s = step(&mut v, &Inputs::rudder(0.0), 0.1);
    // Apparent wind: air (0, +W) minus ship (U, 0) → from the port bow; α = Kw·Va·W/U².
    let alpha = kw * u.hypot(w) * w / (u * u);
    assert!(s.leeway_rad > 0.0, "wind from port must set to starboard");
    assert!((s.leeway_rad - alpha).abs() < 1e-12, "{} vs {alpha}", s.leeway_rad);
    assert!((s.sway_mps - u * alpha.tan()).abs() < 1e-12);
    assert!(s.course_over_ground_rad() > 0.0 && s.course_over_ground_rad() < 0.5);
    // Apparent wind angle on the port bow (between 270° and 360°).
    assert!(s.apparent_wind_angle_rad > 1.5 * PI && s.apparent_wind_angle_rad < TAU);
    // From starboard: the other way.
    let env =
        Environment { current: Current::None, wind: Wind::Constant { from_rad: FRAC_PI_2, speed_mps: w }, waves: None };
    let mut v = vessel(ship, 0.0, env);
    let s = step(&mut v, &Inputs::rudder(0.0), 0.1);
    assert!(s.leeway_rad < 0.0 && s.sway_mps < 0.0);
    assert!(s.course_over_ground_rad() > 1.5 * PI);
    assert!(s.apparent_wind_angle_rad > 0.0 && s.apparent_wind_angle_rad < FRAC_PI_2);
}

#[test]
fn head_wind_apparent_speed_adds_and_gives_no_leeway() {
    let ship = ShipParams::mariner();
    let u = ship.reference_speed_mps;
    let env =
        Environment { current: Current::None, wind: Wind::Constant { from_rad: 0.0, speed_mps: 5.0 }, waves: None };
    let mut v = vessel(ship, 0.0, env);
    let s = step(&mut v, &Inputs::rudder(0.0), 0.1);
    assert!((s.apparent_wind_speed_mps - (u + 5.0)).abs() < 1e-12);
    assert!(s.apparent_wind_angle_rad.abs() < 1e-12 || (s.apparent_wind_angle_rad - TAU).abs() < 1e-12);
    assert!(s.leeway_rad.abs() < 1e-15);
}

#[test]
fn antenna_is_cg_plus_rotated_lever_arm_and_moves_with_r_cross_arm() {
    let arm = Vector3::new(42.0, -3.5, -18.0); // 42 m forward, 3.5 m to port, 18 m up
    let config = SensorConfig {
        antenna_forward_m: arm.x,
        antenna_starboard_m: arm.y,
        antenna_up_m: -arm.z,
        ..SensorConfig::default()
    };
    let mut sens = sensors(config);
    let mut v = vessel(ShipParams::mariner(), 0.3, Environment::default());
    let mut prev: Option<(VesselState, GeoPoint)> = None;
    for i in 0..400 {
        let s = step(&mut v, &Inputs::rudder(35f64.to_radians()), 0.1);
        let r = sens.read(&s);
        // Exact: the navmath offset of R(ψ)·arm, and back to R(ψ)·arm by ned_between.
        let expected = offset_ned(&WGS84, &s.position, &lever_arm_ned(s.heading_rad, &arm));
        assert_eq!(r.gnss.position, expected);
        let back = ned_between(&WGS84, &s.position, &r.gnss.position);
        let want = lever_arm_ned(s.heading_rad, &arm);
        assert!((back - want).norm() < 1e-4, "{back} vs {want}");
        // An independent check of the rotation: 42 m ahead at heading ψ.
        let (sp, cp) = s.heading_rad.sin_cos();
        assert!((back.x - (42.0 * cp + 3.5 * sp)).abs() < 1e-4 && (back.y - (42.0 * sp - 3.5 * cp)).abs() < 1e-4);
        assert!((back.z + 18.0).abs() < 1e-3);
        // Antenna velocity against the finite difference of antenna positions.
        if let Some((ps, pa)) = prev
            && i > 50
        {
            let d = ned_between(&WGS84, &pa, &r.gnss.position) / 0.1;
            let (n0, e0) = antenna_velocity_ne(&ps, &arm);
            let (n1, e1) = antenna_velocity_ne(&s, &arm);
            let (n, e) = ((n0 + n1) / 2.0, (e0 + e1) / 2.0);
            assert!((d.x - n).abs() < 2e-3 && (d.y - e).abs() < 2e-3, "fd ({}, {}) vs ({n}, {e})", d.x, d.y);
        }
        assert_eq!(antenna_position(&s, &arm), r.gnss.position);
        prev = Some((s, r.gnss.position));
    }
}

#[test]
fn an_antenna_at_the_pivot_point_moves_along_the_heading() {
    // The CG slips outwards at cβ·L·r; a point cβ·L ahead of it has no
    // lateral velocity in the turn (the pivot point), so its COG is the heading.
    let ship = ShipParams::mariner();
    let pivot = ship.turn_drift * ship.length_m;
    let mut sens = sensors(SensorConfig { antenna_forward_m: pivot, ..SensorConfig::default() });
    let mut behind = sensors(SensorConfig { antenna_forward_m: -20.0, ..SensorConfig::default() });
    let mut v = vessel(ship, 0.0, Environment::default());
    for _ in 0..3000 {
        let s = step(&mut v, &Inputs::rudder(-35f64.to_radians()), 0.1);
        let r = sens.read(&s);
        let diff = usv_navmath::angle::angle_diff(r.gnss.cog_rad, s.heading_rad);
        assert!(diff.abs() < 1e-9, "pivot COG − heading = {diff}");
        // Aft of the CG the stern swings out further: slower in heading, faster over the ground.
        assert!(behind.read(&s).gnss.sog_mps >= s.speed_over_ground_mps() - 1e-12);
    }
}

#[test]
fn noise_free_readings_are_exact() {
    let env = Environment {
        current: Current::Constant { set_rad: 2.0, drift_mps: 0.7 },
        wind: Wind::Constant { from_rad: 4.0, speed_mps: 9.0 },
        waves: None,
    };
    let mut v = vessel(ShipParams::mariner(), 1.0, env);
    let mut sens = sensors(SensorConfig { depth_m: Some(25.0), seed: 3, ..SensorConfig::default() });
    let s = step(&mut v, &Inputs::rudder(0.2), 10.0);
    let r = sens.read(&s);
    assert_eq!(r.heading_rad, s.heading_rad);
    assert_eq!(r.rate_of_turn_radps, s.yaw_rate_radps);
    assert_eq!(r.water_speed_longitudinal_mps, s.surge_mps);
    assert_eq!(r.water_speed_transverse_mps, s.sway_mps);
    assert_eq!(r.apparent_wind_angle_rad, s.apparent_wind_angle_rad);
    assert_eq!(r.apparent_wind_speed_mps, s.apparent_wind_speed_mps);
    assert_eq!(r.rudder_angle_rad, s.rudder_rad);
    assert_eq!(r.depth_m, Some(25.0));
    // Zero lever arm: the same point, up to the ECEF round trip of offset_ned.
    assert!(ned_between(&WGS84, &s.position, &r.gnss.position).norm() < 1e-6);
    assert!((r.gnss.sog_mps - s.speed_over_ground_mps()).abs() < 1e-12);
    assert!((r.gnss.cog_rad - s.course_over_ground_rad()).abs() < 1e-12);
    assert_eq!(r.time_s, s.time_s);
}

#[test]
fn a_sea_bed_of_the_callers_moves_only_the_sounder() {
    // The same seed read twice: once at the configured 25 m, once over 7.5 m
    // of the caller's chart. Only the depth differs, by exactly 17.5 m (the
    // same noise sample), and every other instrument reads the same.
    let config =
        SensorConfig { depth_m: Some(25.0), noise: NoiseSigmas::typical(), seed: 11, ..SensorConfig::default() };
    let env = Environment { current: Current::None, wind: Wind::None, waves: None };
    let mut v = vessel(ShipParams::mariner(), 1.0, env);
    let s = step(&mut v, &Inputs::rudder(0.1), 5.0);
    let (mut a, mut b) = (sensors(config), sensors(config));
    for _ in 0..3 {
        let (ra, rb) = (a.read(&s), b.read_at_depth(&s, Some(7.5)));
        let (da, db) = (ra.depth_m.unwrap_or(f64::NAN), rb.depth_m.unwrap_or(f64::NAN));
        assert!((da - db - 17.5).abs() < 1e-12, "{da} vs {db}");
        assert_eq!(SensorReadings { depth_m: None, ..ra }, SensorReadings { depth_m: None, ..rb });
    }
    // No sounder: no depth, and the streams still advance as with one.
    let (mut c, mut d) = (sensors(config), sensors(config));
    assert_eq!(c.read_at_depth(&s, None).depth_m, None);
    d.read(&s);
    assert_eq!(SensorReadings { depth_m: None, ..c.read(&s) }, SensorReadings { depth_m: None, ..d.read(&s) });
    // A reading is never negative: 0.1 m of water and 0.1 m σ noise.
    let mut e = sensors(SensorConfig { noise: NoiseSigmas { depth_m: 0.1, ..NoiseSigmas::NONE }, ..config });
    assert!((0..200).all(|_| e.read_at_depth(&s, Some(0.1)).depth_m.is_some_and(|x| x >= 0.0)));
}

/// Sample mean and standard deviation.
fn stats(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

#[test]
fn noise_has_the_configured_sigma_and_is_reproducible() {
    let noise = NoiseSigmas {
        gnss_horizontal_m: 2.0,
        gnss_vertical_m: 3.0,
        gnss_velocity_mps: 0.1,
        heading_rad: 0.5f64.to_radians(),
        rate_of_turn_radps: 0.02f64.to_radians(),
        water_speed_mps: 0.05,
        wind_angle_rad: 3f64.to_radians(),
        wind_speed_mps: 0.4,
        rudder_rad: 0.3f64.to_radians(),
        depth_m: 0.2,
    };
    let config =
        SensorConfig { antenna_forward_m: 20.0, depth_m: Some(40.0), noise, seed: 2024, ..SensorConfig::default() };
    let env =
        Environment { current: Current::None, wind: Wind::Constant { from_rad: 0.5, speed_mps: 10.0 }, waves: None };
    let mut v = vessel(ShipParams::mariner(), 1.2, env);
    let s = step(&mut v, &Inputs::rudder(0.1), 1.0);
    let exact = sensors(SensorConfig { noise: NoiseSigmas::NONE, ..config }).read(&s);
    let mut sens = sensors(config);
    let n = 20_000;
    let mut cols: Vec<Vec<f64>> = (0..10).map(|_| Vec::with_capacity(n)).collect();
    for _ in 0..n {
        let r = sens.read(&s);
        let d = ned_between(&WGS84, &exact.gnss.position, &r.gnss.position);
        let row = [
            d.x,
            d.y,
            -d.z,
            r.gnss.velocity_north_mps - exact.gnss.velocity_north_mps,
            usv_navmath::angle::angle_diff(r.heading_rad, exact.heading_rad),
            r.rate_of_turn_radps - exact.rate_of_turn_radps,
            r.water_speed_transverse_mps - exact.water_speed_transverse_mps,
            usv_navmath::angle::angle_diff(r.apparent_wind_angle_rad, exact.apparent_wind_angle_rad),
            r.rudder_angle_rad - exact.rudder_angle_rad,
            r.depth_m.unwrap_or(f64::NAN) - 40.0,
        ];
        for (c, x) in cols.iter_mut().zip(row) {
            c.push(x);
        }
    }
    let sigmas = [
        2.0,
        2.0,
        3.0,
        0.1,
        noise.heading_rad,
        noise.rate_of_turn_radps,
        0.05,
        noise.wind_angle_rad,
        noise.rudder_rad,
        0.2,
    ];
    // σ of a 20 000-sample estimate has a relative standard error of 0.5 %: 3 % is six of them.
    for (i, (c, sigma)) in cols.iter().zip(sigmas).enumerate() {
        let (mean, sd) = stats(c);
        assert!((sd / sigma - 1.0).abs() < 0.03, "channel {i}: σ {sd} vs {sigma}");
        assert!(mean.abs() < 0.03 * sigma, "channel {i}: mean {mean}");
    }
    // The same seed gives the same numbers; another seed does not.
    let mut a = sensors(config);
    let mut b = sensors(config);
    let mut c = sensors(SensorConfig { seed: 2025, ..config });
    let (ra, rb, rc) = (a.read(&s), b.read(&s), c.read(&s));
    assert_eq!(ra, rb);
    assert_ne!(ra.heading_rad, rc.heading_rad);
    // Changing one channel's σ leaves the others' noise alone.
    let mut d = sensors(SensorConfig { noise: NoiseSigmas { heading_rad: 0.0, ..noise }, ..config });
    let rd = d.read(&s);
    assert_eq!(rd.rate_of_turn_radps, ra.rate_of_turn_radps);
    assert_eq!(rd.gnss.position, ra.gnss.position);
    assert_eq!(rd.heading_rad, exact.heading_rad);
}

#[test]
fn gauss_markov_gnss_noise_keeps_sigma_and_correlates() {
    let tau = 5.0;
    let config = SensorConfig {
        noise: NoiseSigmas { gnss_horizontal_m: 1.5, ..NoiseSigmas::NONE },
        gnss_position_correlation_s: tau,
        seed: 11,
        ..SensorConfig::default()
    };
    let mut sens = sensors(config);
    let mut v = vessel(ShipParams::mariner(), 0.0, Environment::default());
    let mut s = *v.state();
    let mut north = Vec::new();
    for _ in 0..20_000 {
        let r = sens.read(&s);
        north.push(ned_between(&WGS84, &s.position, &r.gnss.position).x);
        // Advance time without moving far: the noise process only sees the clock.
        s.time_s += 1.0;
    }
    let (mean, sd) = stats(&north);
    // 20 000 samples 1 s apart with τ = 5 s are worth ~2000 independent ones: σ within 5 % (3 standard errors).
    assert!((sd / 1.5 - 1.0).abs() < 0.05, "σ {sd}");
    assert!(mean.abs() < 0.15, "mean {mean}");
    let lag1 =
        north.windows(2).map(|w| (w[0] - mean) * (w[1] - mean)).sum::<f64>() / ((north.len() - 1) as f64 * sd * sd);
    assert!((lag1 - (-1.0 / tau).exp()).abs() < 0.02, "lag-1 correlation {lag1}");
    let _ = step(&mut v, &Inputs::rudder(0.0), 1.0);
}

#[test]
fn bad_rudder_orders_do_not_disturb_the_state() {
    let mut a = vessel(ShipParams::mariner(), 0.0, Environment::default());
    let mut b = vessel(ShipParams::mariner(), 0.0, Environment::default());
    let order = 15f64.to_radians();
    for i in 0..600 {
        let sa = step(&mut a, &Inputs::rudder(order), 0.1);
        let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        let inputs = if i > 0 && i % 7 == 0 { Inputs::rudder(bad[i % 3]) } else { Inputs::rudder(order) };
        let sb = step(&mut b, &inputs, 0.1);
        assert_eq!(sa, sb, "step {i}");
    }
    assert_eq!(a.rejected_orders(), 0);
    assert_eq!(b.rejected_orders(), 85);
    // Bad speed orders too.
    let before = b.rejected_orders();
    for u in [f64::NAN, -1.0, f64::INFINITY] {
        let s = step(&mut b, &Inputs { rudder_order_rad: order, speed_order_mps: Some(u) }, 0.1);
        assert_eq!(s.speed_order_mps, ShipParams::mariner().reference_speed_mps);
    }
    assert_eq!(b.rejected_orders(), before + 3);
    // Beyond hard over is clamped, not rejected.
    let s = step(&mut b, &Inputs::rudder(2.0), 0.1);
    assert_eq!(s.rudder_order_rad, 35f64.to_radians());
}

#[test]
fn invalid_time_steps_are_refused_and_change_nothing() {
    let mut v = vessel(ShipParams::mariner(), 0.0, Environment::default());
    let _ = step(&mut v, &Inputs::rudder(0.3), 5.0);
    let before = *v.state();
    for dt in [0.0, -0.1, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e9] {
        match v.step(&Inputs::rudder(0.3), dt) {
            Err(StepError::InvalidTimeStep { .. }) => {}
            other => panic!("dt = {dt}: {other:?}"),
        }
        assert_eq!(*v.state(), before);
    }
}

#[test]
fn a_non_finite_environment_refuses_the_step() {
    let flag = Arc::new(std::sync::atomic::AtomicBool::new(false));
    let f = flag.clone();
    let wind = Wind::Field(Arc::new(move |_t, _p: &GeoPoint| {
        let speed = if f.load(std::sync::atomic::Ordering::Relaxed) { f64::NAN } else { 5.0 };
        TrueWind { from_rad: 1.0, speed_mps: speed }
    }));
    let mut v = vessel(ShipParams::mariner(), 0.0, Environment { current: Current::None, wind, waves: None });
    let _ = step(&mut v, &Inputs::rudder(0.0), 1.0);
    let before = *v.state();
    flag.store(true, std::sync::atomic::Ordering::Relaxed);
    assert!(matches!(v.step(&Inputs::rudder(0.0), 1.0), Err(StepError::NonFiniteEnvironment { .. })));
    assert_eq!(*v.state(), before);
    // Replace the environment and carry on.
    v.environment_mut().wind = Wind::None;
    assert!(v.step(&Inputs::rudder(0.0), 1.0).is_ok());
}

#[test]
fn long_steps_equal_many_short_ones_and_runs_are_deterministic() {
    let env = || Environment {
        current: Current::Constant { set_rad: 1.0, drift_mps: 0.5 },
        wind: Wind::Constant { from_rad: 3.0, speed_mps: 15.0 },
        waves: None,
    };
    let mut a = vessel(ShipParams::mariner(), 0.0, env());
    let mut b = vessel(ShipParams::mariner(), 0.0, env());
    for _ in 0..30 {
        let sa = step(&mut a, &Inputs::rudder(0.2), 1.0);
        let mut sb = *b.state();
        for _ in 0..10 {
            sb = step(&mut b, &Inputs::rudder(0.2), 0.1);
        }
        let d = ned_between(&WGS84, &sa.position, &sb.position).norm();
        assert!(d < 1e-6, "{d} m apart");
        assert!((sa.heading_unwrapped_rad - sb.heading_unwrapped_rad).abs() < 1e-12);
        assert!((sa.time_s - sb.time_s).abs() < 1e-9);
    }
    let mut c = vessel(ShipParams::mariner(), 0.0, env());
    for _ in 0..30 {
        let _ = step(&mut c, &Inputs::rudder(0.2), 1.0);
    }
    assert_eq!(c.state(), a.state());
}

#[test]
fn rudder_follows_the_servo_limits_and_heading_convention() {
    let mut v = vessel(ShipParams::mariner(), 6.2, Environment::default());
    let s = step(&mut v, &Inputs::rudder(1.0), 1.0);
    // 5°/s for the first second (35° order, the MSS servo ramps until 1 s from the end).
    assert!((s.rudder_rad - 5f64.to_radians()).abs() < 1e-12);
    let mut s = s;
    for _ in 0..600 {
        s = step(&mut v, &Inputs::rudder(1.0), 0.1);
        assert!(s.rudder_rad <= 35f64.to_radians() + 1e-15);
        assert!((0.0..TAU).contains(&s.heading_rad));
    }
    // Starboard rudder: heading increased (wrapped through north) and r > 0.
    assert!(s.yaw_rate_radps > 0.0);
    assert!(s.heading_unwrapped_rad > 6.2 + 0.5 && s.heading_rad < 1.0);
}

#[test]
fn speed_order_is_a_first_order_response() {
    let ship = ShipParams::mariner();
    let tu = ship.surge.time_constant_s;
    let u0 = ship.reference_speed_mps;
    let mut v = vessel(ship, 0.0, Environment::default());
    let order = 3.0;
    for i in 1..=1000 {
        let s = step(&mut v, &Inputs { rudder_order_rad: 0.0, speed_order_mps: Some(order) }, 0.1);
        let t = 0.1 * i as f64;
        let want = order + (u0 - order) * (-t / tu).exp();
        assert!((s.surge_mps - want).abs() < 1e-9, "t = {t}: {} vs {want}", s.surge_mps);
    }
}

#[test]
fn speed_loss_in_a_turn_and_recovery() {
    let ship = ShipParams::mariner();
    let u0 = ship.reference_speed_mps;
    let mut v = vessel(ship, 0.0, Environment::default());
    let mut s = *v.state();
    for _ in 0..6000 {
        s = step(&mut v, &Inputs::rudder(35f64.to_radians()), 0.1);
    }
    assert!(s.surge_mps < 0.8 * u0 && s.surge_mps > 0.7 * u0);
    // The CG drifts outward (to port in a starboard turn).
    assert!(s.sway_mps < 0.0 && s.drift_angle_rad() < -0.1);
    for _ in 0..12_000 {
        s = step(&mut v, &Inputs::rudder(0.0), 0.1);
    }
    assert!((s.surge_mps - u0).abs() < 0.01 && s.yaw_rate_radps.abs() < 1e-5);
}

#[test]
fn crossing_the_antimeridian() {
    let ship = ShipParams::mariner();
    let start = GeoPoint::from_degrees(-10.0, 179.99, 0.0);
    let initial = InitialState::new(start, FRAC_PI_2, ship.reference_speed_mps);
    let mut v = match Vessel::new(ship, initial, Environment::default()) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    };
    let s = step(&mut v, &Inputs::rudder(0.0), 600.0);
    assert!(s.position.lon_rad < 0.0 && s.position.is_valid());
    let d = ned_between(&WGS84, &start, &s.position);
    assert!((d.y - 7.7175 * 600.0).abs() < 0.5, "east {}", d.y);
}

#[test]
fn invalid_parameters_are_refused() {
    let ship = ShipParams::mariner();
    let bad_start = InitialState::new(GeoPoint::new(f64::NAN, 0.0, 0.0), 0.0, 5.0);
    assert!(Vessel::new(ship.clone(), bad_start, Environment::default()).is_err());
    let bad_speed = InitialState::new(start(), 0.0, -1.0);
    assert!(Vessel::new(ship.clone(), bad_speed, Environment::default()).is_err());
    let bad_rudder = InitialState { rudder_rad: 1.0, ..InitialState::new(start(), 0.0, 5.0) };
    assert!(Vessel::new(ship, bad_rudder, Environment::default()).is_err());
    let bad_noise =
        SensorConfig { noise: NoiseSigmas { heading_rad: -1.0, ..NoiseSigmas::NONE }, ..SensorConfig::default() };
    assert!(Sensors::new(bad_noise).is_err());
    let bad_arm = SensorConfig { antenna_up_m: f64::NAN, ..SensorConfig::default() };
    assert!(Sensors::new(bad_arm).is_err());
}

#[test]
fn closed_loop_heading_autopilot_with_noisy_gyro_settles() {
    // The intended use: a controller reads the sensors and orders the rudder
    // every step. A PD autopilot (Kp = 2, Kd = 60 s) turns the Mariner from
    // 000° to 090° and holds it within half a degree despite gyro noise.
    let ship = ShipParams::mariner();
    let mut v = vessel(ship, 0.0, Environment::default());
    let config = SensorConfig {
        noise: NoiseSigmas {
            heading_rad: 0.1f64.to_radians(),
            rate_of_turn_radps: 0.005f64.to_radians(),
            ..NoiseSigmas::NONE
        },
        seed: 5,
        ..SensorConfig::default()
    };
    let mut sens = sensors(config);
    let target = FRAC_PI_2;
    let mut s = *v.state();
    let mut worst_late: f64 = 0.0;
    for i in 0..9000 {
        let r = sens.read(&s);
        let error = usv_navmath::angle::angle_diff(target, r.heading_rad);
        let order = 2.0 * error - 60.0 * r.rate_of_turn_radps;
        s = step(&mut v, &Inputs::rudder(order), 0.1);
        if i > 6000 {
            worst_late = worst_late.max(usv_navmath::angle::angle_diff(target, s.heading_rad).abs());
        }
    }
    assert!(worst_late < 0.5f64.to_radians(), "heading error {:.2}°", worst_late.to_degrees());
}
