//! The engine as the node will wrap it: every condition raised in one
//! voyage, each accepted by the real alert list (the deviation alarm's
//! engine) and re-sent every `condition_refresh_s` while active; garbage
//! on every input refused and counted, never a panic, never a NaN out.

mod common;

use common::*;
use deviation_alarm_engine::{Engine as AlertList, Input as ListInput, Output as ListOutput, Params as ListParams};
use safety_monitor_engine::{
    Engine, ID_DEPTH_LOST, ID_DEPTH_TREND, ID_POSITION_DISAGREEMENT, ID_POSITION_INTEGRITY, ID_SHALLOW_WATER,
    ID_SWEPT_PATH, Input, Output, Params, Rejection, SOURCE,
};
use std::collections::{BTreeMap, BTreeSet};
use usv_msgs::diagnostic_msgs::DiagnosticStatus;
use usv_msgs::sensor_msgs::NavSatFix;
use usv_msgs::usv::{Alert, CgState, CurrentEstimate, Depth, Heading, HullPoint, WaterSpeed};

#[test]
fn every_condition_of_a_bad_voyage_reaches_the_alert_list() {
    // The hand plan near the equator, d_min 12 m. The ship makes 5 m/s
    // north on leg 1, set 8° to starboard by a current from the west, 15 m
    // to starboard of the leg's 100 m channel axis: the live strip is
    // 100·sin 8° + 16·cos 8° = 29.76 m each side, 5.24 m from the starboard
    // edge (raised at once); in the bend ahead the 8° on top of the turn's
    // 3.18° put the stern 42.1 m out against 40 m (raised at once). The
    // water shoals from 4 m at 0.05 m/s (the trend at once, 40 s to the
    // 2 m safety depth) and the sounder stops at t = 60; the GNSS jumps
    // 300 m north from t = 40 to 70, and its σ grows to 5 m at t = 50
    // (r95 12.2 m > 10 m).
    let plane = Plane::at_deg(1.0, 30.0);
    let mut p = Params::default();
    p.swept_path.hull.length_m = 200.0;
    p.swept_path.hull.beam_m = 32.0;
    p.swept_path.hull.bow_forward_of_cg_m = 100.0;
    p.swept_path.min_edge_distance_m = 12.0;
    let mut e = Engine::with_channel(p, Box::new(hand_channel(plane))).expect("valid");
    let mut list = AlertList::new(ListParams::default()).expect("valid");
    list.step(ListInput::Plan(Box::new(hand_plan(&plane))), t(0.0));
    e.step(Input::Trajectory(Box::new(hand_plan(&plane))), t(0.0));
    let mut sent: BTreeMap<String, Vec<(f64, bool)>> = BTreeMap::new();
    for k in 0..=100 {
        let s = f64::from(k);
        let north = -1500.0 + 5.0 * s;
        let mut inputs = vec![
            Input::Heading(gyro(s, (-8f64).to_radians().rem_euclid(std::f64::consts::TAU))),
            Input::WaterSpeed(log(s, 5.0 / 8f64.to_radians().cos())),
            Input::Current(Box::new(current(s, std::f64::consts::FRAC_PI_2, 5.0 * 8f64.to_radians().tan(), 0.02))),
            Input::Cg(Box::new(cg(s, &plane.geo(north, 15.0), 0.0, 5.0, 8f64.to_radians(), Some(0.0)))),
        ];
        let jump = if (40.0..70.0).contains(&s) { 300.0 } else { 0.0 };
        let sigma = if s >= 50.0 { 5.0 } else { 2.0 };
        inputs.push(Input::Fix(Box::new(fix(s, &plane.geo(north + jump, 15.0), sigma, sigma))));
        if s < 60.0 {
            inputs.push(Input::Depth(depth_below_keel(s, 4.0 - 0.05 * s)));
        }
        inputs.push(Input::Tick);
        for input in inputs {
            for o in e.step(input, t(s)) {
                let Output::Condition(c) = o else { continue };
                assert_eq!(c.source, SOURCE);
                assert!(c.id.len() <= 64 && c.text.chars().count() <= 200, "{c:?}");
                assert!(c.value.is_finite() && c.limit.is_finite());
                sent.entry(c.id.clone()).or_default().push((s, c.active));
                for r in list.step(ListInput::Condition(Box::new(c.clone())), t(s)) {
                    assert!(!matches!(r, ListOutput::Rejected { .. }), "{c:?}: {r:?}");
                }
            }
        }
        list.step(ListInput::Tick, t(s));
    }
    let raised: BTreeSet<&str> =
        sent.iter().filter(|(_, v)| v.iter().any(|(_, a)| *a)).map(|(id, _)| id.as_str()).collect();
    let want: BTreeSet<&str> = [
        ID_SHALLOW_WATER,
        ID_DEPTH_TREND,
        ID_DEPTH_LOST,
        ID_POSITION_INTEGRITY,
        ID_POSITION_DISAGREEMENT,
        ID_SWEPT_PATH,
        "swept_path/WP1",
    ]
    .into_iter()
    .collect();
    assert_eq!(raised, want, "{sent:?}");
    // Hand-worked times: the jump at 40, the radial error at 50, the
    // sounder silent for more than 10 s at 70, shallow when the median
    // (two soundings back) is below 2 m: 4 − 0.05·(s − 2) < 2 → s = 43.
    let first = |id: &str| sent[id].iter().find(|(_, a)| *a).map(|(s, _)| *s);
    assert_eq!(first(ID_POSITION_DISAGREEMENT), Some(40.0));
    assert_eq!(first(ID_POSITION_INTEGRITY), Some(50.0));
    assert_eq!(first(ID_DEPTH_LOST), Some(70.0));
    assert_eq!(first(ID_SHALLOW_WATER), Some(43.0));
    assert_eq!(first(ID_SWEPT_PATH), Some(0.0));
    // An active condition goes out again every 5 s, never more often.
    for (id, v) in &sent {
        for w in v.windows(2) {
            if w[0].1 && w[1].1 {
                assert_eq!(w[1].0 - w[0].0, 5.0, "{id}: {v:?}");
            }
        }
    }
    // The disagreement cleared when the fixes came back (t = 70).
    assert_eq!(sent[ID_POSITION_DISAGREEMENT].last(), Some(&(70.0, false)));
}

