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

/// BAM priority, in increasing order of urgency.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Priority {
    Caution,
    Warning,
    Alarm,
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
