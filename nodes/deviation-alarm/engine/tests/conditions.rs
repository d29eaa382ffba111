//! Conditions of other monitors (alarms/conditions) in the alert list: the
//! same BAM rules as the alarm's own alerts, validation of what a source
//! sends, the silent-source watch, and the re-sent list with the stamp of its
//! last change.

mod common;

use common::time;
use deviation_alarm_engine::{AlertKind, AlertList, AlertState, Engine, Input, Output, Params, Priority};
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{Alert as AlertMsg, AlertCondition};

use AlertState::*;

const LINK: &str = "link_lost";
const SOURCE: &str = "vessel_link";

fn condition(id: &str, priority: u8, active: bool, text: &str, t: f64) -> AlertCondition {
    AlertCondition {
        header: Header::new(time(t), ""),
        source: SOURCE.into(),
        id: id.into(),
        kind: AlertMsg::KIND_LINK_LOST,
        priority,
        active,
        text: text.into(),
        value: 12.0,
        limit: 10.0,
    }
}

#[derive(Debug, Clone, Copy)]
enum Ev {
    /// The source says `link_lost` holds, with this priority and text.
    Raise(u8, &'static str),
    Clear,
    Ack,
    Silence,
    Tick,
}

#[derive(Debug, Clone, Copy)]
enum Ex {
    /// `link_lost` in this state (`Normal` also when not in the list).
    State(AlertState),
    Prio(Priority),
    Escalated(bool),
    TextIs(&'static str),
    /// An `Output::SourceSilent` / `SourceBack` / `Rejected` in this step.
    Silent,
    Back,
    Rejected,
    /// No alert list given out in this step.
    NoList,
}

struct Sim {
    eng: Engine,
}

impl Sim {
    fn new() -> Sim {
        Sim { eng: Engine::new(Params::default()).unwrap() }
    }

    fn step(&mut self, input: Input, t: f64) -> Vec<Output> {
        let out = self.eng.step(input, time(t));
        assert!(out.iter().all(Output::is_finite), "{out:?}");
        out
    }

