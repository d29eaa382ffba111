//! The alert conditions over time: a dangerous target raised at T_min before
//! its CPA and cleared after it has passed, re-sent while active, the
//! hysteresis, lost targets (warned, aged out, cleared), and what happens
//! when the own ship's state is missing.

mod common;

use common::*;
use traffic_monitor_engine::{Engine, Input, KIND_DANGEROUS_TARGET, KIND_LOST_TARGET, Output, Params, VelocitySource};
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{Alert, AlertCondition, CgState, WaterSpeed};

/// Own ship and targets moving straight in the plane; nav/cg every second,
/// each target's AIS every `ais_every_s` while it transmits, a tick every second.
struct Rig {
    plane: Plane,
    engine: Engine,
    own: Mover,
    targets: Vec<(u32, Mover, f64, Option<f64>)>,
    own_until: Option<f64>,
}

impl Rig {
    fn new(params: Params, own: Mover) -> Rig {
        Rig {
            plane: Plane::at_deg(54.2, 11.3),
            engine: Engine::new(params).expect("valid"),
            own,
            targets: Vec::new(),
            own_until: None,
        }
    }

    /// A target reporting every `every_s` until `silent_from` (if any).
    fn target(&mut self, mmsi: u32, m: Mover, every_s: f64, silent_from: Option<f64>) {
        self.targets.push((mmsi, m, every_s, silent_from));
    }

    fn second(&mut self, s: f64) -> Vec<Output> {
        if self.own_until.is_none_or(|u| s < u) {
            self.engine.step(Input::OwnShip(Box::new(cg(&self.plane, &self.own, s))), t(s));
        }
        for (mmsi, m, every, silent) in &self.targets {
            let due = (s / every).fract().abs() < 1e-9;
            if due && silent.is_none_or(|q| s < q) {
                self.engine.step(Input::Ais(Box::new(ais(&self.plane, *mmsi, m, s))), t(s));
            }
        }
        self.engine.step(Input::Tick, t(s))
    }
}

fn of<'a>(out: &'a [Output], id: &str) -> Vec<&'a AlertCondition> {
    conditions(out).into_iter().filter(|c| c.id == id).collect()
}

#[test]
fn dangerous_target_raised_before_t_min_and_cleared_after_it_passed() {
    // Own ship north at 10 kn; target 3 nm north, 3 nm east, west at 10 kn:
    // r = (3, 3) nm, w = (−10, −10) kn → CPA 0 at TCPA 18 min (1080 s). With
    // T_min = 12 min it becomes dangerous once TCPA < 720 s, i.e. after
    // t = 360 s; after the CPA (t = 1080 s) it stays so by the hysteresis
    // until TCPA < −30 s, i.e. until t = 1110 s.
    let mut params = Params::default();
    params.advice.enabled = false; // the proposals have their own tests
    let mut rig = Rig::new(params, Mover::nm(0.0, 0.0, 0.0, 10.0));
    rig.target(2001, Mover::nm(3.0, 3.0, 270.0, 10.0), 10.0, None);
    let mut raised_at = None;
    let mut cleared_at = None;
    let mut active_messages = Vec::new();
    for s in 0..=1300 {
        let s = f64::from(s);
        let out = rig.second(s);
        for c in of(&out, "cpa/2001") {
            assert_eq!(
                (c.kind, c.priority, c.source.as_str()),
                (KIND_DANGEROUS_TARGET, Alert::PRIORITY_ALARM, "traffic_monitor")
            );
            assert!(c.value.is_finite() && c.limit == 1852.0);
            if c.active {
                assert!(cleared_at.is_none(), "raised again after the clear at {s} s");
                raised_at.get_or_insert(s);
                active_messages.push(s);
            } else {
                assert!(cleared_at.is_none(), "cleared twice");
                cleared_at = Some(s);
            }
        }
        let tg = target(&out, 2001).expect("tracked");
        let tcpa = tg.relative.and_then(|r| r.cpa.time_s).expect("relative motion");
        if s <= 359.0 {
            assert!(!tg.dangerous, "{s} s: TCPA {tcpa} s ≥ T_min, not dangerous yet");
        }
        if (362.0..=1109.0).contains(&s) {
            assert!(tg.dangerous, "{s} s: TCPA {tcpa} s: dangerous");
        }
    }
    let raised = raised_at.expect("raised");
    assert!((360.0..=361.0).contains(&raised), "raised at {raised} s, i.e. at TCPA {} s", 1080.0 - raised);
    let cleared = cleared_at.expect("cleared");
    assert!((1110.0..=1111.0).contains(&cleared), "cleared at {cleared} s");
    // Re-sent every 5 s while active.
    for pair in active_messages.windows(2) {
        assert!((pair[1] - pair[0] - 5.0).abs() < 1e-9, "re-sent at {pair:?}");
    }
    assert_eq!(active_messages.len() as f64, ((cleared - raised) / 5.0).ceil());
}

