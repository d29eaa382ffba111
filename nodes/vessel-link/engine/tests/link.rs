//! The vessel side of the shore link, case by case: who may command, which
//! frames are refused and why, the minimal risk condition and its end.

use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{
    AlarmAck, Alert, AlertCondition, CommandAuthority, CommandResult, ControlCommand, ControlStatus, Route,
    RouteWaypoint, ShoreHeartbeat, VesselHeartbeat,
};
use vessel_link_engine::{Engine, Input, MRC_POST, MinimalRiskCondition, Output, Params, Refusal};

fn t(s: f64) -> Time {
    Time::from_secs_f64(1000.0 + s)
}

/// A vessel link with a plan in force, an alert list and a controller in
/// track mode, and the shore posts around it.
struct Rig {
    engine: Engine,
    now: f64,
    /// Newest vessel heartbeat, as the posts echo it.
    last: Option<VesselHeartbeat>,
    seqs: std::collections::BTreeMap<String, u32>,
    heartbeat_seqs: std::collections::BTreeMap<String, u32>,
}

fn status(mode: u8, waypoint: u32) -> ControlStatus {
    ControlStatus {
        mode,
        track_valid: mode == ControlStatus::MODE_TRACK,
        waypoint_index: waypoint,
        track_course_rad: 1.0,
        plan_id: "trial".into(),
        plan_revision: 2,
        ..ControlStatus::default()
    }
}

impl Rig {
    fn new(params: Params) -> Rig {
        let mut engine = Engine::new(params).expect("valid parameters");
        engine.step(Input::Plan { plan_id: "trial".into(), revision: 2 }, t(0.0));
        engine.step(Input::Alerts { stamp: t(-5.0) }, t(0.0));
        engine.step(Input::Status(Box::new(status(ControlStatus::MODE_TRACK, 1))), t(0.0));
        let mut rig =
            Rig { engine, now: 0.0, last: None, seqs: Default::default(), heartbeat_seqs: Default::default() };
        rig.tick();
        rig
    }

    fn step(&mut self, input: Input) -> Vec<Output> {
        let out = self.engine.step(input, t(self.now));
        for o in &out {
            if let Output::Heartbeat(h) = o {
                self.last = Some((**h).clone());
            }
        }
        out
    }

    fn tick(&mut self) -> Vec<Output> {
        self.step(Input::Tick)
    }

    /// A heartbeat from `post`, resynchronised with what the last vessel heartbeat declared.
    fn heartbeat(&mut self, post: &str) -> Vec<Output> {
        let hb = self.heartbeat_msg(post, true);
        self.step(Input::ShoreHeartbeat(hb))
    }

    fn heartbeat_msg(&mut self, post: &str, synchronised: bool) -> ShoreHeartbeat {
        let seq = self.heartbeat_seqs.entry(post.into()).or_default();
        *seq += 1;
        let last = self.last.clone().unwrap_or_default();
        ShoreHeartbeat {
            header: Header::new(t(self.now), ""),
            post_id: post.into(),
            seq: *seq,
            echo_seq: last.seq,
            echo_stamp: last.header.stamp,
            echo_hold_s: 0.1,
            synchronised,
            plan_id: last.plan_id.clone(),
            plan_revision: last.plan_revision,
            alerts_stamp: last.alerts_stamp,
            round_trip_s: f64::NAN,
            loss_ratio: 0.0,
        }
    }

    fn next_seq(&mut self, post: &str, topic: &str) -> u32 {
        let s = self.seqs.entry(format!("{post}/{topic}")).or_default();
        *s += 1;
        *s
    }

    fn authority(&mut self, post: &str, action: u8, to: &str) -> Vec<Output> {
        let seq = self.next_seq(post, "authority");
        self.step(Input::Authority(CommandAuthority {
            header: Header::new(t(self.now), ""),
            post_id: post.into(),
            seq,
            action,
            to_post_id: to.into(),
        }))
    }

    fn command_msg(&mut self, post: &str, mode: u8) -> ControlCommand {
        let seq = self.next_seq(post, "command");
        ControlCommand {
            header: Header::new(t(self.now), ""),
            post_id: post.into(),
            seq,
            mode,
            heading_rad: f64::NAN,
            ..ControlCommand::default()
        }
    }

