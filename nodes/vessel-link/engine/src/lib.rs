//! The vessel side of the shore link, as an engine: `step(input, now) -> outputs`.
//!
//! Every command that reaches the vessel from shore passes here first
//! (shore/command, shore/authority, shore/alarm_ack, shore/route); only what
//! is accepted goes on to the nodes that obey it (control/command,
//! alarms/ack, plan/route), and every command gets its answer on
//! vessel/command_result. A command is obeyed only when all of these hold:
//!
//! 1. it names a post, and its `seq` is above the last one accepted from that
//!    post on that topic — a replayed or reordered frame is refused (a
//!    restarted post, seen as its heartbeat counter starting again, starts a
//!    new sequence);
//! 2. it is fresh: stamped at most `max_command_age_s` ago on the vessel's
//!    clock, and not more than `max_clock_skew_s` ahead of it — an old frame
//!    delivered late (a DDS writer repairing its history after a link
//!    outage does exactly that) must not steer the ship;
//! 3. the post is alive (its heartbeats come within `link_timeout_s`);
//! 4. it holds command (shore/authority decides who: one post at a time,
//!    taken when nobody holds it or the holder's link is lost, otherwise
//!    only by an explicit handover that the receiving post accepts);
//! 5. the post is resynchronised: its last heartbeat says it holds the plan
//!    revision and the alert list that the vessel heartbeat it echoes
//!    declared, received after the link last came back.
//!
//! When the heartbeats of the post in command stop for `link_timeout_s` the
//! link is lost: the vessel raises `link_lost` (an alert condition for the
//! alert list) and enters its minimal risk condition by commanding the
//! track controller itself (post id [`MRC_POST`]); it stays in it after the
//! link returns until the post in command, resynchronised, commands again.
//!
//! Round trip and loss are measured without synchronised clocks: each side
//! echoes the newest heartbeat of the other with the time it held it, so
//! round trip = now − echoed stamp − hold, on one clock.

pub mod params;

pub use params::{MinimalRiskCondition, Params, ParamsError};

use std::collections::{BTreeMap, VecDeque};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{
    AlarmAck, Alert, AlertCondition, CommandAuthority, CommandResult, ControlCommand, ControlStatus, LinkPeer, Route,
    ShoreHeartbeat, VesselHeartbeat,
};

/// The post id of the vessel's own commands in its minimal risk condition.
pub const MRC_POST: &str = "vessel-link (minimal risk)";
/// Id of the link-loss alert condition.
pub const LINK_LOST_ID: &str = "link_lost";
const SOURCE: &str = "vessel_link";
/// Vessel heartbeats remembered, to judge what a post echoing one of them holds.
const DECLARED_KEPT: usize = 120;
/// Posts remembered; a flood of made-up post ids must not grow memory without bound.
const MAX_PEERS: usize = 64;
/// Post ids are cut to this many characters in logs and messages.
const MAX_ID_CHARS: usize = 64;

/// What the engine is given.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    ShoreHeartbeat(ShoreHeartbeat),
    Command(ControlCommand),
    Authority(CommandAuthority),
    Ack(AlarmAck),
    Route(Box<Route>),
    /// The track controller's state (control/status).
    Status(Box<ControlStatus>),
    /// The plan in force (from plan/trajectory: only its id and revision matter here).
    Plan {
        plan_id: String,
        revision: u32,
    },
    /// The alert list's time of last change (AlertList.header.stamp).
    Alerts {
        stamp: Time,
    },
    /// One heartbeat period.
    Tick,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    Info,
    Warning,
    Alarm,
}

/// What the engine returns.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    Heartbeat(Box<VesselHeartbeat>),
    /// To the track controller (control/command).
    Command(ControlCommand),
    /// To the alert list (alarms/ack).
    Ack(AlarmAck),
    /// To the planner (plan/route).
    Route(Box<Route>),
    /// The answer to a shore command (vessel/command_result).
    Result(CommandResult),
    /// To the alert list (alarms/conditions).
    Condition(AlertCondition),
    /// For the log.
    Event {
        level: Level,
        text: String,
    },
}

/// Why a command was refused, for the diagnostics' counters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Refusal {
    Malformed,
    OutOfSequence,
    Stale,
    FutureStamp,
    NoHeartbeat,
    NotInCommand,
    NotResynchronised,
    Authority,
}