/// Places a target each second so that its CPA and TCPA are exactly the
/// given ones: own ship north at 10 kn at the origin, target heading south
/// at 10 kn, `tcpa`·20 kn ahead and `cpa` to starboard.
fn run_sequence(seq: &[(f64, f64)]) -> Vec<bool> {
    let plane = Plane::at_deg(54.2, 11.3);
    let mut params = Params::default();
    params.advice.enabled = false;
    let mut e = Engine::new(params).expect("valid");
    let own = Mover::nm(0.0, 0.0, 0.0, 10.0);
    let mut states = Vec::new();
    for (i, &(cpa_m, tcpa_s)) in seq.iter().enumerate() {
        let s = i as f64;
        let at = |m: &Mover| Mover { p0: m.at(-s), v: m.v };
        let tg =
            Mover { p0: nalgebra::Vector2::new(20.0 * KN * tcpa_s, cpa_m), v: nalgebra::Vector2::new(-10.0 * KN, 0.0) };
        e.step(Input::OwnShip(Box::new(cg(&plane, &at(&own), s))), t(s));
        e.step(Input::Ais(Box::new(ais(&plane, 3001, &at(&tg), s))), t(s));
        let out = e.step(Input::Tick, t(s));
        let r = target(&out, 3001).and_then(|t| t.relative).expect("relative");
        assert!((r.cpa.distance_m - cpa_m).abs() < 0.5 && (r.cpa.time_s.unwrap() - tcpa_s).abs() < 0.1);
        states.push(target(&out, 3001).unwrap().dangerous);
    }
    states
}

#[test]
fn hysteresis_keeps_the_alarm_from_chattering() {
    // D_min 1852 m, hysteresis 185.2 m: raised below 1852 m, cleared at
    // 2037.2 m or more. TCPA fixed at 10 min.
    let cpas = [2000.0, 1800.0, 1900.0, 1830.0, 2000.0, 1700.0, 2030.0, 2050.0, 1900.0, 1840.0];
    let want = [false, true, true, true, true, true, true, false, false, true];
    let seq: Vec<(f64, f64)> = cpas.iter().map(|&c| (c, 600.0)).collect();
    assert_eq!(run_sequence(&seq), want);
    // T_min 720 s, hysteresis 30 s: raised below 720 s, cleared at 750 s or
    // more; CPA fixed at 500 m.
    let tcpas = [760.0, 700.0, 740.0, 719.0, 749.0, 751.0, 730.0, 715.0];
    let want = [false, true, true, true, true, false, false, true];
    let seq: Vec<(f64, f64)> = tcpas.iter().map(|&t| (500.0, t)).collect();
    assert_eq!(run_sequence(&seq), want);
}

#[test]
fn a_target_that_goes_silent_is_lost_then_aged_out_and_cleared() {
    // Class A, 2 nm abeam on the same course and speed (no relative motion,
    // so never dangerous), reporting every 10 s until t = 100 s: lost when
    // its last report is more than 60 s old (first tick: 161 s), dropped
    // when more than 180 s old (281 s), and the warning cleared with it.
    let mut rig = Rig::new(Params::default(), Mover::nm(0.0, 0.0, 0.0, 10.0));
    rig.target(4001, Mover::nm(0.0, 2.0, 0.0, 10.0), 10.0, Some(101.0));
    let mut log = Vec::new();
    for s in 0..=400 {
        let s = f64::from(s);
        let out = rig.second(s);
        for c in of(&out, "lost_target/4001") {
            assert_eq!((c.kind, c.priority), (KIND_LOST_TARGET, Alert::PRIORITY_WARNING));
            log.push((s, c.active, c.value, c.limit));
        }
        let tg = target(&out, 4001);
        if s <= 160.0 {
            assert!(tg.is_some_and(|t| !t.lost), "{s} s {:?}", tg.map(|t| t.age_s));
        } else if s <= 280.0 {
            let tg = tg.expect("still in the table");
            assert!(tg.lost && tg.lost_warning, "{s} s");
            // Dead-reckoned: still 2 nm abeam.
            assert!((tg.relative.unwrap().range_m - 2.0 * NM).abs() < 1.0);
        } else {
            assert!(tg.is_none(), "{s} s: aged out");
        }
    }
    let raised: Vec<f64> = log.iter().filter(|l| l.1).map(|l| l.0).collect();
    let cleared: Vec<f64> = log.iter().filter(|l| !l.1).map(|l| l.0).collect();
    assert_eq!(raised.first(), Some(&161.0));
    assert_eq!(cleared, vec![281.0]);
    assert!(raised.windows(2).all(|w| w[1] - w[0] == 5.0), "re-sent every 5 s: {raised:?}");
    assert_eq!(log[0].3, 60.0);
    assert!((log[0].2 - 61.0).abs() < 1e-6, "value: the age");
}

