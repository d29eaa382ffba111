//! The shore post's command language, for `--exec` scripts and the TUI's
//! command line. Commands are separated by `;` or new lines; `#` starts a
//! comment; an argument with spaces goes in double quotes. Degrees and knots
//! here, as an operator says them; radians from here on.
//!
//! ```text
//! take | release | handover POST | accept
//! mode track [PLAN_ID [REVISION]] | mode heading [DEG] | mode rudder DEG | mode stop
//! ack ALERT_ID | silence ALERT_ID
//! route FILE                      (RTZ or CSV waypoint table)
//! wait SECONDS | wait-sync | wait-mode MODE | wait-alert ALERT_ID [STATE ...]
//! proposal MMSI starboard|port   (steer the traffic monitor's proposed alteration: heading hold on its course)
//! status
//! vessel NAMESPACE                (the vessel the next commands go to)
//! retry SECONDS COMMAND ...       (again every second until done or SECONDS pass)
//! timeout SECONDS                 (how long the next actions and waits may take; default --action-timeout)
//! ```
//! STATE: active, unacknowledged, silenced, acknowledged, rectified, normal.

use crate::post::{Action, ModeOrder};
use crate::view::Side;
use std::path::PathBuf;
use usv_msgs::usv::{Alert, ControlStatus};

#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    Action(Action),
    /// A route file to load and send.
    RouteFile(PathBuf),
    /// Switch to the vessel of this namespace.
    Vessel(String),
    /// An action tried again every second until it is done or `seconds` pass
    /// (track control is refused until the plan is out and the position fresh).
    Retry {
        seconds: f64,
        action: Action,
    },
    /// How long the following actions (and waits) may take [s].
    Timeout(f64),
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("command {index} `{text}`: {reason}")]
pub struct ScriptError {
    pub index: usize,
    pub text: String,
    pub reason: String,
}

fn tokens(s: &str) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut any = false;
    for ch in s.chars() {
        match ch {
            '"' => {
                quoted = !quoted;
                any = true;
            }
            c if c.is_whitespace() && !quoted => {
                if any {
                    out.push(std::mem::take(&mut cur));
                    any = false;
                }
            }
            c => {
                cur.push(c);
                any = true;
            }
        }
    }
    if quoted {
        return Err("unclosed quote".into());
    }
    if any {
        out.push(cur);
    }
    Ok(out)
}

fn number(s: Option<&String>, what: &str) -> Result<f64, String> {
    let s = s.ok_or_else(|| format!("{what} missing"))?;
    let v: f64 = s.parse().map_err(|_| format!("{what} {s:?} is not a number"))?;
    if v.is_finite() { Ok(v) } else { Err(format!("{what} {s:?} is not finite")) }
}

fn state(s: &str) -> Result<Vec<u8>, String> {
    Ok(match s {
        "active" => {
            vec![Alert::STATE_ACTIVE_UNACKNOWLEDGED, Alert::STATE_ACTIVE_SILENCED, Alert::STATE_ACTIVE_ACKNOWLEDGED]
        }
        "unacknowledged" | "unack" => vec![Alert::STATE_ACTIVE_UNACKNOWLEDGED, Alert::STATE_RECTIFIED_UNACKNOWLEDGED],
        "silenced" => vec![Alert::STATE_ACTIVE_SILENCED],
        "acknowledged" | "acked" => vec![Alert::STATE_ACTIVE_ACKNOWLEDGED],
        "rectified" => vec![Alert::STATE_RECTIFIED_UNACKNOWLEDGED],
        "normal" => vec![Alert::STATE_NORMAL],
        other => return Err(format!("unknown alert state {other:?}")),
    })
}

fn mode_code(s: &str) -> Result<u8, String> {
    Ok(match s {
        "stop" => ControlStatus::MODE_STOP,
        "manual" | "rudder" => ControlStatus::MODE_MANUAL,
        "heading" => ControlStatus::MODE_HEADING,
        "track" => ControlStatus::MODE_TRACK,
        other => return Err(format!("unknown mode {other:?} (stop, rudder, heading, track)")),
    })
}

