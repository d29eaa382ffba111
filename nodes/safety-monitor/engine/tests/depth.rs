//! Depth and grounding: the depth under the keel from each kind of sample,
//! bad soundings refused and counted, the spike filter, the robust trend
//! with hand-worked times, the conditions raised and cleared with their
//! hysteresis, and the stale sounder.

mod common;

use common::*;
use safety_monitor_engine::depth::{robust_trend, under_keel_m};
use safety_monitor_engine::{Engine, ID_DEPTH_LOST, ID_DEPTH_TREND, ID_SHALLOW_WATER, Input, Params, Rejection};
use usv_msgs::usv::{Alert, Depth};

fn sample(bt: f64, keel: Option<f64>) -> Depth {
    Depth {
        below_transducer_m: bt,
        below_keel_m: keel.unwrap_or(0.0),
        below_keel_valid: keel.is_some(),
        ..Depth::default()
    }
}

#[test]
fn depth_under_the_keel_from_each_kind_of_sample() {
    // (below transducer, below keel from the sounder, transducer depth,
    // draught) → depth under the keel or the reason for refusing it.
    type Case = (f64, Option<f64>, Option<f64>, Option<f64>, Result<f64, Rejection>);
    let cases: [Case; 11] = [
        // The sounder's own (DPT offset): taken as it is.
        (12.0, Some(5.0), None, None, Ok(5.0)),
        // DBT without an offset: 12 − (8 − 1.5) = 5.5 m.
        (12.0, None, Some(1.5), Some(8.0), Ok(5.5)),
        // A reading shallower than the keel offset: the bottom above the
        // keel, which only a spike does; the median deals with it.
        (4.0, None, Some(1.5), Some(8.0), Ok(-2.5)),
        (12.0, None, None, Some(8.0), Err(Rejection::DepthNoKeelReference)),
        (12.0, None, Some(1.5), None, Err(Rejection::DepthNoKeelReference)),
        (f64::NAN, Some(5.0), None, None, Err(Rejection::DepthNotFinite)),
        (12.0, Some(f64::INFINITY), None, None, Err(Rejection::DepthNotFinite)),
        (-0.5, Some(5.0), None, None, Err(Rejection::DepthNegative)),
        // 0 m: the "no bottom" of many sounders.
        (0.0, Some(-6.5), None, None, Err(Rejection::DepthBottomLost)),
        (20_000.0, None, Some(1.5), Some(8.0), Err(Rejection::DepthOutOfRange)),
        // A keel 40 m off the transducer is no ship's.
        (12.0, Some(52.0), None, None, Err(Rejection::DepthOutOfRange)),
    ];
    for (bt, keel, transducer, draught, want) in cases {
        let got = under_keel_m(&sample(bt, keel), transducer, draught, 11_000.0);
        match (got, want) {
            (Ok(a), Ok(b)) => assert!((a - b).abs() < 1e-12, "{bt} {keel:?}: {a} vs {b}"),
            (a, b) => assert_eq!(a, b, "{bt} {keel:?} {transducer:?} {draught:?}"),
        }
    }
}

#[test]
fn bad_soundings_are_counted_and_the_plan_draught_is_used_without_one_of_its_own() {
    let mut p = Params::default();
    p.depth.transducer_depth_m = Some(1.5);
    let mut e = Engine::new(p).expect("valid");
    // No draught yet: refused.
    e.step(Input::Depth(Depth { header: header(0.0), below_transducer_m: 12.0, ..Depth::default() }), t(0.0));
    for bt in [f64::NAN, -1.0, 0.0] {
        e.step(Input::Depth(Depth { header: header(0.0), below_transducer_m: bt, ..Depth::default() }), t(0.0));
    }
    let c = e.counters();
    assert_eq!(c.soundings, 0);
    for why in [
        Rejection::DepthNoKeelReference,
        Rejection::DepthNotFinite,
        Rejection::DepthNegative,
        Rejection::DepthBottomLost,
    ] {
        assert_eq!(c.rejected.get(&why), Some(&1), "{why:?}");
    }
    // A plan brings the draught (10 m): 12 − (10 − 1.5) = 3.5 m under the keel.
    let plan = usv_msgs::usv::Trajectory { draught_m: 10.0, ..straight_plan() };
    e.step(Input::Trajectory(Box::new(plan)), t(1.0));
    e.step(Input::Depth(Depth { header: header(1.0), below_transducer_m: 12.0, ..Depth::default() }), t(1.0));
    let out = e.step(Input::Tick, t(1.0));
    assert_eq!(status(&out).depth.under_keel_m, Some(3.5));
    // A sounding older than the last one is refused.
    e.step(Input::Depth(Depth { header: header(0.5), below_transducer_m: 12.0, ..Depth::default() }), t(1.2));
    assert_eq!(e.counters().rejected.get(&Rejection::DepthOutOfOrder), Some(&1));
}