    fn command(&mut self, post: &str, mode: u8) -> Vec<Output> {
        let c = self.command_msg(post, mode);
        self.step(Input::Command(c))
    }

    /// Runs `seconds` of heartbeat periods (1 s) with heartbeats from `posts`.
    fn run(&mut self, seconds: u32, posts: &[&str]) -> Vec<Output> {
        let mut out = Vec::new();
        for _ in 0..seconds {
            self.now += 1.0;
            for p in posts {
                out.extend(self.heartbeat(p));
            }
            out.extend(self.tick());
        }
        out
    }

    /// A post that has heartbeats going and holds command.
    fn with_holder(params: Params, post: &str) -> Rig {
        let mut rig = Rig::new(params);
        rig.run(2, &[post]);
        let out = rig.authority(post, CommandAuthority::ACTION_TAKE, "");
        assert_eq!(accepted(&out), Some(true), "{out:?}");
        rig
    }
}

fn result(out: &[Output]) -> Option<&CommandResult> {
    out.iter().find_map(|o| if let Output::Result(r) = o { Some(r) } else { None })
}

fn accepted(out: &[Output]) -> Option<bool> {
    result(out).map(|r| r.accepted)
}

fn forwarded(out: &[Output]) -> Vec<&ControlCommand> {
    out.iter().filter_map(|o| if let Output::Command(c) = o { Some(c) } else { None }).collect()
}

fn conditions(out: &[Output]) -> Vec<&AlertCondition> {
    out.iter().filter_map(|o| if let Output::Condition(c) = o { Some(c) } else { None }).collect()
}

fn refused_for(out: &[Output], needle: &str) {
    let r = result(out).unwrap_or_else(|| panic!("no result in {out:?}"));
    assert!(!r.accepted, "accepted: {r:?}");
    assert!(r.reason.contains(needle), "reason {:?} does not say {needle:?}", r.reason);
    assert!(forwarded(out).is_empty(), "a refused command went on: {out:?}");
}

#[test]
fn the_holder_commands_and_a_second_post_is_refused() {
    let mut rig = Rig::with_holder(Params::default(), "Odesa");
    rig.run(1, &["Odesa", "Izmail"]);
    let out = rig.command("Odesa", ControlCommand::MODE_HEADING);
    assert_eq!(accepted(&out), Some(true), "{out:?}");
    let f = forwarded(&out);
    assert_eq!(f.len(), 1);
    assert_eq!((f[0].post_id.as_str(), f[0].mode), ("Odesa", ControlCommand::MODE_HEADING));

    let out = rig.command("Izmail", ControlCommand::MODE_STOP);
    refused_for(&out, "Izmail does not hold command (Odesa does)");
    let out = rig.authority("Izmail", CommandAuthority::ACTION_TAKE, "");
    refused_for(&out, "Odesa holds command: it must hand over");
    assert_eq!(rig.engine.holder(), Some("Odesa"));
    assert_eq!(rig.engine.refusals().get(&Refusal::NotInCommand), Some(&1));
    assert_eq!(rig.engine.refusals().get(&Refusal::Authority), Some(&1));
}

#[test]
fn nobody_commands_before_taking_command() {
    let mut rig = Rig::new(Params::default());
    rig.run(1, &["Odesa"]);
    let out = rig.command("Odesa", ControlCommand::MODE_STOP);
    refused_for(&out, "nobody does: take it first");
}

