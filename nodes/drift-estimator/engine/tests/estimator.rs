//! The drift estimator on synthetic data: recovery of a known current within
//! its covariance (NEES), convergence, unobservability without the log, GNSS
//! jump gating, leeway sign, parameters.

mod common;

use common::{Rng, apparent_wind, assert_finite, cg, log, t};
use drift_estimator_engine::{
    DriftEstimate, DriftEstimator, DriftEstimatorParams, Input, LeewayModel, ShipParticulars,
};
use nalgebra::{Matrix2, Vector2};
use usv_navmath::angle::wrap_2pi;
use usv_navmath::units::{deg_to_rad, knots_to_mps};

fn container() -> ShipParticulars {
    ShipParticulars { block_coefficient: 0.66, draught_m: 10.5, waterline_length_m: 183.0, windage_area_m2: 3000.0 }
}

/// Truth and noise of a synthetic run.
struct Scenario {
    current_ne: (f64, f64),
    /// Water speed along the hull [m/s] (true, after the log factor).
    u_mps: f64,
    log_factor: f64,
    /// Apparent wind FROM relative to the bow [rad], speed [m/s]; None = no wind sent.
    wind: Option<(f64, f64)>,
    /// Truth leeway relative noise (white, per sample).
    leeway_noise_rel: f64,
    /// Send the log's transverse axis (VBW).
    vbw: bool,
    gnss_sigma: f64,
    log_sigma: f64,
    heading_sigma: f64,
}

impl Scenario {
    fn heading_at(time_s: f64) -> f64 {
        // Legs of 300 s on 000°, 090°, 200°, 300°, … with a 60 s turn between.
        let legs = [0.0, 90.0, 200.0, 300.0, 45.0, 160.0, 250.0];
        let i = (time_s / 300.0) as usize;
        let (a, b) = (legs[i % legs.len()], legs[(i + 1) % legs.len()]);
        let s = time_s - 300.0 * i as f64;
        let frac = ((s - 240.0) / 60.0).clamp(0.0, 1.0);
        let d = usv_navmath::angle::angle_diff(deg_to_rad(b), deg_to_rad(a));
        wrap_2pi(deg_to_rad(a) + frac * d)
    }

    /// Feeds the estimator at 1 Hz from `from_s` to `to_s`; calls `check` on every CG estimate.
    fn run(
        &self,
        est: &mut DriftEstimator,
        rng: &mut Rng,
        from_s: u32,
        to_s: u32,
        send_log: bool,
        mut check: impl FnMut(f64, &DriftEstimate),
    ) {
        let model = *est.leeway_model();
        for k in from_s..to_s {
            let time = f64::from(k);
            let now = t(time + 0.05);
            let h = Self::heading_at(time);
            // Truth leeway from the same model, with white relative error.
            let alpha = self
                .wind
                .and_then(|(q, w)| model.leeway_rad(q, w, self.u_mps))
                .map_or(0.0, |a| a * (1.0 + self.leeway_noise_rel * rng.gauss()));
            let v = self.u_mps * alpha.tan();
            let g_n = self.u_mps * h.cos() - v * h.sin() + self.current_ne.0;
            let g_e = self.u_mps * h.sin() + v * h.cos() + self.current_ne.1;
            if send_log {
                let reading = self.u_mps / self.log_factor + self.log_sigma * rng.gauss();
                let transverse = self.vbw.then(|| v / self.log_factor + self.log_sigma * rng.gauss());
                assert!(est.step(Input::WaterSpeed(log(t(time), reading, transverse)), now).is_none());
            }
            if let Some((q, w)) = self.wind {
                est.step(Input::Wind(apparent_wind(t(time), q, w)), now);
            }
            let m_n = g_n + self.gnss_sigma * rng.gauss();
            let m_e = g_e + self.gnss_sigma * rng.gauss();
            let cog = wrap_2pi(m_e.atan2(m_n));
            let heading = wrap_2pi(h + self.heading_sigma * rng.gauss());
            let e = est.step(Input::Cg(cg(t(time), heading, cog, m_n.hypot(m_e))), now).expect("estimate on cg");
            assert_finite(&e);
            check(time, &e);
        }
    }
}

