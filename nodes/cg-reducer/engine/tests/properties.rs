//! Random inputs, including garbage, never panic, and whatever is published
//! is finite and obeys the age limit.

use cg_reducer_engine::{CgReducer, CgReducerConfig, Input, NamedPoint, Output};
use proptest::prelude::*;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::sensor_msgs::{NavSatFix, NavSatStatus};
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{GnssVelocity, Heading};

/// Mostly plausible values, sometimes extreme or non-finite.
fn number(lo: f64, hi: f64) -> BoxedStrategy<f64> {
    prop_oneof![
        8 => lo..hi,
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY), Just(f64::MAX), Just(-f64::MAX), Just(0.0), Just(lo), Just(hi)],
        1 => any::<f64>(),
    ]
    .boxed()
}

fn stamp() -> impl Strategy<Value = Time> {
    prop_oneof![
        9 => (0u32..4, 0u32..1_000_000_000).prop_map(|(s, n)| Time { sec: 1_765_000_000 + s as i32, nanosec: n }),
        1 => (any::<i32>(), any::<u32>()).prop_map(|(sec, nanosec)| Time { sec, nanosec }),
    ]
}

fn input() -> BoxedStrategy<Input> {
    let fix = (
        stamp(),
        -2i8..3,
        number(-90.0, 90.0),
        number(-180.0, 180.0),
        number(-100.0, 100.0),
        proptest::array::uniform9(number(0.0, 10.0)),
        0u8..5,
    )
        .prop_map(|(stamp, status, lat, lon, alt, cov, cov_type)| {
            Input::Fix(NavSatFix {
                header: Header::new(stamp, "gnss"),
                status: NavSatStatus { status, service: 1 },
                latitude: lat,
                longitude: lon,
                altitude: alt,
                position_covariance: cov,
                position_covariance_type: cov_type,
            })
        });
    let heading = (stamp(), number(0.0, 6.3), number(-0.2, 0.2), any::<bool>()).prop_map(|(stamp, h, rot, valid)| {
        Input::Heading(Heading {
            header: Header::new(stamp, "base_link"),
            heading_rad: h,
            rate_of_turn_radps: rot,
            rate_of_turn_valid: valid,
            ..Heading::default()
        })
    });
    let velocity = (stamp(), number(0.0, 6.3), number(0.0, 20.0), number(-20.0, 20.0), number(-20.0, 20.0)).prop_map(
        |(stamp, cog, sog, vn, ve)| {
            Input::Velocity(GnssVelocity {
                header: Header::new(stamp, "gnss"),
                course_over_ground_rad: cog,
                speed_over_ground_mps: sog,
                velocity_north_mps: vn,
                velocity_east_mps: ve,
                ..GnssVelocity::default()
            })
        },
    );
    prop_oneof![2 => fix.boxed(), 2 => heading.boxed(), 1 => velocity.boxed()].boxed()
}

fn config() -> impl Strategy<Value = CgReducerConfig> {
    (proptest::array::uniform3(-1000.0..1000.0f64), 0.01..5.0f64, 0.01..5.0f64, 0.0..0.5f64).prop_map(
        |(arm, ha, va, sigma)| CgReducerConfig {
            antenna_position_m: arm,
            hull_points: vec![NamedPoint { name: "bow".into(), position_m: [-arm[0], arm[1], 1000.0] }],
            max_heading_age_s: ha,
            max_velocity_age_s: va,
            heading_sigma_rad: sigma,
            ..CgReducerConfig::default()
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn never_panics_and_outputs_are_finite(cfg in config(), inputs in proptest::collection::vec((input(), stamp()), 1..120)) {
        let max_age = cfg.max_heading_age_s;
        let Ok(mut r) = CgReducer::new(cfg) else { return Err(TestCaseError::fail("config")) };
        let mut published = 0u64;
        for (input, now) in inputs {
            for out in r.step(input, now) {
                match out {
                    Output::Cg(s) => {
                        published += 1;
                        let mut values = vec![s.latitude_rad, s.longitude_rad, s.altitude_m, s.heading_rad, s.heading_age_s,
                            s.rate_of_turn_radps, s.course_over_ground_rad, s.speed_over_ground_mps, s.drift_angle_rad];
                        values.extend(s.position_covariance);
                        for p in &s.hull_points {
                            values.extend([p.latitude_rad, p.longitude_rad, p.altitude_m]);
                        }
                        prop_assert!(values.iter().all(|v| v.is_finite()), "{s:?}");
                        prop_assert!(s.heading_age_s <= max_age + 1e-9, "{s:?}");
                        prop_assert!((0.0..std::f64::consts::TAU).contains(&s.heading_rad));
                        prop_assert!(s.latitude_rad.abs() <= std::f64::consts::FRAC_PI_2);
                        prop_assert!(s.fix_status >= NavSatStatus::STATUS_FIX);
                    }
                    Output::CgFix(f) => {
                        let mut values = vec![f.latitude, f.longitude, f.altitude];
                        values.extend(f.position_covariance);
                        prop_assert!(values.iter().all(|v| v.is_finite()), "{f:?}");
                    }
                }
            }
            let h = r.health(now);
            prop_assert!(h.last_heading_age_s.is_none_or(|a| a.is_finite()));
        }
        let c = r.health(Time::ZERO).counters;
        prop_assert_eq!(c.published, published);
        prop_assert_eq!(c.fixes_in, c.published + c.rejected_no_fix + c.rejected_non_finite + c.rejected_out_of_range + c.dropped_no_fresh_heading);
    }
}

/// The generator above is only worth something if many of its fixes get
/// through to the checks: count them on a fixed seed.
#[test]
fn the_generator_reaches_publication() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let strategy = (config(), proptest::collection::vec((input(), stamp()), 1..120));
    let (mut fixes, mut published) = (0u64, 0u64);
    for _ in 0..100 {
        let Ok(tree) = strategy.new_tree(&mut runner) else { panic!("generator") };
        let (cfg, inputs) = tree.current();
        let Ok(mut r) = CgReducer::new(cfg) else { panic!("config") };
        for (input, now) in inputs {
            r.step(input, now);
        }
        let c = r.health(Time::ZERO).counters;
        fixes += c.fixes_in;
        published += c.published;
    }
    println!("{published} of {fixes} random fixes published");
    assert!(published * 5 > fixes, "{published} of {fixes}");
}
