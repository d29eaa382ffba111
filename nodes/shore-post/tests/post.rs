//! The shore post's engine against a scripted vessel: resynchronisation
//! before commanding, each action waiting for the vessel's answer and its
//! effect, refusals reported with the vessel's reason, round trip from the
//! echo.

use shore_post::post::{Action, Input, ModeOrder, Output, Post};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{
    Alert, AlertList, CommandAuthority, CommandResult, ControlCommand, ControlStatus, LinkPeer, Trajectory,
    VesselHeartbeat,
};

fn t(s: f64) -> Time {
    Time::from_secs_f64(5000.0 + s)
}

struct Vessel {
    seq: u32,
    status_seq: u32,
}

impl Vessel {
    fn heartbeat(&mut self, at: f64, echo: Option<(u32, Time, f64)>) -> Input {
        self.seq += 1;
        // The vessel sees the post resynchronised (what it judges from the
        // post's heartbeats is vessel-link's test, not this one's).
        // Without an echo given: it has heard the post's newest heartbeat.
        let (last_seq, last_stamp, echo_hold_s) = echo.unwrap_or((u32::MAX, Time::default(), 0.0));
        let peers = vec![LinkPeer {
            post_id: "Odesa".into(),
            last_seq,
            last_stamp,
            echo_hold_s,
            alive: true,
            synchronised: true,
            ..LinkPeer::default()
        }];
        Input::VesselHeartbeat(Box::new(VesselHeartbeat {
            header: Header::new(t(at), ""),
            seq: self.seq,
            command_holder: "Odesa".into(),
            plan_id: "trial".into(),
            plan_revision: 2,
            alerts_stamp: t(-10.0),
            peers,
            ..VesselHeartbeat::default()
        }))
    }

    fn status(&mut self, mode: u8, by: &str, reason: &str) -> Input {
        self.status_seq += 1;
        Input::Status(Box::new(ControlStatus {
            seq: self.status_seq,
            mode,
            commanded_by: by.into(),
            mode_reason: reason.into(),
            ..ControlStatus::default()
        }))
    }
}

fn plan() -> Input {
    Input::Plan(Box::new(Trajectory { plan_id: "trial".into(), revision: 2, ..Trajectory::default() }))
}

fn alerts(state: u8) -> Input {
    Input::Alerts(Box::new(AlertList {
        header: Header::new(t(-10.0), ""),
        alerts: vec![Alert {
            id: "xte".into(),
            state,
            priority: Alert::PRIORITY_ALARM,
            text: "XTE 40 m".into(),
            ..Alert::default()
        }],
        ..AlertList::default()
    }))
}

fn result(topic: u8, seq: u32, accepted: bool, reason: &str) -> Input {
    Input::Result(CommandResult {
        header: Header::default(),
        post_id: "Odesa".into(),
        seq,
        topic,
        accepted,
        reason: reason.into(),
    })
}

fn done(out: &[Output]) -> Option<(bool, String)> {
    out.iter().find_map(|o| if let Output::Done { ok, text } = o { Some((*ok, text.clone())) } else { None })
}

/// A post with the link up and everything received.
fn synced() -> (Post, Vessel) {
    let mut post = Post::new("Odesa", 10.0, 20.0);
    let mut v = Vessel { seq: 0, status_seq: 0 };
    post.step(v.heartbeat(0.0, None), t(0.05));
    post.step(plan(), t(0.1));
    post.step(alerts(Alert::STATE_ACTIVE_UNACKNOWLEDGED), t(0.1));
    post.step(v.status(ControlStatus::MODE_TRACK, "Odesa", ""), t(0.2));
    assert!(post.link.synchronised(t(0.3)), "{:?}", post.link.missing(t(0.3)));
    (post, v)
}

#[test]
fn nothing_is_sent_before_the_post_is_resynchronised() {
    let mut post = Post::new("Odesa", 10.0, 5.0);
    let mut v = Vessel { seq: 0, status_seq: 0 };
    post.step(v.heartbeat(0.0, None), t(0.0));
    let out = post.step(Input::Action(Action::Mode(ModeOrder::Stop)), t(0.1));
    assert!(!out.iter().any(|o| matches!(o, Output::Command(_))), "{out:?}");
    assert_eq!(post.link.missing(t(0.1)), vec!["plan trial revision 2", "the alert list", "the controller status"]);
    post.step(plan(), t(0.5));
    post.step(alerts(Alert::STATE_NORMAL), t(0.6));
    // Still no status: the action times out and says what was missing.
    let mut out = Vec::new();
    for i in 1..=6 {
        out.extend(post.step(v.heartbeat(f64::from(i), None), t(f64::from(i))));
        out.extend(post.step(Input::Tick, t(f64::from(i))));
    }
    let (ok, text) = done(&out).expect("done");
    assert!(!ok && text.contains("not resynchronised (missing the controller status)"), "{text}");
    // With it, the command goes out at once.
    post.step(v.status(ControlStatus::MODE_TRACK, "", ""), t(6.5));
    let out = post.step(Input::Action(Action::Mode(ModeOrder::Stop)), t(6.6));
    assert!(
        out.iter().any(|o| matches!(o, Output::Command(c) if c.mode == ControlCommand::MODE_STOP && c.seq == 1)),
        "{out:?}"
    );
}