fn nees(e: &DriftEstimate, truth: (f64, f64)) -> f64 {
    let err = Vector2::new(e.current_north_mps - truth.0, e.current_east_mps - truth.1);
    let c = e.covariance_ne;
    let p = Matrix2::new(c[0], c[1], c[2], c[3]);
    let p_inv = p.try_inverse().expect("covariance invertible");
    (err.transpose() * p_inv * err)[(0, 0)]
}

/// χ²(2) 95 % quantile.
const CHI2_2_95: f64 = 5.991;

#[test]
fn recovers_a_known_current_within_its_covariance() {
    // 0.8 kn setting 135°.
    let (set, drift) = (deg_to_rad(135.0), knots_to_mps(0.8));
    let truth = (drift * set.cos(), drift * set.sin());
    let params = DriftEstimatorParams {
        ship: Some(container()),
        log_factor: 1.03,
        leeway_relative_sigma: 0.1,
        ..Default::default()
    };
    let mut est = DriftEstimator::new(params.clone()).expect("params");
    let scenario = Scenario {
        current_ne: truth,
        u_mps: 6.0,
        log_factor: params.log_factor,
        wind: Some((deg_to_rad(60.0), 10.0)),
        leeway_noise_rel: 0.1,
        vbw: false,
        gnss_sigma: params.gnss_velocity_sigma_mps,
        log_sigma: params.log_sigma_mps,
        heading_sigma: params.heading_sigma_rad,
    };
    let mut rng = Rng::new(0x5EED_0002);
    let mut samples = Vec::new();
    scenario.run(&mut est, &mut rng, 0, 2100, true, |time, e| {
        samples.push((
            time,
            nees(e, truth),
            (e.current_north_mps - truth.0).hypot(e.current_east_mps - truth.1),
            e.clone(),
        ));
    });
    // Convergence: the first time after which the error stays below 0.1 m/s (0.19 kn).
    let converged_at = samples.iter().rposition(|s| s.2 >= 0.1).map_or(0.0, |i| samples[i].0 + 1.0);
    let after: Vec<_> = samples.iter().filter(|s| s.0 >= 60.0).collect();
    let inside = after.iter().filter(|s| s.1 <= CHI2_2_95).count() as f64 / after.len() as f64;
    let mean_nees = after.iter().map(|s| s.1).sum::<f64>() / after.len() as f64;
    let last = &samples.last().expect("samples").3;
    println!(
        "converged (|err| < 0.1 m/s for good) after {converged_at} s; NEES mean {mean_nees:.2}, {:.1} % of steps \
         within the 95 % bound (5.99); final set {:.2}° drift {:.3} kn (truth 135°, 0.8 kn), 1σ {:.3} m/s; \
         leeway {:.2}°; updates {}, gated {}",
        100.0 * inside,
        last.set_rad.to_degrees(),
        last.drift_mps / knots_to_mps(1.0),
        last.drift_sigma_mps,
        last.leeway_rad.to_degrees(),
        last.counters.updates,
        last.counters.gnss_jumps_gated
    );
    assert!(converged_at <= 60.0, "converged only after {converged_at} s");
    assert!(inside >= 0.90, "only {:.1} % of steps inside the 95 % bound", 100.0 * inside);
    assert!((0.5..=3.5).contains(&mean_nees), "mean NEES {mean_nees}");
    assert!(last.observable && last.initialised);
    assert!((last.set_rad - set).abs() < deg_to_rad(5.0));
    assert!((last.drift_mps - drift).abs() < 0.05);
    // Wind from 060° relative (starboard bow) sets her to port.
    assert!(last.leeway_valid && last.leeway_rad < 0.0);
    assert!(last.made_good_valid);
    // Few false gates on clean data.
    assert!(last.counters.gnss_jumps_gated <= 5, "{:?}", last.counters);
}

fn clean_scenario(current_ne: (f64, f64)) -> Scenario {
    Scenario {
        current_ne,
        u_mps: 6.0,
        log_factor: 1.0,
        wind: None,
        leeway_noise_rel: 0.0,
        vbw: false,
        gnss_sigma: 0.05,
        log_sigma: 0.05,
        heading_sigma: 0.002,
    }
}

