//! `deviation-alarm`: the shell around `deviation_alarm_engine::Engine`.
//! Subscribes the plan, the CG, sensor health, control/status, the
//! conditions of other monitors (alarms/conditions: vessel-link's link loss,
//! later the safety monitors) and the acknowledgements of the post in
//! command (alarms/ack, passed on by vessel-link: shore posts do not reach
//! the alarm directly, so only the holder of command acknowledges).
//! Publishes the full alert list on `alarms/state` (reliable, transient
//! local) when it changes and again unchanged every `republish_period_s`,
//! with the stamp of its last change (which vessel-link's heartbeat declares
//! for posts that rejoin), every CG checked against the plan on
//! `alarms/deviation`, and a summary on /diagnostics.

use clap::Parser;
use deviation_alarm_engine::{Alert, AlertState, AlertSummary, Deviation, Engine, Input, Output, Params, Priority};
use futures::{FutureExt, StreamExt};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_yaml::Mapping;
use std::time::Duration;
use usv_msgs::diagnostic_msgs::{DiagnosticStatus, KeyValue};
use usv_msgs::std_msgs::Header;
use usv_msgs::topics;
use usv_msgs::usv::{self as m, AlarmAck};
use usv_node::params::{check, engine_part, merged_map, take_key};
use usv_node::{DiagnosticsPublisher, NodeHandle};

const NODE_NAME: &str = "deviation_alarm";
const NODE_KEYS: [&str; 2] = ["tick_period_s", "diagnostics_period_s"];

#[derive(Parser)]
#[command(name = "deviation-alarm", about = "Deviation of the CG from the plan, and the alerts of the track")]
struct Args {
    #[command(flatten)]
    common: usv_node::CommonArgs,
}

/// The node's parameters beside the engine's.
#[derive(Debug, Clone, PartialEq)]
struct NodeParams {
    /// How often the alerts are re-evaluated without new input [s], [0.1, 5]
    /// (timers: re-alarm, escalation, lost sensors).
    tick_period_s: f64,
    /// Period of /diagnostics [s], [0.1, 60].
    diagnostics_period_s: f64,
    engine: Params,
}

impl Default for NodeParams {
    fn default() -> Self {
        NodeParams { tick_period_s: 0.5, diagnostics_period_s: 1.0, engine: Params::default() }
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
        p.engine = engine_part(map, &NODE_KEYS)?;
        Ok(p)
    }
}

impl Serialize for NodeParams {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut node = Mapping::new();
        node.insert("tick_period_s".into(), self.tick_period_s.into());
        node.insert("diagnostics_period_s".into(), self.diagnostics_period_s.into());
        merged_map::<S>(node, &self.engine)?.serialize(s)
    }
}

impl usv_node::NodeParams for NodeParams {
    fn validate(&self) -> Vec<String> {
        let mut problems = Vec::new();
        check::in_range(&mut problems, "tick_period_s", self.tick_period_s, 0.1, 5.0, "s");
        check::in_range(&mut problems, "diagnostics_period_s", self.diagnostics_period_s, 0.1, 60.0, "s");
        if let Err(e) = self.engine.validate() {
            problems.push(e.to_string());
        }
        problems
    }
}

fn state_code(s: AlertState) -> u8 {
    match s {
        AlertState::ActiveUnacknowledged => m::Alert::STATE_ACTIVE_UNACKNOWLEDGED,
        AlertState::ActiveSilenced => m::Alert::STATE_ACTIVE_SILENCED,
        AlertState::ActiveAcknowledged => m::Alert::STATE_ACTIVE_ACKNOWLEDGED,
        AlertState::RectifiedUnacknowledged => m::Alert::STATE_RECTIFIED_UNACKNOWLEDGED,
        AlertState::Normal => m::Alert::STATE_NORMAL,
    }
}

fn alert_msg(a: &Alert) -> m::Alert {
    m::Alert {
        id: a.id.clone(),
        kind: a.kind.code(),
        priority: a.priority.code(),
        base_priority: a.base_priority.code(),
        state: state_code(a.state),
        escalated: a.escalated,
        text: a.text.clone(),
        value: a.value,
        limit: a.limit,
        raised_at: a.raised_at,
        changed_at: a.changed_at,
        acknowledged_by: a.acknowledged_by.clone(),
    }
}