fn one(t: &[String]) -> Result<Step, String> {
    let word = t.first().map(String::as_str).unwrap_or_default();
    let arg = |i: usize, what: &str| t.get(i).cloned().ok_or_else(|| format!("{what} missing"));
    let nargs = |n: usize| {
        if t.len() > n + 1 { Err(format!("{} arguments given, {word} takes {n}", t.len() - 1)) } else { Ok(()) }
    };
    let step = match word {
        "take" => {
            nargs(0)?;
            Action::Take
        }
        "release" => {
            nargs(0)?;
            Action::Release
        }
        "handover" | "hand-over" => {
            nargs(1)?;
            Action::HandOver(arg(1, "post")?)
        }
        "accept" => {
            nargs(0)?;
            Action::Accept
        }
        "mode" => match t.get(1).map(String::as_str) {
            Some("stop") => {
                nargs(1)?;
                Action::Mode(ModeOrder::Stop)
            }
            Some("rudder" | "manual") => {
                nargs(2)?;
                let deg = number(t.get(2), "rudder angle")?;
                if deg.abs() > 45.0 {
                    return Err(format!("rudder {deg}° is beyond hard over"));
                }
                Action::Mode(ModeOrder::Manual { rudder_rad: deg.to_radians() })
            }
            Some("heading") => {
                nargs(2)?;
                let heading_rad = match t.get(2) {
                    None => None,
                    Some(_) => {
                        let deg = number(t.get(2), "heading")?;
                        if !(0.0..=360.0).contains(&deg) {
                            return Err(format!("heading {deg}° is not in 0..360"));
                        }
                        Some(deg.rem_euclid(360.0).to_radians())
                    }
                };
                Action::Mode(ModeOrder::Heading { heading_rad })
            }
            Some("track") => {
                nargs(3)?;
                let plan_id = t.get(2).cloned().unwrap_or_default();
                let revision = match t.get(3) {
                    None => 0,
                    Some(r) => r.parse().map_err(|_| format!("revision {r:?} is not a number"))?,
                };
                Action::Mode(ModeOrder::Track { plan_id, revision })
            }
            other => return Err(format!("mode {other:?}: stop, rudder DEG, heading [DEG] or track [PLAN [REV]]")),
        },
        "ack" | "acknowledge" => {
            nargs(1)?;
            Action::Ack(arg(1, "alert id")?)
        }
        "silence" => {
            nargs(1)?;
            Action::Silence(arg(1, "alert id")?)
        }
        "route" => {
            nargs(1)?;
            return Ok(Step::RouteFile(PathBuf::from(arg(1, "route file")?)));
        }
        "vessel" => {
            nargs(1)?;
            return Ok(Step::Vessel(arg(1, "namespace")?));
        }
        "wait" => {
            nargs(1)?;
            let s = number(t.get(1), "seconds")?;
            if !(0.0..=86_400.0).contains(&s) {
                return Err(format!("wait {s} s: 0 to 86400"));
            }
            Action::Wait(s)
        }
        "wait-sync" => {
            nargs(0)?;
            Action::WaitSync
        }
        "wait-mode" => {
            nargs(1)?;
            Action::WaitMode(mode_code(&arg(1, "mode")?)?)
        }
        "wait-alert" => {
            let id = arg(1, "alert id")?;
            let mut states = Vec::new();
            for s in &t[2..] {
                states.extend(state(s)?);
            }
            Action::WaitAlert { id, states }
        }
        "retry" => {
            let seconds = number(t.get(1), "seconds")?;
            if !(0.0..=86_400.0).contains(&seconds) {
                return Err(format!("retry {seconds} s: 0 to 86400"));
            }
            return match one(&t[2.min(t.len())..])? {
                Step::Action(action) if !matches!(action, Action::Wait(_)) => Ok(Step::Retry { seconds, action }),
                _ => Err("retry takes an action (not route, vessel, wait or retry)".into()),
            };
        }
        "timeout" => {
            nargs(1)?;
            let s = number(t.get(1), "seconds")?;
            if !(0.1..=86_400.0).contains(&s) {
                return Err(format!("timeout {s} s: 0.1 to 86400"));
            }
            return Ok(Step::Timeout(s));
        }
        "status" => {
            nargs(0)?;
            Action::Status
        }
        "proposal" => {
            nargs(2)?;
            let id = arg(1, "MMSI")?;
            let mmsi: u32 = id.parse().map_err(|_| format!("MMSI {id:?} is not a number"))?;
            let side = match arg(2, "side")?.as_str() {
                "starboard" | "stbd" => Side::Starboard,
                "port" => Side::Port,
                other => return Err(format!("side {other:?}: starboard or port (a speed reduction is not steered)")),
            };
            Action::Proposal { mmsi, side }
        }
        other => return Err(format!("unknown command {other:?}")),
    };
    Ok(Step::Action(step))
}

