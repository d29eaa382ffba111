//! `shore-post`: the operator's station on the shore network. Watches one or
//! more vessels (by namespace), keeps a heartbeat to each, and sends the
//! operator's actions — each confirmed by the vessel and logged.
//!
//!   shore-post --post-id Odesa-1                      live view (terminal UI; plain text when not a terminal)
//!   shore-post --post-id Odesa-1 --exec 'take; mode heading 270'
//!   shore-post --post-id Odesa-1 --exec 'take; mode track' --stay --plain 10
//!
//! Exit status of `--exec`: 0 = every action done, 1 = one refused or
//! failed (the rest are not run), 2 = the script does not parse or a file
//! cannot be read.

use clap::Parser;
use futures::{FutureExt, StreamExt};
use shore_post::post::{Action, Input, Level, Output, Post};
use shore_post::script::{self, Step};
use shore_post::tui::{Tui, UiEvent};
use std::collections::VecDeque;
use std::path::Path;
use std::time::Duration;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::topics;
use usv_msgs::usv::{AlarmAck, CommandAuthority, ControlCommand, Route, ShoreHeartbeat};
use usv_node::NodeHandle;
use usv_node::dds::TopicPublisher;

const NODE_NAME: &str = "shore_post";

#[derive(Parser)]
#[command(name = "shore-post", about = "Shore control post: watch vessels, acknowledge alerts, command over DDS")]
struct Args {
    #[command(flatten)]
    common: usv_node::CommonArgs,
    /// This post's id: shown in the vessel's status and alert list, and the
    /// name command authority is given to.
    #[arg(long, default_value = "shore-post")]
    post_id: String,
    /// Vessels to watch (namespaces; repeatable). Default: --namespace.
    #[arg(long = "vessel", value_name = "NAMESPACE")]
    vessels: Vec<String>,
    /// Run these commands (see `script` in the crate docs; `;`-separated) and exit.
    #[arg(long)]
    exec: Option<String>,
    /// As --exec, from a file.
    #[arg(long, value_name = "FILE", conflicts_with = "exec")]
    exec_file: Option<std::path::PathBuf>,
    /// After --exec, keep running (heartbeats, view) until stopped.
    #[arg(long)]
    stay: bool,
    /// Plain text view every N seconds instead of the terminal UI (0 = no view).
    #[arg(long, value_name = "SECONDS")]
    plain: Option<f64>,
    /// Heartbeat period [s].
    #[arg(long, default_value_t = 1.0)]
    heartbeat_period: f64,
    /// The link is down after this long without a vessel heartbeat [s].
    #[arg(long, default_value_t = 10.0)]
    link_timeout: f64,
    /// An action fails after this long without the vessel's answer and its effect [s].
    #[arg(long, default_value_t = 20.0)]
    action_timeout: f64,
    /// With the terminal UI the log goes to this file (the screen is the UI's).
    #[arg(long, value_name = "FILE", default_value = "shore-post.log")]
    log_file: std::path::PathBuf,
}

/// The terminal UI when no script is given, no plain view asked for, and
/// standard output is a terminal.
fn wants_tui(args: &Args) -> bool {
    use std::io::IsTerminal;
    args.exec.is_none() && args.exec_file.is_none() && args.plain.is_none() && std::io::stdout().is_terminal()
}

/// What the post publishes to one vessel.
struct Outs {
    heartbeat: TopicPublisher<ShoreHeartbeat>,
    command: TopicPublisher<ControlCommand>,
    authority: TopicPublisher<CommandAuthority>,
    ack: TopicPublisher<AlarmAck>,
    route: TopicPublisher<Route>,
}

fn main() {
    let args = Args::parse();
    if wants_tui(&args)
        && let Err(e) = usv_node::logging::init_to_file(NODE_NAME, &args.log_file)
    {
        eprintln!("shore-post: log file {}: {e}", args.log_file.display());
        std::process::exit(2);
    }
    let code = std::cell::Cell::new(0);
    usv_node::main_of(NODE_NAME, || {
        let c = run(&args)?;
        code.set(c);
        Ok(())
    });
    std::process::exit(code.get());
}

fn check_args(args: &Args) -> Result<(), String> {
    let positive = |name: &str, v: f64, max: f64| {
        if v.is_finite() && v > 0.0 && v <= max { Ok(()) } else { Err(format!("--{name} {v}: must be in (0, {max}]")) }
    };
    positive("heartbeat-period", args.heartbeat_period, 10.0)?;
    positive("link-timeout", args.link_timeout, 600.0)?;
    positive("action-timeout", args.action_timeout, 3600.0)?;
    if args.post_id.trim().is_empty() || args.post_id.chars().count() > 64 {
        return Err("--post-id: 1 to 64 characters".into());
    }
    Ok(())
}

