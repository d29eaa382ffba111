//! The shore post for one vessel, as an engine: `step(input, now) -> outputs`.
//! It keeps the vessel's picture ([`VesselView`]), the link
//! ([`crate::link::Link`]), and runs one operator action at a time: builds
//! the message, waits for the vessel's answer (vessel/command_result) and
//! for the effect (the mode in control/status, the alert's state, the new
//! plan), and reports the outcome. The shell sends, logs and shows.

use crate::link::{Link, ShoreTopic};
use crate::view::{Side, VesselView, mode_name};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{
    AlarmAck, Alert, AlertList, CgState, CommandAuthority, CommandResult, ControlCommand, ControlStatus,
    CurrentEstimate, HeadingOrder, Route, RouteWaypoint, Rudder, RudderOrder, ShoreHeartbeat, TrafficPicture,
    Trajectory, VesselHeartbeat,
};

/// Steering modes an operator can order.
#[derive(Debug, Clone, PartialEq)]
pub enum ModeOrder {
    Stop,
    /// Manual rudder [rad], + starboard.
    Manual {
        rudder_rad: f64,
    },
    /// Heading hold [rad, true]; `None` = the present heading.
    Heading {
        heading_rad: Option<f64>,
    },
    /// Track control; empty id = the plan in force, revision 0 = any.
    Track {
        plan_id: String,
        revision: u32,
    },
}

impl ModeOrder {
    fn code(&self) -> u8 {
        match self {
            ModeOrder::Stop => ControlCommand::MODE_STOP,
            ModeOrder::Manual { .. } => ControlCommand::MODE_MANUAL,
            ModeOrder::Heading { .. } => ControlCommand::MODE_HEADING,
            ModeOrder::Track { .. } => ControlCommand::MODE_TRACK,
        }
    }

    pub fn describe(&self) -> String {
        match self {
            ModeOrder::Stop => "stop".into(),
            ModeOrder::Manual { rudder_rad } => format!("manual rudder {:+.1}°", rudder_rad.to_degrees()),
            ModeOrder::Heading { heading_rad: Some(h) } => format!("heading hold {:05.1}°", h.to_degrees()),
            ModeOrder::Heading { heading_rad: None } => "heading hold on the present heading".into(),
            ModeOrder::Track { plan_id, revision } if plan_id.is_empty() => {
                let _ = revision;
                "track on the plan in force".into()
            }
            ModeOrder::Track { plan_id, revision } => format!("track on plan {plan_id} revision {revision}"),
        }
    }
}

/// One operator action.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    Take,
    Release,
    HandOver(String),
    Accept,
    Mode(ModeOrder),
    Ack(String),
    Silence(String),
    /// A route to plan: its name and waypoints (from a route file).
    Route {
        name: String,
        waypoints: Vec<RouteWaypoint>,
    },
    /// Wait this long [s].
    Wait(f64),
    /// Wait until the post is resynchronised.
    WaitSync,
    /// Wait until the alert is in one of these BAM states (Alert.STATE_*);
    /// empty = any active state.
    WaitAlert {
        id: String,
        states: Vec<u8>,
    },
    /// Wait until the controller is in this mode (ControlStatus.MODE_*).
    WaitMode(u8),
    /// Print the picture once.
    Status,
    /// Steer the traffic monitor's proposed course alteration for this
    /// target (heading hold on the new course): the operator's decision,
    /// resolved against the latest picture when it starts.
    Proposal {
        mmsi: u32,
        side: Side,
    },
}

impl Action {
    pub fn describe(&self) -> String {
        match self {
            Action::Take => "take command".into(),
            Action::Release => "release command".into(),
            Action::HandOver(to) => format!("hand over command to {to}"),
            Action::Accept => "accept command".into(),
            Action::Mode(m) => format!("mode {}", m.describe()),
            Action::Ack(id) => format!("acknowledge {id}"),
            Action::Silence(id) => format!("silence {id}"),
            Action::Route { name, waypoints } => format!("send route {name} ({} waypoints)", waypoints.len()),
            Action::Wait(s) => format!("wait {s} s"),
            Action::WaitSync => "wait until resynchronised".into(),
            Action::WaitAlert { id, .. } => format!("wait for alert {id}"),
            Action::WaitMode(m) => format!("wait for mode {}", mode_name(*m)),
            Action::Status => "status".into(),
            Action::Proposal { mmsi, side } => format!("steer the {} proposal for {mmsi}", side.name()),
        }
    }

