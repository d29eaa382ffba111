//! The bridge alert management (BAM, IMO MSC.302(87)) model: priorities,
//! states, and the state machine of one alert.
//!
//! ```text
//!                 raise                    ack
//!   Normal ─────────────────▶ ActiveUnack ─────────▶ ActiveAck
//!     ▲                        │  ▲   │ silence         │ clear
//!     │ ack                    │  │   ▼                 ▼
//!  RectifiedUnack ◀── clear ───┘  └─ ActiveSilenced   Normal
//!     │ raise → ActiveUnack        (re-alarm after realarm_period_s;
//!                                   ack → ActiveAck; clear → RectifiedUnack)
//! ```
//!
//! Cautions have no acknowledgement in BAM: a caution goes straight to
//! `ActiveAcknowledged` when raised and to `Normal` when cleared; ack and
//! silence are refused. An unacknowledged warning (active-unacknowledged or
//! active-silenced) becomes an alarm after `escalation_time_s`
//! (`escalated = true`) and keeps that priority until it returns to normal.

use serde::{Deserialize, Serialize};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::usv::Alert as AlertMsg;

/// BAM priority, in increasing order of urgency.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Priority {
    Caution,
    Warning,
    Alarm,
}

impl Priority {
    /// The priority of a wire code (Alert.PRIORITY_*); None for any other value.
    pub fn from_code(code: u8) -> Option<Priority> {
        match code {
            AlertMsg::PRIORITY_CAUTION => Some(Priority::Caution),
            AlertMsg::PRIORITY_WARNING => Some(Priority::Warning),
            AlertMsg::PRIORITY_ALARM => Some(Priority::Alarm),
            _ => None,
        }
    }

    pub fn code(self) -> u8 {
        match self {
            Priority::Caution => AlertMsg::PRIORITY_CAUTION,
            Priority::Warning => AlertMsg::PRIORITY_WARNING,
            Priority::Alarm => AlertMsg::PRIORITY_ALARM,
        }
    }
}

/// BAM alert state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum AlertState {
    ActiveUnacknowledged,
    ActiveSilenced,
    ActiveAcknowledged,
    RectifiedUnacknowledged,
    Normal,
}

impl AlertState {
    pub fn is_active(self) -> bool {
        matches!(self, AlertState::ActiveUnacknowledged | AlertState::ActiveSilenced | AlertState::ActiveAcknowledged)
    }

    pub fn is_unacknowledged(self) -> bool {
        matches!(
            self,
            AlertState::ActiveUnacknowledged | AlertState::ActiveSilenced | AlertState::RectifiedUnacknowledged
        )
    }
}

/// The condition an alert is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum AlertKind {
    /// Seed 001 eq. 14–19: CG displaced from the plan point for the present time.
    Deviation,
    /// Cross-track error beyond the leg's port/starboard limit.
    CrossTrack,
    /// Course over ground differs from the planned course.
    CourseDifference,
    /// Ahead of or behind the plan along the track.
    TimeLag,
    /// 1 min (parameter) before a wheel-over point.
    EarlyCourseChange,
    /// Wheel-over point reached; active until the end of the turn.
    WheelOver,
    /// 1 min (parameter) before the last waypoint.
    EndOfTrack,
    PositionLost,
    HeadingLost,
    LogLost,
    /// No plan, or past its end.
    StalePlan,
    /// The track controller left the commanded mode by itself (heading
    /// lost, dead reckoning expired, a plan it could not join, end of track).
    TrackControl,
    /// The track controller steers on dead reckoning (position lost).
    DeadReckoning,
    /// No heartbeat from the post in command (vessel-link, on alarms/conditions).
    LinkLost,
    /// A kind of another monitor's condition that this build has no name
    /// for, carried with its wire code. A monitor newer than the alarm (AIS
    /// CPA/TCPA, depth, ...) must still reach the operator: the kind only
    /// labels an alert, the BAM handling does not depend on it, so refusing
    /// an unknown kind would drop an alarm over its label.
    External(u8),
}

impl AlertKind {
    /// The kind of a wire code (Alert.KIND_*); never fails, see [`AlertKind::External`].
    pub fn from_code(code: u8) -> AlertKind {
        use AlertKind::*;
        match code {
            AlertMsg::KIND_DEVIATION => Deviation,
            AlertMsg::KIND_CROSS_TRACK => CrossTrack,
            AlertMsg::KIND_COURSE_DIFFERENCE => CourseDifference,
            AlertMsg::KIND_TIME_LAG => TimeLag,
            AlertMsg::KIND_EARLY_COURSE_CHANGE => EarlyCourseChange,
            AlertMsg::KIND_WHEEL_OVER => WheelOver,
            AlertMsg::KIND_END_OF_TRACK => EndOfTrack,
            AlertMsg::KIND_POSITION_LOST => PositionLost,
            AlertMsg::KIND_HEADING_LOST => HeadingLost,
            AlertMsg::KIND_LOG_LOST => LogLost,
            AlertMsg::KIND_STALE_PLAN => StalePlan,
            AlertMsg::KIND_TRACK_CONTROL => TrackControl,
            AlertMsg::KIND_DEAD_RECKONING => DeadReckoning,
            AlertMsg::KIND_LINK_LOST => LinkLost,
            other => External(other),
        }
    }