/// The route file as waypoints for Route, by the planner's own readers.
fn route_of(path: &Path) -> Result<Action, String> {
    let route = planner_engine::load_route(path).map_err(|e| e.to_string())?;
    Ok(Action::Route { name: route.name.clone(), waypoints: planner_engine::wire::route_to_waypoints(&route) })
}

fn run(args: &Args) -> Result<i32, usv_node::StartError> {
    let other = usv_node::StartError::Other;
    check_args(args).map_err(other)?;
    let subscribes = [
        topics::VESSEL_HEARTBEAT.info(),
        topics::VESSEL_COMMAND_RESULT.info(),
        topics::CONTROL_STATUS.info(),
        topics::NAV_CG.info(),
        topics::NAV_DRIFT.info(),
        topics::PLAN_TRAJECTORY.info(),
        topics::ALARMS_STATE.info(),
        topics::SENSORS_RUDDER.info(),
        topics::CONTROL_RUDDER_ORDER.info(),
        topics::CONTROL_HEADING_ORDER.info(),
        topics::TRAFFIC_TARGETS.info(),
    ];
    let publishes = [
        topics::SHORE_HEARTBEAT.info(),
        topics::SHORE_COMMAND.info(),
        topics::SHORE_AUTHORITY.info(),
        topics::SHORE_ALARM_ACK.info(),
        topics::SHORE_ROUTE.info(),
    ];
    if args.common.interface {
        print!("{}", usv_node::cli::interface_text(NODE_NAME, &subscribes, &publishes));
        return Ok(0);
    }
    let script = match (&args.exec, &args.exec_file) {
        (Some(s), _) => Some(s.clone()),
        (None, Some(f)) => {
            Some(std::fs::read_to_string(f).map_err(|e| other(format!("--exec-file {}: {e}", f.display())))?)
        }
        (None, None) => None,
    };
    let steps: VecDeque<Step> = match &script {
        Some(s) => match script::parse(s) {
            Ok(steps) => steps.into(),
            Err(e) => {
                eprintln!("shore-post: {e}");
                return Ok(2);
            }
        },
        None => VecDeque::new(),
    };
    let scripted = script.is_some();
    let vessels: Vec<String> =
        if args.vessels.is_empty() { vec![args.common.namespace.clone()] } else { args.vessels.clone() };
    let plain_period = match (args.plain, scripted) {
        (Some(p), _) => p,
        (None, true) => 0.0,
        // Without a terminal there is no one to draw for: plain lines every 10 s.
        (None, false) => 10.0,
    };
    if !plain_period.is_finite() || plain_period < 0.0 {
        return Err(other(format!("--plain {plain_period}: seconds, ≥ 0")));
    }

    // A post is not a node of the vessel: its identity in the keystore is its post id.
    let first = NodeHandle::new_in_enclave(
        NODE_NAME,
        &usv_node::CommonArgs { namespace: vessels[0].clone(), ..args.common.clone() },
        &format!("/shore/{}", args.post_id),
    )?;
    let mut nodes = vec![first];
    for ns in &vessels[1..] {
        let n = nodes[0].sibling(ns)?;
        nodes.push(n);
    }
    let (clock, clock_feed) = nodes[0].clock(&args.common)?;
    let executor = smol::Executor::new();
    let (tx, rx) = smol::channel::unbounded::<(usize, Input)>();
    let mut outs = Vec::new();
    let mut tasks = Vec::new();
    for (i, node) in nodes.iter_mut().enumerate() {
        outs.push(Outs {
            heartbeat: node.publisher(&topics::SHORE_HEARTBEAT)?,
            command: node.publisher(&topics::SHORE_COMMAND)?,
            authority: node.publisher(&topics::SHORE_AUTHORITY)?,
            ack: node.publisher(&topics::SHORE_ALARM_ACK)?,
            route: node.publisher(&topics::SHORE_ROUTE)?,
        });
        macro_rules! feed {
            ($topic:expr, $wrap:expr) => {{
                let sub = node.subscription(&$topic)?;
                let tx = tx.clone();
                tasks.push(executor.spawn(async move {
                    let mut s = sub.stream();
                    while let Some(m) = s.next().await {
                        if tx.send((i, $wrap(m))).await.is_err() {
                            break;
                        }
                    }
                }));
            }};
        }
        feed!(topics::VESSEL_HEARTBEAT, |m| Input::VesselHeartbeat(Box::new(m)));
        feed!(topics::VESSEL_COMMAND_RESULT, Input::Result);
        feed!(topics::CONTROL_STATUS, |m| Input::Status(Box::new(m)));
        feed!(topics::NAV_CG, |m| Input::Cg(Box::new(m)));
        feed!(topics::NAV_DRIFT, |m| Input::Drift(Box::new(m)));
        feed!(topics::PLAN_TRAJECTORY, |m| Input::Plan(Box::new(m)));
        feed!(topics::ALARMS_STATE, |m| Input::Alerts(Box::new(m)));
        feed!(topics::SENSORS_RUDDER, Input::Rudder);
        feed!(topics::CONTROL_RUDDER_ORDER, Input::RudderOrder);
        feed!(topics::CONTROL_HEADING_ORDER, Input::HeadingOrder);
        feed!(topics::TRAFFIC_TARGETS, |m| Input::Traffic(Box::new(m)));
    }
    drop(tx);
    let mut spinners = Vec::new();
    for node in nodes.iter_mut() {
        spinners.push(executor.spawn(node.spinner()?));
    }
    let clock_task = clock_feed.map(|feed| executor.spawn(feed));
    let mut posts: Vec<Post> =
        vessels.iter().map(|_| Post::new(&args.post_id, args.link_timeout, args.action_timeout)).collect();
    tracing::info!(post = %args.post_id, vessels = ?vessels, "shore post up");
    let (mut tui, ui_events) = if wants_tui(args) {
        match Tui::start(vessels.clone()) {
            Ok((t, rx)) => (Some(t), Some(rx)),
            Err(e) => {
                tracing::warn!("no terminal UI ({e}): plain view every {plain_period} s");
                (None, None)
            }
        }
    } else {
        (None, None)
    };
    // The screen is the UI's: no plain lines over it.
    let plain_period = if tui.is_some() { 0.0 } else { plain_period };

    let heartbeat_period = Duration::from_secs_f64(args.heartbeat_period);
    let stay = args.stay || !scripted;
    let mut runner =
        Runner { steps, target: 0, retry: None, code: 0, interactive: tui.is_some(), log: VecDeque::new() };
    smol::block_on(executor.run(async {
        let mut rx = Box::pin(rx).fuse();
        let mut tick = StreamExt::fuse(clock.interval(heartbeat_period));
        let view_period = Duration::from_secs_f64(if plain_period > 0.0 { plain_period } else { 3600.0 });
        let mut view = StreamExt::fuse(clock.interval(view_period));
        let mut stop = Box::pin(usv_node::shutdown::signal().fuse());
        let mut ui_events = match ui_events {
            Some(rx) => Box::pin(rx).left_stream(),
            None => Box::pin(futures::stream::pending::<UiEvent>()).right_stream(),
        }
        .fuse();
        // The screen is redrawn on real time, whatever the clock.
        let mut redraw = StreamExt::fuse(smol::Timer::interval(Duration::from_millis(250)));
        loop {
            futures::select! {
                ev = ui_events.next() => match ev {
                    Some(UiEvent::Command { vessel, text }) => match script::parse(&text) {
                        Ok(steps) => {
                            runner.log_line(format!("> {}: {text}", vessels.get(vessel).map_or("?", String::as_str)));
                            if let Some(ns) = vessels.get(vessel) {
                                runner.steps.push_back(Step::Vessel(ns.clone()));
                            }
                            runner.steps.extend(steps);
                        }
                        Err(e) => runner.log_line(format!("not sent: {e}")),
                    },
                    Some(UiEvent::Quit) | None => break,
                },
                _ = redraw.next() => {
                    if let Some(t) = &mut tui
                        && let Err(e) = t.draw(&posts, clock.now(), &runner.log)
                    {
                        tracing::error!("terminal UI: {e}");
                        break;
                    }
                    continue;
                }
                m = rx.next() => match m {
                    Some((idx, input)) => {
                        if clock.is_running() {
                            let outputs = posts[idx].step(input, clock.now());
                            let done = runner.handle(outputs, &outs[idx], &vessels[idx]);
                            runner.outcome(idx, done, &vessels, clock.now());
                        }
                    }
                    None => break,
                },
                _ = tick.next() => {
                    // Every post ticks: heartbeats to every vessel.
                    if clock.is_running() {
                        for (i, post) in posts.iter_mut().enumerate() {
                            let done = runner.handle(post.step(Input::Tick, clock.now()), &outs[i], &vessels[i]);
                            runner.outcome(i, done, &vessels, clock.now());
                        }
                    }
                }
                _ = view.next() => {
                    if plain_period > 0.0 && clock.is_running() {
                        for (i, p) in posts.iter().enumerate() {
                            println!("== {} ({})\n{}", vessels[i], args.post_id, p.view.summary(&p.link, clock.now()));
                        }
                    }
                }
                _ = stop => break,
            }
            if !clock.is_running() {
                continue;
            }
            runner.next(&mut posts, &outs, &vessels, clock.now());
            if scripted
                && (runner.code != 0 || (runner.finished() && !posts[runner.target].busy()))
                && (!stay || runner.code != 0)
            {
                break;
            }
        }
        drop(tasks);
    }));
    if let Some(t) = tui {
        t.stop();
    }
    let code = runner.code;
    drop(outs);
    drop(clock_task);
    for (node, spinner) in nodes.into_iter().zip(spinners) {
        smol::block_on(usv_node::dds::leave(node, spinner));
    }
    Ok(code)
}