    /// Whether the action sends something to the vessel (and so needs the
    /// post resynchronised first).
    fn commands(&self) -> bool {
        !matches!(
            self,
            Action::Wait(_) | Action::WaitSync | Action::WaitAlert { .. } | Action::WaitMode(_) | Action::Status
        )
    }
}

/// What the post is given.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    VesselHeartbeat(Box<VesselHeartbeat>),
    Result(CommandResult),
    Status(Box<ControlStatus>),
    Cg(Box<CgState>),
    Drift(Box<CurrentEstimate>),
    Plan(Box<Trajectory>),
    Alerts(Box<AlertList>),
    Rudder(Rudder),
    RudderOrder(RudderOrder),
    HeadingOrder(HeadingOrder),
    /// The traffic monitor's picture (traffic/targets): shown, its
    /// proposals never sent.
    Traffic(Box<TrafficPicture>),
    /// Start an action (one at a time: a second one while one runs is refused).
    Action(Action),
    /// One heartbeat period.
    Tick,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    Info,
    Warning,
    Alarm,
}

/// What the post returns.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    Heartbeat(ShoreHeartbeat),
    Command(ControlCommand),
    Authority(CommandAuthority),
    Ack(AlarmAck),
    Route(Box<Route>),
    /// For the operator's log.
    Log {
        level: Level,
        text: String,
    },
    /// The action finished: done or failed, and what happened.
    Done {
        ok: bool,
        text: String,
    },
}

#[derive(Debug, Clone, PartialEq)]
enum Stage {
    /// Waiting for the post to be resynchronised before sending.
    Syncing,
    /// Sent on `topic` with `seq`; waiting for the vessel's answer.
    Sent { topic: u8, seq: u32 },
    /// The vessel accepted it; waiting for the effect.
    Accepted { at: Time },
    /// Nothing to send (waits).
    Waiting,
}

#[derive(Debug, Clone, PartialEq)]
struct Running {
    action: Action,
    stage: Stage,
    deadline: Time,
    /// Plan revision before a route was sent.
    plan_before: (String, u32),
}

/// The shore post's engine for one vessel.
#[derive(Debug, Clone)]
pub struct Post {
    pub link: Link,
    pub view: VesselView,
    running: Option<Running>,
    action_timeout_s: f64,
    /// The controller's status from before the present action, so an old
    /// refusal is not taken for the answer.
    status_seq_at_accept: Option<u32>,
    /// Said that the outage outlasted the DDS lease (once per outage).
    lease_warned: bool,
}

/// RustDDS 0.15.1 drops a silent peer after its 50 s participant lease and
/// then never carries data on the old matches again, even when the peer is
/// back (tests/veth_link.rs measured it); only a new participant is served.
const LEASE_WARNING_S: f64 = 45.0;

impl Post {
    /// A post `post_id` watching one vessel; the link is down after
    /// `link_timeout_s` without a vessel heartbeat; an action fails after
    /// `action_timeout_s` without its effect.
    pub fn new(post_id: &str, link_timeout_s: f64, action_timeout_s: f64) -> Post {
        Post {
            link: Link::new(post_id, link_timeout_s),
            view: VesselView::default(),
            running: None,
            action_timeout_s,
            status_seq_at_accept: None,
            lease_warned: false,
        }
    }

    /// How long the next actions may take before they fail [s].
    pub fn set_action_timeout(&mut self, seconds: f64) {
        self.action_timeout_s = seconds;
    }

    pub fn busy(&self) -> bool {
        self.running.is_some()
    }