#[test]
fn replayed_reordered_stale_and_future_frames_are_refused() {
    let mut rig = Rig::with_holder(Params::default(), "Odesa");
    let first = rig.command_msg("Odesa", ControlCommand::MODE_HEADING);
    assert_eq!(accepted(&rig.step(Input::Command(first.clone()))), Some(true));
    // The same frame again, as a replay would send it.
    refused_for(&rig.step(Input::Command(first.clone())), "out of sequence: seq 1, last accepted 1");
    // An older one arriving after a newer.
    let second = rig.command_msg("Odesa", ControlCommand::MODE_TRACK);
    let third = rig.command_msg("Odesa", ControlCommand::MODE_HEADING);
    assert_eq!(accepted(&rig.step(Input::Command(third))), Some(true));
    refused_for(&rig.step(Input::Command(second)), "out of sequence: seq 2, last accepted 3");
    // Sent 6 s ago (limit 5 s), and 3 s in the future (limit 2 s).
    let mut stale = rig.command_msg("Odesa", ControlCommand::MODE_STOP);
    stale.header.stamp = t(rig.now - 6.0);
    refused_for(&rig.step(Input::Command(stale)), "stale: sent 6.0 s ago (limit 5.0 s)");
    let mut future = rig.command_msg("Odesa", ControlCommand::MODE_STOP);
    future.header.stamp = t(rig.now + 3.0);
    refused_for(&rig.step(Input::Command(future)), "ahead of the vessel's clock");
    // A refused frame does not use up its seq for the next good one? It
    // does not matter: seqs only have to rise.
    let good = rig.command_msg("Odesa", ControlCommand::MODE_STOP);
    assert_eq!(accepted(&rig.step(Input::Command(good))), Some(true));
    let r = rig.engine.refusals();
    assert_eq!(
        (r.get(&Refusal::OutOfSequence), r.get(&Refusal::Stale), r.get(&Refusal::FutureStamp)),
        (Some(&2), Some(&1), Some(&1))
    );
}

#[test]
fn garbage_commands_are_refused_not_passed_on() {
    let mut rig = Rig::with_holder(Params::default(), "Odesa");
    let mut c = rig.command_msg("Odesa", ControlCommand::MODE_MANUAL);
    c.rudder_rad = f64::NAN;
    refused_for(&rig.step(Input::Command(c)), "not a command");
    let mut c = rig.command_msg("Odesa", 9);
    c.rudder_rad = 0.0;
    refused_for(&rig.step(Input::Command(c)), "not a command");
    let mut c = rig.command_msg("Odesa", ControlCommand::MODE_HEADING);
    c.heading_rad = f64::INFINITY;
    refused_for(&rig.step(Input::Command(c)), "not a command");
    let mut c = rig.command_msg("Odesa", ControlCommand::MODE_STOP);
    c.seq = 0;
    refused_for(&rig.step(Input::Command(c)), "seq 0");
    let mut c = rig.command_msg("Odesa", ControlCommand::MODE_STOP);
    c.header.stamp.nanosec = 2_000_000_000;
    refused_for(&rig.step(Input::Command(c)), "bad stamp");
}

#[test]
fn a_post_that_is_not_resynchronised_may_not_command() {
    let mut rig = Rig::with_holder(Params::default(), "Odesa");
    // The post says it is still resynchronising.
    rig.now += 1.0;
    let hb = rig.heartbeat_msg("Odesa", false);
    rig.step(Input::ShoreHeartbeat(hb));
    refused_for(&rig.command("Odesa", ControlCommand::MODE_STOP), "still resynchronising");
    // It says it is, but holds an older plan revision than the vessel declared.
    rig.step(Input::Plan { plan_id: "trial".into(), revision: 3 });
    rig.tick();
    let mut hb = rig.heartbeat_msg("Odesa", true);
    hb.plan_revision = 2;
    rig.step(Input::ShoreHeartbeat(hb));
    refused_for(
        &rig.command("Odesa", ControlCommand::MODE_STOP),
        "revision 2, the vessel declared \"trial\" revision 3",
    );
    // An alert list older than the declared one.
    rig.step(Input::Alerts { stamp: t(rig.now) });
    rig.tick();
    let mut hb = rig.heartbeat_msg("Odesa", true);
    hb.alerts_stamp = t(-5.0);
    rig.step(Input::ShoreHeartbeat(hb));
    refused_for(&rig.command("Odesa", ControlCommand::MODE_STOP), "alert list is older");
    // Caught up.
    rig.heartbeat("Odesa");
    assert_eq!(accepted(&rig.command("Odesa", ControlCommand::MODE_STOP)), Some(true));
    // A new alert after the heartbeat the post echoes does not lock it out:
    // it is judged against what it had been told.
    rig.step(Input::Alerts { stamp: t(rig.now + 0.5) });
    assert_eq!(accepted(&rig.command("Odesa", ControlCommand::MODE_STOP)), Some(true));
}

