//! Random inputs — finite and not — never panic and never produce a non-finite output.

mod common;

use common::assert_finite;
use drift_estimator_engine::{
    DriftEstimator, DriftEstimatorParams, Input, LeewayModel, ShipParticulars, SteeringWind, course_to_steer,
};
use proptest::prelude::*;
use usv_msgs::builtin_interfaces::Time;

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -20.0..20.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => any::<f64>(),
    ]
}

fn any_time() -> impl Strategy<Value = Time> {
    prop_oneof![
        4 => (0i32..2000, 0u32..1_000_000_000).prop_map(|(sec, nanosec)| Time { sec, nanosec }),
        1 => Just(Time::ZERO),
        1 => (any::<i32>(), 0u32..1_000_000_000).prop_map(|(sec, nanosec)| Time { sec, nanosec }),
    ]
}

fn any_input() -> impl Strategy<Value = Input> {
    prop_oneof![
        (any_time(), any_f64(), any_f64(), any_f64(), any::<bool>()).prop_map(|(t, h, c, s, valid)| {
            let mut m = common::cg(t, h, c, s);
            m.velocity_valid = valid;
            Input::Cg(m)
        }),
        (any_time(), any_f64(), any_f64(), any::<bool>()).prop_map(|(t, u, v, vbw)| Input::WaterSpeed(common::log(
            t,
            u,
            vbw.then_some(v)
        ))),
        (any_time(), any_f64(), any_f64(), 0u8..4).prop_map(|(t, d, s, r)| {
            let mut w = common::apparent_wind(t, d, s);
            w.reference = r;
            Input::Wind(w)
        }),
        Just(Input::Tick),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn estimator_never_panics_nor_outputs_non_finite(
        steps in proptest::collection::vec((any_input(), any_time()), 1..60),
        with_leeway in any::<bool>(),
    ) {
        let ship = ShipParticulars {
            block_coefficient: 0.66, draught_m: 10.5, waterline_length_m: 183.0, windage_area_m2: 3000.0,
        };
        let params = DriftEstimatorParams { ship: with_leeway.then_some(ship), ..Default::default() };
        let mut est = DriftEstimator::new(params).expect("params");
        for (input, now) in steps {
            if let Some(e) = est.step(input, now) {
                assert_finite(&e);
            }
        }
        assert_finite(&est.step(Input::Tick, Time { sec: i32::MAX, nanosec: 0 }).expect("tick"));
    }

    #[test]
    fn course_to_steer_never_panics_nor_returns_non_finite(
        track in any_f64(), u in any_f64(), set in any_f64(), drift in any_f64(),
        wind_dir in any_f64(), wind_speed in any_f64(), kind in 0u8..3,
    ) {
        let ship = ShipParticulars {
            block_coefficient: 0.66, draught_m: 10.5, waterline_length_m: 183.0, windage_area_m2: 3000.0,
        };
        let model = LeewayModel::from_ship(&ship, 0.26, 1.0).expect("model");
        let wind = match kind {
            0 => SteeringWind::Calm,
            1 => SteeringWind::ApparentHeld { relative_from_rad: wind_dir, speed_mps: wind_speed },
            _ => SteeringWind::TrueOverGround { from_rad: wind_dir, speed_mps: wind_speed },
        };
        if let Ok(r) = course_to_steer(track, u, set, drift, &model, wind) {
            for v in [r.heading_rad, r.current_angle_rad, r.leeway_rad, r.water_track_rad, r.speed_over_ground_mps] {
                prop_assert!(v.is_finite(), "{r:?}");
            }
            prop_assert!(r.speed_over_ground_mps > 0.0);
        }
    }
}