    fn run(&mut self, script: &[(f64, Ev, &[Ex])]) {
        for &(t, ev, checks) in script {
            let input = match ev {
                Ev::Raise(p, text) => Input::Condition(Box::new(condition(LINK, p, true, text, t))),
                Ev::Clear => Input::Condition(Box::new(condition(LINK, AlertMsg::PRIORITY_ALARM, false, "", t))),
                Ev::Ack => Input::Ack { alert_id: LINK.into(), by: "post A".into() },
                Ev::Silence => Input::Silence { alert_id: LINK.into() },
                Ev::Tick => Input::Tick,
            };
            let out = self.step(input, t);
            let alert = self.eng.alert(LINK).cloned();
            let ctx = format!("t = {t} s, {ev:?}: alert {alert:#?}, out {out:#?}");
            for ex in checks {
                let ok = match *ex {
                    Ex::State(s) => alert.as_ref().map_or(Normal, |a| a.state) == s,
                    Ex::Prio(p) => alert.as_ref().is_some_and(|a| a.priority == p),
                    Ex::Escalated(e) => alert.as_ref().is_some_and(|a| a.escalated == e),
                    Ex::TextIs(s) => alert.as_ref().is_some_and(|a| a.text == s),
                    Ex::Silent => {
                        out.iter().any(|o| matches!(o, Output::SourceSilent { alert_id, .. } if alert_id == LINK))
                    }
                    Ex::Back => {
                        out.iter().any(|o| matches!(o, Output::SourceBack { alert_id, .. } if alert_id == LINK))
                    }
                    Ex::Rejected => out.iter().any(|o| matches!(o, Output::Rejected { .. })),
                    Ex::NoList => !out.iter().any(|o| matches!(o, Output::Alerts(_))),
                };
                assert!(ok, "{ex:?} fails at {ctx}");
            }
        }
    }
}

fn last_list(out: &[Output]) -> Option<&AlertList> {
    out.iter().rev().find_map(|o| if let Output::Alerts(l) = o { Some(l) } else { None })
}

const ALARM: u8 = AlertMsg::PRIORITY_ALARM;
const WARNING: u8 = AlertMsg::PRIORITY_WARNING;
const CAUTION: u8 = AlertMsg::PRIORITY_CAUTION;

#[test]
fn a_condition_is_raised_refreshed_acknowledged_and_cleared() {
    let mut sim = Sim::new();
    sim.run(&[
        (0.0, Ev::Tick, &[Ex::State(Normal)]),
        (1.0, Ev::Clear, &[Ex::State(Normal), Ex::NoList]),
        (2.0, Ev::Raise(ALARM, "Link lost"), &[Ex::State(ActiveUnacknowledged), Ex::Prio(Priority::Alarm)]),
        // A re-send that says the same is no change of the list.
        (4.0, Ev::Raise(ALARM, "Link lost"), &[Ex::State(ActiveUnacknowledged), Ex::NoList]),
        // A new text alone is taken, and goes out with the next change.
        (5.0, Ev::Raise(ALARM, "Link lost: post A"), &[Ex::TextIs("Link lost: post A"), Ex::NoList]),
        (6.0, Ev::Ack, &[Ex::State(ActiveAcknowledged)]),
        (7.0, Ev::Raise(ALARM, "Link lost: post A"), &[Ex::State(ActiveAcknowledged), Ex::NoList]),
        (8.0, Ev::Clear, &[Ex::State(Normal)]),
    ]);
    assert!(sim.eng.alert(LINK).is_none(), "an external condition back to normal is forgotten");
}

#[test]
fn a_condition_as_published_has_its_kind_source_values_and_acknowledger() {
    let mut sim = Sim::new();
    let out = sim.step(Input::Condition(Box::new(condition(LINK, ALARM, true, "Link lost", 0.0))), 0.0);
    let list = last_list(&out).expect("the list with the new alert");
    let a = list.alerts.iter().find(|a| a.id == LINK).expect("link_lost in the list");
    assert_eq!((a.kind, a.kind.code()), (AlertKind::LinkLost, AlertMsg::KIND_LINK_LOST));
    assert_eq!((a.value, a.limit, a.raised_at), (12.0, 10.0, time(0.0)));
    sim.step(Input::Ack { alert_id: LINK.into(), by: "post A".into() }, 1.0);
    assert_eq!(sim.eng.alert(LINK).map(|a| a.acknowledged_by.as_str()), Some("post A"));
}

#[test]
fn a_cleared_unacknowledged_condition_waits_for_its_acknowledgement() {
    let mut sim = Sim::new();
    sim.run(&[
        (0.0, Ev::Raise(WARNING, "Link lost"), &[Ex::State(ActiveUnacknowledged), Ex::Prio(Priority::Warning)]),
        (3.0, Ev::Clear, &[Ex::State(RectifiedUnacknowledged)]),
        // Nothing holds: the source's clears and the silent watch leave it be.
        (40.0, Ev::Tick, &[Ex::State(RectifiedUnacknowledged)]),
        (41.0, Ev::Raise(WARNING, "Link lost"), &[Ex::State(ActiveUnacknowledged)]),
        (42.0, Ev::Clear, &[Ex::State(RectifiedUnacknowledged)]),
        (43.0, Ev::Ack, &[Ex::State(Normal)]),
    ]);
}

#[test]
fn an_unacknowledged_warning_condition_escalates_and_a_silenced_one_sounds_again() {
    let mut sim = Sim::new();
    sim.run(&[
        (0.0, Ev::Raise(WARNING, "Link lost"), &[Ex::Prio(Priority::Warning)]),
        (5.0, Ev::Silence, &[Ex::State(ActiveSilenced)]),
        (10.0, Ev::Raise(WARNING, "Link lost"), &[Ex::State(ActiveSilenced)]),
        // 30 s unacknowledged, silenced or not: an alarm.
        (29.0, Ev::Raise(WARNING, "Link lost"), &[Ex::Prio(Priority::Warning), Ex::Escalated(false)]),
        (30.0, Ev::Tick, &[Ex::Prio(Priority::Alarm), Ex::Escalated(true)]),
        (35.0, Ev::Tick, &[Ex::State(ActiveUnacknowledged)]),
        // The source re-sends its warning: it stays an escalated alarm.
        (36.0, Ev::Raise(WARNING, "Link lost"), &[Ex::Prio(Priority::Alarm), Ex::Escalated(true)]),
        (37.0, Ev::Ack, &[Ex::State(ActiveAcknowledged), Ex::Prio(Priority::Alarm)]),
        (38.0, Ev::Clear, &[Ex::State(Normal)]),
        (39.0, Ev::Raise(WARNING, "Link lost"), &[Ex::Prio(Priority::Warning), Ex::Escalated(false)]),
    ]);
}

#[test]
fn a_caution_condition_needs_no_acknowledgement() {
    let mut sim = Sim::new();
    sim.run(&[
        (0.0, Ev::Raise(CAUTION, "CPA 0.8 nm"), &[Ex::State(ActiveAcknowledged), Ex::Prio(Priority::Caution)]),
        (1.0, Ev::Ack, &[Ex::Rejected, Ex::State(ActiveAcknowledged)]),
        (2.0, Ev::Clear, &[Ex::State(Normal)]),
    ]);
}

#[test]
fn a_condition_raised_in_priority_asks_for_acknowledgement_again() {
    let mut sim = Sim::new();
    sim.run(&[
        (0.0, Ev::Raise(WARNING, "CPA 0.5 nm"), &[Ex::State(ActiveUnacknowledged)]),
        (1.0, Ev::Ack, &[Ex::State(ActiveAcknowledged)]),
        (2.0, Ev::Raise(ALARM, "CPA 0.2 nm"), &[Ex::State(ActiveUnacknowledged), Ex::Prio(Priority::Alarm)]),
        (3.0, Ev::Ack, &[Ex::State(ActiveAcknowledged)]),
        // Less urgent: what was acknowledged stays acknowledged.
        (4.0, Ev::Raise(WARNING, "CPA 0.5 nm"), &[Ex::State(ActiveAcknowledged), Ex::Prio(Priority::Warning)]),
        // Down to a caution while unacknowledged: cautions have no acknowledgement.
        (5.0, Ev::Raise(ALARM, "CPA 0.2 nm"), &[Ex::State(ActiveUnacknowledged)]),
        (6.0, Ev::Raise(CAUTION, "CPA 1 nm"), &[Ex::State(ActiveAcknowledged), Ex::Prio(Priority::Caution)]),
    ]);
}

#[test]
fn a_silent_source_keeps_its_alarm_marked_once_until_it_speaks_again() {
    let mut sim = Sim::new();
    let silent = "Link lost (source vessel_link silent for 16 s)";
    sim.run(&[
        (0.0, Ev::Raise(ALARM, "Link lost"), &[Ex::State(ActiveUnacknowledged)]),
        (5.0, Ev::Raise(ALARM, "Link lost"), &[]),
        (19.9, Ev::Tick, &[Ex::TextIs("Link lost")]),
        (21.0, Ev::Tick, &[Ex::TextIs(silent), Ex::Silent, Ex::State(ActiveUnacknowledged)]),
        // Once: no new text, no new event while it stays silent.
        (60.0, Ev::Tick, &[Ex::TextIs(silent), Ex::State(ActiveUnacknowledged)]),
        (61.0, Ev::Ack, &[Ex::State(ActiveAcknowledged), Ex::TextIs(silent)]),
        (62.0, Ev::Raise(ALARM, "Link lost"), &[Ex::TextIs("Link lost"), Ex::Back, Ex::State(ActiveAcknowledged)]),
        (78.0, Ev::Tick, &[Ex::Silent]),
        // A silent source still clears its own alarm.
        (80.0, Ev::Clear, &[Ex::State(Normal)]),
    ]);
    let out = sim.step(Input::Tick, 200.0);
    assert!(!out.iter().any(|o| matches!(o, Output::SourceSilent { .. })), "a cleared condition is not watched");
}

#[test]
fn the_silent_mark_is_published_once_and_counted_in_the_summary() {
    let mut sim = Sim::new();
    sim.step(Input::Condition(Box::new(condition(LINK, ALARM, true, "Link lost", 0.0))), 0.0);
    let mut events = 0;
    let mut summary = None;
    for t in 1..=40 {
        for o in sim.step(Input::Tick, f64::from(t)) {
            match o {
                Output::SourceSilent { source, silent_s, .. } => {
                    assert_eq!(source, SOURCE);
                    assert!((15.0..17.0).contains(&silent_s), "{silent_s}");
                    events += 1;
                }
                Output::Summary(s) => summary = Some(s),
                _ => {}
            }
        }
    }
    assert_eq!(events, 1);
    let s = summary.expect("a summary every 10 s");
    assert_eq!((s.external, s.silent_sources), (1, 1));
}

#[test]
fn bad_conditions_are_rejected_with_a_reason_and_change_nothing() {
    let ok = || condition("depth", ALARM, true, "Depth 2.1 m", 0.0);
    let mut bad: Vec<(&str, AlertCondition)> = vec![
        ("empty id", AlertCondition { id: String::new(), ..ok() }),
        ("own id", AlertCondition { id: "deviation".into(), ..ok() }),
        ("own per-waypoint id", AlertCondition { id: "wheel_over/WP3".into(), ..ok() }),
        ("own id, a clear", AlertCondition { id: "position_lost".into(), active: false, ..ok() }),
        ("id too long", AlertCondition { id: "x".repeat(65), ..ok() }),
        ("priority 3", AlertCondition { priority: 3, ..ok() }),
        ("priority 255", AlertCondition { priority: 255, ..ok() }),
        ("NaN value", AlertCondition { value: f64::NAN, ..ok() }),
        ("NaN limit", AlertCondition { limit: f64::NAN, ..ok() }),
        ("infinite value", AlertCondition { value: f64::INFINITY, ..ok() }),
    ];
    bad.push(("NaN limit on a clear", AlertCondition { limit: f64::NAN, active: false, ..ok() }));
    let mut eng = Engine::new(Params::default()).unwrap();
    eng.step(Input::Tick, time(0.0));
    let before = eng.alerts();
    for (i, (what, c)) in bad.into_iter().enumerate() {
        let out = eng.step(Input::Condition(Box::new(c)), time(1.0 + i as f64 * 0.01));
        let reason = out.iter().find_map(|o| match o {
            Output::Rejected { what, reason } if what.starts_with("condition ") => Some(reason.clone()),
            _ => None,
        });
        assert!(reason.as_ref().is_some_and(|r| !r.is_empty()), "{what}: not rejected: {out:?}");
        assert!(out.iter().all(Output::is_finite), "{what}");
    }
    assert_eq!(eng.alerts(), before, "a rejected condition changed the list");
    assert!(eng.alert("depth").is_none());
    assert_eq!(eng.alert("deviation").map(|a| a.kind), Some(AlertKind::Deviation));
}

#[test]
fn only_the_source_of_an_active_condition_updates_or_clears_it() {
    let mut eng = Engine::new(Params::default()).unwrap();
    eng.step(Input::Condition(Box::new(condition(LINK, ALARM, true, "Link lost", 0.0))), time(0.0));
    let other = |active| AlertCondition { source: "ais_monitor".into(), ..condition(LINK, CAUTION, active, "x", 1.0) };
    for active in [false, true] {
        let out = eng.step(Input::Condition(Box::new(other(active))), time(1.0));
        assert!(out.iter().any(|o| matches!(o, Output::Rejected { reason, .. } if reason.contains(SOURCE))), "{out:?}");
    }
    let a = eng.alert(LINK).expect("still there");
    assert_eq!((a.state, a.priority, a.text.as_str()), (ActiveUnacknowledged, Priority::Alarm, "Link lost"));
    // Once rectified, another monitor may raise the id anew.
    eng.step(Input::Condition(Box::new(condition(LINK, ALARM, false, "", 2.0))), time(2.0));
    let out = eng.step(Input::Condition(Box::new(other(true))), time(3.0));
    assert!(!out.iter().any(|o| matches!(o, Output::Rejected { .. })), "{out:?}");
}

#[test]
fn kinds_unknown_to_this_build_are_kept_with_their_code() {
    let mut eng = Engine::new(Params::default()).unwrap();
    let c = AlertCondition { kind: 200, ..condition("ais_cpa/247123456", WARNING, true, "CPA 0.3 nm in 6 min", 0.0) };
    let out = eng.step(Input::Condition(Box::new(c)), time(0.0));
    let list = last_list(&out).expect("list");
    let a = list.alerts.iter().find(|a| a.id == "ais_cpa/247123456").expect("kept");
    assert_eq!((a.kind, a.kind.code(), a.state), (AlertKind::External(200), 200, ActiveUnacknowledged));
}

#[test]
fn a_source_cannot_grow_the_list_without_end() {
    let mut eng = Engine::new(Params::default()).unwrap();
    let mut rejected = 0;
    for i in 0..100 {
        let c = condition(&format!("target/{i}"), CAUTION, true, "CPA", 0.0);
        let out = eng.step(Input::Condition(Box::new(c)), time(0.0));
        rejected += out.iter().filter(|o| matches!(o, Output::Rejected { .. })).count();
    }
    assert_eq!(rejected, 100 - deviation_alarm_engine::MAX_EXTERNAL_ALERTS);
    // A clear still goes through, and frees a place.
    eng.step(Input::Condition(Box::new(condition("target/0", CAUTION, false, "", 1.0))), time(1.0));
    let out = eng.step(Input::Condition(Box::new(condition("target/99", CAUTION, true, "CPA", 2.0))), time(2.0));
    assert!(!out.iter().any(|o| matches!(o, Output::Rejected { .. })), "{out:?}");
}

/// The list is re-sent unchanged with the stamp of its last change; a change
/// gives a new stamp and restarts the period.
#[test]
fn the_list_is_re_sent_with_the_stamp_of_its_last_change() {
    let mut eng = Engine::new(Params::default()).unwrap();
    // The first step gives out the list, empty, for late joiners.
    let out = eng.step(Input::Tick, time(0.0));
    let first = last_list(&out).expect("the first list").clone();
    assert_eq!(first.stamp, time(0.0));
    assert!(first.alerts.is_empty() && first.plan_id.is_empty());
    let out = eng.step(Input::Condition(Box::new(condition(LINK, ALARM, true, "Link lost", 2.0))), time(2.0));
    let changed = last_list(&out).expect("the change").clone();
    assert_eq!(changed.stamp, time(2.0));
    let mut sends = Vec::new();
    let mut t = 2.0;
    while t < 9.9 {
        t += 0.5;
        // The source re-sends with a new value only: no change of the list.
        let c = AlertCondition { value: 12.0 + t, ..condition(LINK, ALARM, true, "Link lost", t) };
        let mut out = eng.step(Input::Condition(Box::new(c)), time(t));
        out.extend(eng.step(Input::Tick, time(t)));
        if let Some(l) = last_list(&out) {
            sends.push((t, l.clone()));
        }
    }
    // Before the startup grace ends (10 s) nothing of the alarm's own changes.
    assert_eq!(sends.iter().map(|(t, _)| *t).collect::<Vec<_>>(), vec![7.0], "re-sent every 5 s");
    assert_eq!(sends[0].1, changed, "the same content and stamp as the change");
    // A change: new stamp; the re-sends then repeat it.
    let out = eng.step(Input::Ack { alert_id: LINK.into(), by: "post A".into() }, time(11.0));
    let acked = last_list(&out).expect("the ack is a change").clone();
    assert_eq!(acked.stamp, time(11.0));
    let out = eng.step(Input::Tick, time(16.0));
    assert_eq!(last_list(&out), Some(&acked), "no re-send of the last change 5 s after it");
}