#[test]
fn a_lost_target_that_reports_again_is_cleared() {
    // Silent after its report at 100 s: lost at 161 s; it transmits again
    // from 200 s, and the warning clears at that tick.
    let mut rig = Rig::new(Params::default(), Mover::nm(0.0, 0.0, 0.0, 10.0));
    rig.target(4002, Mover::nm(0.0, 2.0, 0.0, 10.0), 10.0, Some(101.0));
    let mut log = Vec::new();
    for s in 0..=260 {
        let s = f64::from(s);
        if s == 200.0 {
            rig.targets[0].3 = None;
        }
        let out = rig.second(s);
        log.extend(of(&out, "lost_target/4002").into_iter().map(|c| (s, c.active)));
        if s == 200.0 {
            assert!(target(&out, 4002).is_some_and(|t| !t.lost && !t.lost_warning));
        }
    }
    let changes: Vec<(f64, bool)> =
        log.iter().enumerate().filter(|(i, l)| *i == 0 || log[i - 1].1 != l.1).map(|(_, l)| *l).collect();
    assert_eq!(changes, vec![(161.0, true), (200.0, false)]);
}

#[test]
fn the_lost_target_filter() {
    // Far (8 nm, beyond the 6 nm filter) and moored (0 kn) targets go
    // silent too: lost in the picture, but no warning.
    let mut rig = Rig::new(Params::default(), Mover::nm(0.0, 0.0, 0.0, 10.0));
    rig.target(5001, Mover::nm(0.0, 8.0, 0.0, 10.0), 10.0, Some(11.0));
    rig.target(5002, Mover::nm(1.0, 1.0, 0.0, 0.0), 10.0, Some(11.0));
    for s in 0..=170 {
        let out = rig.second(f64::from(s));
        assert!(conditions(&out).iter().all(|c| !c.id.starts_with("lost_target/")), "{s} s");
        if s == 170 {
            assert!(target(&out, 5001).is_some_and(|t| t.lost && !t.lost_warning));
        }
    }
}

#[test]
fn own_ship_stale_holds_the_conditions() {
    // Head-on at 9 min: dangerous at once. nav/cg stops after 19 s; from 25 s
    // (older than own_ship_timeout_s = 5 s) there is no CPA, the alarm is
    // held (re-sent, never cleared) and an event says why.
    let mut params = Params::default();
    params.advice.enabled = false;
    let mut rig = Rig::new(params, Mover::nm(0.0, 0.0, 0.0, 10.0));
    rig.target(6001, Mover::nm(3.0, 0.0, 180.0, 10.0), 10.0, None);
    rig.own_until = Some(20.0);
    let mut events = Vec::new();
    for s in 0..=60 {
        let s = f64::from(s);
        let out = rig.second(s);
        for c in of(&out, "cpa/6001") {
            assert!(c.active, "{s} s: never cleared while the own ship is unknown");
        }
        for o in &out {
            if let Output::Event { text, .. } = o {
                events.push((s, text.clone()));
            }
        }
        let p = picture(&out);
        if s >= 25.0 {
            assert!(p.own.is_none());
            assert!(p.targets[0].relative.is_none() && p.targets[0].dangerous, "{s} s");
        }
    }
    assert!(events.iter().any(|(s, e)| *s == 25.0 && e.contains("own ship unknown")), "{events:?}");
}

#[test]
fn own_velocity_falls_back_to_heading_and_log() {
    // nav/cg without a valid velocity, heading 000°, log 10 kn ahead: the
    // head-on target 3 nm ahead at 10 kn gives TCPA 9 min as over ground.
    let plane = Plane::at_deg(54.2, 11.3);
    let mut e = Engine::new(Params::default()).expect("valid");
    let own = CgState {
        velocity_valid: false,
        course_over_ground_rad: f64::NAN,
        speed_over_ground_mps: f64::NAN,
        ..cg(&plane, &Mover::nm(0.0, 0.0, 0.0, 10.0), 0.0)
    };
    e.step(Input::OwnShip(Box::new(own)), t(0.0));
    e.step(Input::Ais(Box::new(ais(&plane, 7001, &Mover::nm(3.0, 0.0, 180.0, 10.0), 0.0))), t(0.0));
    let out = e.step(Input::Tick, t(0.0));
    assert!(picture(&out).own.is_none(), "no velocity, no log: no own ship");
    let log =
        WaterSpeed { header: Header::new(t(0.0), "base_link"), longitudinal_mps: 10.0 * KN, ..WaterSpeed::default() };
    e.step(Input::WaterSpeed(log), t(0.0));
    let out = e.step(Input::Tick, t(0.5));
    let own = picture(&out).own.clone().expect("own ship through the water");
    assert_eq!(own.velocity_source, VelocitySource::ThroughWater);
    assert!((own.speed_mps - 10.0 * KN).abs() < 1e-9 && own.course_rad.abs() < 1e-9);
    let r = target(&out, 7001).and_then(|t| t.relative).expect("relative");
    assert!((r.cpa.time_s.unwrap() - 539.5).abs() < 0.5, "{:?}", r.cpa);
    assert!(r.cpa.distance_m < 1.0);
}
