//! The shore side of the link to one vessel: heartbeats out with the echo
//! of the vessel's, round trip and loss from the vessel's echo of ours, the
//! per-topic command sequences, and resynchronisation — after the link
//! (re)appears the post holds the vessel's state only once it has the plan
//! revision and the alert list that a vessel heartbeat declared and a
//! controller status received since.

use std::collections::VecDeque;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{ShoreHeartbeat, VesselHeartbeat};

/// Heartbeats counted for the loss ratio [s].
const LOSS_WINDOW_S: f64 = 60.0;

/// The shore topics a post sends commands on, each with its own sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShoreTopic {
    Command,
    Authority,
    AlarmAck,
    Route,
}

impl ShoreTopic {
    fn index(self) -> usize {
        match self {
            ShoreTopic::Command => 0,
            ShoreTopic::Authority => 1,
            ShoreTopic::AlarmAck => 2,
            ShoreTopic::Route => 3,
        }
    }
}

#[derive(Debug, Clone)]
pub struct Link {
    post_id: String,
    /// After this long without a vessel heartbeat the link is down [s].
    timeout_s: f64,
    seq: u32,
    seqs: [u32; 4],
    last: Option<(VesselHeartbeat, Time)>,
    window: VecDeque<(Time, u32)>,
    round_trip_s: f64,
    /// When the link last came up (first heartbeat after a silence), and
    /// our heartbeat count then: the vessel's word on our state counts only
    /// once it has heard a heartbeat sent after that.
    up_since: Option<Time>,
    seq_at_up: u32,
    /// A controller status received after `up_since`.
    status_since_up: bool,
    have_plan: (String, u32),
    have_alerts: Option<Time>,
    was_up: bool,
}

impl Link {
    pub fn new(post_id: &str, timeout_s: f64) -> Link {
        Link {
            post_id: post_id.to_owned(),
            timeout_s,
            seq: 0,
            seqs: [0; 4],
            last: None,
            window: VecDeque::new(),
            round_trip_s: f64::NAN,
            up_since: None,
            seq_at_up: 0,
            status_since_up: false,
            have_plan: (String::new(), 0),
            have_alerts: None,
            was_up: false,
        }
    }

    pub fn post_id(&self) -> &str {
        &self.post_id
    }

    /// The next seq on `topic` (from 1).
    pub fn next_seq(&mut self, topic: ShoreTopic) -> u32 {
        let s = &mut self.seqs[topic.index()];
        *s += 1;
        *s
    }

    pub fn vessel(&self) -> Option<&VesselHeartbeat> {
        self.last.as_ref().map(|(h, _)| h)
    }

    pub fn is_up(&self, now: Time) -> bool {
        self.last.as_ref().is_some_and(|(_, at)| now.seconds_since(*at) <= self.timeout_s)
    }

    /// Seconds since the last vessel heartbeat (infinite before the first).
    pub fn silent_s(&self, now: Time) -> f64 {
        self.last.as_ref().map_or(f64::INFINITY, |(_, at)| now.seconds_since(*at))
    }

    pub fn round_trip_s(&self) -> f64 {
        self.round_trip_s
    }

    pub fn loss_ratio(&self) -> f64 {
        let (Some(first), Some(last)) = (self.window.front(), self.window.back()) else { return 0.0 };
        let span = f64::from(last.1.saturating_sub(first.1)) + 1.0;
        (1.0 - self.window.len() as f64 / span).clamp(0.0, 1.0)
    }

