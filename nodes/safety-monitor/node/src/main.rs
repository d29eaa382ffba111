//! `safety-monitor`: the shell around `safety_monitor_engine::Engine` — the
//! monitors seed 001 says an uncrewed ship still needs beside its plan and
//! its track controller: depth under the keel and its trend (grounding
//! warning), the integrity of the GNSS position (its radial error, and a
//! dead-reckoning position from log and gyro as the independent second
//! source MSC.74(69) asks of track control), and the strip the hull sweeps
//! against the fairway edges (seed 004: B_k and d_min), live and predicted
//! over the next turn of the plan.
//!
//! Subscribes sensors/depth, nav/cg/fix, nav/cg, sensors/water_speed,
//! sensors/heading, nav/drift and plan/trajectory; evaluates every
//! `tick_period_s` on the node clock (simulated time with `use_sim_time`).
//! Publishes the conditions on alarms/conditions (the deviation alarm keeps
//! them in the one alert list with their BAM states) and its figures on
//! /diagnostics. The fairway comes from `fairway_file` (GeoJSON, the
//! planner's format: `usv_fairway`); without one the swept path is computed
//! but checked against nothing.

use clap::Parser;
use futures::{FutureExt, StreamExt};
use safety_monitor_engine::{Channel, CrossSection, Engine, Input, Level, Output, Params, Status};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_yaml::Mapping;
use std::collections::BTreeMap;
use std::time::Duration;
use usv_msgs::diagnostic_msgs::DiagnosticStatus;
use usv_msgs::topics;
use usv_msgs::usv::AlertCondition;
use usv_navmath::GeoPoint;
use usv_node::params::{check, engine_part, merged_map, resolve_path, take_key};
use usv_node::{DiagnosticsPublisher, NodeHandle};

const NODE_NAME: &str = "safety_monitor";
const NODE_KEYS: [&str; 3] = ["tick_period_s", "diagnostics_period_s", "fairway_file"];

#[derive(Parser)]
#[command(
    name = "safety-monitor",
    about = "Depth and grounding, GNSS integrity against dead reckoning, swept path against the fairway: alert conditions"
)]
struct Args {
    #[command(flatten)]
    common: usv_node::CommonArgs,
}

#[derive(Debug, Clone, PartialEq)]
struct NodeParams {
    /// How often the monitors are evaluated and the conditions sent [s],
    /// [0.2, 5]. Default 1 s: the sounder and the GNSS give 1–10 Hz, and an
    /// alarm a second late is within IEC 62923's alert timing.
    tick_period_s: f64,
    /// Period of /diagnostics [s], [0.1, 60].
    diagnostics_period_s: f64,
    /// Fairway and no-go areas (GeoJSON, as the planner's `fairway_file`;
    /// relative to this parameter file). Empty: no channel to check the
    /// swept path against.
    fairway_file: String,
    engine: Params,
}