/// A two-point plan, only for its draught.
fn straight_plan() -> usv_msgs::usv::Trajectory {
    use usv_msgs::usv::{TrajectoryPoint, TrajectorySegment};
    let plane = Plane::at_deg(46.3, 30.9);
    let point = |n: f64, time_s: f64| {
        let g = plane.geo(n, 0.0);
        TrajectoryPoint {
            latitude_rad: g.lat_rad,
            longitude_rad: g.lon_rad,
            speed_mps: 5.0,
            time_s,
            ..Default::default()
        }
    };
    usv_msgs::usv::Trajectory {
        start_time: t(0.0),
        segments: vec![TrajectorySegment {
            kind: 0,
            waypoint_index: 1,
            points: vec![point(0.0, 0.0), point(500.0, 100.0)],
        }],
        ..Default::default()
    }
}

#[test]
fn a_falling_bottom_is_fitted_exactly_and_its_time_to_the_safety_depth_is_hand_worked() {
    // 15 m falling at 0.1 m/s, sampled at 1 Hz for 30 s: the line at now
    // (t = 30 s) is 12 m, and it reaches 10 m in (12 − 10)/0.1 = 20 s —
    // 50 s after the start.
    let samples: Vec<(f64, f64)> = (0..=30).map(|k| (f64::from(k) - 30.0, 15.0 - 0.1 * f64::from(k))).collect();
    let fit = robust_trend(&samples, 3.5, 0.1, 10, 15.0).expect("a trend");
    assert!((fit.slope_mps + 0.1).abs() < 1e-12, "{fit:?}");
    assert!((fit.depth_now_m - 12.0).abs() < 1e-10);
    assert!(fit.slope_sigma_mps < 1e-12);
    assert_eq!((fit.inliers, fit.outliers), (31, 0));
    assert!((fit.time_to_m(10.0).expect("falling") - 20.0).abs() < 1e-9);
    // Already below: 0; not falling: none.
    assert_eq!(fit.time_to_m(13.0), Some(0.0));
    let flat: Vec<(f64, f64)> = samples.iter().map(|(t, _)| (*t, 12.0)).collect();
    assert_eq!(robust_trend(&flat, 3.5, 0.1, 10, 15.0).expect("flat").time_to_m(10.0), None);
}

#[test]
fn spikes_are_left_out_of_the_fit() {
    // The same bottom with three spikes a sounder makes (a 2 m fish echo,
    // a 40 m second echo, a 0.4 m aeration hit): all three are outliers
    // and the line is still exact.
    let mut samples: Vec<(f64, f64)> = (0..=30).map(|k| (f64::from(k) - 30.0, 15.0 - 0.1 * f64::from(k))).collect();
    samples[5].1 = 2.0;
    samples[17].1 = 40.0;
    samples[29].1 = 0.4;
    let fit = robust_trend(&samples, 3.5, 0.1, 10, 15.0).expect("a trend");
    assert_eq!((fit.inliers, fit.outliers), (28, 3));
    assert!((fit.slope_mps + 0.1).abs() < 1e-12 && (fit.depth_now_m - 12.0).abs() < 1e-10, "{fit:?}");
    // Too few samples, or too short a span: no trend.
    assert!(robust_trend(&samples[..8], 3.5, 0.1, 10, 15.0).is_none());
    assert!(robust_trend(&samples[..12], 3.5, 0.1, 10, 15.0).is_none());
}

/// Feeds one sounding a second (`depth(s)`, `None`: no sounding) and
/// ticks; returns the ticks at which `id` was raised and cleared.
fn run(p: Params, until_s: u32, depth: impl Fn(f64) -> Option<f64>, id: &str) -> (Vec<f64>, Vec<f64>, Engine) {
    let mut e = Engine::new(p).expect("valid");
    let (mut raised, mut cleared) = (Vec::new(), Vec::new());
    for k in 0..=until_s {
        let s = f64::from(k);
        if let Some(d) = depth(s) {
            e.step(Input::Depth(depth_below_keel(s, d)), t(s));
        }
        for c in of(&e.step(Input::Tick, t(s)), id) {
            match (c.active, raised.len() > cleared.len()) {
                (true, false) => raised.push(s),
                (false, true) => cleared.push(s),
                (true, true) => {} // the refresh
                (false, false) => panic!("cleared while not active at {s}"),
            }
        }
    }
    (raised, cleared, e)
}