#[test]
fn without_the_log_the_current_is_not_observable_and_the_covariance_grows() {
    let truth = (-0.3, 0.4);
    let mut est = DriftEstimator::new(DriftEstimatorParams::default()).expect("params");
    let mut rng = Rng::new(7);
    let s = clean_scenario(truth);
    s.run(&mut est, &mut rng, 0, 300, true, |_, e| {
        if e.counters.updates > 0 {
            assert!(e.observable);
        }
    });
    let mut previous_trace = 0.0;
    let mut held = None;
    let mut unobservable_seen = 0;
    s.run(&mut est, &mut rng, 300, 900, false, |time, e| {
        let trace = e.covariance_ne[0] + e.covariance_ne[3];
        if time >= 304.0 {
            assert!(!e.observable, "log stale at {time} s but observable");
            assert!(!e.made_good_valid);
            assert!(trace > previous_trace, "covariance does not grow at {time} s");
            let x = (e.current_north_mps, e.current_east_mps);
            assert_eq!(*held.get_or_insert(x), x, "estimate must be held, not invented");
            unobservable_seen += 1;
        }
        previous_trace = trace;
    });
    assert!(unobservable_seen > 500);
    let e = est.step(Input::Tick, t(900.0)).expect("tick");
    assert!(e.counters.unobservable_fixes >= 590, "{:?}", e.counters);
    // Ten minutes of random walk at 0.002 m/s/√s: variance grew by 0.0024 m²/s² per axis.
    assert!(e.covariance_ne[0] > 0.002);
    // The log comes back: observable again, covariance shrinks.
    let trace_before = e.covariance_ne[0] + e.covariance_ne[3];
    let mut last = None;
    s.run(&mut est, &mut rng, 900, 960, true, |_, e| last = Some(e.clone()));
    let last = last.expect("estimates");
    assert!(last.observable);
    assert!(last.covariance_ne[0] + last.covariance_ne[3] < trace_before);
}

#[test]
fn covariance_growth_without_any_data_is_capped_and_finite() {
    let mut est = DriftEstimator::new(DriftEstimatorParams::default()).expect("params");
    let mut rng = Rng::new(9);
    clean_scenario((0.2, 0.2)).run(&mut est, &mut rng, 0, 60, true, |_, _| {});
    // Ten years later.
    let e = est.step(Input::Tick, t(3.2e8)).expect("tick");
    assert_finite(&e);
    assert!(!e.observable);
    assert!(e.covariance_ne[0] <= 3.0f64.powi(2) + 1e-9);
}

#[test]
fn a_gnss_velocity_jump_is_gated_and_counted() {
    let truth = (0.5, -0.2);
    let mut est = DriftEstimator::new(DriftEstimatorParams::default()).expect("params");
    let mut rng = Rng::new(11);
    let s = clean_scenario(truth);
    s.run(&mut est, &mut rng, 0, 200, true, |_, _| {});
    let before = est.step(Input::Tick, t(200.0)).expect("tick");
    assert_eq!(before.counters.gnss_jumps_gated, 0);
    // One fix whose velocity jumped 3 m/s (multipath): heading 000°, true ground ≈ 6.5 m/s north.
    est.step(Input::WaterSpeed(log(t(200.0), 6.0, None)), t(200.05));
    let e = est.step(Input::Cg(cg(t(200.0), 0.0, deg_to_rad(30.0), 9.0)), t(200.05)).expect("estimate");
    assert_eq!(e.counters.gnss_jumps_gated, 1);
    assert!(e.last_nis > est.params().gate_chi2);
    assert_eq!((e.current_north_mps, e.current_east_mps), (before.current_north_mps, before.current_east_mps));
    // Normal data is accepted again.
    let updates = e.counters.updates;
    s.run(&mut est, &mut rng, 201, 260, true, |_, _| {});
    let after = est.step(Input::Tick, t(260.0)).expect("tick");
    assert!(after.counters.updates > updates + 50);
    assert_eq!(after.counters.gnss_jumps_gated, 1);
    // A persistent change (the current really jumped by 3 m/s): restart after N consecutive gates.
    let jumped = clean_scenario((3.5, -0.2));
    let mut last = None;
    jumped.run(&mut est, &mut rng, 260, 400, true, |_, e| last = Some(e.clone()));
    let last = last.expect("estimates");
    assert_eq!(last.counters.reinitialisations, 1, "{:?}", last.counters);
    assert_eq!(last.counters.gnss_jumps_gated, 1 + u64::from(est.params().max_consecutive_rejections));
    assert!((last.current_north_mps - 3.5).abs() < 0.1 && (last.current_east_mps + 0.2).abs() < 0.1);
}

