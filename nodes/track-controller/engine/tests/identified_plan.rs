//! Issue 8's closed-loop check of `planner identify`: a ship that turns
//! quicker than her file says is recorded doing rudder steps; the turning
//! rows identified from that record go into her ship file; the planner
//! plans a 60° turn with that file, with the file as it was, and with a
//! deliberately wrong one; this controller sails each plan with the
//! simulated ship (vessel-sim-model). The identified file must give the
//! smallest overshoot: its wheel-over point and planned rudder are the
//! ship's own, so the controller's feed-forward puts her on the arc and
//! the new leg instead of correcting after the event.
//!
//! Run with `--nocapture` for the figures.

mod common;

use common::*;
use planner_engine::Ship;
use planner_engine::identify::ship_edit::{IdentifiedRow, update_turning_table};
use planner_engine::identify::{
    HeadingSample, IdentifySettings, PositionSample, Record, RudderSource, SpeedSource, identify,
};
use planner_engine::turn::TurnModel;
use track_controller_engine::{Input, Mode};
use usv_msgs::usv::{ControlCommand, Trajectory};
use usv_navmath::Ellipsoid;
use vessel_sim_model::{Environment, InitialState, Inputs, NoiseSigmas, SensorConfig, Sensors, ShipParams, Vessel};

const DEG: f64 = std::f64::consts::PI / 180.0;
/// The loaded draught of the example ship file, whose turning table is rewritten.
const DRAUGHT_M: f64 = 10.5;

/// The true ship: the example ship's fitted model, 25 % more rate of turn
/// per degree of rudder than her file says (a new rudder, a lighter load).
fn true_ship() -> ShipParams {
    let mut s = sim_ship();
    s.nomoto.k_per_s *= 1.25;
    s.name = "example 2100 TEU, turning 25 % quicker than her file".into();
    s
}

/// Rudder steps of 5°, 10° and 15° to starboard and to port from a steady
/// course, recorded at 2 Hz with the sensors' typical noise.
fn recorded_steps(ship: &ShipParams) -> Record {
    let start = InitialState::new(origin(), 0.0, ship.reference_speed_mps);
    let mut v = Vessel::new(ship.clone(), start, Environment::default()).expect("vessel");
    let config = SensorConfig { noise: NoiseSigmas::typical(), seed: 31, ..SensorConfig::default() };
    let mut sensors = Sensors::new(config).expect("sensors");
    let mut rec = Record {
        heading: Vec::new(),
        rudder: Vec::new(),
        rudder_source: RudderSource::Order,
        speed: Vec::new(),
        speed_source: SpeedSource::ThroughWater,
        transverse_speed: Vec::new(),
        positions: Vec::new(),
    };
    let programme = |t: f64| {
        let cycle = 700.0;
        let k = (t / cycle).floor();
        let beta = [5.0, 10.0, 15.0].get(k as usize).copied().unwrap_or(0.0) * DEG;
        match t - k * cycle {
            x if x < 120.0 => 0.0,
            x if x < 270.0 => beta,
            x if x < 470.0 => 0.0,
            x if x < 620.0 => -beta,
            _ => 0.0,
        }
    };
    let dt = 0.1;
    for k in 0..=21_000 {
        let s = *v.state();
        let order = programme(s.time_s);
        if k % 5 == 0 {
            let r = sensors.read(&s);
            rec.heading.push(HeadingSample {
                t_s: s.time_s,
                heading_rad: r.heading_rad,
                rate_of_turn_radps: Some(r.rate_of_turn_radps),
            });
            rec.rudder.push((s.time_s, order));
            rec.speed.push((s.time_s, r.water_speed_longitudinal_mps));
            rec.transverse_speed.push((s.time_s, r.water_speed_transverse_mps));
            rec.positions.push(PositionSample { t_s: s.time_s, position: r.gnss.position });
        }
        v.step(&Inputs::rudder(order), dt).expect("sim step");
    }
    rec
}

fn ship_file_text() -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../planner/engine/ships/example_container_2100teu.yaml");
    std::fs::read_to_string(path).expect("example ship file")
}

fn with_rows(rows: &[IdentifiedRow], source: &str) -> Ship {
    let edit = update_turning_table(&ship_file_text(), "example", DRAUGHT_M, rows, source).expect("table update");
    Ship::from_yaml(&edit.text, "edited example").expect("edited ship file")
}

