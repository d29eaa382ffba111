//! `track-controller`: the shell around `track_controller_engine::Engine`.
//! Subscribes the plan, the CG, the gyro, the log, the rudder feedback, the
//! drift estimate and the shore's steering commands; every control period
//! publishes `control/heading_order` and `control/rudder_order`, and
//! `control/status` once a second and at every change; mode changes,
//! refusals and fallbacks go to the log and to /diagnostics.

use clap::Parser;
use futures::{FutureExt, StreamExt};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_yaml::Mapping;
use std::time::Duration;
use track_controller_engine::{Engine, Input, Level, Mode, Output, Params};
use usv_msgs::diagnostic_msgs::{DiagnosticStatus, KeyValue};
use usv_msgs::topics;
use usv_msgs::usv::{ControlCommand, ControlStatus};
use usv_node::params::{check, engine_part, merged_map, take_key};
use usv_node::{DiagnosticsPublisher, NodeHandle};

const NODE_NAME: &str = "track_controller";
const NODE_KEYS: [&str; 2] = ["control_period_s", "diagnostics_period_s"];

#[derive(Parser)]
#[command(name = "track-controller", about = "Keeps the ship's CG on the plan: heading and rudder orders")]
struct Args {
    #[command(flatten)]
    common: usv_node::CommonArgs,
}

/// The node's parameters beside the engine's.
#[derive(Debug, Clone, PartialEq)]
struct NodeParams {
    /// Control period: orders are computed and published this often [s], [0.05, 1].
    control_period_s: f64,
    /// Period of /diagnostics [s], [0.1, 60].
    diagnostics_period_s: f64,
    engine: Params,
}

impl Default for NodeParams {
    fn default() -> Self {
        NodeParams { control_period_s: 0.2, diagnostics_period_s: 1.0, engine: Params::default() }
    }
}

impl<'de> Deserialize<'de> for NodeParams {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut map = Mapping::deserialize(d)?;
        let mut p = NodeParams::default();
        if let Some(v) = take_key(&mut map, "control_period_s")? {
            p.control_period_s = v;
        }
        if let Some(v) = take_key(&mut map, "diagnostics_period_s")? {
            p.diagnostics_period_s = v;
        }
        p.engine = engine_part(map, &NODE_KEYS)?;
        Ok(p)
    }
}

impl Serialize for NodeParams {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut node = Mapping::new();
        node.insert("control_period_s".into(), self.control_period_s.into());
        node.insert("diagnostics_period_s".into(), self.diagnostics_period_s.into());
        merged_map::<S>(node, &self.engine)?.serialize(s)
    }
}

impl usv_node::NodeParams for NodeParams {
    fn validate(&self) -> Vec<String> {
        let mut problems = Vec::new();
        check::in_range(&mut problems, "control_period_s", self.control_period_s, 0.05, 1.0, "s");
        check::in_range(&mut problems, "diagnostics_period_s", self.diagnostics_period_s, 0.1, 60.0, "s");
        if let Err(e) = self.engine.validate() {
            problems.push(e.to_string());
        }
        problems
    }
}

fn main() {
    let args = Args::parse();
    usv_node::main_of(NODE_NAME, || run(&args.common));
}

/// /diagnostics level for the controller's state.
fn level_of(status: &ControlStatus) -> u8 {
    if !status.heading_valid && status.mode != ControlStatus::MODE_STOP {
        DiagnosticStatus::ERROR
    } else if status.position_source == ControlStatus::POSITION_DEAD_RECKONING || !status.mode_reason.is_empty() {
        DiagnosticStatus::WARN
    } else {
        DiagnosticStatus::OK
    }
}