/// The script: steps left, the vessel they go to, a retried action.
struct Runner {
    steps: VecDeque<Step>,
    target: usize,
    /// The action being retried, until when, and when to try it next.
    retry: Option<(Action, Time, Option<Time>)>,
    code: i32,
    /// At the UI: a failed action is reported and the operator goes on;
    /// outcomes and the operator log go to `log` (the UI's log panel), not stdout.
    interactive: bool,
    log: VecDeque<String>,
}

impl Runner {
    fn log_line(&mut self, line: String) {
        self.log.push_back(line);
        while self.log.len() > 500 {
            self.log.pop_front();
        }
    }

    /// Publishes what the post sends and logs; returns the outcome of the
    /// action that finished, if one did.
    fn handle(&mut self, outputs: Vec<Output>, out: &Outs, vessel: &str) -> Option<(bool, String)> {
        let mut done = None;
        for o in outputs {
            match o {
                Output::Heartbeat(h) => out.heartbeat.publish(h),
                Output::Command(c) => out.command.publish(c),
                Output::Authority(a) => out.authority.publish(a),
                Output::Ack(a) => out.ack.publish(a),
                Output::Route(r) => out.route.publish(*r),
                Output::Log { level, text } => {
                    match level {
                        Level::Info => tracing::info!(target: "operator", vessel, "{text}"),
                        Level::Warning => tracing::warn!(target: "operator", vessel, "{text}"),
                        Level::Alarm => tracing::error!(target: "operator", vessel, "{text}"),
                    }
                    if self.interactive {
                        self.log_line(format!("{vessel}: {text}"));
                    }
                }
                Output::Done { ok, text } => done = Some((ok, text)),
            }
        }
        done
    }