    pub fn step(&mut self, input: Input, now: Time) -> Vec<Output> {
        let mut out = Vec::new();
        match input {
            Input::VesselHeartbeat(h) => {
                let holder_before = self.link.vessel().map(|v| v.command_holder.clone());
                let mrc_before = self.link.vessel().map(|v| v.minimal_risk_active);
                let h = *h;
                let (holder, mrc, mrc_text) =
                    (h.command_holder.clone(), h.minimal_risk_active, h.minimal_risk_text.clone());
                if self.link.on_vessel_heartbeat(h, now) {
                    out.push(Output::Log { level: Level::Info, text: "link to the vessel up: resynchronising".into() });
                }
                if holder_before.is_some_and(|b| b != holder) {
                    let who = if holder.is_empty() { "nobody".to_owned() } else { holder };
                    out.push(Output::Log { level: Level::Warning, text: format!("command now held by {who}") });
                }
                if mrc_before != Some(mrc) && mrc {
                    out.push(Output::Log {
                        level: Level::Alarm,
                        text: format!("vessel in its minimal risk condition: {mrc_text}"),
                    });
                }
            }
            Input::Result(r) => {
                if r.post_id == self.link.post_id() {
                    self.view.push_result(r.clone());
                    self.on_result(&r, now, &mut out);
                }
            }
            Input::Status(s) => {
                self.link.on_status(now);
                self.view.status = Some(*s);
                self.check_effect(now, &mut out);
            }
            Input::Cg(c) => self.view.on_cg(*c, now),
            Input::Drift(d) => self.view.drift = Some(*d),
            Input::Plan(p) => {
                self.link.on_plan(&p.plan_id, p.revision);
                self.view.plan = Some(*p);
                self.check_effect(now, &mut out);
            }
            Input::Alerts(a) => {
                self.link.on_alerts(a.header.stamp);
                for line in self.view.on_alerts(*a, now) {
                    out.push(Output::Log { level: Level::Warning, text: line });
                }
                self.check_effect(now, &mut out);
            }
            Input::Rudder(r) => self.view.rudder = Some(r),
            Input::RudderOrder(r) => self.view.rudder_order = Some(r),
            Input::HeadingOrder(h) => self.view.heading_order = Some(h),
            Input::Traffic(p) => self.view.on_traffic(*p, now),
            Input::Action(a) => self.start(a, now, &mut out),
            Input::Tick => {
                let (hb, went_down) = self.link.heartbeat(now);
                if went_down {
                    out.push(Output::Log {
                        level: Level::Alarm,
                        text: format!("link to the vessel lost: no heartbeat for {:.0} s", self.link.silent_s(now)),
                    });
                }
                out.push(Output::Heartbeat(hb));
                let silent = self.link.silent_s(now);
                if self.link.vessel().is_some() && silent > LEASE_WARNING_S && !self.lease_warned {
                    self.lease_warned = true;
                    out.push(Output::Log {
                        level: Level::Alarm,
                        text: format!(
                            "no vessel heartbeat for {silent:.0} s: longer than the DDS participant lease (50 s), after \
                             which RustDDS does not resume on its own; restart the shore post once the link is back"
                        ),
                    });
                } else if silent <= LEASE_WARNING_S {
                    self.lease_warned = false;
                }
                self.advance(now, &mut out);
            }
        }
        out
    }

    fn start(&mut self, action: Action, now: Time, out: &mut Vec<Output>) {
        if let Some(r) = &self.running {
            out.push(Output::Done {
                ok: false,
                text: format!("{}: refused, still busy with {}", action.describe(), r.action.describe()),
            });
            return;
        }
        if let Action::Status = action {
            out.push(Output::Done { ok: true, text: self.view.summary(&self.link, now) });
            return;
        }
        let action = match action {
            Action::Proposal { mmsi, side } => match self.view.proposed_heading(mmsi, side, now) {
                Ok((heading_rad, what)) => {
                    out.push(Output::Log {
                        level: Level::Info,
                        text: format!("operator takes the traffic proposal: {what}"),
                    });
                    Action::Mode(ModeOrder::Heading { heading_rad: Some(heading_rad) })
                }
                Err(reason) => {
                    let text = format!("{}: refused here: {reason}", action.describe());
                    out.push(Output::Log { level: Level::Warning, text: text.clone() });
                    out.push(Output::Done { ok: false, text });
                    return;
                }
            },
            other => other,
        };
        let deadline = match action {
            Action::Wait(s) => Time::from_nanos(now.to_nanos() + (s.max(0.0) * 1e9) as i64),
            _ => Time::from_nanos(now.to_nanos() + (self.action_timeout_s * 1e9) as i64),
        };
        let stage = if action.commands() { Stage::Syncing } else { Stage::Waiting };
        if action.commands() {
            out.push(Output::Log { level: Level::Info, text: format!("operator action: {}", action.describe()) });
        }
        let plan_before = self.view.plan.as_ref().map_or((String::new(), 0), |p| (p.plan_id.clone(), p.revision));
        self.running = Some(Running { action, stage, deadline, plan_before });
        self.advance(now, out);
    }