#[test]
fn leeway_sign_from_wind_on_either_side() {
    let model = LeewayModel::from_ship(&container(), deg_to_rad(15.0), 1.0).expect("model");
    // Wind from starboard (q = 090° relative) sets the ship to port: α < 0.
    let stbd = model.leeway_rad(deg_to_rad(90.0), 12.0, 6.0).expect("alpha");
    let port = model.leeway_rad(deg_to_rad(270.0), 12.0, 6.0).expect("alpha");
    assert!(stbd < 0.0 && port > 0.0);
    assert!((stbd + port).abs() < 1e-15);
    // kw = (0.1·0.66 − 0.5·10.5/183)·sqrt(3000/(183·10.5)) = 0.04662 rad (Kw = 2.671° in the seed's unit).
    assert!((model.kw_rad - 0.046_62).abs() < 1e-5, "{}", model.kw_rad);
    assert!((stbd + model.kw_rad * 4.0).abs() < 1e-12);
    // Head and stern winds: no leeway; below the minimum speed: not modelled.
    assert!(model.leeway_rad(0.0, 12.0, 6.0).expect("alpha").abs() < 1e-15);
    assert!(model.leeway_rad(deg_to_rad(90.0), 12.0, 0.5).is_none());
    assert!(model.leeway_rad(deg_to_rad(90.0), 12.0, -3.0).is_none());

    // In the estimator: no current, wind from either side. With the leeway modelled
    // the estimated current is ~0; the drift angle shows the set to the lee side.
    for (q_deg, sign) in [(90.0, -1.0), (270.0, 1.0), (45.0, -1.0), (300.0, 1.0)] {
        let params = DriftEstimatorParams { ship: Some(container()), ..Default::default() };
        let mut est = DriftEstimator::new(params).expect("params");
        let mut rng = Rng::new(13);
        let mut s = clean_scenario((0.0, 0.0));
        s.wind = Some((deg_to_rad(q_deg), 9.0));
        let mut last = None;
        s.run(&mut est, &mut rng, 0, 240, true, |_, e| last = Some(e.clone()));
        let e = last.expect("estimates");
        assert!(e.leeway_valid && e.leeway_rad * sign > deg_to_rad(1.0), "q {q_deg}: {e:?}");
        assert!(e.drift_angle_valid && e.drift_angle_rad * sign > 0.0, "q {q_deg}: γ {}", e.drift_angle_rad);
        assert!(e.drift_mps < 0.05, "q {q_deg}: leeway taken for current: {} m/s", e.drift_mps);

        // The same with a dual-axis log (VBW): the transverse speed already holds the
        // leeway; it must not be added twice.
        let params = DriftEstimatorParams { ship: Some(container()), ..Default::default() };
        let mut est = DriftEstimator::new(params).expect("params");
        s.vbw = true;
        let mut last = None;
        s.run(&mut est, &mut rng, 0, 240, true, |_, e| last = Some(e.clone()));
        let e = last.expect("estimates");
        assert!(e.drift_mps < 0.05, "VBW q {q_deg}: {} m/s", e.drift_mps);
    }
}