/// Values no sensor should send.
const BAD: [f64; 8] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e300, 1e300, -5.0, 0.0, 1e-310];

#[test]
fn garbage_on_every_input_is_refused_and_counted() {
    let plane = Plane::at_deg(46.3, 30.9);
    let mut e = Engine::with_channel(Params::default(), Box::new(hand_channel(plane))).expect("valid");
    let mut k = 0usize;
    let mut bad = || {
        k += 1;
        BAD[k % BAD.len()]
    };
    for step in 0..400 {
        let s = f64::from(step) * 0.25;
        let inputs = vec![
            Input::Depth(Depth {
                header: header(s),
                below_transducer_m: bad(),
                below_keel_m: bad(),
                below_keel_valid: step % 2 == 0,
                ..Depth::default()
            }),
            Input::Fix(Box::new(NavSatFix {
                header: header(s),
                latitude: bad(),
                longitude: bad(),
                position_covariance: [bad(); 9],
                position_covariance_type: (step % 5) as u8,
                ..NavSatFix::default()
            })),
            Input::Heading(Heading { header: header(s), heading_rad: bad(), ..Heading::default() }),
            Input::WaterSpeed(WaterSpeed {
                header: header(s),
                longitudinal_mps: bad(),
                transverse_mps: bad(),
                transverse_valid: true,
                ..WaterSpeed::default()
            }),
            Input::Current(Box::new(CurrentEstimate {
                header: header(s),
                initialised: true,
                current_north_mps: bad(),
                current_east_mps: bad(),
                current_covariance: [bad(); 4],
                ..CurrentEstimate::default()
            })),
            Input::Cg(Box::new(CgState {
                header: header(s),
                latitude_rad: bad(),
                longitude_rad: bad(),
                heading_rad: bad(),
                course_over_ground_rad: bad(),
                speed_over_ground_mps: bad(),
                velocity_valid: true,
                drift_angle_rad: bad(),
                hull_points: vec![HullPoint {
                    name: "bow".into(),
                    offset_body_m: [bad(), bad(), bad()],
                    ..HullPoint::default()
                }],
                ..CgState::default()
            })),
            Input::Trajectory(Box::new(usv_msgs::usv::Trajectory {
                draught_m: bad(),
                ..hand_plan_with_garbage(&plane, bad())
            })),
            Input::Tick,
        ];
        for input in inputs {
            for o in e.step(input, t(s)) {
                match o {
                    Output::Condition(c) => assert!(c.value.is_finite() && c.limit.is_finite(), "{c:?}"),
                    Output::Status(st) => {
                        let d = &st.depth;
                        for v in
                            [d.under_keel_m, d.filtered_under_keel_m, d.time_to_safety_depth_s].into_iter().flatten()
                        {
                            assert!(v.is_finite());
                        }
                        assert!(st.position.radial_error_95_m.is_none_or(f64::is_finite));
                    }
                    Output::Event { .. } => {}
                }
            }
        }
    }
    let c = e.counters();
    assert!(c.rejected_total() > 0);
    // Of the garbage, only the few values that are plausible (5 m below the
    // transducer with a keel of 5 m, a heading of 0 or 5 rad, a log of 0 or
    // −5 m/s, ...) may be taken; nothing else. A CG, a current or a plan
    // with NaN in them never.
    assert_eq!(c.cg_states, 0);
    assert_eq!(c.plans, 0);
    assert!(c.soundings < 400 && c.headings < 400 && c.logs < 400 && c.fixes < 400, "{c:?}");
    for why in [
        Rejection::DepthNotFinite,
        Rejection::DepthNegative,
        Rejection::FixInvalidPosition,
        Rejection::HeadingInvalid,
        Rejection::LogInvalid,
        Rejection::CurrentInvalid,
        Rejection::CgInvalid,
        Rejection::PlanInvalid,
    ] {
        assert!(c.rejected.get(&why).is_some_and(|n| *n > 0), "{}: {c:?}", why.as_str());
    }
}