#[test]
fn shallow_water_is_raised_on_the_median_and_cleared_with_hysteresis() {
    // Safety depth 2 m, hysteresis 0.5 m, median of 5. 5 m until t = 9,
    // then 1.8 m: the median of [5, 5, 1.8, 1.8, 1.8] first falls below 2 m
    // with the third shallow sounding, t = 12. Back to 2.3 m from t = 30:
    // above the safety depth but below 2.5 m, so it holds; 2.6 m from t = 50:
    // cleared with the third, t = 52.
    let p = Params::default();
    let profile = |s: f64| {
        Some(if s < 10.0 {
            5.0
        } else if s < 30.0 {
            1.8
        } else if s < 50.0 {
            2.3
        } else {
            2.6
        })
    };
    let (raised, cleared, _) = run(p, 70, profile, ID_SHALLOW_WATER);
    assert_eq!((raised, cleared), (vec![12.0], vec![52.0]));
}

#[test]
fn a_single_spike_or_bottom_lost_sample_raises_nothing() {
    // 6 m under the keel with, at t = 20, one 0 m sample (bottom lost,
    // refused) and at t = 30 and 31 two spikes of 0.3 m: two of five.
    let mut e = Engine::new(Params::default()).expect("valid");
    for k in 0..=60 {
        let s = f64::from(k);
        let d = if k == 20 {
            Depth {
                header: header(s),
                below_transducer_m: 0.0,
                below_keel_m: -8.0,
                below_keel_valid: true,
                ..Depth::default()
            }
        } else if k == 30 || k == 31 {
            depth_below_keel(s, 0.3)
        } else {
            depth_below_keel(s, 6.0)
        };
        e.step(Input::Depth(d), t(s));
        let out = e.step(Input::Tick, t(s));
        let depth: Vec<_> = conditions(&out).into_iter().filter(|c| c.id != "position_integrity").collect();
        assert!(depth.is_empty(), "at {s}: {depth:?}");
    }
    assert_eq!(e.counters().rejected.get(&Rejection::DepthBottomLost), Some(&1));
}

#[test]
fn the_trend_warns_when_the_line_reaches_the_safety_depth_within_the_horizon() {
    // 15 m falling at 0.1 m/s from t = 0; safety depth 10 m (reached at
    // t = 50 s). With a 35.5 s horizon the warning comes when 50 − t ≤ 35.5,
    // at the first tick from t = 14.5: t = 15 (16 soundings over 15 s, the
    // least the fit takes). The shallow alarm follows at t = 53 (the median
    // of 5 lags two soundings: 15 − 0.1·51 = 9.9 m < 10 m is the middle of
    // [t = 49 … 53]). The bottom levels off at 8 m from t = 70: the warning
    // clears when the line no longer falls significantly.
    let mut p = Params::default();
    p.depth.safety_depth_m = 10.0;
    p.depth.trend_horizon_s = 35.5;
    let profile = |s: f64| Some((15.0 - 0.1 * s).max(8.0));
    let (raised, cleared, _) = run(p.clone(), 200, profile, ID_DEPTH_TREND);
    assert_eq!(raised, vec![15.0]);
    assert_eq!(cleared.len(), 1);
    // Cleared once the window has mostly flat soundings, and by the time
    // it has only those (t = 70 + 60).
    assert!(cleared[0] > 70.0 && cleared[0] <= 130.0, "{cleared:?}");
    let (raised, _, _) = run(p, 60, profile, ID_SHALLOW_WATER);
    assert_eq!(raised, vec![53.0]);
}