#[test]
fn a_mode_command_is_done_when_the_controller_is_in_the_mode() {
    let (mut post, mut v) = synced();
    let out = post.step(Input::Action(Action::Mode(ModeOrder::Heading { heading_rad: Some(4.71) })), t(1.0));
    let c = out.iter().find_map(|o| if let Output::Command(c) = o { Some(c.clone()) } else { None }).expect("sent");
    assert_eq!((c.post_id.as_str(), c.seq, c.mode, c.heading_rad), ("Odesa", 1, ControlCommand::MODE_HEADING, 4.71));
    assert_eq!(c.header.stamp, t(1.0));
    assert!(done(&post.step(result(CommandResult::TOPIC_COMMAND, 1, true, "passed on"), t(1.1))).is_none());
    // A status of the old mode is not the answer.
    assert!(done(&post.step(v.status(ControlStatus::MODE_TRACK, "Odesa", ""), t(1.15))).is_none());
    let (ok, text) = done(&post.step(v.status(ControlStatus::MODE_HEADING, "Odesa", ""), t(1.2))).expect("done");
    assert!(ok && text.contains("heading hold by Odesa"), "{text}");
    assert!(!post.busy());
}

#[test]
fn refusals_of_the_vessel_and_of_the_controller_are_reported() {
    let (mut post, mut v) = synced();
    post.step(Input::Action(Action::Take), t(1.0));
    let (ok, text) = done(
        &post.step(result(CommandResult::TOPIC_AUTHORITY, 1, false, "Izmail holds command: it must hand over"), t(1.1)),
    )
    .expect("done");
    assert!(!ok && text.contains("refused by the vessel: Izmail holds command"), "{text}");
    // A result for another seq or topic is not this action's.
    post.step(Input::Action(Action::Mode(ModeOrder::Track { plan_id: "other".into(), revision: 0 })), t(2.0));
    assert!(done(&post.step(result(CommandResult::TOPIC_AUTHORITY, 1, true, ""), t(2.1))).is_none());
    assert!(done(&post.step(result(CommandResult::TOPIC_COMMAND, 1, true, ""), t(2.2))).is_none());
    let (ok, text) = done(
        &post.step(v.status(ControlStatus::MODE_TRACK, "Odesa", "track refused: the plan in force is trial"), t(2.3)),
    )
    .expect("done");
    assert!(!ok && text.contains("refused by the track controller: track refused"), "{text}");
}

#[test]
fn authority_actions_and_acks() {
    let (mut post, _v) = synced();
    let out = post.step(Input::Action(Action::HandOver("Izmail".into())), t(1.0));
    assert!(out.iter().any(|o| matches!(o, Output::Authority(a) if a.action == CommandAuthority::ACTION_HAND_OVER && a.to_post_id == "Izmail")));
    let (ok, _) = done(&post.step(result(CommandResult::TOPIC_AUTHORITY, 1, true, "offered"), t(1.1))).expect("done");
    assert!(ok);
    let out = post.step(Input::Action(Action::Ack("xte".into())), t(2.0));
    assert!(out.iter().any(|o| matches!(o, Output::Ack(a) if a.alert_id == "xte" && a.by == "Odesa" && a.seq == 1)));
    assert!(done(&post.step(result(CommandResult::TOPIC_ALARM_ACK, 1, true, ""), t(2.1))).is_none());
    let (ok, text) = done(&post.step(alerts(Alert::STATE_ACTIVE_ACKNOWLEDGED), t(2.2))).expect("done");
    assert!(ok && text.contains("xte is active, acknowledged"), "{text}");
}

#[test]
fn round_trip_from_the_vessels_echo_and_link_loss() {
    let (mut post, mut v) = synced();
    let out = post.step(Input::Tick, t(1.0));
    let hb =
        out.iter().find_map(|o| if let Output::Heartbeat(h) = o { Some(h.clone()) } else { None }).expect("heartbeat");
    assert_eq!((hb.echo_seq, hb.synchronised, hb.plan_revision), (1, true, 2));
    assert!((hb.echo_hold_s - 0.95).abs() < 1e-6);
    // The vessel echoes it 0.2 s later having held it 0.05 s: round trip 0.15 s.
    post.step(v.heartbeat(1.2, Some((hb.seq, hb.header.stamp, 0.05))), t(1.2));
    assert!((post.link.round_trip_s() - 0.15).abs() < 1e-6, "{}", post.link.round_trip_s());
    // Silence: after 10 s the link is down, and the post says so once.
    let mut logs = Vec::new();
    for i in 2..=13 {
        logs.extend(post.step(Input::Tick, t(f64::from(i))));
    }
    let lost: Vec<_> = logs
        .iter()
        .filter(|o| matches!(o, Output::Log { text, .. } if text.contains("link to the vessel lost")))
        .collect();
    assert_eq!(lost.len(), 1, "{logs:?}");
    assert!(!post.link.synchronised(t(13.0)));
    // Back: resynchronising until a status comes after it, and until the
    // vessel has heard a heartbeat of ours sent since (its word from before
    // the outage does not count).
    post.step(v.heartbeat(14.0, Some((hb.seq, hb.header.stamp, 0.05))), t(14.0));
    assert_eq!(post.link.missing(t(14.0)), vec!["the controller status"]);
    post.step(v.status(ControlStatus::MODE_HEADING, "vessel-link (minimal risk)", ""), t(14.1));
    assert_eq!(post.link.missing(t(14.1)), vec!["the vessel's confirmation"]);
    post.step(v.heartbeat(14.5, None), t(14.5));
    assert!(post.link.synchronised(t(14.6)));
}