impl Refusal {
    pub const ALL: [Refusal; 8] = [
        Refusal::Malformed,
        Refusal::OutOfSequence,
        Refusal::Stale,
        Refusal::FutureStamp,
        Refusal::NoHeartbeat,
        Refusal::NotInCommand,
        Refusal::NotResynchronised,
        Refusal::Authority,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Refusal::Malformed => "malformed",
            Refusal::OutOfSequence => "out_of_sequence",
            Refusal::Stale => "stale",
            Refusal::FutureStamp => "future_stamp",
            Refusal::NoHeartbeat => "no_heartbeat",
            Refusal::NotInCommand => "not_in_command",
            Refusal::NotResynchronised => "not_resynchronised",
            Refusal::Authority => "authority",
        }
    }
}

/// One shore frame being judged: its topic, post and seq.
#[derive(Debug, Clone, Copy)]
struct Frame<'a> {
    topic: Topic,
    post: &'a str,
    seq: u32,
}

/// Which shore topic a command came on; indexes the per-post sequences.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Topic {
    Command,
    Authority,
    Ack,
    Route,
}

impl Topic {
    fn index(self) -> usize {
        match self {
            Topic::Command => 0,
            Topic::Authority => 1,
            Topic::Ack => 2,
            Topic::Route => 3,
        }
    }

    fn code(self) -> u8 {
        match self {
            Topic::Command => CommandResult::TOPIC_COMMAND,
            Topic::Authority => CommandResult::TOPIC_AUTHORITY,
            Topic::Ack => CommandResult::TOPIC_ALARM_ACK,
            Topic::Route => CommandResult::TOPIC_ROUTE,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Topic::Command => "command",
            Topic::Authority => "authority",
            Topic::Ack => "alarm ack",
            Topic::Route => "route",
        }
    }
}

#[derive(Debug, Clone)]
struct Peer {
    last: ShoreHeartbeat,
    received_at: Time,
    /// (received at, seq) of the heartbeats within the loss window.
    window: VecDeque<(Time, u32)>,
    round_trip_s: f64,
    /// Highest seq accepted per topic (Topic::index).
    accepted: [u32; 4],
    alive: bool,
}

impl Peer {
    fn loss_ratio(&self) -> f64 {
        let (Some(first), Some(last)) = (self.window.front(), self.window.back()) else { return 0.0 };
        let span = f64::from(last.1.saturating_sub(first.1)) + 1.0;
        (1.0 - self.window.len() as f64 / span).clamp(0.0, 1.0)
    }
}

/// What one vessel heartbeat declared a post must hold.
#[derive(Debug, Clone, PartialEq)]
struct Declared {
    seq: u32,
    stamp: Time,
    plan_id: String,
    plan_revision: u32,
    alerts_stamp: Time,
}

#[derive(Debug, Clone, PartialEq)]
enum MrcPhase {
    /// Following the plan until the controller reports a waypoint index above this.
    ContinuingPast {
        waypoint_index: u32,
    },
    Holding,
}

#[derive(Debug, Clone, PartialEq)]
struct Mrc {
    phase: MrcPhase,
    text: String,
}

/// The vessel side of the shore link.
#[derive(Debug, Clone)]
pub struct Engine {
    params: Params,
    peers: BTreeMap<String, Peer>,
    holder: Option<String>,
    handover: Option<(String, Time)>,
    status: Option<ControlStatus>,
    plan: (String, u32),
    alerts_stamp: Time,
    declared: VecDeque<Declared>,
    heartbeat_seq: u32,
    own_seq: u32,
    link_lost: bool,
    condition_sent: Option<Time>,
    mrc: Option<Mrc>,
    refusals: BTreeMap<Refusal, u64>,
}

fn cut(s: &str) -> String {
    s.chars().take(MAX_ID_CHARS).collect()
}

fn time_ok(t: Time) -> bool {
    t.nanosec < 1_000_000_000
}