/// The hand plan with one point's latitude replaced.
fn hand_plan_with_garbage(plane: &Plane, v: f64) -> usv_msgs::usv::Trajectory {
    let mut t = hand_plan(plane);
    t.segments[1].points[3].latitude_rad = if v.is_finite() && v.abs() <= 1.5 { f64::NAN } else { v };
    t
}

#[test]
fn the_status_says_what_the_monitor_knows() {
    let plane = Plane::at_deg(46.3, 30.9);
    let mut e = Engine::new(Params::default()).expect("valid");
    let out = e.step(Input::Tick, t(0.0));
    let st = status(&out);
    assert!(st.depth.under_keel_m.is_none() && st.position.fix_age_s.is_none() && st.swept_path.live.is_none());
    assert!(st.active.is_empty());
    e.step(Input::Depth(depth_below_keel(1.0, 7.5)), t(1.0));
    e.step(Input::Fix(Box::new(fix(1.0, &plane.origin, 3.0, 3.0))), t(1.0));
    let out = e.step(Input::Tick, t(3.0));
    let st = status(&out);
    assert_eq!(st.depth.under_keel_m, Some(7.5));
    assert_eq!(st.depth.sounder_age_s, Some(2.0));
    assert_eq!(st.position.fix_age_s, Some(2.0));
    assert!((st.position.radial_error_95_m.expect("known") - 7.343_24).abs() < 1e-5);
    assert_eq!(st.position.covariance_type, NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN);
    // No heading or log: no dead reckoning.
    assert!(st.position.dead_reckoning.is_none());
    let out = e.step(Input::Tick, t(12.0));
    let st = status(&out);
    assert_eq!(st.active, vec![ID_DEPTH_LOST.to_owned(), ID_POSITION_INTEGRITY.to_owned()]);
    let c = of(&out, ID_POSITION_INTEGRITY);
    assert_eq!((c[0].priority, c[0].kind), (Alert::PRIORITY_ALARM, Alert::KIND_POSITION_INTEGRITY));
    // For /diagnostics: an alarm is active, so ERROR.
    assert_eq!(st.level(), DiagnosticStatus::ERROR);
    assert_eq!(st.message(), "active: depth_lost, position_integrity");
    let kv = st.key_values();
    let get = |k: &str| kv.iter().find(|x| x.key == k).map(|x| x.value.clone());
    assert_eq!(get("radial_error_95_m").as_deref(), Some("7.343"));
    assert_eq!(get("sounder_stale").as_deref(), Some("true"));
    assert_eq!(get("fixes").as_deref(), Some("1"));
    assert_eq!(get("dead_reckoning_age_s").as_deref(), Some(""));
}