    /// Returns true when this heartbeat brought the link up (first, or after a silence).
    pub fn on_vessel_heartbeat(&mut self, h: VesselHeartbeat, now: Time) -> bool {
        if let Some((last, _)) = &self.last
            && h.seq <= last.seq
            && h.header.stamp.to_nanos() <= last.header.stamp.to_nanos()
        {
            return false; // an old one, late
        }
        let came_up = !self.is_up(now);
        if came_up {
            self.up_since = Some(now);
            self.seq_at_up = self.seq;
            self.status_since_up = false;
            self.window.clear();
        }
        // Our own heartbeat echoed: its stamp is on our clock.
        if let Some(p) = h.peers.iter().find(|p| p.post_id == self.post_id)
            && p.last_seq > 0
            && p.echo_hold_s.is_finite()
        {
            let rtt = now.seconds_since(p.last_stamp) - p.echo_hold_s;
            if (0.0..3600.0).contains(&rtt) {
                self.round_trip_s = rtt;
            }
        }
        self.window.push_back((now, h.seq));
        while self.window.front().is_some_and(|(t, _)| now.seconds_since(*t) > LOSS_WINDOW_S) {
            self.window.pop_front();
        }
        self.last = Some((h, now));
        came_up
    }

    pub fn on_status(&mut self, now: Time) {
        if self.up_since.is_some_and(|t| now.to_nanos() >= t.to_nanos()) {
            self.status_since_up = true;
        }
    }

    pub fn on_plan(&mut self, plan_id: &str, revision: u32) {
        self.have_plan = (plan_id.to_owned(), revision);
    }

    pub fn on_alerts(&mut self, stamp: Time) {
        self.have_alerts = Some(stamp);
    }

    /// What the post still lacks to hold the vessel's state; empty when it has it all.
    fn missing_state(&self, now: Time) -> Vec<String> {
        let mut missing = Vec::new();
        let Some(h) = self.vessel().filter(|_| self.is_up(now)) else {
            return vec!["no vessel heartbeat".into()];
        };
        if (h.plan_id.as_str(), h.plan_revision) != (self.have_plan.0.as_str(), self.have_plan.1) {
            missing.push(format!("plan {} revision {}", h.plan_id, h.plan_revision));
        }
        if !h.alerts_stamp.is_zero() && self.have_alerts.is_none_or(|s| s.to_nanos() < h.alerts_stamp.to_nanos()) {
            missing.push("the alert list".into());
        }
        if !self.status_since_up {
            missing.push("the controller status".into());
        }
        missing
    }

    /// What the post still lacks to be resynchronised: the state, and then
    /// the vessel's word that it sees the post so (its heartbeat's entry for
    /// this post) — the vessel judges by the post's last heartbeat, so a
    /// command sent the moment the post has the state would race it.
    pub fn missing(&self, now: Time) -> Vec<String> {
        let mut missing = self.missing_state(now);
        if missing.is_empty() {
            let confirmed = self.vessel().is_some_and(|v| {
                v.peers
                    .iter()
                    .any(|p| p.post_id == self.post_id && p.alive && p.synchronised && p.last_seq > self.seq_at_up)
            });
            if !confirmed {
                missing.push("the vessel's confirmation".into());
            }
        }
        missing
    }

    pub fn synchronised(&self, now: Time) -> bool {
        self.missing(now).is_empty()
    }

    /// Call once per heartbeat period. The second value is true when the
    /// link just went down (for the log).
    pub fn heartbeat(&mut self, now: Time) -> (ShoreHeartbeat, bool) {
        let up = self.is_up(now);
        let went_down = self.was_up && !up;
        self.was_up = up;
        self.seq += 1;
        let (echo_seq, echo_stamp, hold) = self
            .last
            .as_ref()
            .map_or((0, Time::default(), 0.0), |(h, at)| (h.seq, h.header.stamp, now.seconds_since(*at)));
        let hb = ShoreHeartbeat {
            header: Header::new(now, ""),
            post_id: self.post_id.clone(),
            seq: self.seq,
            echo_seq,
            echo_stamp,
            echo_hold_s: hold,
            synchronised: self.missing_state(now).is_empty(),
            plan_id: self.have_plan.0.clone(),
            plan_revision: self.have_plan.1,
            alerts_stamp: self.have_alerts.unwrap_or_default(),
            round_trip_s: self.round_trip_s,
            loss_ratio: self.loss_ratio(),
        };
        (hb, went_down)
    }
}
