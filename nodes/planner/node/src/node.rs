//! The planner as a ROS 2 node: plans the route file of its parameters at
//! start and every route that arrives on `plan/route`, and publishes each
//! plan on `plan/trajectory` (reliable, transient local: a controller or a
//! shore post that joins later still gets the plan in force) with a new
//! revision. A route that cannot be planned is refused with the reason on
//! /diagnostics and in the log; the plan in force stays in force.
//!
//! Before a plan is published it passes the plan check
//! (`planner_engine::plan_check`): the fairway and no-go areas of
//! `fairway_file` with `d_min_m`, and the route's RTZ safety depths with
//! `under_keel_clearance_m`. A plan that fails it is refused the same way,
//! every violation logged, and raised as the alert condition `plan_check` on
//! `alarms/conditions` (a warning, sent again every 5 s while it holds)
//! naming the first violation and the count; the next plan that passes
//! clears it.

use crate::params::{PlannerParams, resolve};
use futures::{FutureExt, StreamExt};
use planner_engine::plan_check::{CheckSettings, PlanChecker};
use planner_engine::wire;
use planner_engine::{Route, Ship};
use std::sync::Arc;
use std::time::Duration;
use usv_msgs::diagnostic_msgs::{DiagnosticStatus, KeyValue};
use usv_msgs::topics;
use usv_msgs::usv::{AlertCondition, Trajectory};
use usv_node::{DiagnosticsPublisher, NodeHandle};

pub const NODE_NAME: &str = "planner";

/// An active alert condition is sent again this often (AlertCondition.msg:
/// "its active ones again every few seconds"), as vessel-link does.
const CONDITION_REFRESH_S: f64 = 5.0;

/// What the node last did, for /diagnostics.
#[derive(Default)]
struct Status {
    revision: u32,
    route_name: String,
    points: usize,
    passage_time_s: f64,
    plans: u64,
    refused: u64,
    /// Of `refused`, the routes refused by the plan check.
    refused_by_check: u64,
    last_error: Option<String>,
    /// The plan last published, to announce again.
    in_force: Option<Trajectory>,
    /// The plan check's condition while it is active.
    check_condition: Option<AlertCondition>,
    /// What the check looks at, for /diagnostics.
    areas: String,
}

/// What became of a route.
enum Outcome {
    Published {
        revision: u32,
        name: String,
        points: usize,
        passage_time_s: f64,
        msg: Box<Trajectory>,
    },
    /// Not planned (or not even read).
    Refused(String),
    /// Planned, and refused by the plan check.
    FailedCheck {
        reason: String,
        condition: Box<AlertCondition>,
    },
}

impl Status {
    fn diagnostic(&self, d: &DiagnosticsPublisher) -> DiagnosticStatus {
        let (level, message) = match (&self.last_error, self.revision) {
            (Some(e), _) => (DiagnosticStatus::ERROR, format!("last route refused: {e}")),
            (None, 0) => (DiagnosticStatus::WARN, "no plan yet: waiting for a route on plan/route".to_owned()),
            (None, r) => (DiagnosticStatus::OK, format!("plan revision {r} of route {} in force", self.route_name)),
        };
        let values = vec![
            KeyValue::new("revision", self.revision),
            KeyValue::new("route", &self.route_name),
            KeyValue::new("points", self.points),
            KeyValue::new("passage_time_s", format!("{:.1}", self.passage_time_s)),
            KeyValue::new("plans", self.plans),
            KeyValue::new("refused", self.refused),
            KeyValue::new("refused_by_plan_check", self.refused_by_check),
            KeyValue::new("plan_check_areas", &self.areas),
        ];
        d.status(level, "plan", message, values)
    }
}