fn deviation_msg(d: &Deviation) -> m::TrackDeviation {
    m::TrackDeviation {
        header: Header::new(d.stamp, ""),
        plan_id: d.plan_id.clone(),
        plan_revision: d.plan_revision,
        plan_time_s: d.plan_time_s,
        planned_latitude_rad: d.planned_latitude_rad,
        planned_longitude_rad: d.planned_longitude_rad,
        planned_course_rad: d.planned_course_rad,
        planned_speed_mps: d.planned_speed_mps,
        observed_latitude_rad: d.observed_latitude_rad,
        observed_longitude_rad: d.observed_longitude_rad,
        distance_m: d.distance_m,
        direction_rad: d.direction_rad,
        allowed_m: d.allowed_m,
        track_valid: d.track_valid,
        xte_m: d.xte_m,
        port_limit_m: d.port_limit_m,
        starboard_limit_m: d.starboard_limit_m,
        along_track_m: d.along_track_m,
        planned_along_track_m: d.planned_along_track_m,
        time_ahead_s: d.time_ahead_s,
        course_difference_rad: d.course_difference_rad,
        course_valid: d.course_valid,
        segment_index: d.segment_index,
        waypoint_index: d.waypoint_index,
    }
}

/// Inputs the engine refused, for /diagnostics beside the log.
#[derive(Default)]
struct Refusals {
    inputs: u64,
    conditions: u64,
    last: String,
}

fn summary_status(diagnostics: &DiagnosticsPublisher, s: &AlertSummary, refusals: &Refusals) -> DiagnosticStatus {
    let level = match s.highest {
        Some(Priority::Alarm) => DiagnosticStatus::ERROR,
        Some(_) => DiagnosticStatus::WARN,
        None => DiagnosticStatus::OK,
    };
    let values = vec![
        KeyValue::new("plan", format!("{} rev {}", s.plan_id, s.plan_revision)),
        KeyValue::new("active_alarms", s.active_alarms),
        KeyValue::new("active_warnings", s.active_warnings),
        KeyValue::new("active_cautions", s.active_cautions),
        KeyValue::new("unacknowledged", s.unacknowledged),
        KeyValue::new("external_alerts", s.external),
        KeyValue::new("silent_sources", s.silent_sources),
        KeyValue::new("rejected_inputs", refusals.inputs),
        KeyValue::new("rejected_conditions", refusals.conditions),
        KeyValue::new("last_rejected", refusals.last.clone()),
    ];
    let message = format!(
        "{} alarms, {} warnings, {} cautions active; {} unacknowledged",
        s.active_alarms, s.active_warnings, s.active_cautions, s.unacknowledged
    );
    diagnostics.status(level, "alerts", message, values)
}

fn main() {
    let args = Args::parse();
    usv_node::main_of(NODE_NAME, || run(&args.common));
}