impl Default for NodeParams {
    fn default() -> Self {
        NodeParams {
            tick_period_s: 1.0,
            diagnostics_period_s: 1.0,
            fairway_file: String::new(),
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
        if let Some(v) = take_key(&mut map, "fairway_file")? {
            p.fairway_file = v;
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
        node.insert("fairway_file".into(), self.fairway_file.clone().into());
        merged_map::<S>(node, &self.engine)?.serialize(s)
    }
}

impl usv_node::NodeParams for NodeParams {
    fn validate(&self) -> Vec<String> {
        let mut problems = Vec::new();
        check::in_range(&mut problems, "tick_period_s", self.tick_period_s, 0.2, 5.0, "s");
        check::in_range(&mut problems, "diagnostics_period_s", self.diagnostics_period_s, 0.1, 60.0, "s");
        if let Err(e) = self.engine.validate() {
            problems.extend(e.0);
        }
        problems
    }
}

/// The fairway polygons as the swept-path monitor's channel.
struct Fairway(usv_fairway::FairwayMap);

impl Channel for Fairway {
    fn edges_across(&self, position: &GeoPoint, course_rad: f64) -> Option<CrossSection> {
        self.0.edges_across(position, course_rad).map(|(port_m, starboard_m)| CrossSection { port_m, starboard_m })
    }
}

fn main() {
    let args = Args::parse();
    usv_node::main_of(NODE_NAME, || run(&args.common));
}

fn run(common: &usv_node::CommonArgs) -> Result<(), usv_node::StartError> {
    let subscribes = [
        topics::SENSORS_DEPTH.info(),
        topics::NAV_CG_FIX.info(),
        topics::NAV_CG.info(),
        topics::SENSORS_WATER_SPEED.info(),
        topics::SENSORS_HEADING.info(),
        topics::NAV_DRIFT.info(),
        topics::PLAN_TRAJECTORY.info(),
    ];
    let publishes = [topics::ALARMS_CONDITIONS.info(), topics::DIAGNOSTICS.info()];
    if usv_node::answer_info_flags::<NodeParams>(common, NODE_NAME, &subscribes, &publishes) {
        return Ok(());
    }
    let params: NodeParams = usv_node::params::load(common.params_file.as_deref(), &common.namespace, NODE_NAME)?;
    let start_error = |e: String| usv_node::StartError::Other(e);
    // A broken fairway file is a start error: a swept-path monitor without
    // its channel must not look alive (as the planner's plan check).
    let mut engine = if params.fairway_file.is_empty() {
        Engine::new(params.engine.clone()).map_err(|e| start_error(e.0.join("; ")))?
    } else {
        let path = resolve_path(&params.fairway_file, common.params_file.as_deref());
        let map = usv_fairway::FairwayMap::load(&path).map_err(|e| start_error(e.to_string()))?;
        tracing::info!(file = %path.display(), areas = map.areas().len(), "fairway loaded for the swept path");
        Engine::with_channel(params.engine.clone(), Box::new(Fairway(map))).map_err(|e| start_error(e.0.join("; ")))?
    };

    let mut node = NodeHandle::new(NODE_NAME, common)?;
    let (clock, clock_feed) = node.clock(common)?;
    let depth_in = node.subscription(&topics::SENSORS_DEPTH)?;
    let fix_in = node.subscription(&topics::NAV_CG_FIX)?;
    let cg_in = node.subscription(&topics::NAV_CG)?;
    let log_in = node.subscription(&topics::SENSORS_WATER_SPEED)?;
    let heading_in = node.subscription(&topics::SENSORS_HEADING)?;
    let drift_in = node.subscription(&topics::NAV_DRIFT)?;
    let plan_in = node.subscription(&topics::PLAN_TRAJECTORY)?;
    let condition_pub = node.publisher(&topics::ALARMS_CONDITIONS)?;
    let diagnostics = DiagnosticsPublisher::new(&mut node)?;
    let spinner = node.spinner()?;
    let executor = smol::Executor::new();
    let spin_task = executor.spawn(spinner);
    let clock_task = clock_feed.map(|feed| executor.spawn(feed));
    let tick_period = Duration::from_secs_f64(params.tick_period_s);
    let diag_period = Duration::from_secs_f64(params.diagnostics_period_s);
    let e = engine.params();
    tracing::info!(
        safety_depth_m = e.depth.safety_depth_m,
        fairway = if params.fairway_file.is_empty() { "none" } else { params.fairway_file.as_str() },
        "safety monitor up: depth, position integrity, swept path"
    );

    smol::block_on(executor.run(async move {
        let mut last: Option<Box<Status>> = None;
        let mut active: BTreeMap<String, bool> = BTreeMap::new();
        {
            let mut depth_in = depth_in.stream().fuse();
            let mut fix_in = fix_in.stream().fuse();
            let mut cg_in = cg_in.stream().fuse();
            let mut log_in = log_in.stream().fuse();
            let mut heading_in = heading_in.stream().fuse();
            let mut drift_in = drift_in.stream().fuse();
            let mut plan_in = plan_in.stream().fuse();
            let mut tick = StreamExt::fuse(clock.interval(tick_period));
            let mut diag = StreamExt::fuse(clock.interval(diag_period));
            let mut stop = Box::pin(usv_node::shutdown::signal().fuse());
            loop {
                let input = futures::select! {
                    d = depth_in.next() => d.map(Input::Depth),
                    f = fix_in.next() => f.map(|f| Input::Fix(Box::new(f))),
                    c = cg_in.next() => c.map(|c| Input::Cg(Box::new(c))),
                    w = log_in.next() => w.map(Input::WaterSpeed),
                    h = heading_in.next() => h.map(Input::Heading),
                    d = drift_in.next() => d.map(|d| Input::Current(Box::new(d))),
                    p = plan_in.next() => p.map(|p| Input::Trajectory(Box::new(p))),
                    _ = tick.next() => Some(Input::Tick),
                    _ = diag.next() => {
                        diagnostics.publish(clock.now(), vec![summary(last.as_deref(), &diagnostics)]);
                        None
                    }
                    _ = stop => break,
                };
                let Some(input) = input else { continue };
                // On simulated time nothing is judged before the first /clock: its `now` would be zero.
                if !clock.is_running() {
                    continue;
                }
                for out in engine.step(input, clock.now()) {
                    match out {
                        Output::Condition(c) => {
                            log_condition(&c, &mut active);
                            condition_pub.publish(c);
                        }
                        Output::Status(s) => last = Some(s),
                        Output::Event { level: Level::Info, text } => tracing::info!("{text}"),
                        Output::Event { level: Level::Warning, text } => tracing::warn!("{text}"),
                    }
                }
            }
        }
        drop((depth_in, fix_in, cg_in, log_in, heading_in, drift_in, plan_in));
        drop((condition_pub, diagnostics));
        drop(clock_task);
        usv_node::dds::leave(node, spin_task).await;
    }));
    Ok(())
}

fn summary(status: Option<&Status>, diagnostics: &DiagnosticsPublisher) -> DiagnosticStatus {
    match status {
        None => diagnostics.status(DiagnosticStatus::WARN, "safety", "not evaluated yet".to_owned(), Vec::new()),
        Some(s) => diagnostics.status(s.level(), "safety", s.message(), s.key_values()),
    }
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
        active.remove(&c.id);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;
    use usv_node::NodeParams as _;

    #[test]
    fn defaults_are_valid_and_print_back() {
        assert!(NodeParams::default().validate().is_empty(), "{:?}", NodeParams::default().validate());
        let text = usv_node::params::defaults_yaml::<NodeParams>(NODE_NAME);
        let back: NodeParams =
            usv_node::params::from_str(&text, Path::new("safety.yaml"), "/usv", NODE_NAME).expect("defaults");
        assert_eq!(back, NodeParams::default(), "{text}");
    }

    #[test]
    fn a_tick_out_of_range_and_an_unknown_key_are_refused() {
        let p = NodeParams { tick_period_s: 10.0, ..NodeParams::default() };
        assert!(p.validate().iter().any(|e| e.contains("tick_period_s")), "{:?}", p.validate());
        let text = "safety_monitor:\n  ros__parameters:\n    depth:\n      safety_depht_m: 3.0\n";
        let r: Result<NodeParams, _> = usv_node::params::from_str(text, Path::new("s.yaml"), "/usv", NODE_NAME);
        assert!(r.is_err(), "a misspelt key must be refused");
    }
}
