//! CPA/TCPA of the classic encounters, computed by hand in the flat plane
//! (own ship at the origin, x north, y east; r the target's relative
//! position, w = v_target − v_own; TCPA = −r·w/|w|², CPA = |r + w·TCPA|),
//! against the engine at three places: the equator, 54° N and next to the
//! 180° meridian at 34° S. The scene is laid out in the tangent plane of the
//! own ship and each ship reports its course against its own meridian (as
//! AIS does), so the engine must rotate the targets' velocities back into
//! the own ship's frame (meridian convergence Δλ·sin φ: 0.1° for 5 nm east
//! at 54° N, enough to move a CPA by ~10 m): the tolerance is 1 m and 0.5 s.
//! D_min = 1 nm, T_min = 12 min (the defaults).

mod common;

use common::*;
use traffic_monitor_engine::{Engine, Input, Params};

struct Case {
    name: &'static str,
    own: Mover,
    target: Mover,
    /// When the target's last report was sent [s] (tick at 0).
    report_s: f64,
    cpa_m: f64,
    /// None: no relative motion.
    tcpa_s: Option<f64>,
    dangerous: bool,
}

fn cases() -> Vec<Case> {
    let north = |kn| Mover::nm(0.0, 0.0, 0.0, kn);
    vec![
        // r = (1.5, 1.5) nm, w = (−10, −10) kn: r·w = −30, |w|² = 200 →
        // TCPA = 0.15 h = 9 min; r + 0.15·w = (0, 0) → CPA 0.
        Case {
            name: "crossing from starboard, collision course",
            own: north(10.0),
            target: Mover::nm(1.5, 1.5, 270.0, 10.0),
            report_s: 0.0,
            cpa_m: 0.0,
            tcpa_s: Some(540.0),
            dangerous: true,
        },
        // r = (0, 5) nm, w = (−10, −10) kn: r·w = −50 → TCPA = 0.25 h = 15 min;
        // r + 0.25·w = (−2.5, 2.5) nm → CPA = 2.5·√2 = 3.536 nm = 6548.3 m.
        // (Not a collision course: that needs the target on 045°.)
        Case {
            name: "crossing from starboard, 5 nm east heading west",
            own: north(10.0),
            target: Mover::nm(0.0, 5.0, 270.0, 10.0),
            report_s: 0.0,
            cpa_m: 2.5 * 2f64.sqrt() * NM,
            tcpa_s: Some(900.0),
            dangerous: false,
        },
        // r = (1, 2) nm, w = (−10, −10): r·w = −30 → 9 min; r + 0.15·w =
        // (−0.5, 0.5) nm → CPA = 0.7071 nm = 1309.6 m; it crosses astern.
        Case {
            name: "crossing from starboard, passing astern within T_min",
            own: north(10.0),
            target: Mover::nm(1.0, 2.0, 270.0, 10.0),
            report_s: 0.0,
            cpa_m: 0.5 * 2f64.sqrt() * NM,
            tcpa_s: Some(540.0),
            dangerous: true,
        },
        // r = (3, 3) nm: TCPA = 60/200 h = 18 min, CPA 0: beyond T_min.
        Case {
            name: "crossing, collision course beyond T_min",
            own: north(10.0),
            target: Mover::nm(3.0, 3.0, 270.0, 10.0),
            report_s: 0.0,
            cpa_m: 0.0,
            tcpa_s: Some(1080.0),
            dangerous: false,
        },
        // r = (3, 0) nm, w = (−20, 0) kn: TCPA = 60/400 h = 9 min, CPA 0.
        Case {
            name: "head-on",
            own: north(10.0),
            target: Mover::nm(3.0, 0.0, 180.0, 10.0),
            report_s: 0.0,
            cpa_m: 0.0,
            tcpa_s: Some(540.0),
            dangerous: true,
        },
        // r = (3, 0.5) nm: TCPA 9 min, CPA 0.5 nm = 926 m.
        Case {
            name: "head-on, 0.5 nm to starboard",
            own: north(10.0),
            target: Mover::nm(3.0, 0.5, 180.0, 10.0),
            report_s: 0.0,
            cpa_m: 0.5 * NM,
            tcpa_s: Some(540.0),
            dangerous: true,
        },
        // Own 15 kn, target 1.5 nm ahead 0.3 nm to starboard at 5 kn:
        // w = (−10, 0) kn, r·w = −15 → TCPA = 0.15 h = 9 min; CPA 0.3 nm = 555.6 m.
        Case {
            name: "overtaking",
            own: north(15.0),
            target: Mover::nm(1.5, 0.3, 0.0, 5.0),
            report_s: 0.0,
            cpa_m: 0.3 * NM,
            tcpa_s: Some(540.0),
            dangerous: true,
        },
        // Own 10 kn, target 1.5 nm astern 0.3 nm to port at 20 kn:
        // w = (10, 0) kn, r·w = −15 → 9 min; CPA 0.3 nm.
        Case {
            name: "being overtaken",
            own: north(10.0),
            target: Mover::nm(-1.5, -0.3, 0.0, 20.0),
            report_s: 0.0,
            cpa_m: 0.3 * NM,
            tcpa_s: Some(540.0),
            dangerous: true,
        },
        // Same course and speed 0.5 nm abeam: w = 0, no TCPA, CPA = range;
        // not dangerous although inside D_min (no approach).
        Case {
            name: "parallel courses, no relative motion",
            own: north(10.0),
            target: Mover::nm(0.0, 0.5, 0.0, 10.0),
            report_s: 0.0,
            cpa_m: 0.5 * NM,
            tcpa_s: None,
            dangerous: false,
        },
        // Target 2 nm east heading east: w = (−10, 10) kn, r·w = +20 →
        // TCPA = −0.1 h = −6 min; r − 0.1·w = (1, 1) nm → CPA 1.414 nm (past).
        Case {
            name: "diverging",
            own: north(10.0),
            target: Mover::nm(0.0, 2.0, 90.0, 10.0),
            report_s: 0.0,
            cpa_m: 2f64.sqrt() * NM,
            tcpa_s: Some(-360.0),
            dangerous: false,
        },
        // A stationary target 1 nm dead ahead (SOG 0, COG "not available"):
        // w = (−10, 0) kn → TCPA 6 min, CPA 0.
        Case {
            name: "stationary target ahead",
            own: north(10.0),
            target: Mover::nm(1.0, 0.0, 0.0, 0.0),
            report_s: 0.0,
            cpa_m: 0.0,
            tcpa_s: Some(360.0),
            dangerous: true,
        },
        // The first case with the report 45 s old: dead-reckoned to the tick
        // it is where it would be, so the same CPA and TCPA.
        Case {
            name: "crossing, last report 45 s old",
            own: north(10.0),
            target: Mover::nm(1.5, 1.5, 270.0, 10.0),
            report_s: -45.0,
            cpa_m: 0.0,
            tcpa_s: Some(540.0),
            dangerous: true,
        },
    ]
}