#[test]
fn the_trend_warning_carries_the_time_to_the_safety_depth() {
    let mut p = Params::default();
    p.depth.safety_depth_m = 10.0;
    let mut e = Engine::new(p).expect("valid");
    let mut first = None;
    for k in 0..=20 {
        let s = f64::from(k);
        e.step(Input::Depth(depth_below_keel(s, 15.0 - 0.1 * s)), t(s));
        let out = e.step(Input::Tick, t(s));
        if let Some(c) = of(&out, ID_DEPTH_TREND).first() {
            first.get_or_insert(((*c).clone(), s));
        }
        if k == 20 {
            let st = status(&out);
            assert!((st.depth.time_to_safety_depth_s.expect("falling") - 30.0).abs() < 1e-9);
        }
    }
    // The default 120 s horizon: warned at the first fit (t = 15 s), value
    // the time to 10 m (35 s), limit the horizon.
    let (c, s) = first.expect("warned");
    assert_eq!(s, 15.0);
    assert_eq!((c.kind, c.priority, c.active), (Alert::KIND_DEPTH_TREND, Alert::PRIORITY_WARNING, true));
    assert!((c.value - 35.0).abs() < 1e-9 && c.limit == 120.0, "{c:?}");
    assert!(c.text.contains("in 35 s"), "{}", c.text);
}

#[test]
fn a_noisy_flat_bottom_gives_no_trend_warning() {
    // 10.6 m under the keel, safety depth 10 m, the default 120 s horizon,
    // with a sounder's noise: ±0.2 m (a fixed pseudo-random sequence,
    // quantised to the DPT's 0.1 m) and a wake spike of 4 m every 23 s.
    let mut p = Params::default();
    p.depth.safety_depth_m = 10.0;
    let mut state: u32 = 12345;
    let mut noise = move || {
        state = state.wrapping_mul(1_103_515_245).wrapping_add(12345);
        (f64::from((state >> 16) & 0x7fff) / 32767.0 - 0.5) * 0.4
    };
    let soundings: Vec<f64> =
        (0..=900).map(|k| if k % 23 == 22 { 4.0 } else { ((10.6 + noise()) * 10.0).round() / 10.0 }).collect();
    let (raised, _, e) = run(p, 900, |s| soundings.get(s as usize).copied(), ID_DEPTH_TREND);
    assert!(raised.is_empty(), "{raised:?}");
    assert_eq!(e.counters().soundings, 901);
}

#[test]
fn a_silent_sounder_is_a_caution_and_the_alarm_keeps_its_state() {
    // Soundings of 1 m (shallow, raised at t = 4 with the fifth) until
    // t = 20, then none: the sounder is stale after 10 s (t = 31), a caution;
    // the shallow alarm is held (once fewer than 5 soundings are younger
    // than 10 s, t = 27) and re-sent; soundings of 5 m from t = 60 clear the
    // caution at once and the alarm when five fresh ones are in (t = 64).
    let p = Params::default();
    let profile = |s: f64| {
        if s <= 20.0 {
            Some(1.0)
        } else if s >= 60.0 {
            Some(5.0)
        } else {
            None
        }
    };
    let (raised, cleared, _) = run(p.clone(), 80, profile, ID_DEPTH_LOST);
    assert_eq!((raised, cleared), (vec![31.0], vec![60.0]));
    let (raised, cleared, _) = run(p.clone(), 80, profile, ID_SHALLOW_WATER);
    assert_eq!((raised, cleared), (vec![4.0], vec![64.0]));

    let mut e = Engine::new(p).expect("valid");
    let mut lost = Vec::new();
    for k in 0..=45 {
        let s = f64::from(k);
        if let Some(d) = profile(s) {
            e.step(Input::Depth(depth_below_keel(s, d)), t(s));
        }
        let out = e.step(Input::Tick, t(s));
        for c in of(&out, ID_DEPTH_LOST) {
            assert_eq!((c.kind, c.priority), (Alert::KIND_SHALLOW_WATER, Alert::PRIORITY_CAUTION));
            lost.push((s, c.value));
        }
        if k > 20 {
            // Re-sent every 5 s while held.
            let shallow = of(&out, ID_SHALLOW_WATER);
            assert_eq!(shallow.len(), usize::from(k % 5 == 4), "{s}");
            assert!(shallow.iter().all(|c| c.active && (k < 27 || c.text.contains("held"))));
        }
        let st = status(&out);
        assert_eq!(st.depth.sounder_stale, k > 30, "{s}");
    }
    // Raised at 31 s with the age 11 s, re-sent every 5 s.
    assert_eq!(lost, vec![(31.0, 11.0), (36.0, 16.0), (41.0, 21.0)]);
}

#[test]
fn no_sounding_since_start_is_reported_after_the_timeout() {
    let (raised, _, _) = run(Params::default(), 20, |_| None, ID_DEPTH_LOST);
    assert_eq!(raised, vec![11.0]);
}