    /// The wire code (Alert.KIND_*).
    pub fn code(self) -> u8 {
        use AlertKind::*;
        match self {
            Deviation => AlertMsg::KIND_DEVIATION,
            CrossTrack => AlertMsg::KIND_CROSS_TRACK,
            CourseDifference => AlertMsg::KIND_COURSE_DIFFERENCE,
            TimeLag => AlertMsg::KIND_TIME_LAG,
            EarlyCourseChange => AlertMsg::KIND_EARLY_COURSE_CHANGE,
            WheelOver => AlertMsg::KIND_WHEEL_OVER,
            EndOfTrack => AlertMsg::KIND_END_OF_TRACK,
            PositionLost => AlertMsg::KIND_POSITION_LOST,
            HeadingLost => AlertMsg::KIND_HEADING_LOST,
            LogLost => AlertMsg::KIND_LOG_LOST,
            StalePlan => AlertMsg::KIND_STALE_PLAN,
            TrackControl => AlertMsg::KIND_TRACK_CONTROL,
            DeadReckoning => AlertMsg::KIND_DEAD_RECKONING,
            LinkLost => AlertMsg::KIND_LINK_LOST,
            External(code) => code,
        }
    }
}

/// One alert as published: the BAM record plus the measured value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Alert {
    /// Unique, stable id per condition: "deviation", "xte", "wheel_over/WP3", …
    pub id: String,
    pub kind: AlertKind,
    /// Present priority (escalated warnings show `Alarm`).
    pub priority: Priority,
    /// The priority the condition is raised with.
    pub base_priority: Priority,
    pub state: AlertState,
    /// True when an unacknowledged warning was escalated to an alarm.
    pub escalated: bool,
    /// For people, in human units (metres, degrees, minutes).
    pub text: String,
    /// Measured value and its limit, SI (m, rad or s; see `kind`).
    pub value: f64,
    pub limit: f64,
    /// When the alert last went from normal/rectified to active.
    pub raised_at: Time,
    /// When the state or priority last changed.
    pub changed_at: Time,
    /// Who acknowledged it (empty until acknowledged).
    pub acknowledged_by: String,
}

/// Internal slot: the published alert plus the timers.
#[derive(Debug, Clone)]
pub(crate) struct Slot {
    pub alert: Alert,
    /// The latched (hysteresis) condition.
    pub condition: bool,
    /// Start of the present unacknowledged period (escalation timer).
    pub unack_since: Time,
    pub silenced_at: Time,
    /// Set for a condition of another monitor (alarms/conditions): the
    /// engine does not evaluate it, the source raises and clears it.
    pub source: Option<Source>,
}

/// The monitor behind an external condition, for the silent-source watch.
#[derive(Debug, Clone)]
pub(crate) struct Source {
    pub name: String,
    /// Engine time of the source's last message about the condition: the
    /// source's own stamp is on another clock.
    pub last_seen: Time,
    /// The text as the source sent it, without the silent suffix.
    pub text: String,
    /// The silent suffix is on the alert's text (put on once, not counted up,
    /// so that a silent source does not change the list every tick).
    pub silent: bool,
}

/// What the engine evaluated for one alert id in one step.
#[derive(Debug, Clone)]
pub(crate) struct Condition {
    pub id: String,
    pub kind: AlertKind,
    pub priority: Priority,
    /// `None`: cannot be evaluated now (its input is lost): keep the state.
    pub active: Option<bool>,
    pub value: f64,
    pub limit: f64,
    pub text: String,
}

/// Why an acknowledgement or silence was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Refusal {
    UnknownAlert,
    NotUnacknowledged,
    CautionHasNoAcknowledgement,
}

fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

impl Slot {
    pub fn new(c: &Condition, now: Time) -> Slot {
        Slot {
            alert: Alert {
                id: c.id.clone(),
                kind: c.kind,
                priority: c.priority,
                base_priority: c.priority,
                state: AlertState::Normal,
                escalated: false,
                text: c.text.clone(),
                value: finite_or_zero(c.value),
                limit: finite_or_zero(c.limit),
                raised_at: now,
                changed_at: now,
                acknowledged_by: String::new(),
            },
            condition: false,
            unack_since: now,
            silenced_at: now,
            source: None,
        }
    }

    fn set_state(&mut self, state: AlertState, now: Time) {
        self.alert.state = state;
        self.alert.changed_at = now;
        if state == AlertState::Normal {
            self.alert.priority = self.alert.base_priority;
            self.alert.escalated = false;
            self.alert.acknowledged_by.clear();
        }
    }

