//! `traffic-monitor`: the shell around `traffic_monitor_engine::Engine`.
//! Subscribes the AIS messages the sensor bridge decodes (`sensors/ais`),
//! the own ship (`nav/cg`) and the log (`sensors/water_speed`, the fallback
//! when the CG's velocity is invalid); evaluates on the node's clock every
//! `tick_period_s` (1 Hz; simulated time with `use_sim_time`). Publishes the
//! dangerous-target alarms `cpa/<mmsi>` and lost-target warnings
//! `lost_target/<mmsi>` on `alarms/conditions` — the deviation alarm keeps
//! them in the one alert list with their BAM states, as vessel-link's
//! `link_lost` — the picture with the avoidance proposals on
//! `traffic/targets` for the shore post, and its counters on /diagnostics.
//! The proposals are advice for the operator: this node publishes nothing
//! that steers.

mod wire;

use clap::Parser;
use futures::{FutureExt, StreamExt};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_yaml::Mapping;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::time::Duration;
use traffic_monitor_engine::{Advice, Engine, Input, Level, Output, Params, Rejection, TurningParams, VelocitySource};
use usv_msgs::diagnostic_msgs::{DiagnosticStatus, KeyValue};
use usv_msgs::topics;
use usv_msgs::usv::AlertCondition;
use usv_node::params::{check, engine_part, merged_map, take_key};
use usv_node::{DiagnosticsPublisher, NodeHandle};

const NODE_NAME: &str = "traffic_monitor";
const NODE_KEYS: [&str; 5] = ["tick_period_s", "diagnostics_period_s", "picture_max_targets", "ship_file", "draught_m"];

#[derive(Parser)]
#[command(
    name = "traffic-monitor",
    about = "AIS targets against the own ship: CPA/TCPA, dangerous- and lost-target alerts, avoidance proposals"
)]
struct Args {
    #[command(flatten)]
    common: usv_node::CommonArgs,
}

/// The node's parameters beside the engine's.
#[derive(Debug, Clone, PartialEq)]
struct NodeParams {
    /// How often the table is evaluated, the conditions sent and the
    /// picture published [s], [0.2, 5]. Default 1 s: class A ships report
    /// every 2–10 s underway (ITU-R M.1371-5 Annex 1 Table 1).
    tick_period_s: f64,
    /// Period of /diagnostics [s], [0.1, 60].
    diagnostics_period_s: f64,
    /// At most this many targets in a picture on traffic/targets (the
    /// dangerous and lost-warning ones always, then the nearest) [count],
    /// [1, 100 000]. Default 200: the picture goes to shore every second,
    /// and a busy port's whole AIS table is no use to the operator.
    picture_max_targets: usize,
    /// The own ship's file (the planner's ship file; relative to this
    /// parameter file): when set, `advice.turning`'s aω, T1, T2 come from its
    /// turning tables at `draught_m` for `advice.turning.rudder_rad` and
    /// `advice.turning.reference_speed_mps`. Empty: `advice.turning` as given.
    ship_file: String,
    /// Draught for the ship file's tables [m], within its ballast…loaded range.
    draught_m: f64,
    engine: Params,
}

impl Default for NodeParams {
    fn default() -> Self {
        NodeParams {
            tick_period_s: 1.0,
            diagnostics_period_s: 1.0,
            picture_max_targets: 200,
            ship_file: String::new(),
            draught_m: 0.0,
            engine: Params::default(),
        }
    }
}

impl<'de> Deserialize<'de> for NodeParams {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut map = Mapping::deserialize(d)?;
        let mut p = NodeParams::default();
        if let Some(v) = take_key(&mut map, "tick_period_s")? {
            p.tick_period_s = v;
        }
        if let Some(v) = take_key(&mut map, "diagnostics_period_s")? {
            p.diagnostics_period_s = v;
        }
        if let Some(v) = take_key(&mut map, "picture_max_targets")? {
            p.picture_max_targets = v;
        }
        if let Some(v) = take_key(&mut map, "ship_file")? {
            p.ship_file = v;
        }
        if let Some(v) = take_key(&mut map, "draught_m")? {
            p.draught_m = v;
        }
        p.engine = engine_part(map, &NODE_KEYS)?;
        Ok(p)
    }
}

impl Serialize for NodeParams {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut node = Mapping::new();
        node.insert("tick_period_s".into(), self.tick_period_s.into());
        node.insert("diagnostics_period_s".into(), self.diagnostics_period_s.into());
        node.insert("picture_max_targets".into(), (self.picture_max_targets as u64).into());
        node.insert("ship_file".into(), self.ship_file.clone().into());
        node.insert("draught_m".into(), self.draught_m.into());
        merged_map::<S>(node, &self.engine)?.serialize(s)
    }
}