fn run(common: &usv_node::CommonArgs) -> Result<(), usv_node::StartError> {
    let subscribes = [
        topics::PLAN_TRAJECTORY.info(),
        topics::NAV_CG.info(),
        topics::SENSORS_HEALTH.info(),
        topics::CONTROL_STATUS.info(),
        topics::ALARMS_CONDITIONS.info(),
        topics::ALARMS_ACK.info(),
    ];
    let publishes = [topics::ALARMS_STATE.info(), topics::ALARMS_DEVIATION.info(), topics::DIAGNOSTICS.info()];
    if usv_node::answer_info_flags::<NodeParams>(common, NODE_NAME, &subscribes, &publishes) {
        return Ok(());
    }
    let params: NodeParams = usv_node::params::load(common.params_file.as_deref(), &common.namespace, NODE_NAME)?;
    let mut engine = Engine::new(params.engine.clone()).map_err(|e| usv_node::StartError::Other(e.to_string()))?;

    let mut node = NodeHandle::new(NODE_NAME, common)?;
    let (clock, clock_feed) = node.clock(common)?;
    let plans = node.subscription(&topics::PLAN_TRAJECTORY)?;
    let cgs = node.subscription(&topics::NAV_CG)?;
    let health = node.subscription(&topics::SENSORS_HEALTH)?;
    let controls = node.subscription(&topics::CONTROL_STATUS)?;
    let conditions = node.subscription(&topics::ALARMS_CONDITIONS)?;
    let acks = node.subscription(&topics::ALARMS_ACK)?;
    let alerts_pub = node.publisher(&topics::ALARMS_STATE)?;
    let deviation_pub = node.publisher(&topics::ALARMS_DEVIATION)?;
    let diagnostics = DiagnosticsPublisher::new(&mut node)?;
    let spinner = node.spinner()?;
    let executor = smol::Executor::new();
    let spin_task = executor.spawn(spinner);
    let clock_task = clock_feed.map(|feed| executor.spawn(feed));
    let tick_period = Duration::from_secs_f64(params.tick_period_s);
    let diag_period = Duration::from_secs_f64(params.diagnostics_period_s);

    smol::block_on(executor.run(async move {
        let mut last_summary: Option<AlertSummary> = None;
        let mut refusals = Refusals::default();
        {
            let mut plans = plans.stream().fuse();
            let mut cgs = cgs.stream().fuse();
            let mut health = health.stream().fuse();
            let mut controls = controls.stream().fuse();
            let mut conditions = conditions.stream().fuse();
            let mut acks = acks.stream().fuse();
            let mut tick = StreamExt::fuse(clock.interval(tick_period));
            let mut diag = StreamExt::fuse(clock.interval(diag_period));
            let mut stop = Box::pin(usv_node::shutdown::signal().fuse());
            loop {
                let input = futures::select! {
                    p = plans.next() => p.map(|p| Input::Plan(Box::new(p))),
                    c = cgs.next() => c.map(|c| Input::Cg(Box::new(c))),
                    h = health.next() => h.map(Input::SensorHealth),
                    c = controls.next() => c.map(|c| Input::ControlStatus(Box::new(c))),
                    c = conditions.next() => c.map(|c| Input::Condition(Box::new(c))),
                    a = acks.next() => a.map(|a: AlarmAck| {
                        tracing::info!(alert = %a.alert_id, by = %a.by, seq = a.seq, action = a.action, "operator action");
                        if a.action == AlarmAck::ACTION_SILENCE {
                            Input::Silence { alert_id: a.alert_id }
                        } else {
                            Input::Ack { alert_id: a.alert_id, by: a.by }
                        }
                    }),
                    _ = tick.next() => Some(Input::Tick),
                    _ = diag.next() => {
                        let status = match &last_summary {
                            Some(s) => summary_status(&diagnostics, s, &refusals),
                            None => diagnostics.status(DiagnosticStatus::WARN, "alerts", "no summary yet", vec![]),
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
                        // The engine's stamp is the time of the list's last change, also on
                        // a re-send: posts compare it with VesselHeartbeat.alerts_stamp.
                        Output::Alerts(list) => alerts_pub.publish(m::AlertList {
                            header: Header::new(list.stamp, ""),
                            plan_id: list.plan_id,
                            plan_revision: list.plan_revision,
                            alerts: list.alerts.iter().map(alert_msg).collect(),
                        }),
                        Output::Summary(s) => last_summary = Some(s),
                        Output::Deviation(d) => deviation_pub.publish(deviation_msg(&d)),
                        Output::Rejected { what, reason } => {
                            tracing::warn!(%what, %reason, "input refused");
                            refusals.inputs += 1;
                            if what.starts_with("condition ") {
                                refusals.conditions += 1;
                            }
                            refusals.last = format!("{what}: {reason}");
                        }
                        Output::SourceSilent { alert_id, source, silent_s } => {
                            tracing::warn!(alert = %alert_id, %source, silent_s, "condition source silent; alert kept active")
                        }
                        Output::SourceBack { alert_id, source, silent_s } => {
                            tracing::info!(alert = %alert_id, %source, silent_s, "condition source heard again")
                        }
                    }
                }
            }
        }
        drop((plans, cgs, health, controls, conditions, acks, alerts_pub, deviation_pub, diagnostics));
        drop(clock_task);
        usv_node::dds::leave(node, spin_task).await;
    }));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use deviation_alarm_engine::AlertKind;
    use std::path::Path;
    use usv_node::NodeParams as _;

    #[test]
    fn defaults_are_valid_and_print_back() {
        assert!(NodeParams::default().validate().is_empty(), "{:?}", NodeParams::default().validate());
        let text = usv_node::params::defaults_yaml::<NodeParams>(NODE_NAME);
        let back: NodeParams = usv_node::params::from_str(&text, Path::new("alarm.yaml"), "/usv", NODE_NAME).unwrap();
        assert_eq!(back, NodeParams::default(), "{text}");
    }

    #[test]
    fn every_engine_state_and_kind_has_its_wire_code() {
        let states = [
            AlertState::ActiveUnacknowledged,
            AlertState::ActiveSilenced,
            AlertState::ActiveAcknowledged,
            AlertState::RectifiedUnacknowledged,
            AlertState::Normal,
        ];
        let codes: Vec<u8> = states.iter().map(|s| state_code(*s)).collect();
        assert_eq!(codes, vec![0, 1, 2, 3, 4]);
        assert_eq!(Priority::Alarm.code(), m::Alert::PRIORITY_ALARM);
        // Every wire kind, known to this build or not, goes back out as it came in.
        for code in 0..=u8::MAX {
            assert_eq!(AlertKind::from_code(code).code(), code);
        }
        assert_eq!(AlertKind::from_code(m::Alert::KIND_LINK_LOST), AlertKind::LinkLost);
    }
}