pub fn run(common: &usv_node::CommonArgs) -> Result<(), usv_node::StartError> {
    let subscribes = [topics::PLAN_ROUTE.info()];
    let publishes = [topics::PLAN_TRAJECTORY.info(), topics::ALARMS_CONDITIONS.info(), topics::DIAGNOSTICS.info()];
    if usv_node::answer_info_flags::<PlannerParams>(common, NODE_NAME, &subscribes, &publishes) {
        return Ok(());
    }
    let params: PlannerParams = usv_node::params::load(common.params_file.as_deref(), &common.namespace, NODE_NAME)?;
    let params_file = common.params_file.as_deref();
    // An impossible ship file is a start error: a planner without its ship
    // must not look alive.
    let ship_path = resolve(&params.ship_file, params_file);
    let ship = Arc::new(Ship::load(&ship_path).map_err(|e| usv_node::StartError::Other(e.to_string()))?);
    let settings = params.settings.clone();
    let initial_route = if params.route_file.is_empty() {
        None
    } else {
        let path = resolve(&params.route_file, params_file);
        Some(planner_engine::load_route(&path).map_err(|e| usv_node::StartError::Other(e.to_string()))?)
    };
    // So is a broken area file: a plan check without its areas would pass
    // plans it should refuse.
    let areas = if params.fairway_file.is_empty() {
        None
    } else {
        let path = resolve(&params.fairway_file, params_file);
        let map = usv_fairway::FairwayMap::load(&path).map_err(|e| usv_node::StartError::Other(e.to_string()))?;
        tracing::info!(
            file = %path.display(),
            areas = map.areas().len(),
            radius_m = map.radius_m(),
            scale_error = map.scale_error_bound(),
            "fairway and no-go areas loaded for the plan check"
        );
        Some(map)
    };
    let areas_label = if params.fairway_file.is_empty() { "none".to_owned() } else { params.fairway_file.clone() };
    let check_settings =
        CheckSettings { d_min_m: params.d_min_m, under_keel_clearance_m: params.under_keel_clearance_m };
    let checker = Arc::new(PlanChecker::new(check_settings, areas).map_err(usv_node::StartError::Other)?);
    tracing::info!(ship = %ship_path.display(), d_min_m = params.d_min_m, under_keel_clearance_m = params.under_keel_clearance_m, "planner configured");

    let mut node = NodeHandle::new(NODE_NAME, common)?;
    let (clock, clock_feed) = node.clock(common)?;
    let routes = node.subscription(&topics::PLAN_ROUTE)?;
    let trajectory_pub = node.publisher(&topics::PLAN_TRAJECTORY)?;
    let condition_pub = node.publisher(&topics::ALARMS_CONDITIONS)?;
    let diagnostics = DiagnosticsPublisher::new(&mut node)?;
    let spinner = node.spinner()?;
    let executor = smol::Executor::new();
    let spin_task = executor.spawn(spinner);
    let clock_task = clock_feed.map(|feed| executor.spawn(feed));
    let period = Duration::from_secs_f64(params.diagnostics_period_s);
    let plan_id = params.plan_id.clone();

    smol::block_on(executor.run(async move {
        let mut status = Status { areas: areas_label, ..Status::default() };
        {
            // Planning a long route takes a while (about 2 µs per trajectory
            // point): it runs on the blocking pool so the spinner stays
            // responsive; so does the check.
            let plan_and_publish = |route: Route, status: &mut Status| {
                let ship = ship.clone();
                let settings = settings.clone();
                let checker = checker.clone();
                let clock = clock.clone();
                let trajectory_pub = &trajectory_pub;
                let plan_id = &plan_id;
                let mut revision = status.revision;
                async move {
                    let name = route.name.clone();
                    let planned = smol::unblock(move || {
                        let result = planner_engine::plan(&route, &ship, &settings)
                            .map(|plan| {
                                let violations = checker.check(&plan, &route, &ship);
                                (plan, violations)
                            });
                        (route, result)
                    })
                    .await;
                    match planned {
                        (route, Ok((plan, violations))) if violations.is_empty() => {
                            revision += 1;
                            let id = if plan_id.is_empty() { route.name.clone() } else { plan_id.clone() };
                            let msg = wire::trajectory_msg(&plan, &route, &id, revision, clock.now());
                            trajectory_pub.publish(msg.clone());
                            for w in &plan.warnings {
                                tracing::warn!(route = %name, "{w}");
                            }
                            tracing::info!(route = %name, revision, points = plan.point_count(), passage_time_s = plan.passage_time_s, "plan published");
                            Outcome::Published {
                                revision,
                                name,
                                points: plan.point_count(),
                                passage_time_s: plan.passage_time_s,
                                msg: Box::new(msg),
                            }
                        }
                        (_, Ok((_, violations))) => {
                            for v in &violations {
                                tracing::error!(route = %name, "plan check: {v}");
                            }
                            let summary = planner_engine::plan_check::summary(&violations);
                            tracing::error!(route = %name, "route refused by the plan check: {summary}");
                            Outcome::FailedCheck {
                                reason: format!("{name}: refused by the plan check: {summary}"),
                                condition: Box::new(wire::plan_check_refused(&name, &violations, clock.now())),
                            }
                        }
                        (_, Err(e)) => {
                            tracing::error!(route = %name, "route refused: {e}");
                            Outcome::Refused(format!("{name}: {e}"))
                        }
                    }
                }
            };
            let apply = |outcome: Outcome, status: &mut Status| match outcome {
                Outcome::Published { revision, name, points, passage_time_s, msg } => {
                    if status.check_condition.take().is_some() {
                        condition_pub.publish(wire::plan_check_cleared(&name, revision, clock.now()));
                    }
                    status.in_force = Some(*msg);
                    status.revision = revision;
                    status.route_name = name;
                    status.points = points;
                    status.passage_time_s = passage_time_s;
                    status.plans += 1;
                    status.last_error = None;
                }
                Outcome::Refused(e) => {
                    status.refused += 1;
                    status.last_error = Some(e);
                }
                Outcome::FailedCheck { reason, condition } => {
                    status.refused += 1;
                    status.refused_by_check += 1;
                    status.last_error = Some(reason);
                    condition_pub.publish((*condition).clone());
                    status.check_condition = Some(*condition);
                }
            };
            let mut stop = Box::pin(usv_node::shutdown::signal().fuse());
            let mut stopping = false;
            if let Some(route) = initial_route {
                // On simulated time the plan is stamped with the first /clock time, not zero.
                futures::select! {
                    _ = Box::pin(clock.running()).fuse() => {
                        let r = plan_and_publish(route, &mut status).await;
                        apply(r, &mut status);
                    }
                    _ = stop => stopping = true,
                }
            }
            let mut incoming = routes.stream().fuse();
            let mut tick = StreamExt::fuse(clock.interval(period));
            // Never fires when re-announcing is off.
            let republish_period = Duration::from_secs_f64(if params.republish_period_s > 0.0 { params.republish_period_s } else { 1e9 });
            let mut republish = StreamExt::fuse(clock.interval(republish_period));
            let mut refresh = StreamExt::fuse(clock.interval(Duration::from_secs_f64(CONDITION_REFRESH_S)));
            if !stopping { loop {
                futures::select! {
                    msg = incoming.next() => {
                        let Some(msg) = msg else { break };
                        match wire::route_from_msg(&msg) {
                            Ok(route) => {
                                let r = plan_and_publish(route, &mut status).await;
                                apply(r, &mut status);
                            }
                            Err(e) => {
                                tracing::error!("route refused: {e}");
                                apply(Outcome::Refused(e), &mut status);
                            }
                        }
                    }
                    _ = tick.next() => diagnostics.publish(clock.now(), vec![status.diagnostic(&diagnostics)]),
                    _ = republish.next() => {
                        if let Some(msg) = &status.in_force {
                            trajectory_pub.publish(msg.clone());
                        }
                    }
                    _ = refresh.next() => {
                        if let Some(c) = &status.check_condition {
                            let mut c = c.clone();
                            c.header.stamp = clock.now();
                            condition_pub.publish(c);
                        }
                    }
                    _ = stop => break,
                }
            } }
        }
        tracing::info!(plans = status.plans, refused = status.refused, "stopped");
        drop((routes, trajectory_pub, condition_pub, diagnostics));
        drop(clock_task);
        usv_node::dds::leave(node, spin_task).await;
    }));
    Ok(())
}
