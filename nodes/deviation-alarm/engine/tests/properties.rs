//! Random inputs, finite and not, never panic and never give non-finite numbers.

mod common;

use common::{cg, health, plan, time};
use deviation_alarm_engine::{Engine, Input, Output, Params};
use proptest::prelude::*;
use usv_msgs::usv::AlertCondition;

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -1e3f64..1e3,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => any::<f64>(),
        1 => -4.0f64..4.0,
    ]
}

#[derive(Debug, Clone)]
enum Op {
    Cg {
        t: f64,
        lat: f64,
        lon: f64,
        x: f64,
        cog: f64,
        sog: f64,
        hdg_age: f64,
        stamp_off: f64,
    },
    Plan {
        corrupt: usize,
        v: f64,
        field: u8,
    },
    Health(bool, bool, f64),
    Ack(u8),
    Silence(u8),
    Tick(f64),
    /// A condition of another monitor: id (of `COND_IDS`), priority, kind, active, value, limit.
    Condition(u8, u8, u8, bool, f64, f64),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        4 => (0.0f64..1400.0, any_f64(), any_f64(), -50.0f64..50.0, any_f64(), any_f64(), any_f64(), any_f64())
            .prop_map(|(t, lat, lon, x, cog, sog, hdg_age, stamp_off)| Op::Cg { t, lat, lon, x, cog, sog, hdg_age, stamp_off }),
        1 => (0usize..60, any_f64(), 0u8..4).prop_map(|(corrupt, v, field)| Op::Plan { corrupt, v, field }),
        1 => (any::<bool>(), any::<bool>(), any_f64()).prop_map(|(a, b, c)| Op::Health(a, b, c)),
        1 => (0u8..7).prop_map(Op::Ack),
        1 => (0u8..7).prop_map(Op::Silence),
        2 => (0.0f64..120.0).prop_map(Op::Tick),
        2 => (0u8..5, 0u8..5, any::<u8>(), any::<bool>(), any_f64(), any_f64())
            .prop_map(|(i, p, k, a, v, l)| Op::Condition(i, p, k, a, v, l)),
    ]
}

const IDS: [&str; 7] =
    ["deviation", "xte", "wheel_over/WP1", "position_lost", "course_difference", "stale_plan", "link_lost"];
const COND_IDS: [&str; 5] = ["link_lost", "", "deviation", "ais_cpa/1", "wheel_over/WP1"];

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
    #[test]
    fn random_inputs_never_panic_and_stay_finite(ops in proptest::collection::vec(op(), 1..40)) {
        let mut eng = Engine::new(Params::default()).unwrap();
        let good = plan(1);
        let mut now_s = 0.0f64;
        for op in ops {
            let input = match op {
                Op::Cg { t, lat, lon, x, cog, sog, hdg_age, stamp_off } => {
                    now_s = now_s.max(t);
                    let mut c = cg(&good, time(now_s), t, x, 0.0, 0.0);
                    if lat.abs() > 3.0 || !lat.is_finite() { c.latitude_rad = lat; }
                    if lon.abs() > 3.0 || !lon.is_finite() { c.longitude_rad = lon; }
                    c.course_over_ground_rad = cog;
                    c.speed_over_ground_mps = sog;
                    c.heading_age_s = hdg_age;
                    if stamp_off.is_finite() { c.header.stamp = time(now_s + stamp_off); }
                    Input::Cg(Box::new(c))
                }
                Op::Plan { corrupt, v, field } => {
                    let mut p = good.clone();
                    let n = p.segments[0].points.len();
                    let pt = &mut p.segments[0].points[corrupt % n];
                    match field {
                        0 => pt.latitude_rad = v,
                        1 => pt.time_s = v,
                        2 => pt.course_rad = v,
                        _ => p.waypoints[1].port_xtd_m = v,
                    }
                    Input::Plan(Box::new(p))
                }
                Op::Health(a, b, age) => {
                    let mut h = health(time(now_s), a, b);
                    h.streams[0].age_s = age;
                    Input::SensorHealth(h)
                }
                Op::Ack(i) => Input::Ack { alert_id: IDS[i as usize % IDS.len()].into(), by: "p".into() },
                Op::Silence(i) => Input::Silence { alert_id: IDS[i as usize % IDS.len()].into() },
                Op::Tick(dt) => { now_s += dt; Input::Tick }
                Op::Condition(i, priority, kind, active, value, limit) => Input::Condition(Box::new(AlertCondition {
                    source: "monitor".into(),
                    id: COND_IDS[i as usize % COND_IDS.len()].into(),
                    kind,
                    priority,
                    active,
                    text: "condition".into(),
                    value,
                    limit,
                    ..AlertCondition::default()
                })),
            };
            for o in eng.step(input, time(now_s)) {
                prop_assert!(o.is_finite(), "{o:?}");
                if let Output::Alerts(l) = &o {
                    for a in &l.alerts { prop_assert!(a.value.is_finite() && a.limit.is_finite()); }
                }
            }
        }
    }
}
