//! Parameters of the vessel side of the shore link. Seconds throughout.

use serde::{Deserialize, Serialize};

/// What the vessel does when the link to the post in command is lost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MinimalRiskCondition {
    /// Keep following the plan through the next waypoint (and its turn),
    /// then hold the course of the leg after it. Out of track mode: heading hold.
    ContinueToWaypoint,
    /// Hold the heading the ship has.
    HeadingHold,
    /// Stop steering: rudder amidships. (This stack gives no propulsion
    /// orders yet, so "slow and stop" is the rudder's part of it.)
    Stop,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// A post whose heartbeats stop for this long is gone; for the post in
    /// command that is link loss and the minimal risk condition [s], [2, 600].
    /// Default 10 s: ten heartbeats, and longer than the ~5 s RTPS needs to
    /// repair a lost burst on a poor link.
    pub link_timeout_s: f64,
    /// A command sent longer ago than this (by its stamp, on the vessel's
    /// clock) is refused as stale [s], [0.5, 60]. Default 5 s.
    pub max_command_age_s: f64,
    /// A command stamped further in the future than this is refused: the
    /// post's clock is off, and its ages mean nothing [s], [0, 10]. Default 2 s.
    pub max_clock_skew_s: f64,
    /// An offered handover not accepted within this lapses [s], [5, 600].
    pub handover_timeout_s: f64,
    /// What to do on link loss.
    pub minimal_risk_condition: MinimalRiskCondition,
    /// Loss ratios are counted over the heartbeats of this last span [s], [10, 3600].
    pub loss_window_s: f64,
    /// An active condition (link lost) is sent again this often, so the alert
    /// list's owner can tell a silent source from a cleared one [s], [1, 60].
    pub condition_refresh_s: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            link_timeout_s: 10.0,
            max_command_age_s: 5.0,
            max_clock_skew_s: 2.0,
            handover_timeout_s: 30.0,
            minimal_risk_condition: MinimalRiskCondition::ContinueToWaypoint,
            loss_window_s: 60.0,
            condition_refresh_s: 5.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid parameters: {}", .0.join("; "))]
pub struct ParamsError(pub Vec<String>);

impl Params {
    pub fn validate(&self) -> Result<(), ParamsError> {
        let mut problems = Vec::new();
        let mut range = |name: &str, v: f64, lo: f64, hi: f64| {
            if !(v.is_finite() && v >= lo && v <= hi) {
                problems.push(format!("{name} = {v} s: must be in [{lo}, {hi}] s"));
            }
        };
        range("link_timeout_s", self.link_timeout_s, 2.0, 600.0);
        range("max_command_age_s", self.max_command_age_s, 0.5, 60.0);
        range("max_clock_skew_s", self.max_clock_skew_s, 0.0, 10.0);
        range("handover_timeout_s", self.handover_timeout_s, 5.0, 600.0);
        range("loss_window_s", self.loss_window_s, 10.0, 3600.0);
        range("condition_refresh_s", self.condition_refresh_s, 1.0, 60.0);
        if problems.is_empty() { Ok(()) } else { Err(ParamsError(problems)) }
    }
}