#[test]
fn handover_is_offered_and_accepted() {
    let mut rig = Rig::with_holder(Params::default(), "Odesa");
    rig.run(1, &["Odesa", "Izmail"]);
    refused_for(&rig.authority("Izmail", CommandAuthority::ACTION_ACCEPT, ""), "no handover to this post is pending");
    refused_for(&rig.authority("Odesa", CommandAuthority::ACTION_HAND_OVER, "Reni"), "no heartbeat from Reni");
    assert_eq!(accepted(&rig.authority("Odesa", CommandAuthority::ACTION_HAND_OVER, "Izmail")), Some(true));
    rig.run(1, &["Odesa", "Izmail"]);
    assert_eq!(rig.last.as_ref().map(|h| h.handover_to.as_str()), Some("Izmail"));
    // Until accepted, the holder still commands.
    assert_eq!(accepted(&rig.command("Odesa", ControlCommand::MODE_HEADING)), Some(true));
    let out = rig.authority("Izmail", CommandAuthority::ACTION_ACCEPT, "");
    assert_eq!(accepted(&out), Some(true), "{out:?}");
    assert_eq!(rig.engine.holder(), Some("Izmail"));
    refused_for(&rig.command("Odesa", ControlCommand::MODE_STOP), "Odesa does not hold command (Izmail does)");
    assert_eq!(accepted(&rig.command("Izmail", ControlCommand::MODE_STOP)), Some(true));
}

#[test]
fn an_offered_handover_lapses() {
    let mut rig = Rig::with_holder(Params::default(), "Odesa");
    rig.run(1, &["Odesa", "Izmail"]);
    assert_eq!(accepted(&rig.authority("Odesa", CommandAuthority::ACTION_HAND_OVER, "Izmail")), Some(true));
    rig.run(31, &["Odesa", "Izmail"]);
    refused_for(&rig.authority("Izmail", CommandAuthority::ACTION_ACCEPT, ""), "no handover");
    assert_eq!(rig.engine.holder(), Some("Odesa"));
}

#[test]
fn command_is_released_only_when_the_ship_is_not_steered() {
    let mut rig = Rig::with_holder(Params::default(), "Odesa");
    refused_for(&rig.authority("Odesa", CommandAuthority::ACTION_RELEASE, ""), "hand over, or stop first");
    rig.step(Input::Status(Box::new(status(ControlStatus::MODE_STOP, 0))));
    assert_eq!(accepted(&rig.authority("Odesa", CommandAuthority::ACTION_RELEASE, "")), Some(true));
    assert_eq!(rig.engine.holder(), None);
}

#[test]
fn link_loss_enters_heading_hold_and_the_holder_ends_it() {
    let params = Params { minimal_risk_condition: MinimalRiskCondition::HeadingHold, ..Params::default() };
    let mut rig = Rig::with_holder(params, "Odesa");
    // Heartbeats stop. Within the 10 s timeout nothing happens.
    let out = rig.run(10, &[]);
    assert!(forwarded(&out).is_empty(), "{out:?}");
    assert!(!rig.engine.link_lost());
    let out = rig.run(1, &[]);
    let f = forwarded(&out);
    assert_eq!(f.len(), 1, "{out:?}");
    assert_eq!((f[0].post_id.as_str(), f[0].mode), (MRC_POST, ControlCommand::MODE_HEADING));
    assert!(f[0].heading_rad.is_nan(), "present heading");
    let c = conditions(&out);
    assert_eq!(c.len(), 1);
    assert!(c[0].active && c[0].kind == Alert::KIND_LINK_LOST && c[0].priority == Alert::PRIORITY_ALARM, "{c:?}");
    assert!(c[0].value > 10.0 && c[0].limit == 10.0);
    let hb = rig.last.clone().expect("heartbeat");
    assert_eq!((hb.link_state, hb.minimal_risk_active), (VesselHeartbeat::LINK_LOST, true));
    // Re-sent while active, every condition_refresh_s (5 s).
    let out = rig.run(5, &[]);
    assert_eq!(conditions(&out).len(), 1);
    assert!(forwarded(&out).is_empty(), "the order is given once: {out:?}");
    // Another post cannot command in the meantime — but may take command,
    // since the holder's link is lost.
    rig.run(1, &["Izmail"]);
    refused_for(&rig.command("Izmail", ControlCommand::MODE_STOP), "does not hold command");
    // The link returns: the condition clears, the minimal risk condition stays.
    let out = rig.run(1, &["Odesa"]);
    let c = conditions(&out);
    assert_eq!(c.len(), 1);
    assert!(!c[0].active);
    assert!(rig.engine.in_minimal_risk());
    assert_eq!(rig.last.as_ref().map(|h| h.link_state), Some(VesselHeartbeat::LINK_UP));
    // The holder, resynchronised, commands: it ends.
    assert_eq!(accepted(&rig.command("Odesa", ControlCommand::MODE_TRACK)), Some(true));
    assert!(!rig.engine.in_minimal_risk());
}