    fn finish(&mut self, ok: bool, text: String, out: &mut Vec<Output>) {
        if let Some(r) = self.running.take() {
            let text = format!("{}: {text}", r.action.describe());
            out.push(Output::Log { level: if ok { Level::Info } else { Level::Warning }, text: text.clone() });
            out.push(Output::Done { ok, text });
        }
    }

    /// Moves the running action on: sends once resynchronised, completes
    /// waits, times out.
    fn advance(&mut self, now: Time, out: &mut Vec<Output>) {
        let Some(r) = &self.running else { return };
        if r.stage == Stage::Syncing && self.link.synchronised(now) {
            let action = r.action.clone();
            self.send(&action, now, out);
            return;
        }
        self.check_effect(now, out);
        let Some(r) = &self.running else { return };
        if now.to_nanos() >= r.deadline.to_nanos() {
            match (&r.action, &r.stage) {
                (Action::Wait(_), _) => self.finish(true, "done".into(), out),
                (_, Stage::Syncing) => {
                    let missing = self.link.missing(now).join(", ");
                    self.finish(false, format!("not sent: not resynchronised (missing {missing})"), out);
                }
                (_, Stage::Sent { .. }) => self.finish(false, "no answer from the vessel".into(), out),
                (_, Stage::Accepted { .. }) => {
                    self.finish(false, "accepted by the vessel, but no effect seen in time".into(), out)
                }
                (_, Stage::Waiting) => self.finish(false, "timed out".into(), out),
            }
        }
    }

    fn send(&mut self, action: &Action, now: Time, out: &mut Vec<Output>) {
        let post = self.link.post_id().to_owned();
        let header = Header::new(now, "");
        let (topic, seq) = match action {
            Action::Take | Action::Release | Action::HandOver(_) | Action::Accept => {
                let seq = self.link.next_seq(ShoreTopic::Authority);
                let (code, to) = match action {
                    Action::Take => (CommandAuthority::ACTION_TAKE, String::new()),
                    Action::Release => (CommandAuthority::ACTION_RELEASE, String::new()),
                    Action::HandOver(to) => (CommandAuthority::ACTION_HAND_OVER, to.clone()),
                    _ => (CommandAuthority::ACTION_ACCEPT, String::new()),
                };
                out.push(Output::Authority(CommandAuthority {
                    header,
                    post_id: post,
                    seq,
                    action: code,
                    to_post_id: to,
                }));
                (CommandResult::TOPIC_AUTHORITY, seq)
            }
            Action::Mode(m) => {
                let seq = self.link.next_seq(ShoreTopic::Command);
                let (heading_rad, rudder_rad, plan_id, plan_revision) = match m {
                    ModeOrder::Stop => (f64::NAN, 0.0, String::new(), 0),
                    ModeOrder::Manual { rudder_rad } => (f64::NAN, *rudder_rad, String::new(), 0),
                    ModeOrder::Heading { heading_rad } => (heading_rad.unwrap_or(f64::NAN), 0.0, String::new(), 0),
                    ModeOrder::Track { plan_id, revision } => (f64::NAN, 0.0, plan_id.clone(), *revision),
                };
                out.push(Output::Command(ControlCommand {
                    header,
                    post_id: post,
                    seq,
                    mode: m.code(),
                    heading_rad,
                    rudder_rad,
                    plan_id,
                    plan_revision,
                }));
                (CommandResult::TOPIC_COMMAND, seq)
            }
            Action::Ack(id) | Action::Silence(id) => {
                let seq = self.link.next_seq(ShoreTopic::AlarmAck);
                let code = if matches!(action, Action::Ack(_)) {
                    AlarmAck::ACTION_ACKNOWLEDGE
                } else {
                    AlarmAck::ACTION_SILENCE
                };
                out.push(Output::Ack(AlarmAck { header, alert_id: id.clone(), by: post, seq, action: code }));
                (CommandResult::TOPIC_ALARM_ACK, seq)
            }
            Action::Route { name, waypoints } => {
                let seq = self.link.next_seq(ShoreTopic::Route);
                out.push(Output::Route(Box::new(Route {
                    header,
                    route_name: name.clone(),
                    source: post,
                    seq,
                    waypoints: waypoints.clone(),
                })));
                (CommandResult::TOPIC_ROUTE, seq)
            }
            _ => return,
        };
        if let Some(r) = &mut self.running {
            r.stage = Stage::Sent { topic, seq };
        }
    }