impl usv_node::NodeParams for NodeParams {
    fn validate(&self) -> Vec<String> {
        let mut problems = Vec::new();
        check::in_range(&mut problems, "tick_period_s", self.tick_period_s, 0.2, 5.0, "s");
        check::in_range(&mut problems, "diagnostics_period_s", self.diagnostics_period_s, 0.1, 60.0, "s");
        if !(1..=100_000).contains(&self.picture_max_targets) {
            problems.push(format!("picture_max_targets = {}: must be in [1, 100000]", self.picture_max_targets));
        }
        if !self.ship_file.is_empty() {
            check::positive(&mut problems, "draught_m", self.draught_m, "m (required with ship_file)");
        }
        if let Err(e) = self.engine.validate() {
            problems.push(e.to_string());
        }
        // The engine re-sends an active condition every condition_refresh_s
        // at a tick: no faster than the ticks come.
        if self.engine.condition_refresh_s < self.tick_period_s {
            problems.push(format!(
                "condition_refresh_s = {} s must be at least tick_period_s = {} s",
                self.engine.condition_refresh_s, self.tick_period_s
            ));
        }
        problems
    }
}

use usv_node::params::resolve_path as resolve;

/// The engine's parameters with the turning model from the ship file, when
/// one is given.
fn engine_params(params: &NodeParams, params_file: Option<&Path>) -> Result<Params, String> {
    let mut engine = params.engine.clone();
    if params.ship_file.is_empty() {
        return Ok(engine);
    }
    let path = resolve(&params.ship_file, params_file);
    let ship = planner_engine::Ship::load(&path).map_err(|e| format!("ship_file: {e}"))?;
    let at = ship.at_draught(params.draught_m).map_err(|e| format!("ship_file: {e}"))?;
    let t = &engine.advice.turning;
    let (rudder, speed) = (t.rudder_rad, t.reference_speed_mps);
    let model = at.turn_model(rudder, speed).map_err(|e| format!("ship_file: {e}"))?;
    engine.advice.turning = TurningParams::from_model(&model, rudder, speed);
    engine.validate().map_err(|e| format!("ship_file {}: {e}", path.display()))?;
    Ok(engine)
}

fn velocity_name(v: Option<VelocitySource>) -> &'static str {
    match v {
        None => "none",
        Some(VelocitySource::OverGround) => "over_ground",
        Some(VelocitySource::ThroughWater) => "through_water",
    }
}

/// What the last picture said, for /diagnostics.
#[derive(Default)]
struct LastPicture {
    seen: bool,
    velocity: Option<VelocitySource>,
    dangerous: usize,
    lost: usize,
    lost_warnings: usize,
    published_targets: usize,
}

fn summary(engine: &Engine, last: &LastPicture, diagnostics: &DiagnosticsPublisher) -> DiagnosticStatus {
    let c = engine.counters();
    let rejected = c.rejected_total();
    let mut values = vec![
        KeyValue::new("targets", engine.target_count()),
        KeyValue::new("dangerous", last.dangerous),
        KeyValue::new("lost", last.lost),
        KeyValue::new("lost_warnings", last.lost_warnings),
        KeyValue::new("published_targets", last.published_targets),
        KeyValue::new("own_ship_velocity", velocity_name(last.velocity)),
        KeyValue::new("position_reports", c.position_reports),
        KeyValue::new("static_reports", c.static_reports),
        KeyValue::new("own_ship_messages", c.own_ship),
        KeyValue::new("rejected", rejected),
    ];
    for r in Rejection::ALL {
        values.push(KeyValue::new(format!("rejected_{}", r.name()), c.rejected.get(&r).copied().unwrap_or(0)));
    }
    values.push(KeyValue::new("own_ship_rejected", c.own_rejected));
    values.push(KeyValue::new("evicted", c.evicted));
    values.push(KeyValue::new("aged_out", c.aged_out));
    let counts = format!(
        "{} targets, {} dangerous, {} lost; {rejected} AIS messages refused",
        engine.target_count(),
        last.dangerous,
        last.lost
    );
    let (level, message) = match last.velocity {
        _ if !last.seen => (DiagnosticStatus::WARN, format!("not evaluated yet; {counts}")),
        None => (DiagnosticStatus::WARN, format!("own ship unknown or stale (nav/cg): no CPA; {counts}")),
        Some(VelocitySource::ThroughWater) => (
            DiagnosticStatus::WARN,
            format!("own ship velocity through the water (nav/cg velocity invalid): CPAs ignore the current; {counts}"),
        ),
        Some(VelocitySource::OverGround) => (DiagnosticStatus::OK, counts),
    };
    diagnostics.status(level, "traffic", message, values)
}