#[test]
fn one_action_at_a_time() {
    let (mut post, _v) = synced();
    post.step(Input::Action(Action::Take), t(1.0));
    let (ok, text) = done(&post.step(Input::Action(Action::Release), t(1.1))).expect("refused");
    assert!(!ok && text.contains("still busy with take command"), "{text}");
}

fn crossing_picture(dangerous: bool) -> Input {
    use usv_msgs::usv::{TrafficPicture, TrafficTarget};
    Input::Traffic(Box::new(TrafficPicture {
        header: Header::new(t(0.9), ""),
        targets: vec![TrafficTarget {
            mmsi: 272000001,
            name: "CROSSER".into(),
            dangerous,
            advice_valid: dangerous,
            manoeuvre_needed: dangerous,
            // 061.2° to starboard from 000.5°: shown as 62°, steered on 062° (061.5°: at least the proposal).
            starboard_valid: true,
            starboard_alteration_rad: 61.2f64.to_radians(),
            starboard_course_rad: 61.7f64.to_radians(),
            port_valid: false,
            ..TrafficTarget::default()
        }],
        ..TrafficPicture::default()
    }))
}

#[test]
fn a_traffic_proposal_is_steered_as_shown_only_when_the_operator_asks_and_it_stands() {
    use shore_post::view::Side;
    let (mut post, _) = synced();
    // No picture yet: refused here, nothing sent.
    let out = post.step(Input::Action(Action::Proposal { mmsi: 272000001, side: Side::Starboard }), t(0.5));
    assert!(!out.iter().any(|o| matches!(o, Output::Command(_))), "{out:?}");
    let (ok, text) = done(&out).expect("refused");
    assert!(!ok && text.contains("no traffic picture"), "{text}");
    // The picture alone sends nothing: a proposal is advice.
    let out = post.step(crossing_picture(true), t(1.0));
    assert!(!out.iter().any(|o| matches!(o, Output::Command(_))), "{out:?}");
    // No port option: refused with the reason.
    let (ok, text) =
        done(&post.step(Input::Action(Action::Proposal { mmsi: 272000001, side: Side::Port }), t(1.1))).expect("done");
    assert!(!ok && text.contains("no alteration to port"), "{text}");
    // Starboard: heading hold on the whole-degree course the operator was shown.
    let out = post.step(Input::Action(Action::Proposal { mmsi: 272000001, side: Side::Starboard }), t(1.2));
    let c = out.iter().find_map(|o| if let Output::Command(c) = o { Some(c.clone()) } else { None }).expect("sent");
    assert_eq!(c.mode, ControlCommand::MODE_HEADING);
    assert!((c.heading_rad.to_degrees() - 62.0).abs() < 1e-9, "{}°", c.heading_rad.to_degrees());
    assert!(
        out.iter().any(
            |o| matches!(o, Output::Log { text, .. } if text.contains("alter 62° to starboard → 062° for CROSSER"))
        ),
        "{out:?}"
    );
}

#[test]
fn no_proposal_is_steered_from_an_old_picture_or_for_a_target_no_longer_dangerous() {
    use shore_post::view::Side;
    let (mut post, _) = synced();
    post.step(crossing_picture(false), t(1.0));
    let (ok, text) =
        done(&post.step(Input::Action(Action::Proposal { mmsi: 272000001, side: Side::Starboard }), t(1.1)))
            .expect("done");
    assert!(!ok && text.contains("not dangerous"), "{text}");
    post.step(crossing_picture(true), t(2.0));
    let (ok, text) =
        done(&post.step(Input::Action(Action::Proposal { mmsi: 999, side: Side::Starboard }), t(2.5))).expect("done");
    assert!(!ok && text.contains("no target 999"), "{text}");
    let (ok, text) =
        done(&post.step(Input::Action(Action::Proposal { mmsi: 272000001, side: Side::Starboard }), t(9.0)))
            .expect("done");
    assert!(!ok && text.contains("7 s old"), "{text}");
}