    fn finished(&self) -> bool {
        self.steps.is_empty() && self.retry.is_none()
    }

    /// The outcome of an action of vessel `idx`: printed, or retried.
    fn outcome(&mut self, idx: usize, done: Option<(bool, String)>, vessels: &[String], now: Time) {
        let Some((ok, text)) = done else { return };
        if let Some((_, until, next)) = &mut self.retry
            && idx == self.target
        {
            if !ok && now.to_nanos() < until.to_nanos() {
                tracing::info!(target: "operator", "{text}: trying again");
                *next = Some(Time::from_nanos(now.to_nanos() + 1_000_000_000));
                return;
            }
            self.retry = None;
        }
        let line = format!("{}: {}: {text}", vessels[idx], if ok { "ok" } else { "FAILED" });
        if self.interactive {
            self.log_line(line);
        } else {
            println!("{line}");
            if !ok {
                self.code = 1;
            }
        }
    }

    /// Starts the next step once the target's post is free.
    fn next(&mut self, posts: &mut [Post], outs: &[Outs], vessels: &[String], now: Time) {
        while self.code == 0 && !posts[self.target].busy() {
            let action = match &mut self.retry {
                Some((action, _, next)) => match next {
                    Some(at) if now.to_nanos() >= at.to_nanos() => {
                        *next = None;
                        action.clone()
                    }
                    _ => return,
                },
                None => match self.steps.pop_front() {
                    None => return,
                    Some(Step::Vessel(ns)) => {
                        match vessels.iter().position(|v| *v == ns) {
                            Some(i) => self.target = i,
                            None => {
                                eprintln!("shore-post: vessel {ns} is not watched (--vessel)");
                                self.code = 2;
                            }
                        }
                        continue;
                    }
                    Some(Step::RouteFile(f)) => match route_of(&f) {
                        Ok(a) => a,
                        Err(e) => {
                            eprintln!("shore-post: route {}: {e}", f.display());
                            self.code = 2;
                            continue;
                        }
                    },
                    Some(Step::Timeout(s)) => {
                        for p in posts.iter_mut() {
                            p.set_action_timeout(s);
                        }
                        continue;
                    }
                    Some(Step::Retry { seconds, action }) => {
                        let until = Time::from_nanos(now.to_nanos() + (seconds * 1e9) as i64);
                        self.retry = Some((action.clone(), until, None));
                        action
                    }
                    Some(Step::Action(a)) => a,
                },
            };
            let t = self.target;
            let done = self.handle(posts[t].step(Input::Action(action), now), &outs[t], &vessels[t]);
            self.outcome(t, done, vessels, now);
        }
    }
}
