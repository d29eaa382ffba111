//! `vessel-link`: the shell around `vessel_link_engine::Engine`, the one
//! door from the shore network into the vessel graph. Shore posts publish
//! on shore/*; only vessel-link publishes what the vessel obeys
//! (control/command, alarms/ack, plan/route), so DDS access control can say
//! exactly that (the security issue builds on it).

use clap::Parser;
use futures::{FutureExt, StreamExt};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_yaml::Mapping;
use std::time::Duration;
use usv_msgs::diagnostic_msgs::{DiagnosticStatus, KeyValue};
use usv_msgs::topics;
use usv_node::params::{check, engine_part, merged_map, take_key};
use usv_node::security::{self, AttemptKind};
use usv_node::{DiagnosticsPublisher, NodeHandle};
use vessel_link_engine::{Engine, Input, Level, Output, Params, Refusal};

const NODE_NAME: &str = "vessel_link";
const NODE_KEYS: [&str; 2] = ["heartbeat_period_s", "diagnostics_period_s"];

#[derive(Parser)]
#[command(
    name = "vessel-link",
    about = "The vessel side of the shore link: command authority, heartbeats, minimal risk condition"
)]
struct Args {
    #[command(flatten)]
    common: usv_node::CommonArgs,
}

#[derive(Debug, Clone, PartialEq)]
struct NodeParams {
    /// Period of vessel/heartbeat, and of the link checks [s], [0.1, 10].
    heartbeat_period_s: f64,
    /// Period of /diagnostics [s], [0.1, 60].
    diagnostics_period_s: f64,
    engine: Params,
}

impl Default for NodeParams {
    fn default() -> Self {
        NodeParams { heartbeat_period_s: 1.0, diagnostics_period_s: 1.0, engine: Params::default() }
    }
}

impl<'de> Deserialize<'de> for NodeParams {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut map = Mapping::deserialize(d)?;
        let mut p = NodeParams::default();
        if let Some(v) = take_key(&mut map, "heartbeat_period_s")? {
            p.heartbeat_period_s = v;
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
        node.insert("heartbeat_period_s".into(), self.heartbeat_period_s.into());
        node.insert("diagnostics_period_s".into(), self.diagnostics_period_s.into());
        merged_map::<S>(node, &self.engine)?.serialize(s)
    }
}

impl usv_node::NodeParams for NodeParams {
    fn validate(&self) -> Vec<String> {
        let mut problems = Vec::new();
        check::in_range(&mut problems, "heartbeat_period_s", self.heartbeat_period_s, 0.1, 10.0, "s");
        check::in_range(&mut problems, "diagnostics_period_s", self.diagnostics_period_s, 0.1, 60.0, "s");
        if let Err(e) = self.engine.validate() {
            problems.push(e.to_string());
        }
        if self.heartbeat_period_s * 2.0 > self.engine.link_timeout_s {
            problems.push(format!(
                "link_timeout_s = {} s must be at least two heartbeat periods ({} s)",
                self.engine.link_timeout_s, self.heartbeat_period_s
            ));
        }
        problems
    }
}

fn main() {
    let args = Args::parse();
    usv_node::main_of(NODE_NAME, || run(&args.common));
}