    /// Applies one evaluation; true when state or priority changed.
    pub fn apply(&mut self, c: &Condition, now: Time) -> bool {
        self.alert.text.clone_from(&c.text);
        self.alert.value = finite_or_zero(c.value);
        self.alert.limit = finite_or_zero(c.limit);
        let Some(active) = c.active else { return false };
        self.condition = active;
        let caution = self.alert.base_priority == Priority::Caution;
        use AlertState::*;
        let next = match (self.alert.state, active) {
            (Normal, true) if caution => ActiveAcknowledged,
            (Normal | RectifiedUnacknowledged, true) => ActiveUnacknowledged,
            (ActiveUnacknowledged | ActiveSilenced, false) => RectifiedUnacknowledged,
            (ActiveAcknowledged, false) => Normal,
            (s, _) => s,
        };
        if next == self.alert.state {
            return false;
        }
        if self.alert.state == Normal {
            self.alert.raised_at = now;
            self.unack_since = now;
        } else if self.alert.state == RectifiedUnacknowledged {
            self.alert.raised_at = now;
        }
        self.set_state(next, now);
        true
    }

    /// A source raises its condition with another priority than before.
    /// True when it did. Called before [`Slot::apply`] of the same condition.
    pub fn reprioritise(&mut self, p: Priority, now: Time) -> bool {
        if p == self.alert.base_priority {
            return false;
        }
        let shown = self.alert.priority;
        self.alert.base_priority = p;
        self.alert.escalated &= p == Priority::Warning;
        self.alert.priority = if self.alert.escalated { Priority::Alarm } else { p };
        self.alert.changed_at = now;
        use AlertState::*;
        match self.alert.state {
            // More urgent than what the operator acknowledged is a new
            // announcement: it has to be seen and acknowledged again.
            ActiveAcknowledged if p > shown => {
                self.alert.state = ActiveUnacknowledged;
                self.alert.acknowledged_by.clear();
                self.unack_since = now;
            }
            // Cautions have no acknowledgement (see the module comment).
            ActiveUnacknowledged | ActiveSilenced if p == Priority::Caution => self.alert.state = ActiveAcknowledged,
            // `apply` then raises it as a caution is raised, from normal.
            RectifiedUnacknowledged if p == Priority::Caution => self.set_state(Normal, now),
            _ => {}
        }
        true
    }

    /// Time-driven transitions: re-alarm of a silenced alert, escalation of
    /// an unacknowledged warning. True when something changed.
    pub fn tick(&mut self, now: Time, realarm_period_s: f64, escalation_time_s: f64) -> bool {
        let mut changed = false;
        if self.alert.state == AlertState::ActiveSilenced && now.seconds_since(self.silenced_at) >= realarm_period_s {
            self.set_state(AlertState::ActiveUnacknowledged, now);
            changed = true;
        }
        if escalation_time_s > 0.0
            && self.alert.base_priority == Priority::Warning
            && !self.alert.escalated
            && matches!(self.alert.state, AlertState::ActiveUnacknowledged | AlertState::ActiveSilenced)
            && now.seconds_since(self.unack_since) >= escalation_time_s
        {
            self.alert.priority = Priority::Alarm;
            self.alert.escalated = true;
            self.alert.changed_at = now;
            changed = true;
        }
        changed
    }

    pub fn acknowledge(&mut self, by: &str, now: Time) -> Result<(), Refusal> {
        if self.alert.base_priority == Priority::Caution {
            return Err(Refusal::CautionHasNoAcknowledgement);
        }
        match self.alert.state {
            AlertState::ActiveUnacknowledged | AlertState::ActiveSilenced => {
                self.set_state(AlertState::ActiveAcknowledged, now);
                self.alert.acknowledged_by = by.to_owned();
                Ok(())
            }
            AlertState::RectifiedUnacknowledged => {
                self.set_state(AlertState::Normal, now);
                Ok(())
            }
            _ => Err(Refusal::NotUnacknowledged),
        }
    }

    pub fn silence(&mut self, now: Time) -> Result<(), Refusal> {
        if self.alert.base_priority == Priority::Caution {
            return Err(Refusal::CautionHasNoAcknowledgement);
        }
        if self.alert.state != AlertState::ActiveUnacknowledged {
            return Err(Refusal::NotUnacknowledged);
        }
        self.set_state(AlertState::ActiveSilenced, now);
        self.silenced_at = now;
        Ok(())
    }
}

/// Latch with hysteresis: raise above `limit`, clear below `limit − margin`
/// (the margin capped at half the limit so small limits still clear).
pub(crate) fn hysteresis(on: bool, value: f64, limit: f64, margin: f64) -> bool {
    let clear_below = limit - margin.min(0.5 * limit.abs());
    if on { value >= clear_below } else { value > limit }
}