#[test]
fn another_post_may_take_command_when_the_holders_link_is_lost() {
    let mut rig = Rig::with_holder(Params::default(), "Odesa");
    rig.run(12, &["Izmail"]);
    assert!(rig.engine.link_lost());
    let out = rig.authority("Izmail", CommandAuthority::ACTION_TAKE, "");
    assert_eq!(accepted(&out), Some(true), "{out:?}");
    assert!(result(&out).is_some_and(|r| r.reason.contains("the link to Odesa was lost")));
    rig.run(1, &["Izmail"]);
    assert!(!rig.engine.link_lost(), "Izmail's link is up");
}

#[test]
fn continue_to_waypoint_follows_the_plan_then_holds_the_course() {
    let mut rig = Rig::with_holder(Params::default(), "Odesa");
    let out = rig.run(11, &[]);
    assert!(rig.engine.link_lost());
    assert!(forwarded(&out).is_empty(), "in track mode it keeps following the plan: {out:?}");
    assert!(rig.last.as_ref().is_some_and(|h| h.minimal_risk_text.contains("through waypoint 1")));
    // Still on the leg to waypoint 1, then in its turn: nothing.
    let out = rig.step(Input::Status(Box::new(status(ControlStatus::MODE_TRACK, 1))));
    assert!(forwarded(&out).is_empty());
    // On the next leg: hold its course.
    let out = rig.step(Input::Status(Box::new(status(ControlStatus::MODE_TRACK, 2))));
    let f = forwarded(&out);
    assert_eq!(f.len(), 1, "{out:?}");
    assert_eq!((f[0].mode, f[0].heading_rad), (ControlCommand::MODE_HEADING, 1.0));
    let out = rig.step(Input::Status(Box::new(status(ControlStatus::MODE_HEADING, 0))));
    assert!(forwarded(&out).is_empty(), "once: {out:?}");
}

#[test]
fn stop_puts_the_rudder_amidships_and_a_stopped_ship_gets_no_order() {
    let params = Params { minimal_risk_condition: MinimalRiskCondition::Stop, ..Params::default() };
    let mut rig = Rig::with_holder(params.clone(), "Odesa");
    let out = rig.run(11, &[]);
    let f = forwarded(&out);
    assert_eq!(f.len(), 1);
    assert_eq!(f[0].mode, ControlCommand::MODE_STOP);

    let mut rig = Rig::with_holder(params, "Odesa");
    rig.step(Input::Status(Box::new(status(ControlStatus::MODE_STOP, 0))));
    let out = rig.run(11, &[]);
    assert!(forwarded(&out).is_empty());
    assert!(rig.engine.link_lost(), "the alert is raised all the same");
}

#[test]
fn round_trip_and_loss_are_measured_from_the_echo() {
    let mut rig = Rig::new(Params::default());
    // Heartbeat 1 was sent at t = 0; the post receives it and answers 0.3 s
    // later having held it 0.1 s: the round trip is 0.2 s.
    rig.now = 0.3;
    rig.heartbeat("Odesa");
    rig.tick();
    let peer = rig.last.as_ref().and_then(|h| h.peers.first().cloned()).expect("peer");
    assert!((peer.round_trip_s - 0.2).abs() < 1e-6, "{peer:?}");
    // Lose every other heartbeat of the post.
    for _ in 0..20 {
        rig.now += 1.0;
        let _lost = rig.heartbeat_msg("Odesa", true);
        rig.now += 1.0;
        rig.heartbeat("Odesa");
        rig.tick();
    }
    let peer = rig.last.as_ref().and_then(|h| h.peers.first().cloned()).expect("peer");
    assert!((peer.loss_ratio - 0.5).abs() < 0.05, "{peer:?}");
    assert!(peer.alive && peer.synchronised);
}