fn run(common: &usv_node::CommonArgs) -> Result<(), usv_node::StartError> {
    let subscribes = [
        topics::PLAN_TRAJECTORY.info(),
        topics::NAV_CG.info(),
        topics::SENSORS_HEADING.info(),
        topics::SENSORS_WATER_SPEED.info(),
        topics::SENSORS_RUDDER.info(),
        topics::NAV_DRIFT.info(),
        topics::CONTROL_COMMAND.info(),
    ];
    let publishes = [
        topics::CONTROL_HEADING_ORDER.info(),
        topics::CONTROL_RUDDER_ORDER.info(),
        topics::CONTROL_STATUS.info(),
        topics::DIAGNOSTICS.info(),
    ];
    if usv_node::answer_info_flags::<NodeParams>(common, NODE_NAME, &subscribes, &publishes) {
        return Ok(());
    }
    let params: NodeParams = usv_node::params::load(common.params_file.as_deref(), &common.namespace, NODE_NAME)?;
    let mut engine = Engine::new(params.engine.clone()).map_err(|e| usv_node::StartError::Other(e.to_string()))?;

    let mut node = NodeHandle::new(NODE_NAME, common)?;
    let (clock, clock_feed) = node.clock(common)?;
    let plans = node.subscription(&topics::PLAN_TRAJECTORY)?;
    let cgs = node.subscription(&topics::NAV_CG)?;
    let headings = node.subscription(&topics::SENSORS_HEADING)?;
    let logs = node.subscription(&topics::SENSORS_WATER_SPEED)?;
    let rudders = node.subscription(&topics::SENSORS_RUDDER)?;
    let drifts = node.subscription(&topics::NAV_DRIFT)?;
    let commands = node.subscription(&topics::CONTROL_COMMAND)?;
    let heading_pub = node.publisher(&topics::CONTROL_HEADING_ORDER)?;
    let rudder_pub = node.publisher(&topics::CONTROL_RUDDER_ORDER)?;
    let status_pub = node.publisher(&topics::CONTROL_STATUS)?;
    let diagnostics = DiagnosticsPublisher::new(&mut node)?;
    let spinner = node.spinner()?;
    let executor = smol::Executor::new();
    let spin_task = executor.spawn(spinner);
    let clock_task = clock_feed.map(|feed| executor.spawn(feed));
    let control_period = Duration::from_secs_f64(params.control_period_s);
    let diag_period = Duration::from_secs_f64(params.diagnostics_period_s);

    smol::block_on(executor.run(async move {
        let mut last_status: Option<ControlStatus> = None;
        let mut last_event: Option<(Level, String)> = None;
        let mut rejected: u64 = 0;
        {
            let mut plans = plans.stream().fuse();
            let mut cgs = cgs.stream().fuse();
            let mut headings = headings.stream().fuse();
            let mut logs = logs.stream().fuse();
            let mut rudders = rudders.stream().fuse();
            let mut drifts = drifts.stream().fuse();
            let mut commands = commands.stream().fuse();
            let mut tick = StreamExt::fuse(clock.interval(control_period));
            let mut diag = StreamExt::fuse(clock.interval(diag_period));
            let mut stop = Box::pin(usv_node::shutdown::signal().fuse());
            loop {
                let input = futures::select! {
                    p = plans.next() => p.map(|p| Input::Plan(Box::new(p))),
                    c = cgs.next() => c.map(|c| Input::Cg(Box::new(c))),
                    h = headings.next() => h.map(Input::Heading),
                    w = logs.next() => w.map(Input::WaterSpeed),
                    r = rudders.next() => r.map(Input::Rudder),
                    d = drifts.next() => d.map(|d| Input::Drift(Box::new(d))),
                    c = commands.next() => c.map(|c: ControlCommand| {
                        tracing::info!(by = %c.post_id, mode = c.mode, "steering command");
                        Input::Command(c)
                    }),
                    _ = tick.next() => Some(Input::Tick),
                    _ = diag.next() => {
                        let status = match &last_status {
                            None => diagnostics.status(DiagnosticStatus::WARN, "control", "no status yet", vec![]),
                            Some(s) => {
                                let mode = Mode::from_msg(s.mode).map_or("?", Mode::name);
                                let message = if s.mode_reason.is_empty() {
                                    mode.to_owned()
                                } else {
                                    format!("{mode}: {}", s.mode_reason)
                                };
                                let mut values = vec![
                                    KeyValue::new("mode", mode),
                                    KeyValue::new("position_source", s.position_source),
                                    KeyValue::new("heading_valid", s.heading_valid),
                                    KeyValue::new("xte_m", format!("{:.2}", s.xte_m)),
                                    KeyValue::new("rudder_order_deg", format!("{:.1}", s.rudder_order_rad.to_degrees())),
                                    KeyValue::new("inputs_rejected", rejected),
                                    KeyValue::new("orders_failed", rudder_pub.failures() + heading_pub.failures()),
                                ];
                                // The wave filter's picture of the sea (not on control/status, whose message has no field for it).
                                match engine.wave_estimate() {
                                    Some(w) => {
                                        let period_s = std::f64::consts::TAU / w.frequency_radps;
                                        values.push(KeyValue::new("wave_period_s", format!("{period_s:.1}")));
                                        let rms_deg = w.wave_yaw_rms_rad.to_degrees();
                                        values.push(KeyValue::new("wave_yaw_rms_deg", format!("{rms_deg:.2}")));
                                    }
                                    None => values.push(KeyValue::new("wave_filter", if engine.params().wave_filter.enabled { "no heading" } else { "off" })),
                                }
                                let (refused, restarts) = engine.wave_filter_counts();
                                values.push(KeyValue::new("wave_filter_refused", refused));
                                values.push(KeyValue::new("wave_filter_restarts", restarts));
                                if let Some((level, text)) = &last_event {
                                    values.push(KeyValue::new("last_event", format!("{level:?}: {text}")));
                                }
                                diagnostics.status(level_of(s), "control", message, values)
                            }
                        };
                        diagnostics.publish(clock.now(), vec![status]);
                        None
                    }
                    _ = stop => break,
                };
                let Some(input) = input else { continue };
                // On simulated time nothing is judged before the first /clock: its `now` would be zero.
                if !clock.is_running() {
                    continue;
                }
                let now = clock.now();
                for out in engine.step(input, now) {
                    match out {
                        Output::HeadingOrder(o) => heading_pub.publish(o),
                        Output::RudderOrder(o) => rudder_pub.publish(o),
                        Output::Status(s) => {
                            last_status = Some((*s).clone());
                            status_pub.publish(*s);
                        }
                        Output::Event { level, text } => {
                            match level {
                                Level::Info => tracing::info!("{text}"),
                                Level::Warning => tracing::warn!("{text}"),
                                Level::Alarm => tracing::error!("{text}"),
                            }
                            last_event = Some((level, text));
                        }
                        Output::Rejected { what, reason } => {
                            rejected += 1;
                            tracing::warn!(%what, %reason, "input refused");
                        }
                    }
                }
            }
        }
        drop((plans, cgs, headings, logs, rudders, drifts, commands, heading_pub, rudder_pub, status_pub, diagnostics));
        drop(clock_task);
        usv_node::dds::leave(node, spin_task).await;
    }));
    Ok(())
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
            usv_node::params::from_str(&text, Path::new("controller.yaml"), "/usv", NODE_NAME).unwrap();
        assert_eq!(back, NodeParams::default(), "{text}");
    }

    #[test]
    fn the_default_parameter_file_loads_with_its_wave_filter() {
        let file =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../launch-scripts/params/default/track_controller.yaml");
        let p: NodeParams = usv_node::params::load(Some(&file), "/usv", NODE_NAME).unwrap_or_else(|e| panic!("{e}"));
        assert!(p.engine.wave_filter.enabled);
        assert_eq!(
            p.engine.wave_filter,
            track_controller_engine::WaveFilterParams {
                rudder_lag_ratio: 0.1667,
                model_noise_radps2: 0.00003,
                rudder_bias_noise_radps: 0.0017,
                heading_noise_rad: 0.0035,
                rate_noise_radps: 0.00087,
                ..Default::default()
            }
        );
    }

    #[test]
    fn the_wave_filter_keys_are_read_from_their_section() {
        let text = format!(
            "{NODE_NAME}:\n  ros__parameters:\n    wave_filter:\n      enabled: false\n      min_frequency_radps: 0.4\n"
        );
        let p: NodeParams = usv_node::params::from_str(&text, Path::new("c.yaml"), "/usv", NODE_NAME).unwrap();
        assert!(!p.engine.wave_filter.enabled);
        assert_eq!(p.engine.wave_filter.min_frequency_radps, 0.4);
        assert_eq!(p.engine.wave_filter.max_frequency_radps, 1.5);
        let bad = format!("{NODE_NAME}:\n  ros__parameters:\n    wave_filter: {{enable: true}}\n");
        assert!(usv_node::params::from_str::<NodeParams>(&bad, Path::new("c.yaml"), "/usv", NODE_NAME).is_err());
        let out_of_range =
            format!("{NODE_NAME}:\n  ros__parameters:\n    wave_filter: {{min_frequency_radps: 0.01}}\n");
        assert!(
            usv_node::params::from_str::<NodeParams>(&out_of_range, Path::new("c.yaml"), "/usv", NODE_NAME).is_err()
        );
    }

    #[test]
    fn unknown_keys_are_refused() {
        let text = format!("{NODE_NAME}:\n  ros__parameters:\n    observation_interval: 30\n");
        assert!(usv_node::params::from_str::<NodeParams>(&text, Path::new("c.yaml"), "/usv", NODE_NAME).is_err());
    }
}