fn run(common: &usv_node::CommonArgs) -> Result<(), usv_node::StartError> {
    let subscribes = [
        topics::SHORE_HEARTBEAT.info(),
        topics::SHORE_COMMAND.info(),
        topics::SHORE_AUTHORITY.info(),
        topics::SHORE_ALARM_ACK.info(),
        topics::SHORE_ROUTE.info(),
        topics::CONTROL_STATUS.info(),
        topics::PLAN_TRAJECTORY.info(),
        topics::ALARMS_STATE.info(),
    ];
    let publishes = [
        topics::VESSEL_HEARTBEAT.info(),
        topics::VESSEL_COMMAND_RESULT.info(),
        topics::CONTROL_COMMAND.info(),
        topics::ALARMS_ACK.info(),
        topics::PLAN_ROUTE.info(),
        topics::ALARMS_CONDITIONS.info(),
        topics::DIAGNOSTICS.info(),
    ];
    if usv_node::answer_info_flags::<NodeParams>(common, NODE_NAME, &subscribes, &publishes) {
        return Ok(());
    }
    let params: NodeParams = usv_node::params::load(common.params_file.as_deref(), &common.namespace, NODE_NAME)?;
    let mut engine = Engine::new(params.engine.clone()).map_err(|e| usv_node::StartError::Other(e.to_string()))?;

    let mut node = NodeHandle::new(NODE_NAME, common)?;
    let (clock, clock_feed) = node.clock(common)?;
    let heartbeats_in = node.subscription(&topics::SHORE_HEARTBEAT)?;
    let commands_in = node.subscription(&topics::SHORE_COMMAND)?;
    let authority_in = node.subscription(&topics::SHORE_AUTHORITY)?;
    let acks_in = node.subscription(&topics::SHORE_ALARM_ACK)?;
    let routes_in = node.subscription(&topics::SHORE_ROUTE)?;
    let status_in = node.subscription(&topics::CONTROL_STATUS)?;
    let plans_in = node.subscription(&topics::PLAN_TRAJECTORY)?;
    let alerts_in = node.subscription(&topics::ALARMS_STATE)?;
    let heartbeat_pub = node.publisher(&topics::VESSEL_HEARTBEAT)?;
    let result_pub = node.publisher(&topics::VESSEL_COMMAND_RESULT)?;
    let command_pub = node.publisher(&topics::CONTROL_COMMAND)?;
    let ack_pub = node.publisher(&topics::ALARMS_ACK)?;
    let route_pub = node.publisher(&topics::PLAN_ROUTE)?;
    let condition_pub = node.publisher(&topics::ALARMS_CONDITIONS)?;
    let diagnostics = DiagnosticsPublisher::new(&mut node)?;
    let spinner = node.spinner()?;
    let executor = smol::Executor::new();
    let spin_task = executor.spawn(spinner);
    let clock_task = clock_feed.map(|feed| executor.spawn(feed));
    let heartbeat_period = Duration::from_secs_f64(params.heartbeat_period_s);
    let diag_period = Duration::from_secs_f64(params.diagnostics_period_s);
    tracing::info!(
        minimal_risk_condition = ?params.engine.minimal_risk_condition,
        link_timeout_s = params.engine.link_timeout_s,
        max_command_age_s = params.engine.max_command_age_s,
        "vessel link up: commands from shore are obeyed only from the post in command"
    );

    smol::block_on(executor.run(async move {
        {
            let mut heartbeats_in = heartbeats_in.stream().fuse();
            let mut commands_in = commands_in.stream().fuse();
            let mut authority_in = authority_in.stream().fuse();
            let mut acks_in = acks_in.stream().fuse();
            let mut routes_in = routes_in.stream().fuse();
            let mut status_in = status_in.stream().fuse();
            let mut plans_in = plans_in.stream().fuse();
            let mut alerts_in = alerts_in.stream().fuse();
            let mut tick = StreamExt::fuse(clock.interval(heartbeat_period));
            let mut diag = StreamExt::fuse(clock.interval(diag_period));
            let mut stop = Box::pin(usv_node::shutdown::signal().fuse());
            loop {
                let input = futures::select! {
                    h = heartbeats_in.next() => h.map(Input::ShoreHeartbeat),
                    c = commands_in.next() => c.map(Input::Command),
                    a = authority_in.next() => a.map(Input::Authority),
                    a = acks_in.next() => a.map(Input::Ack),
                    r = routes_in.next() => r.map(|r| Input::Route(Box::new(r))),
                    s = status_in.next() => s.map(|s| Input::Status(Box::new(s))),
                    p = plans_in.next() => p.map(|p| Input::Plan { plan_id: p.plan_id, revision: p.revision }),
                    a = alerts_in.next() => a.map(|a| Input::Alerts { stamp: a.header.stamp }),
                    _ = tick.next() => Some(Input::Tick),
                    _ = diag.next() => {
                        for a in security::watch().take_new() {
                            tracing::error!(kind = a.kind.name(), participant = %a.participant, topic = a.topic.as_deref().unwrap_or(""),
                                detail = %a.detail, "refused by DDS security: {a}");
                        }
                        diagnostics.publish(clock.now(), vec![summary(&engine, &diagnostics), access(&diagnostics)]);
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
                        Output::Heartbeat(h) => heartbeat_pub.publish(*h),
                        Output::Command(c) => {
                            tracing::info!(post = %c.post_id, seq = c.seq, mode = c.mode, "command to the track controller");
                            command_pub.publish(c)
                        }
                        Output::Ack(a) => ack_pub.publish(a),
                        Output::Route(r) => route_pub.publish(*r),
                        Output::Result(r) => result_pub.publish(r),
                        Output::Condition(c) => condition_pub.publish(c),
                        Output::Event { level: Level::Info, text } => tracing::info!("{text}"),
                        Output::Event { level: Level::Warning, text } => tracing::warn!("{text}"),
                        Output::Event { level: Level::Alarm, text } => tracing::error!("{text}"),
                    }
                }
            }
        }
        drop((heartbeats_in, commands_in, authority_in, acks_in, routes_in, status_in, plans_in, alerts_in));
        drop((heartbeat_pub, result_pub, command_pub, ack_pub, route_pub, condition_pub, diagnostics));
        drop(clock_task);
        usv_node::dds::leave(node, spin_task).await;
    }));
    Ok(())
}