#[test]
fn a_restarted_post_starts_a_new_sequence_an_old_frame_does_not() {
    let mut rig = Rig::with_holder(Params::default(), "Odesa");
    for _ in 0..5 {
        assert_eq!(accepted(&rig.command("Odesa", ControlCommand::MODE_HEADING)), Some(true));
    }
    // An old heartbeat delivered late changes nothing.
    rig.now += 1.0;
    let mut old = rig.heartbeat_msg("Odesa", true);
    old.seq = 1;
    old.header.stamp = t(0.5);
    rig.step(Input::ShoreHeartbeat(old));
    let c = ControlCommand { seq: 1, ..rig.command_msg("Odesa", ControlCommand::MODE_STOP) };
    refused_for(&rig.step(Input::Command(c)), "out of sequence");
    // The post restarts: its counters start from 1 with fresh stamps.
    rig.heartbeat_seqs.clear();
    rig.seqs.clear();
    rig.heartbeat("Odesa");
    let out = rig.command("Odesa", ControlCommand::MODE_STOP);
    assert_eq!(accepted(&out), Some(true), "{out:?}");
}

#[test]
fn acks_and_routes_go_on_only_from_the_holder() {
    let mut rig = Rig::with_holder(Params::default(), "Odesa");
    rig.run(1, &["Odesa", "Izmail"]);
    let ack = |post: &str, seq: u32, now: f64| AlarmAck {
        header: Header::new(t(now), ""),
        alert_id: "xte".into(),
        by: post.into(),
        seq,
        action: AlarmAck::ACTION_ACKNOWLEDGE,
    };
    let out = rig.step(Input::Ack(ack("Izmail", 1, rig.now)));
    refused_for(&out, "does not hold command");
    let out = rig.step(Input::Ack(ack("Odesa", 1, rig.now)));
    assert_eq!(accepted(&out), Some(true));
    assert!(out.iter().any(|o| matches!(o, Output::Ack(a) if a.alert_id == "xte" && a.by == "Odesa")));

    let wp = |name: &str| RouteWaypoint { name: name.into(), ..RouteWaypoint::default() };
    let route = |post: &str, seq: u32, n: usize, now: f64| Route {
        header: Header::new(t(now), ""),
        route_name: "r".into(),
        source: post.into(),
        seq,
        waypoints: (0..n).map(|i| wp(&i.to_string())).collect(),
    };
    refused_for(&rig.step(Input::Route(Box::new(route("Izmail", 1, 3, rig.now)))), "does not hold command");
    refused_for(&rig.step(Input::Route(Box::new(route("Odesa", 1, 1, rig.now)))), "1 waypoints");
    let out = rig.step(Input::Route(Box::new(route("Odesa", 2, 3, rig.now))));
    assert_eq!(accepted(&out), Some(true));
    assert!(out.iter().any(|o| matches!(o, Output::Route(r) if r.waypoints.len() == 3 && r.source == "Odesa")));
}

#[test]
fn a_flood_of_post_ids_is_bounded() {
    let mut rig = Rig::new(Params::default());
    for i in 0..200 {
        rig.heartbeat(&format!("post {i}"));
    }
    assert_eq!(rig.engine.peer_count(), 64);
}

#[test]
fn bad_parameters_are_refused() {
    for p in [
        Params { link_timeout_s: 1.0, ..Params::default() },
        Params { max_command_age_s: f64::NAN, ..Params::default() },
        Params { handover_timeout_s: 0.0, ..Params::default() },
    ] {
        assert!(Engine::new(p).is_err());
    }
    let yaml = "link_timeout_s: 20\nminimal_risk_condition: heading_hold\n";
    let p: Params = serde_yaml::from_str(yaml).expect("YAML");
    assert_eq!((p.link_timeout_s, p.minimal_risk_condition), (20.0, MinimalRiskCondition::HeadingHold));
    assert!(serde_yaml::from_str::<Params>("minimal_risk_condition: anchor\n").is_err());
}