impl Engine {
    pub fn new(params: Params) -> Result<Engine, ParamsError> {
        params.validate()?;
        Ok(Engine {
            params,
            peers: BTreeMap::new(),
            holder: None,
            handover: None,
            status: None,
            plan: (String::new(), 0),
            alerts_stamp: Time::default(),
            declared: VecDeque::new(),
            heartbeat_seq: 0,
            own_seq: 0,
            link_lost: false,
            condition_sent: None,
            mrc: None,
            refusals: BTreeMap::new(),
        })
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The post in command, if any.
    pub fn holder(&self) -> Option<&str> {
        self.holder.as_deref()
    }

    pub fn link_lost(&self) -> bool {
        self.link_lost
    }

    pub fn in_minimal_risk(&self) -> bool {
        self.mrc.is_some()
    }

    /// Commands refused since start, by reason.
    pub fn refusals(&self) -> &BTreeMap<Refusal, u64> {
        &self.refusals
    }

    pub fn peer_count(&self) -> usize {
        self.peers.len()
    }

    pub fn step(&mut self, input: Input, now: Time) -> Vec<Output> {
        let mut out = Vec::new();
        match input {
            Input::ShoreHeartbeat(h) => self.heartbeat_in(h, now, &mut out),
            Input::Command(c) => self.command(c, now, &mut out),
            Input::Authority(a) => self.authority(a, now, &mut out),
            Input::Ack(a) => self.ack(a, now, &mut out),
            Input::Route(r) => self.route(*r, now, &mut out),
            Input::Status(s) => {
                self.status = Some(*s);
                self.follow_mrc(now, &mut out);
            }
            Input::Plan { plan_id, revision } => self.plan = (plan_id, revision),
            Input::Alerts { stamp } => {
                if time_ok(stamp) {
                    self.alerts_stamp = stamp;
                }
            }
            Input::Tick => self.tick(now, &mut out),
        }
        out
    }

    // -- heartbeats -----------------------------------------------------------

    fn heartbeat_in(&mut self, h: ShoreHeartbeat, now: Time, out: &mut Vec<Output>) {
        if h.post_id.is_empty() || !time_ok(h.header.stamp) || !time_ok(h.echo_stamp) {
            out.push(Output::Event {
                level: Level::Warning,
                text: "heartbeat without a post id or with a bad stamp: ignored".into(),
            });
            return;
        }
        let id = cut(&h.post_id);
        if !self.peers.contains_key(&id) && self.peers.len() >= MAX_PEERS {
            out.push(Output::Event {
                level: Level::Warning,
                text: format!("heartbeat from a {}th post {id}: ignored (at most {MAX_PEERS} posts)", MAX_PEERS + 1),
            });
            return;
        }
        let window_s = self.params.loss_window_s;
        let rtt = self.round_trip(&h, now);
        match self.peers.get_mut(&id) {
            Some(p) => {
                if h.seq <= p.last.seq {
                    // A counter that starts again with a newer stamp is a
                    // restarted post: its command sequences start again too.
                    // An old frame delivered late has an older stamp: ignored.
                    if h.header.stamp.to_nanos() > p.last.header.stamp.to_nanos() && h.seq < p.last.seq {
                        out.push(Output::Event {
                            level: Level::Info,
                            text: format!("post {id} restarted (heartbeat {} after {})", h.seq, p.last.seq),
                        });
                        p.accepted = [0; 4];
                        p.window.clear();
                    } else {
                        return;
                    }
                }
                if !p.alive {
                    out.push(Output::Event { level: Level::Info, text: format!("post {id}: heartbeats again") });
                }
                p.alive = true;
                p.received_at = now;
                p.window.push_back((now, h.seq));
                while p.window.front().is_some_and(|(t, _)| now.seconds_since(*t) > window_s) {
                    p.window.pop_front();
                }
                if let Some(r) = rtt {
                    p.round_trip_s = r;
                }
                p.last = h;
            }
            None => {
                out.push(Output::Event { level: Level::Info, text: format!("post {id}: first heartbeat") });
                let mut window = VecDeque::new();
                window.push_back((now, h.seq));
                self.peers.insert(
                    id,
                    Peer {
                        last: h,
                        received_at: now,
                        window,
                        round_trip_s: rtt.unwrap_or(f64::NAN),
                        accepted: [0; 4],
                        alive: true,
                    },
                );
            }
        }
    }

    /// Round trip from a post's echo of one of our heartbeats, when it echoes
    /// one we sent (and remember).
    fn round_trip(&self, h: &ShoreHeartbeat, now: Time) -> Option<f64> {
        if h.echo_seq == 0 || !h.echo_hold_s.is_finite() || h.echo_hold_s < 0.0 {
            return None;
        }
        let d = self.declared.iter().find(|d| d.seq == h.echo_seq && d.stamp == h.echo_stamp)?;
        let rtt = now.seconds_since(d.stamp) - h.echo_hold_s;
        (rtt.is_finite() && rtt >= 0.0).then_some(rtt)
    }

    fn peer_alive(&self, id: &str, now: Time) -> bool {
        self.peers.get(id).is_some_and(|p| now.seconds_since(p.received_at) <= self.params.link_timeout_s)
    }

    /// Why the post is not resynchronised, or `None` when it is.
    fn not_synchronised(&self, id: &str) -> Option<String> {
        let p = self.peers.get(id)?;
        let h = &p.last;
        if !h.synchronised {
            return Some("the post says it is still resynchronising".into());
        }
        let Some(d) = self.declared.iter().find(|d| d.seq == h.echo_seq && d.stamp == h.echo_stamp) else {
            return Some(format!("its heartbeat echoes no recent vessel heartbeat (echo {})", h.echo_seq));
        };
        if h.plan_id != d.plan_id || h.plan_revision != d.plan_revision {
            return Some(format!(
                "it holds plan {:?} revision {}, the vessel declared {:?} revision {}",
                h.plan_id, h.plan_revision, d.plan_id, d.plan_revision
            ));
        }
        if h.alerts_stamp.to_nanos() < d.alerts_stamp.to_nanos() {
            return Some("its alert list is older than the vessel's".into());
        }
        None
    }

    // -- commands ---------------------------------------------------------------

    fn refuse(&mut self, frame: Frame<'_>, why: Refusal, reason: String, now: Time, out: &mut Vec<Output>) {
        *self.refusals.entry(why).or_default() += 1;
        out.push(Output::Event {
            level: Level::Warning,
            text: format!("{} {} from {} refused: {reason}", frame.topic.name(), frame.seq, frame.post),
        });
        out.push(Output::Result(CommandResult {
            header: Header::new(now, ""),
            post_id: frame.post.to_owned(),
            seq: frame.seq,
            topic: frame.topic.code(),
            accepted: false,
            reason,
        }));
    }

    fn accept(&mut self, topic: Topic, post: &str, seq: u32, reason: String, now: Time, out: &mut Vec<Output>) {
        if let Some(p) = self.peers.get_mut(post) {
            p.accepted[topic.index()] = seq;
        }
        out.push(Output::Event {
            level: Level::Info,
            text: format!("{} {seq} from {post} accepted: {reason}", topic.name()),
        });
        out.push(Output::Result(CommandResult {
            header: Header::new(now, ""),
            post_id: post.to_owned(),
            seq,
            topic: topic.code(),
            accepted: true,
            reason,
        }));
    }

    /// Checks 1–3 of the module comment.
    fn admissible(
        &mut self,
        topic: Topic,
        post: &str,
        seq: u32,
        stamp: Time,
        now: Time,
        out: &mut Vec<Output>,
    ) -> bool {
        if post.is_empty() || seq == 0 || !time_ok(stamp) {
            let reason = "no post id, seq 0 or a bad stamp".to_owned();
            self.refuse(Frame { topic, post, seq }, Refusal::Malformed, reason, now, out);
            return false;
        }
        let last = self.peers.get(post).map_or(0, |p| p.accepted[topic.index()]);
        if seq <= last {
            let reason = format!("out of sequence: seq {seq}, last accepted {last}");
            self.refuse(Frame { topic, post, seq }, Refusal::OutOfSequence, reason, now, out);
            return false;
        }
        let age = now.seconds_since(stamp);
        if age > self.params.max_command_age_s {
            let reason = format!("stale: sent {age:.1} s ago (limit {:.1} s)", self.params.max_command_age_s);
            self.refuse(Frame { topic, post, seq }, Refusal::Stale, reason, now, out);
            return false;
        }
        if -age > self.params.max_clock_skew_s {
            let reason = format!("stamped {:.1} s ahead of the vessel's clock: are the clocks apart?", -age);
            self.refuse(Frame { topic, post, seq }, Refusal::FutureStamp, reason, now, out);
            return false;
        }
        if !self.peer_alive(post, now) {
            let reason = format!("no heartbeat from {post} within {:.0} s", self.params.link_timeout_s);
            self.refuse(Frame { topic, post, seq }, Refusal::NoHeartbeat, reason, now, out);
            return false;
        }
        true
    }

    /// Check 5 of the module comment.
    fn synchronised(&mut self, topic: Topic, post: &str, seq: u32, now: Time, out: &mut Vec<Output>) -> bool {
        let Some(why) = self.not_synchronised(post) else { return true };
        let reason = format!("not resynchronised: {why}");
        self.refuse(Frame { topic, post, seq }, Refusal::NotResynchronised, reason, now, out);
        false
    }

    fn in_command(&mut self, topic: Topic, post: &str, seq: u32, now: Time, out: &mut Vec<Output>) -> bool {
        if self.holder.as_deref() == Some(post) {
            return true;
        }
        let reason = match &self.holder {
            Some(h) => format!("{post} does not hold command ({h} does)"),
            None => format!("{post} does not hold command (nobody does: take it first)"),
        };
        self.refuse(Frame { topic, post, seq }, Refusal::NotInCommand, reason, now, out);
        false
    }

    fn command(&mut self, c: ControlCommand, now: Time, out: &mut Vec<Output>) {
        let post = cut(&c.post_id);
        if !self.admissible(Topic::Command, &post, c.seq, c.header.stamp, now, out)
            || !self.in_command(Topic::Command, &post, c.seq, now, out)
            || !self.synchronised(Topic::Command, &post, c.seq, now, out)
        {
            return;
        }
        let valid = match c.mode {
            ControlCommand::MODE_STOP | ControlCommand::MODE_TRACK => true,
            ControlCommand::MODE_MANUAL => c.rudder_rad.is_finite(),
            // NaN asks for the present heading; infinities are garbage.
            ControlCommand::MODE_HEADING => !c.heading_rad.is_infinite(),
            _ => false,
        };
        if !valid {
            let reason =
                format!("mode {} with rudder {} / heading {}: not a command", c.mode, c.rudder_rad, c.heading_rad);
            self.refuse(Frame { topic: Topic::Command, post: &post, seq: c.seq }, Refusal::Malformed, reason, now, out);
            return;
        }
        if let Some(m) = self.mrc.take() {
            out.push(Output::Event {
                level: Level::Info,
                text: format!("minimal risk condition ended by {post}'s command ({})", m.text),
            });
        }
        self.accept(Topic::Command, &post, c.seq, "passed to the track controller".into(), now, out);
        out.push(Output::Command(ControlCommand { post_id: post, ..c }));
    }

    fn ack(&mut self, a: AlarmAck, now: Time, out: &mut Vec<Output>) {
        let post = cut(&a.by);
        if !self.admissible(Topic::Ack, &post, a.seq, a.header.stamp, now, out)
            || !self.in_command(Topic::Ack, &post, a.seq, now, out)
            || !self.synchronised(Topic::Ack, &post, a.seq, now, out)
        {
            return;
        }
        if a.alert_id.is_empty() || (a.action != AlarmAck::ACTION_ACKNOWLEDGE && a.action != AlarmAck::ACTION_SILENCE) {
            let reason = format!("alert {:?} action {}: not an acknowledgement", a.alert_id, a.action);
            self.refuse(Frame { topic: Topic::Ack, post: &post, seq: a.seq }, Refusal::Malformed, reason, now, out);
            return;
        }
        self.accept(Topic::Ack, &post, a.seq, format!("{} passed to the alert list", a.alert_id), now, out);
        out.push(Output::Ack(AlarmAck { by: post, ..a }));
    }

    fn route(&mut self, r: Route, now: Time, out: &mut Vec<Output>) {
        let post = cut(&r.source);
        if !self.admissible(Topic::Route, &post, r.seq, r.header.stamp, now, out)
            || !self.in_command(Topic::Route, &post, r.seq, now, out)
            || !self.synchronised(Topic::Route, &post, r.seq, now, out)
        {
            return;
        }
        if r.waypoints.len() < 2 {
            let reason = format!("route {:?} has {} waypoints", r.route_name, r.waypoints.len());
            self.refuse(Frame { topic: Topic::Route, post: &post, seq: r.seq }, Refusal::Malformed, reason, now, out);
            return;
        }
        let reason = format!("route {} ({} waypoints) passed to the planner", r.route_name, r.waypoints.len());
        self.accept(Topic::Route, &post, r.seq, reason, now, out);
        out.push(Output::Route(Box::new(Route { source: post, ..r })));
    }

    fn authority(&mut self, a: CommandAuthority, now: Time, out: &mut Vec<Output>) {
        let post = cut(&a.post_id);
        if !self.admissible(Topic::Authority, &post, a.seq, a.header.stamp, now, out) {
            return;
        }
        let to = cut(&a.to_post_id);
        // Taking command, or accepting it, needs the state the vessel is in.
        let needs_state = matches!(a.action, CommandAuthority::ACTION_TAKE | CommandAuthority::ACTION_ACCEPT);
        if needs_state && !self.synchronised(Topic::Authority, &post, a.seq, now, out) {
            return;
        }
        match a.action {
            CommandAuthority::ACTION_TAKE => {
                let granted = match &self.holder {
                    None => Ok("nobody held command".to_owned()),
                    Some(h) if *h == post => Ok("already held command".to_owned()),
                    Some(h) if !self.peer_alive(h, now) => Ok(format!("the link to {h} was lost")),
                    Some(h) => Err(format!("{h} holds command: it must hand over")),
                };
                match granted {
                    Ok(why) => {
                        let before = self.holder.replace(post.clone());
                        self.handover = None;
                        if before.as_deref() != Some(post.as_str()) {
                            out.push(Output::Event {
                                level: Level::Warning,
                                text: format!("command taken by {post} from {}", before.as_deref().unwrap_or("nobody")),
                            });
                        }
                        self.accept(Topic::Authority, &post, a.seq, format!("{post} holds command ({why})"), now, out);
                    }
                    Err(why) => self.refuse(
                        Frame { topic: Topic::Authority, post: &post, seq: a.seq },
                        Refusal::Authority,
                        why,
                        now,
                        out,
                    ),
                }
            }
            CommandAuthority::ACTION_RELEASE => {
                if !self.in_command(Topic::Authority, &post, a.seq, now, out) {
                    return;
                }
                let steered = self.status.as_ref().is_some_and(|s| s.mode != ControlStatus::MODE_STOP);
                if steered {
                    let why = "the ship is being steered: hand over, or stop first".to_owned();
                    return self.refuse(
                        Frame { topic: Topic::Authority, post: &post, seq: a.seq },
                        Refusal::Authority,
                        why,
                        now,
                        out,
                    );
                }
                self.holder = None;
                self.handover = None;
                out.push(Output::Event { level: Level::Warning, text: format!("command released by {post}") });
                self.accept(Topic::Authority, &post, a.seq, "nobody holds command".into(), now, out);
            }
            CommandAuthority::ACTION_HAND_OVER => {
                if !self.in_command(Topic::Authority, &post, a.seq, now, out) {
                    return;
                }
                let refusal = if to.is_empty() || to == post {
                    Some("hand over to whom?".to_owned())
                } else if !self.peer_alive(&to, now) {
                    Some(format!("no heartbeat from {to}"))
                } else {
                    self.not_synchronised(&to).map(|why| format!("{to} is not resynchronised: {why}"))
                };
                if let Some(why) = refusal {
                    return self.refuse(
                        Frame { topic: Topic::Authority, post: &post, seq: a.seq },
                        Refusal::Authority,
                        why,
                        now,
                        out,
                    );
                }
                self.handover = Some((to.clone(), now));
                out.push(Output::Event { level: Level::Info, text: format!("{post} offers command to {to}") });
                self.accept(Topic::Authority, &post, a.seq, format!("command offered to {to}"), now, out);
            }
            CommandAuthority::ACTION_ACCEPT => {
                let offered = self
                    .handover
                    .as_ref()
                    .is_some_and(|(t, at)| *t == post && now.seconds_since(*at) <= self.params.handover_timeout_s);
                if !offered {
                    let why = "no handover to this post is pending".to_owned();
                    return self.refuse(
                        Frame { topic: Topic::Authority, post: &post, seq: a.seq },
                        Refusal::Authority,
                        why,
                        now,
                        out,
                    );
                }
                let before = self.holder.replace(post.clone()).unwrap_or_default();
                self.handover = None;
                out.push(Output::Event {
                    level: Level::Warning,
                    text: format!("command handed over from {before} to {post}"),
                });
                self.accept(Topic::Authority, &post, a.seq, format!("{post} holds command (from {before})"), now, out);
            }
            other => {
                let why = format!("unknown action {other}");
                self.refuse(
                    Frame { topic: Topic::Authority, post: &post, seq: a.seq },
                    Refusal::Malformed,
                    why,
                    now,
                    out,
                );
            }
        }
    }

    // -- the link and the minimal risk condition ------------------------------

    fn tick(&mut self, now: Time, out: &mut Vec<Output>) {
        let timeout = self.params.link_timeout_s;
        for (id, p) in self.peers.iter_mut() {
            if p.alive && now.seconds_since(p.received_at) > timeout {
                p.alive = false;
                out.push(Output::Event {
                    level: Level::Warning,
                    text: format!("post {id}: no heartbeat for {:.0} s", now.seconds_since(p.received_at)),
                });
            }
        }
        if let Some((to, at)) = &self.handover
            && now.seconds_since(*at) > self.params.handover_timeout_s
        {
            out.push(Output::Event { level: Level::Warning, text: format!("handover to {to} not accepted: lapsed") });
            self.handover = None;
        }
        let lost = self.holder.as_ref().is_some_and(|h| !self.peers.get(h).is_some_and(|p| p.alive));
        if lost && !self.link_lost {
            self.link_lost = true;
            self.enter_mrc(now, out);
        } else if !lost && self.link_lost {
            self.link_lost = false;
            out.push(Output::Event {
                level: Level::Info,
                text: format!(
                    "link to {} back; {}",
                    self.holder.as_deref().unwrap_or("nobody"),
                    if self.mrc.is_some() { "minimal risk condition kept until commanded" } else { "" }
                ),
            });
            out.push(Output::Condition(self.condition(now)));
            self.condition_sent = Some(now);
        }
        if self.link_lost && self.condition_sent.is_none_or(|t| now.seconds_since(t) >= self.params.condition_refresh_s)
        {
            out.push(Output::Condition(self.condition(now)));
            self.condition_sent = Some(now);
        }
        self.follow_mrc(now, out);
        out.push(Output::Heartbeat(Box::new(self.heartbeat(now))));
    }

    fn holder_silent_s(&self, now: Time) -> f64 {
        self.holder.as_ref().and_then(|h| self.peers.get(h)).map_or(0.0, |p| now.seconds_since(p.received_at))
    }

    fn condition(&self, now: Time) -> AlertCondition {
        let silent = self.holder_silent_s(now);
        let what = self.mrc.as_ref().map_or("none", |m| m.text.as_str());
        AlertCondition {
            header: Header::new(now, ""),
            source: SOURCE.into(),
            id: LINK_LOST_ID.into(),
            kind: Alert::KIND_LINK_LOST,
            priority: Alert::PRIORITY_ALARM,
            active: self.link_lost,
            text: format!(
                "link to shore post {} lost: no heartbeat for {silent:.0} s; minimal risk condition: {what}",
                self.holder.as_deref().unwrap_or("?")
            ),
            value: silent,
            limit: self.params.link_timeout_s,
        }
    }

    fn own_command(&mut self, mode: u8, heading_rad: f64, now: Time) -> Output {
        self.own_seq += 1;
        Output::Command(ControlCommand {
            header: Header::new(now, ""),
            post_id: MRC_POST.into(),
            seq: self.own_seq,
            mode,
            heading_rad,
            rudder_rad: 0.0,
            plan_id: String::new(),
            plan_revision: 0,
        })
    }

    fn enter_mrc(&mut self, now: Time, out: &mut Vec<Output>) {
        let mode = self.status.as_ref().map(|s| s.mode);
        let (phase, text, command) = match (self.params.minimal_risk_condition, mode) {
            (_, None | Some(ControlStatus::MODE_STOP)) => {
                (MrcPhase::Holding, "steering already stopped (rudder amidships)".to_owned(), None)
            }
            (MinimalRiskCondition::Stop, _) => (
                MrcPhase::Holding,
                "stop steering: rudder amidships".to_owned(),
                Some((ControlCommand::MODE_STOP, f64::NAN)),
            ),
            (MinimalRiskCondition::ContinueToWaypoint, Some(ControlStatus::MODE_TRACK))
                if self.status.as_ref().is_some_and(|s| s.track_valid) =>
            {
                let wp = self.status.as_ref().map_or(0, |s| s.waypoint_index);
                (
                    MrcPhase::ContinuingPast { waypoint_index: wp },
                    format!("continue the plan through waypoint {wp}, then hold course"),
                    None,
                )
            }
            (MinimalRiskCondition::ContinueToWaypoint | MinimalRiskCondition::HeadingHold, _) => (
                MrcPhase::Holding,
                "heading hold on the present heading".to_owned(),
                (mode != Some(ControlStatus::MODE_HEADING)).then_some((ControlCommand::MODE_HEADING, f64::NAN)),
            ),
        };
        out.push(Output::Event {
            level: Level::Alarm,
            text: format!(
                "link to {} lost (no heartbeat for {:.0} s): minimal risk condition: {text}",
                self.holder.as_deref().unwrap_or("?"),
                self.holder_silent_s(now)
            ),
        });
        if let Some((mode, heading)) = command {
            out.push(self.own_command(mode, heading, now));
        }
        self.mrc = Some(Mrc { phase, text });
        out.push(Output::Condition(self.condition(now)));
        self.condition_sent = Some(now);
    }

    /// In "continue through the waypoint": hold the course once the
    /// controller is past it (its waypoint index moved on), or when it left
    /// track mode by itself.
    fn follow_mrc(&mut self, now: Time, out: &mut Vec<Output>) {
        let Some(Mrc { phase: MrcPhase::ContinuingPast { waypoint_index }, .. }) = &self.mrc else { return };
        let Some(s) = &self.status else { return };
        let past = s.track_valid && s.waypoint_index > *waypoint_index;
        let left_track = s.mode != ControlStatus::MODE_TRACK;
        if !(past || left_track) {
            return;
        }
        let course = if past && s.track_course_rad.is_finite() { s.track_course_rad } else { f64::NAN };
        let text = if past {
            format!("past waypoint {waypoint_index}: holding the course {:.1}°", course.to_degrees())
        } else {
            "the controller left track mode: heading hold".to_owned()
        };
        let already_heading = s.mode == ControlStatus::MODE_HEADING && !past;
        out.push(Output::Event { level: Level::Warning, text: format!("minimal risk condition: {text}") });
        if !already_heading && s.mode != ControlStatus::MODE_STOP {
            let cmd = self.own_command(ControlCommand::MODE_HEADING, course, now);
            out.push(cmd);
        }
        self.mrc = Some(Mrc { phase: MrcPhase::Holding, text });
    }

    fn heartbeat(&mut self, now: Time) -> VesselHeartbeat {
        self.heartbeat_seq += 1;
        let declared = Declared {
            seq: self.heartbeat_seq,
            stamp: now,
            plan_id: self.plan.0.clone(),
            plan_revision: self.plan.1,
            alerts_stamp: self.alerts_stamp,
        };
        self.declared.push_back(declared);
        while self.declared.len() > DECLARED_KEPT {
            self.declared.pop_front();
        }
        let peers = self
            .peers
            .iter()
            .map(|(id, p)| LinkPeer {
                post_id: id.clone(),
                last_seq: p.last.seq,
                last_stamp: p.last.header.stamp,
                age_s: now.seconds_since(p.received_at),
                echo_hold_s: now.seconds_since(p.received_at),
                alive: p.alive,
                synchronised: p.alive && self.not_synchronised(id).is_none(),
                round_trip_s: p.round_trip_s,
                loss_ratio: p.loss_ratio(),
            })
            .collect();
        let (mode, status_seq) = self.status.as_ref().map_or((ControlStatus::MODE_STOP, 0), |s| (s.mode, s.seq));
        VesselHeartbeat {
            header: Header::new(now, ""),
            seq: self.heartbeat_seq,
            command_holder: self.holder.clone().unwrap_or_default(),
            handover_to: self.handover.as_ref().map(|(t, _)| t.clone()).unwrap_or_default(),
            link_state: if self.link_lost { VesselHeartbeat::LINK_LOST } else { VesselHeartbeat::LINK_UP },
            minimal_risk_condition: match self.params.minimal_risk_condition {
                MinimalRiskCondition::ContinueToWaypoint => VesselHeartbeat::MRC_CONTINUE_TO_WAYPOINT,
                MinimalRiskCondition::HeadingHold => VesselHeartbeat::MRC_HEADING_HOLD,
                MinimalRiskCondition::Stop => VesselHeartbeat::MRC_STOP,
            },
            minimal_risk_active: self.mrc.is_some(),
            minimal_risk_text: self.mrc.as_ref().map(|m| m.text.clone()).unwrap_or_default(),
            plan_id: self.plan.0.clone(),
            plan_revision: self.plan.1,
            alerts_stamp: self.alerts_stamp,
            mode,
            status_seq,
            peers,
        }
    }
}