/// Parses a whole script.
pub fn parse(script: &str) -> Result<Vec<Step>, ScriptError> {
    let mut steps = Vec::new();
    let mut index = 0;
    for line in script.lines() {
        let line = line.split('#').next().unwrap_or_default();
        for cmd in line.split(';') {
            let cmd = cmd.trim();
            if cmd.is_empty() {
                continue;
            }
            index += 1;
            let err = |reason: String| ScriptError { index, text: cmd.to_owned(), reason };
            let t = tokens(cmd).map_err(err)?;
            steps.push(one(&t).map_err(|reason| ScriptError { index, text: cmd.to_owned(), reason })?);
        }
    }
    Ok(steps)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_script_of_every_command() {
        let s = parse(
            "take; mode heading 270 # west\nmode rudder -10; mode track trial 3\n\
             ack deviation; silence \"wheel_over/WP 3\"; handover \"shore post 2\"; accept; release\n\
             wait 2.5; wait-sync; wait-mode track; wait-alert link_lost active; route r.csv; vessel /usv2; status; mode stop\n\
             retry 30 mode track; timeout 300; proposal 272000001 starboard",
        )
        .unwrap();
        assert_eq!(s.len(), 20);
        assert_eq!(s[19], Step::Action(Action::Proposal { mmsi: 272000001, side: Side::Starboard }));
        assert!(parse("proposal 272000001 speed").is_err_and(|e| e.reason.contains("not steered")));
        assert!(parse("proposal CROSSER port").is_err());
        assert_eq!(s[18], Step::Timeout(300.0));
        assert_eq!(
            s[17],
            Step::Retry {
                seconds: 30.0,
                action: Action::Mode(ModeOrder::Track { plan_id: String::new(), revision: 0 })
            }
        );
        assert_eq!(s[0], Step::Action(Action::Take));
        assert_eq!(s[1], Step::Action(Action::Mode(ModeOrder::Heading { heading_rad: Some(270f64.to_radians()) })));
        assert_eq!(s[2], Step::Action(Action::Mode(ModeOrder::Manual { rudder_rad: (-10f64).to_radians() })));
        assert_eq!(s[3], Step::Action(Action::Mode(ModeOrder::Track { plan_id: "trial".into(), revision: 3 })));
        assert_eq!(s[5], Step::Action(Action::Silence("wheel_over/WP 3".into())));
        assert_eq!(s[6], Step::Action(Action::HandOver("shore post 2".into())));
        assert_eq!(s[12].clone(), Step::Action(Action::WaitAlert { id: "link_lost".into(), states: vec![0, 1, 2] }));
        assert_eq!(s[13], Step::RouteFile("r.csv".into()));
        assert_eq!(s[14], Step::Vessel("/usv2".into()));
    }

    #[test]
    fn mistakes_are_named() {
        for (script, needle) in [
            ("take; mode heading 400", "command 2 `mode heading 400`: heading 400° is not in 0..360"),
            ("mode rudder", "rudder angle missing"),
            ("mode rudder 50", "beyond hard over"),
            ("mode rudder nan", "not finite"),
            ("ack", "alert id missing"),
            ("fly", "unknown command \"fly\""),
            ("take now", "1 arguments given, take takes 0"),
            ("silence \"x", "unclosed quote"),
            ("wait-alert x purple", "unknown alert state"),
            ("mode track p x", "revision \"x\" is not a number"),
            ("retry 5 vessel /x", "retry takes an action"),
            ("retry x take", "seconds \"x\" is not a number"),
        ] {
            let e = parse(script).expect_err(script).to_string();
            assert!(e.contains(needle), "{script}: {e}");
        }
    }
}