/// Max |XTE| against the ship's own plan, and the largest deviation to the
/// outside of the turn from the new leg once the ship is past the arc [m].
fn sail(plan_msg: &Trajectory, ship: &ShipParams, t_end_s: f64) -> (f64, f64) {
    let ell = Ellipsoid::WGS84;
    // The heading loop tuned to the ship as she is (the identification's
    // first-order K, T would give it; here the truth), so that only the
    // plan differs between the runs.
    let mut params = controller_params();
    params.nomoto_gain_per_s = ship.nomoto.k_per_s;
    let mut vessel =
        Vessel::new(ship.clone(), InitialState::new(origin(), 0.0, SPEED), Environment::default()).expect("vessel");
    let config = SensorConfig { noise: NoiseSigmas::default(), seed: 7, ..SensorConfig::default() };
    let mut sensors = Sensors::new(config).expect("sensors");
    let mut engine = engine(params);
    engine.step(Input::Plan(Box::new(plan_msg.clone())), time(0.0));
    let plan = usv_plan::Plan::from_msg(&ell, plan_msg).expect("plan");
    let (mut along_m, mut xte_max, mut after_arc_max, mut seen_arc) = (0.0, 0.0f64, 0.0f64, false);
    let mut t = 0.0;
    while t < t_end_s {
        let at = time(t);
        let r = sensors.read(vessel.state());
        let cg_msg = usv_msgs::usv::CgState {
            velocity_valid: true,
            ..cg(at, &r.gnss.position, r.heading_rad, r.rate_of_turn_radps, r.gnss.cog_rad, r.gnss.sog_mps)
        };
        engine.step(Input::Cg(Box::new(cg_msg)), at);
        engine.step(Input::Heading(gyro(at, r.heading_rad, r.rate_of_turn_radps)), at);
        engine.step(Input::WaterSpeed(log(at, r.water_speed_longitudinal_mps, Some(r.water_speed_transverse_mps))), at);
        if t == 0.0 {
            let mut c = command(ControlCommand::MODE_TRACK);
            c.plan_id = plan_msg.plan_id.clone();
            let o = sort(engine.step(Input::Command(c), at));
            assert_eq!(engine.mode(), Mode::Track, "{:?}", o.events);
        }
        let o = sort(engine.step(Input::Tick, at));
        let rudder = o.rudder.expect("rudder order").rudder_rad;
        let truth = *vessel.state();
        let ab = plan.abeam_along(&ell, &truth.position, along_m - 300.0, along_m + 1500.0).expect("abeam");
        along_m = ab.along_m;
        xte_max = xte_max.max(ab.track.xte_m.abs());
        let on_arc = ab.segment_kind == usv_msgs::usv::TrajectorySegment::KIND_ARC;
        seen_arc |= on_arc;
        if seen_arc && !on_arc {
            // The turn is to starboard: outside is to port, XTE < 0.
            after_arc_max = after_arc_max.max(-ab.track.xte_m);
        }
        vessel.step(&Inputs::rudder(rudder), DT).expect("sim step");
        t += DT;
    }
    assert!(seen_arc, "the ship never came abeam the arc");
    (xte_max, after_arc_max)
}

#[test]
fn the_identified_ship_file_plans_turns_the_ship_sails_with_the_least_overshoot() {
    let ship = true_ship();
    let id = identify(&recorded_steps(&ship), &IdentifySettings::default()).unwrap_or_else(|e| panic!("{e}"));
    let rows = id.table_rows();
    for deg in [5.0, 10.0, 15.0] {
        assert!(
            rows.iter().any(|r| (r.rudder_rad - deg * DEG).abs() < 0.5 * DEG),
            "no {deg}° row identified: {:#?}",
            id.turns
        );
    }
    let identified = with_rows(&rows, "identified in tests/identified_plan.rs");
    let file = example_ship();
    // Deliberately wrong: 40 % less rate of turn than the file, lags half
    // as long again.
    let at = file.at_draught(DRAUGHT_M).expect("draught");
    let wrong_rows: Vec<IdentifiedRow> = [5.0, 10.0, 15.0]
        .iter()
        .map(|deg| {
            let m = at.turn_model(deg * DEG, SPEED).expect("file row");
            IdentifiedRow {
                rudder_rad: deg * DEG,
                model: TurnModel { a_omega_rad_s: 0.6 * m.a_omega_rad_s, t1_s: 1.5 * m.t1_s, t2_s: 1.5 * m.t2_s },
                speed_mps: SPEED,
                circle_m: None,
                how: "deliberately wrong",
            }
        })
        .collect();
    let wrong = with_rows(&wrong_rows, "deliberately wrong");
    let legs = [(0.0, 6_000.0), (60.0, 6_000.0)];
    let mut figures = Vec::new();
    for (name, ship_file) in [("identified", &identified), ("file", &file), ("wrong", &wrong)] {
        let plan = planned_for(ship_file, DRAUGHT_M, &legs, SPEED, 30.0);
        let (xte_max, overshoot) = sail(&plan, &ship, 900.0);
        let m10 = ship_file.at_draught(DRAUGHT_M).and_then(|a| a.turn_model(10.0 * DEG, SPEED)).expect("10° row");
        println!(
            "{name:<10} 10° row aω {:.3}°/s T1 {:.1} s T2 {:.1} s: XTE max {xte_max:.1} m, overshoot after the arc \
             {overshoot:.1} m",
            m10.a_omega_rad_s / DEG,
            m10.t1_s,
            m10.t2_s
        );
        figures.push((name, xte_max, overshoot));
    }
    // Measured: overshoot 1.8 m (identified), 2.7 m (file), 16.2 m (wrong);
    // XTE max on the arc 12.6, 9.8 and 16.2 m. The arc's own XTE is the
    // heading loop hunting around the planned rudder, and is not what the
    // wheel-over decides: it is reported, not judged.
    let (_, _, over_id) = figures[0];
    assert!(over_id < 5.0, "identified overshoot {over_id:.1} m");
    for (name, _, over) in &figures[1..] {
        assert!(over_id < *over, "identified overshoot {over_id:.1} m not below {name}'s {over:.1} m");
    }
}