#[test]
fn encounters_by_hand() {
    for (lat, lon) in [(0.0, 0.0), (54.0, 10.0), (-34.0, 179.98)] {
        let plane = Plane::at_deg(lat, lon);
        for c in cases() {
            let mut e = Engine::new(Params::default()).expect("defaults are valid");
            e.step(Input::OwnShip(Box::new(cg(&plane, &c.own, 0.0))), t(0.0));
            e.step(Input::Ais(Box::new(ais(&plane, 1001, &c.target, c.report_s))), t(c.report_s.max(0.0)));
            let out = e.step(Input::Tick, t(0.0));
            let tg = target(&out, 1001).unwrap_or_else(|| panic!("{}: target tracked", c.name));
            let rel = tg.relative.unwrap_or_else(|| panic!("{}: own ship known", c.name));
            let what = format!("{} at {lat}°, {lon}°", c.name);
            assert!(
                (rel.cpa.distance_m - c.cpa_m).abs() < 1.0,
                "{what}: CPA {} m, expected {}",
                rel.cpa.distance_m,
                c.cpa_m
            );
            match (rel.cpa.time_s, c.tcpa_s) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 0.5, "{what}: TCPA {a} s, expected {b}"),
                (None, None) => {}
                (a, b) => panic!("{what}: TCPA {a:?}, expected {b:?}"),
            }
            assert_eq!(tg.dangerous, c.dangerous, "{what}: dangerous");
            let raised = conditions(&out).iter().any(|x| x.id == "cpa/1001" && x.active);
            assert_eq!(raised, c.dangerous, "{what}: alarm condition");
            let range = (c.target.at(0.0) - c.own.at(0.0)).norm();
            assert!((rel.range_m - range).abs() < 1.0, "{what}: range {} m, expected {range}", rel.range_m);
        }
    }
}

#[test]
fn bearing_and_range_of_the_crossing_target() {
    // (1.5, 1.5) nm: range 1.5·√2 = 2.121 nm = 3928.6 m, true bearing 045°.
    let plane = Plane::at_deg(54.0, 10.0);
    let mut e = Engine::new(Params::default()).expect("valid");
    e.step(Input::OwnShip(Box::new(cg(&plane, &Mover::nm(0.0, 0.0, 0.0, 10.0), 0.0))), t(0.0));
    e.step(Input::Ais(Box::new(ais(&plane, 7, &Mover::nm(1.5, 1.5, 270.0, 10.0), 0.0))), t(0.0));
    let out = e.step(Input::Tick, t(0.0));
    let rel = target(&out, 7).and_then(|t| t.relative).expect("relative");
    assert!((rel.range_m - 3928.6).abs() < 0.5, "{}", rel.range_m);
    assert!((rel.bearing_rad.to_degrees() - 45.0).abs() < 1e-3, "{}", rel.bearing_rad.to_degrees());
    // Relative motion (−10, −10) kn: 225° at 14.14 kn.
    assert!((rel.relative_course_rad.to_degrees() - 225.0).abs() < 0.01);
    assert!((rel.relative_speed_mps - 200f64.sqrt() * KN).abs() < 0.01);
}
