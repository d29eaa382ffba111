//! Real AIS through the engine, decoded as on the vessel by the sensor
//! bridge (nmea-0183-rs): a receiver's output off Harlingen with the own
//! ship (Signal K's nais400 sample), and GPSD's sample of every message
//! type. No panic, the targets tracked and joined with their static data,
//! no NaN or infinity anywhere in the outputs, and once the recording ends
//! every target is lost, then aged out, and every condition cleared.

mod common;

use common::t;
use sensor_bridge_engine::{BridgeConfig, Input as BridgeInput, Output as BridgeOutput, SensorBridge};
use std::collections::{BTreeMap, BTreeSet};
use traffic_monitor_engine::{Engine, Input, Output, Params, Rejection};
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::CgState;

fn data(name: &str) -> Vec<u8> {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn finite(x: f64, what: &str) {
    assert!(x.is_finite(), "{what} = {x}");
}

fn check_finite(out: &[Output]) {
    for o in out {
        match o {
            Output::Picture(p) => {
                if let Some(own) = &p.own {
                    for (x, w) in [
                        (own.position.lat_rad, "own lat"),
                        (own.position.lon_rad, "own lon"),
                        (own.course_rad, "own course"),
                        (own.speed_mps, "own speed"),
                        (own.heading_rad, "own heading"),
                        (own.age_s, "own age"),
                    ] {
                        finite(x, w);
                    }
                }
                for tg in &p.targets {
                    for (x, w) in [
                        (tg.position.lat_rad, "lat"),
                        (tg.position.lon_rad, "lon"),
                        (tg.course_rad, "course"),
                        (tg.speed_mps, "speed"),
                        (tg.age_s, "age"),
                        (tg.heading_rad.unwrap_or(0.0), "heading"),
                    ] {
                        finite(x, w);
                    }
                    if let Some(r) = tg.relative {
                        for (x, w) in [
                            (r.range_m, "range"),
                            (r.bearing_rad, "bearing"),
                            (r.cpa.distance_m, "cpa"),
                            (r.cpa.time_s.unwrap_or(0.0), "tcpa"),
                            (r.relative_course_rad, "relative course"),
                            (r.relative_speed_mps, "relative speed"),
                        ] {
                            finite(x, w);
                        }
                    }
                    if let Some(s) = &tg.static_data {
                        finite(s.draught_m, "draught");
                    }
                }
            }
            Output::Advice(a) => {
                for (x, w) in [
                    (a.own_course_rad, "course"),
                    (a.own_speed_mps, "speed"),
                    (a.present.distance_m, "cpa"),
                    (a.goal_m, "goal"),
                ] {
                    finite(x, w);
                }
                for c in [&a.starboard, &a.port].into_iter().flatten() {
                    for x in
                        [c.alteration_rad, c.new_course_rad, c.turn_time_s, c.advance_m, c.transfer_m, c.cpa.distance_m]
                    {
                        finite(x, "alteration");
                    }
                }
                if let Some(s) = &a.speed {
                    finite(s.new_speed_mps, "new speed");
                    finite(s.cpa.distance_m, "speed cpa");
                }
            }
            Output::Condition(c) => {
                finite(c.value, "condition value");
                finite(c.limit, "condition limit");
                assert!(c.id.starts_with("cpa/") || c.id.starts_with("lost_target/"), "{}", c.id);
            }
            Output::Event { .. } => {}
        }
    }
}

/// What a run gave.
#[derive(Default)]
struct Run {
    ais_messages: usize,
    position_mmsis: BTreeSet<u32>,
    own_mmsis: BTreeSet<u32>,
    own_messages: usize,
    max_targets: usize,
    named: usize,
    /// Last state sent per condition id.
    last: BTreeMap<String, bool>,
    raised: usize,
}

/// Feeds `bytes` line by line, `line_s` seconds apart, through the bridge
/// and the engine; nav/cg from the recording's GNSS (or `own` when given),
/// a tick every second; then `tail_s` more seconds of ticks with the own
/// ship held where it was.
fn run(bytes: &[u8], line_s: f64, own: Option<CgState>, tail_s: usize) -> (Engine, Run) {
    let mut bridge = SensorBridge::new(BridgeConfig::default()).expect("bridge");
    let src = bridge.add_source("recording");
    let mut engine = Engine::new(Params::default()).expect("engine");
    let mut r = Run::default();
    let mut own_state = own;
    let mut fix_speed = (0.0, 0.0);
    let mut next_tick = 0.0;
    let tick = |engine: &mut Engine, own: &Option<CgState>, s: f64, r: &mut Run| {
        if let Some(cg) = own {
            let mut cg = cg.clone();
            cg.header = Header::new(t(s), "cg");
            engine.step(Input::OwnShip(Box::new(cg)), t(s));
        }
        let out = engine.step(Input::Tick, t(s));
        check_finite(&out);
        for o in &out {
            match o {
                Output::Picture(p) => {
                    r.max_targets = r.max_targets.max(p.targets.len());
                    r.named = r.named.max(
                        p.targets.iter().filter(|x| x.static_data.as_ref().is_some_and(|s| !s.name.is_empty())).count(),
                    );
                }
                Output::Condition(c) => {
                    if c.active && r.last.get(&c.id) != Some(&true) {
                        r.raised += 1;
                        println!("{s:7.1} s: {}", c.text);
                    }
                    r.last.insert(c.id.clone(), c.active);
                }
                _ => {}
            }
        }
    };
    let mut s = 0.0;
    for line in bytes.split_inclusive(|&c| c == b'\n') {
        s += line_s;
        while next_tick <= s {
            tick(&mut engine, &own_state, next_tick, &mut r);
            next_tick += 1.0;
        }
        for o in bridge.step(BridgeInput::Stream { source: src, bytes: line }, t(s)) {
            match o {
                BridgeOutput::Ais(m) => {
                    r.ais_messages += 1;
                    if m.own_ship {
                        r.own_mmsis.insert(m.mmsi);
                        r.own_messages += 1;
                    } else if matches!(m.message_type, 1..=3 | 18 | 19) && m.position_valid {
                        r.position_mmsis.insert(m.mmsi);
                    }
                    let out = engine.step(Input::Ais(Box::new(m)), t(s));
                    check_finite(&out);
                }
                // The cg-reducer's part, roughly: the antenna taken as the CG,
                // the course over ground as the heading (the own ship lies
                // moored: 0.01–0.06 kn, no course in the RMC).
                BridgeOutput::Velocity(v) => {
                    fix_speed = (
                        if v.course_over_ground_rad.is_finite() { v.course_over_ground_rad } else { 0.0 },
                        v.speed_over_ground_mps,
                    );
                }
                BridgeOutput::Fix(f) if f.status.status >= 0 => {
                    own_state = Some(CgState {
                        latitude_rad: f.latitude.to_radians(),
                        longitude_rad: f.longitude.to_radians(),
                        heading_rad: fix_speed.0,
                        course_over_ground_rad: fix_speed.0,
                        speed_over_ground_mps: fix_speed.1,
                        velocity_valid: fix_speed.1.is_finite(),
                        ..CgState::default()
                    });
                }
                _ => {}
            }
        }
    }
    for _ in 0..tail_s {
        tick(&mut engine, &own_state, next_tick, &mut r);
        next_tick += 1.0;
    }
    (engine, r)
}

fn summary(name: &str, e: &Engine, r: &Run) {
    let c = e.counters();
    let rejected: Vec<String> =
        Rejection::ALL.iter().filter_map(|x| c.rejected.get(x).map(|n| format!("{} {n}", x.name()))).collect();
    println!(
        "{name}: {} AIS messages, {} position MMSIs, up to {} targets ({} named), {} position / {} static reports, \
         {} own-ship, rejected: [{}], conditions raised {}",
        r.ais_messages,
        r.position_mmsis.len(),
        r.max_targets,
        r.named,
        c.position_reports,
        c.static_reports,
        c.own_ship,
        rejected.join(", "),
        r.raised
    );
}

#[test]
fn harlingen_receiver_with_own_ship() {
    // 759 lines; the 247 lines between the first and the last $GPRMC span
    // 14 s of the receiver's clock: ≈ 0.057 s a line (the AIS lines carry no
    // time of their own).
    let bytes = data("signalk-server/nais400-merrimac.log");
    let (engine, r) = run(&bytes, 14.0 / 247.0, None, 400);
    summary("nais400", &engine, &r);
    assert!(r.ais_messages > 500, "{}", r.ais_messages);
    // Every MMSI that sent a usable position was tracked at some point; the
    // own ship (its !AIVDO) never.
    assert!(r.position_mmsis.len() >= 40, "{}", r.position_mmsis.len());
    assert!(r.max_targets >= 40 && r.max_targets <= r.position_mmsis.len(), "{}", r.max_targets);
    assert!(r.named >= 10, "static data joined: {}", r.named);
    assert_eq!(r.own_mmsis.len(), 1);
    assert_eq!(engine.counters().own_ship as usize, r.own_messages);
    // After 400 s of silence every target is gone and every condition cleared.
    assert_eq!(engine.target_count(), 0);
    assert!(r.last.values().all(|active| !active), "{:?}", r.last);
}

#[test]
fn gpsd_sample_of_every_type() {
    // Targets from all over the world, an own ship (stopped) off Harlingen:
    // CPAs at thousands of kilometres mean nothing, but must be numbers.
    let own = CgState {
        latitude_rad: 53.18f64.to_radians(),
        longitude_rad: 5.43f64.to_radians(),
        velocity_valid: true,
        ..CgState::default()
    };
    let bytes = data("gpsd/sample.aivdm");
    let (engine, r) = run(&bytes, 0.1, Some(own), 400);
    summary("gpsd sample", &engine, &r);
    // 15 messages of the types the table uses (the rest are 4, 6, 7, 8, 9,
    // 12, 14, 15, 17, 20, 21, 22, 27 ...): 9 ships with a position.
    assert!(r.position_mmsis.len() >= 9, "{}", r.position_mmsis.len());
    assert_eq!(r.max_targets, r.position_mmsis.len());
    assert_eq!(engine.target_count(), 0);
    assert!(r.last.values().all(|active| !active));
}