/// Logs the conditions that change (the engine re-sends active ones every
/// few seconds; those are not logged again).
fn log_condition(c: &AlertCondition, active: &mut BTreeMap<String, bool>) {
    if active.insert(c.id.clone(), c.active) == Some(c.active) {
        return;
    }
    if c.active {
        tracing::warn!(id = %c.id, "{}", c.text);
    } else {
        tracing::info!(id = %c.id, "cleared: {}", c.text);
    }
    if !c.active {
        active.remove(&c.id);
    }
}

fn main() {
    let args = Args::parse();
    usv_node::main_of(NODE_NAME, || run(&args.common));
}

fn run(common: &usv_node::CommonArgs) -> Result<(), usv_node::StartError> {
    let subscribes = [topics::SENSORS_AIS.info(), topics::NAV_CG.info(), topics::SENSORS_WATER_SPEED.info()];
    let publishes = [topics::ALARMS_CONDITIONS.info(), topics::TRAFFIC_TARGETS.info(), topics::DIAGNOSTICS.info()];
    if usv_node::answer_info_flags::<NodeParams>(common, NODE_NAME, &subscribes, &publishes) {
        return Ok(());
    }
    let params: NodeParams = usv_node::params::load(common.params_file.as_deref(), &common.namespace, NODE_NAME)?;
    let engine_params = engine_params(&params, common.params_file.as_deref()).map_err(usv_node::StartError::Other)?;
    let mut engine = Engine::new(engine_params.clone()).map_err(|e| usv_node::StartError::Other(e.to_string()))?;

    let mut node = NodeHandle::new(NODE_NAME, common)?;
    let (clock, clock_feed) = node.clock(common)?;
    let ais_in = node.subscription(&topics::SENSORS_AIS)?;
    let cg_in = node.subscription(&topics::NAV_CG)?;
    let log_in = node.subscription(&topics::SENSORS_WATER_SPEED)?;
    let condition_pub = node.publisher(&topics::ALARMS_CONDITIONS)?;
    let picture_pub = node.publisher(&topics::TRAFFIC_TARGETS)?;
    let diagnostics = DiagnosticsPublisher::new(&mut node)?;
    let spinner = node.spinner()?;
    let executor = smol::Executor::new();
    let spin_task = executor.spawn(spinner);
    let clock_task = clock_feed.map(|feed| executor.spawn(feed));
    let tick_period = Duration::from_secs_f64(params.tick_period_s);
    let diag_period = Duration::from_secs_f64(params.diagnostics_period_s);
    let t = &engine_params.advice.turning;
    tracing::info!(
        cpa_limit_m = engine_params.cpa_limit_m,
        tcpa_limit_s = engine_params.tcpa_limit_s,
        turning = if params.ship_file.is_empty() { "advice.turning" } else { params.ship_file.as_str() },
        a_omega_deg_s = t.a_omega_rad_s.to_degrees(),
        t1_s = t.t1_s,
        t2_s = t.t2_s,
        rudder_deg = t.rudder_rad.to_degrees(),
        "traffic monitor up: proposals are advice for the operator, nothing is steered by them"
    );

    smol::block_on(executor.run(async move {
        let mut seq: u32 = 0;
        let mut last = LastPicture::default();
        let mut active: BTreeMap<String, bool> = BTreeMap::new();
        let mut advised: BTreeSet<u32> = BTreeSet::new();
        {
            let mut ais_in = ais_in.stream().fuse();
            let mut cg_in = cg_in.stream().fuse();
            let mut log_in = log_in.stream().fuse();
            let mut tick = StreamExt::fuse(clock.interval(tick_period));
            let mut diag = StreamExt::fuse(clock.interval(diag_period));
            let mut stop = Box::pin(usv_node::shutdown::signal().fuse());
            loop {
                let input = futures::select! {
                    m = ais_in.next() => m.map(|m| Input::Ais(Box::new(m))),
                    c = cg_in.next() => c.map(|c| Input::OwnShip(Box::new(c))),
                    w = log_in.next() => w.map(Input::WaterSpeed),
                    _ = tick.next() => Some(Input::Tick),
                    _ = diag.next() => {
                        diagnostics.publish(clock.now(), vec![summary(&engine, &last, &diagnostics)]);
                        None
                    }
                    _ = stop => break,
                };
                let Some(input) = input else { continue };
                // On simulated time nothing is judged before the first /clock: its `now` would be zero.
                if !clock.is_running() {
                    continue;
                }
                let mut advice: BTreeMap<u32, Advice> = BTreeMap::new();
                for out in engine.step(input, clock.now()) {
                    match out {
                        Output::Condition(c) => {
                            log_condition(&c, &mut active);
                            condition_pub.publish(c);
                        }
                        Output::Advice(a) => {
                            // Once per dangerous spell in the log; every tick on traffic/targets.
                            if advised.insert(a.mmsi) {
                                tracing::warn!(mmsi = a.mmsi, "proposal (advice, not an order): {}", a.text);
                            }
                            advice.insert(a.mmsi, *a);
                        }
                        Output::Picture(p) => {
                            seq = seq.wrapping_add(1);
                            let msg = wire::picture_msg(&p, &advice, &engine_params, seq, params.picture_max_targets);
                            advised.retain(|m| p.targets.iter().any(|t| t.mmsi == *m && t.dangerous));
                            last = LastPicture {
                                seen: true,
                                velocity: p.own.as_ref().map(|o| o.velocity_source),
                                dangerous: p.targets.iter().filter(|t| t.dangerous).count(),
                                lost: p.targets.iter().filter(|t| t.lost).count(),
                                lost_warnings: p.targets.iter().filter(|t| t.lost_warning).count(),
                                published_targets: msg.targets.len(),
                            };
                            picture_pub.publish(msg);
                        }
                        Output::Event { level: Level::Info, text } => tracing::info!("{text}"),
                        Output::Event { level: Level::Warning, text } => tracing::warn!("{text}"),
                        Output::Event { level: Level::Alarm, text } => tracing::error!("{text}"),
                    }
                }
            }
        }
        drop((ais_in, cg_in, log_in, condition_pub, picture_pub, diagnostics));
        drop(clock_task);
        usv_node::dds::leave(node, spin_task).await;
    }));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use usv_node::NodeParams as _;

    #[test]
    fn defaults_are_valid_and_print_back() {
        assert!(NodeParams::default().validate().is_empty(), "{:?}", NodeParams::default().validate());
        let text = usv_node::params::defaults_yaml::<NodeParams>(NODE_NAME);
        let back: NodeParams = usv_node::params::from_str(&text, Path::new("traffic.yaml"), "/usv", NODE_NAME).unwrap();
        assert_eq!(back, NodeParams::default(), "{text}");
    }

    #[test]
    fn node_and_engine_keys_load_and_a_misspelt_one_is_named() {
        let text = "traffic_monitor:\n  ros__parameters:\n    tick_period_s: 0.5\n    picture_max_targets: 20\n    \
                    cpa_limit_m: 926.0\n    advice:\n      margin_m: 185.2\n";
        let p: NodeParams = usv_node::params::from_str(text, Path::new("t.yaml"), "/usv", NODE_NAME).unwrap();
        assert_eq!((p.tick_period_s, p.picture_max_targets), (0.5, 20));
        assert_eq!((p.engine.cpa_limit_m, p.engine.advice.margin_m), (926.0, 185.2));
        let bad = "traffic_monitor:\n  ros__parameters:\n    cpa_limt_m: 926.0\n";
        let err = usv_node::params::from_str::<NodeParams>(bad, Path::new("t.yaml"), "/usv", NODE_NAME)
            .unwrap_err()
            .to_string();
        assert!(err.contains("cpa_limt_m") && err.contains("picture_max_targets"), "{err}");
    }

    #[test]
    fn a_ship_file_without_a_draught_and_a_refresh_faster_than_the_ticks_are_refused() {
        let p = NodeParams { ship_file: "ship.yaml".into(), ..NodeParams::default() };
        assert!(p.validate().iter().any(|e| e.contains("draught_m")), "{:?}", p.validate());
        let mut p = NodeParams { tick_period_s: 2.0, ..NodeParams::default() };
        p.engine.condition_refresh_s = 1.0;
        assert!(p.validate().iter().any(|e| e.contains("condition_refresh_s")), "{:?}", p.validate());
    }

    /// The example container ship's file at 10.5 m (its loaded condition) and
    /// 10° rudder gives the engine's default model: the defaults are that row.
    #[test]
    fn the_ship_file_fills_the_turning_model() {
        let ship = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../planner/engine/ships/example_container_2100teu.yaml")
            .canonicalize()
            .expect("the planner's example ship file");
        let p = NodeParams { ship_file: ship.display().to_string(), draught_m: 10.5, ..NodeParams::default() };
        let e = engine_params(&p, None).expect("ship file");
        let (got, want) = (&e.advice.turning, &Params::default().advice.turning);
        assert!((got.a_omega_rad_s - want.a_omega_rad_s).abs() < 1e-4 * want.a_omega_rad_s, "{got:?} vs {want:?}");
        assert!((got.t1_s - want.t1_s).abs() < 0.01 && (got.t2_s - want.t2_s).abs() < 0.01, "{got:?} vs {want:?}");
        let p = NodeParams { draught_m: 30.0, ..p };
        assert!(engine_params(&p, None).unwrap_err().contains("draught"), "a draught outside the tables");
    }
}