#[test]
fn parameters_are_validated_and_unknown_keys_rejected() {
    assert!(DriftEstimatorParams::default().validate().is_ok());
    let bad = DriftEstimatorParams { log_factor: f64::NAN, gate_chi2: -1.0, ..Default::default() };
    let err = bad.validate().unwrap_err();
    assert_eq!(err.0.len(), 2, "{err}");
    let both =
        DriftEstimatorParams { ship: Some(container()), leeway_coefficient_deg: Some(1.0), ..Default::default() };
    assert!(both.validate().is_err());
    // A fine, deep hull gives a negative Matusevich coefficient: refused, not used.
    let fine =
        ShipParticulars { block_coefficient: 0.45, draught_m: 6.0, waterline_length_m: 50.0, windage_area_m2: 200.0 };
    assert!(DriftEstimatorParams { ship: Some(fine), ..Default::default() }.validate().is_err());
    let kw = DriftEstimatorParams { leeway_coefficient_deg: Some(2.0), ..Default::default() };
    assert!((kw.validate().expect("valid").kw_rad - 2f64.to_radians()).abs() < 1e-15);
    // serde: unknown keys rejected, missing keys default.
    let json = r#"{"log_factor": 1.02, "ship": {"block_coefficient": 0.66, "draught_m": 10.5,
        "waterline_length_m": 183.0, "windage_area_m2": 3000.0}}"#;
    let p: DriftEstimatorParams = serde_json_lite(json).expect("parses");
    assert_eq!(p.log_factor, 1.02);
    assert!(serde_json_lite::<DriftEstimatorParams>(r#"{"log_facter": 1.0}"#).is_err());
}

/// serde_json is not a dependency of this crate; the workspace's usv-msgs tests
/// use it, but a tiny round trip through serde's own value-less path is enough
/// here: use the `serde::de::value` map deserializer on parsed pairs.
fn serde_json_lite<T: serde::de::DeserializeOwned>(json: &str) -> Result<T, String> {
    json_value::parse(json).and_then(|v| T::deserialize(v).map_err(|e| e.to_string()))
}

mod json_value {
    //! Minimal JSON → serde deserializer for the parameter test (objects, numbers, strings).
    use serde::de::value::{Error, MapDeserializer};
    use serde::de::{Deserializer, IntoDeserializer, Visitor};

    #[derive(Debug, Clone)]
    pub enum V {
        Num(f64),
        Obj(Vec<(String, V)>),
    }

    pub fn parse(s: &str) -> Result<V, String> {
        let mut p = s.trim();
        let v = value(&mut p)?;
        Ok(v)
    }

    fn skip(p: &mut &str) {
        *p = p.trim_start();
    }

    fn value(p: &mut &str) -> Result<V, String> {
        skip(p);
        if let Some(rest) = p.strip_prefix('{') {
            *p = rest;
            let mut fields = Vec::new();
            loop {
                skip(p);
                if let Some(rest) = p.strip_prefix('}') {
                    *p = rest;
                    return Ok(V::Obj(fields));
                }
                let rest = p.strip_prefix('"').ok_or("expected key")?;
                let end = rest.find('"').ok_or("unterminated key")?;
                let key = rest[..end].to_string();
                *p = rest[end + 1..].trim_start().strip_prefix(':').ok_or("expected :")?;
                let v = value(p)?;
                fields.push((key, v));
                skip(p);
                if let Some(rest) = p.strip_prefix(',') {
                    *p = rest;
                }
            }
        }
        let end = p.find(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c))).unwrap_or(p.len());
        let n: f64 = p[..end].parse().map_err(|_| format!("bad number near {p}"))?;
        *p = &p[end..];
        Ok(V::Num(n))
    }

    impl<'de> Deserializer<'de> for V {
        type Error = Error;
        fn deserialize_any<W: Visitor<'de>>(self, visitor: W) -> Result<W::Value, Error> {
            match self {
                V::Num(n) => visitor.visit_f64(n),
                V::Obj(fields) => visitor.visit_map(MapDeserializer::new(fields.into_iter())),
            }
        }
        fn deserialize_option<W: Visitor<'de>>(self, visitor: W) -> Result<W::Value, Error> {
            visitor.visit_some(self)
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
            bytes byte_buf unit unit_struct newtype_struct seq tuple
            tuple_struct map struct enum identifier ignored_any
        }
    }

    impl<'de> IntoDeserializer<'de, Error> for V {
        type Deserializer = V;
        fn into_deserializer(self) -> V {
            self
        }
    }
}