    fn on_result(&mut self, res: &CommandResult, now: Time, out: &mut Vec<Output>) {
        let Some(r) = &mut self.running else { return };
        let Stage::Sent { topic, seq } = r.stage else { return };
        if res.topic != topic || res.seq != seq {
            return;
        }
        if !res.accepted {
            return self.finish(false, format!("refused by the vessel: {}", res.reason), out);
        }
        match r.action {
            Action::Take | Action::Release | Action::HandOver(_) | Action::Accept => {
                self.finish(true, res.reason.clone(), out)
            }
            _ => {
                r.stage = Stage::Accepted { at: now };
                self.status_seq_at_accept = self.view.status.as_ref().map(|s| s.seq);
                self.check_effect(now, out);
            }
        }
    }

    /// Completes an accepted command when its effect shows, and the waits.
    fn check_effect(&mut self, now: Time, out: &mut Vec<Output>) {
        let Some(r) = &self.running else { return };
        let me = self.link.post_id();
        let verdict: Option<(bool, String)> = match (&r.action, &r.stage) {
            (Action::Mode(m), Stage::Accepted { .. }) => self.view.status.as_ref().and_then(|s| {
                // Only a status sent after the command was accepted answers it
                // (the controller reports once a second and at every change).
                let fresh = self.status_seq_at_accept.is_none_or(|before| s.seq != before);
                if fresh && s.mode == m.code() && s.commanded_by == me && s.mode_reason.is_empty() {
                    Some((true, self.view.mode_line()))
                } else if fresh && s.mode_reason.starts_with(&format!("{} refused", mode_name(m.code()))) {
                    Some((
                        false,
                        format!("refused by the track controller: {} (still in {})", s.mode_reason, mode_name(s.mode)),
                    ))
                } else {
                    None
                }
            }),
            (Action::Ack(id) | Action::Silence(id), Stage::Accepted { at }) => {
                let silence = matches!(r.action, Action::Silence(_));
                // A rectified alert leaves the list when acknowledged.
                let gone =
                    self.view.alert(id).is_none() && self.view.alerts_at.is_some_and(|t| t.to_nanos() >= at.to_nanos());
                if gone && !silence {
                    Some((true, format!("{id} acknowledged: rectified, out of the list")))
                } else {
                    self.view.alert(id).and_then(|a| {
                        let done = if silence {
                            a.state == Alert::STATE_ACTIVE_SILENCED
                        } else {
                            a.state == Alert::STATE_ACTIVE_ACKNOWLEDGED || a.state == Alert::STATE_NORMAL
                        };
                        done.then(|| (true, format!("{id} is {}: {}", crate::view::state_name(a.state), a.text)))
                    })
                }
            }
            (Action::Route { .. }, Stage::Accepted { .. }) => self.view.plan.as_ref().and_then(|p| {
                ((p.plan_id.clone(), p.revision) != r.plan_before)
                    .then(|| (true, format!("planned: {} revision {}", p.plan_id, p.revision)))
            }),
            (Action::WaitSync, _) => self.link.synchronised(now).then(|| (true, "resynchronised".to_owned())),
            (Action::WaitAlert { id, states }, _) => self.view.alert(id).and_then(|a| {
                let hit = if states.is_empty() {
                    matches!(
                        a.state,
                        Alert::STATE_ACTIVE_UNACKNOWLEDGED
                            | Alert::STATE_ACTIVE_SILENCED
                            | Alert::STATE_ACTIVE_ACKNOWLEDGED
                    )
                } else {
                    states.contains(&a.state)
                };
                hit.then(|| (true, format!("{id} is {}: {}", crate::view::state_name(a.state), a.text)))
            }),
            (Action::WaitMode(m), _) => {
                self.view.status.as_ref().and_then(|s| (s.mode == *m).then(|| (true, self.view.mode_line())))
            }
            _ => None,
        };
        if let Some((ok, text)) = verdict {
            self.finish(ok, text, out);
        }
    }
}