fn summary(engine: &Engine, diagnostics: &DiagnosticsPublisher) -> DiagnosticStatus {
    let refused: u64 = engine.refusals().values().sum();
    let mut values = vec![
        KeyValue::new("command_holder", engine.holder().unwrap_or("")),
        KeyValue::new("link_lost", engine.link_lost()),
        KeyValue::new("minimal_risk_active", engine.in_minimal_risk()),
        KeyValue::new("posts", engine.peer_count()),
        KeyValue::new("refused", refused),
    ];
    for r in Refusal::ALL {
        values.push(KeyValue::new(format!("refused_{}", r.name()), engine.refusals().get(&r).copied().unwrap_or(0)));
    }
    let (level, message) = if engine.link_lost() {
        (DiagnosticStatus::ERROR, format!("link to {} lost: minimal risk condition", engine.holder().unwrap_or("?")))
    } else if engine.holder().is_none() {
        (DiagnosticStatus::WARN, "no shore post holds command".to_owned())
    } else {
        (DiagnosticStatus::OK, format!("{} holds command; {refused} commands refused", engine.holder().unwrap_or("")))
    };
    diagnostics.status(level, "link", message, values)
}

/// A refusal stays an ERROR on /diagnostics this long, then a WARN.
const RECENT_REFUSAL: Duration = Duration::from_secs(60);

/// Who tried to get through DDS Security to the vessel: participants the
/// security plugins refused (no or a foreign identity, invalid permissions)
/// and writers or readers their permissions do not allow — counted by kind,
/// the latest named.
fn access(diagnostics: &DiagnosticsPublisher) -> DiagnosticStatus {
    let w = security::watch().snapshot();
    let total = w.total();
    let mut values = vec![KeyValue::new("refused_participants_and_endpoints", total)];
    for k in AttemptKind::ALL {
        values.push(KeyValue::new(format!("security_{}", k.name()), w.counts.get(&k).copied().unwrap_or(0)));
    }
    for (i, a) in w.recent.iter().rev().enumerate() {
        values.push(KeyValue::new(format!("last_{i}"), a));
    }
    let (level, message) = match (total, w.since_last) {
        // Nobody is refused because everybody is let in.
        (0, _) if !diagnostics.security().is_secured() => {
            (DiagnosticStatus::WARN, format!("{}: no participant is checked", security::OFF_WARNING))
        }
        (0, _) => (DiagnosticStatus::OK, "no participant refused by DDS security".to_owned()),
        (n, Some(t)) if t < RECENT_REFUSAL => (
            DiagnosticStatus::ERROR,
            format!(
                "{n} refused by DDS security, latest {:.0} s ago: {}",
                t.as_secs_f64(),
                w.recent.last().map(|a| a.to_string()).unwrap_or_default()
            ),
        ),
        (n, _) => (
            DiagnosticStatus::WARN,
            format!("{n} refused by DDS security, none in the last {} s", RECENT_REFUSAL.as_secs()),
        ),
    };
    diagnostics.status(level, "access", message, values)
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
        let back: NodeParams = usv_node::params::from_str(&text, Path::new("link.yaml"), "/usv", NODE_NAME).unwrap();
        assert_eq!(back, NodeParams::default(), "{text}");
    }

    #[test]
    fn a_timeout_shorter_than_two_heartbeats_is_refused() {
        let p = NodeParams { heartbeat_period_s: 6.0, ..NodeParams::default() };
        assert!(p.validate().iter().any(|e| e.contains("two heartbeat periods")), "{:?}", p.validate());
    }
}
