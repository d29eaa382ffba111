//! The terminal UI without a terminal: the screen rendered into ratatui's
//! TestBackend from posts fed a realistic picture, and the keys handled by
//! `on_key` from the operator's key presses to the events the shell gets.

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};
use ratatui::style::{Color, Modifier};
use shore_post::post::{Input, Post};
use shore_post::tui::{Mode, UiEvent, UiState, on_key, on_paste, render};
use std::collections::VecDeque;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{
    Alert, AlertList, CgState, CommandResult, ControlStatus, CurrentEstimate, HeadingOrder, LinkPeer, Rudder,
    RudderOrder, TrafficPicture, TrafficTarget, Trajectory, TrajectoryPoint, TrajectorySegment, VesselHeartbeat,
};

const POST: &str = "Odesa-1";

fn t(s: f64) -> Time {
    Time::from_secs_f64(1_750_000_000.0 + s)
}

fn deg(d: f64) -> f64 {
    d.to_radians()
}

fn cg(at: f64, lat: f64, lon: f64) -> CgState {
    CgState {
        header: Header::new(t(at), "cg"),
        latitude_rad: deg(lat),
        longitude_rad: deg(lon),
        heading_rad: deg(45.0),
        rate_of_turn_radps: 0.0,
        rate_of_turn_valid: true,
        course_over_ground_rad: deg(47.0),
        speed_over_ground_mps: 4.2,
        velocity_valid: true,
        ..Default::default()
    }
}

fn heartbeat(at: f64, mrc: bool) -> VesselHeartbeat {
    VesselHeartbeat {
        header: Header::new(t(at), ""),
        seq: at as u32 + 1,
        command_holder: POST.into(),
        link_state: VesselHeartbeat::LINK_UP,
        minimal_risk_condition: VesselHeartbeat::MRC_HEADING_HOLD,
        minimal_risk_active: mrc,
        minimal_risk_text: if mrc { "link lost 30 s: holding heading 045°".into() } else { String::new() },
        plan_id: "trial".into(),
        plan_revision: 3,
        alerts_stamp: t(0.0),
        mode: ControlStatus::MODE_TRACK,
        status_seq: 7,
        peers: vec![LinkPeer {
            post_id: POST.into(),
            last_seq: 5,
            last_stamp: t(at - 0.12),
            age_s: 0.05,
            echo_hold_s: 0.0,
            alive: true,
            synchronised: true,
            round_trip_s: 0.12,
            loss_ratio: 0.0,
        }],
        ..Default::default()
    }
}

fn alert(id: &str, priority: u8, state: u8, text: &str) -> Alert {
    Alert {
        id: id.into(),
        kind: Alert::KIND_CROSS_TRACK,
        priority,
        base_priority: priority,
        state,
        text: text.into(),
        raised_at: t(-90.0),
        changed_at: t(-90.0),
        ..Default::default()
    }
}

fn alerts() -> AlertList {
    AlertList {
        header: Header::new(t(0.0), ""),
        plan_id: "trial".into(),
        plan_revision: 3,
        alerts: vec![
            alert(
                "wheel_over/WP2",
                Alert::PRIORITY_WARNING,
                Alert::STATE_ACTIVE_UNACKNOWLEDGED,
                "wheel over WP2 in 60 s",
            ),
            alert(
                "xte",
                Alert::PRIORITY_ALARM,
                Alert::STATE_ACTIVE_UNACKNOWLEDGED,
                "cross-track error 62 m stbd (limit 50 m)",
            ),
            alert("time_lag", Alert::PRIORITY_CAUTION, Alert::STATE_ACTIVE_ACKNOWLEDGED, "1:15 behind the plan"),
            alert("position_lost", Alert::PRIORITY_ALARM, Alert::STATE_NORMAL, "position lost"),
        ],
    }
}

fn plan() -> Trajectory {
    // A leg to the north-east through the CG, then a short one to the east.
    let point = |lat: f64, lon: f64, time_s: f64| TrajectoryPoint {
        latitude_rad: deg(lat),
        longitude_rad: deg(lon),
        course_rad: deg(45.0),
        speed_mps: 4.0,
        time_s,
        ..Default::default()
    };
    let leg1: Vec<TrajectoryPoint> = (0..12)
        .map(|i| point(46.475 + 0.002 * f64::from(i), 30.748 + 0.0029 * f64::from(i), 60.0 * f64::from(i)))
        .collect();
    let leg2: Vec<TrajectoryPoint> =
        (1..6).map(|i| point(46.497, 30.7799 + 0.003 * f64::from(i), 720.0 + 60.0 * f64::from(i))).collect();
    Trajectory {
        header: Header::new(t(-600.0), ""),
        plan_id: "trial".into(),
        revision: 3,
        start_time: t(-600.0),
        route_name: "Odesa approach".into(),
        segments: vec![
            TrajectorySegment { kind: TrajectorySegment::KIND_LEG, waypoint_index: 1, points: leg1 },
            TrajectorySegment { kind: TrajectorySegment::KIND_LEG, waypoint_index: 2, points: leg2 },
        ],
        ..Default::default()
    }
}

fn status() -> ControlStatus {
    ControlStatus {
        header: Header::new(t(0.0), ""),
        seq: 7,
        mode: ControlStatus::MODE_TRACK,
        commanded_by: POST.into(),
        position_source: ControlStatus::POSITION_GNSS,
        heading_valid: true,
        plan_id: "trial".into(),
        plan_revision: 3,
        track_valid: true,
        segment_kind: TrajectorySegment::KIND_LEG,
        waypoint_index: 2,
        xte_m: 62.0,
        time_ahead_s: -75.0,
        distance_to_wheel_over_m: 740.8,
        time_to_wheel_over_s: 180.0,
        heading_order_rad: deg(43.5),
        heading_order_valid: true,
        rudder_order_rad: deg(-3.0),
        ..Default::default()
    }
}

/// A post with the whole picture, fed through `Post::step` as the shell does.
fn post(mrc: bool) -> Post {
    let mut p = Post::new(POST, 10.0, 20.0);
    let now = t(0.0);
    p.step(Input::VesselHeartbeat(Box::new(heartbeat(0.0, mrc))), now);
    for i in 0..8 {
        let s = -40.0 + 5.0 * f64::from(i);
        let f = f64::from(i) / 8.0;
        p.step(Input::Cg(Box::new(cg(s, 46.4834 + 0.002 * f, 30.7585 + 0.0028 * f))), t(s));
    }
    p.step(Input::Cg(Box::new(cg(0.0, 46.485_383, 30.761_3))), now);
    p.step(Input::Status(Box::new(status())), now);
    p.step(Input::Plan(Box::new(plan())), now);
    p.step(Input::Alerts(Box::new(alerts())), now);
    p.step(
        Input::Drift(Box::new(CurrentEstimate {
            initialised: true,
            observable: true,
            set_rad: deg(120.0),
            drift_mps: 0.4,
            ..Default::default()
        })),
        now,
    );
    p.step(Input::Rudder(Rudder { starboard_rad: deg(-2.5), starboard_valid: true, ..Default::default() }), now);
    p.step(Input::RudderOrder(RudderOrder { rudder_rad: deg(-3.0), ..Default::default() }), now);
    p.step(Input::HeadingOrder(HeadingOrder { valid: true, heading_rad: deg(43.5), ..Default::default() }), now);
    p.step(
        Input::Result(CommandResult {
            header: Header::new(t(-30.0), ""),
            post_id: POST.into(),
            seq: 2,
            topic: CommandResult::TOPIC_COMMAND,
            accepted: true,
            reason: "track on trial rev 3".into(),
        }),
        now,
    );
    p
}

fn names() -> Vec<String> {
    vec!["/usv".into(), "/usv2".into()]
}

fn log() -> VecDeque<String> {
    (0..30).map(|i| format!("12:{i:02}:00 /usv operator log line {i}")).collect()
}

/// Renders into a TestBackend; the screen's text, one string per row.
fn screen(ui: &UiState, posts: &[Post], w: u16, h: u16) -> (Vec<String>, ratatui::buffer::Buffer) {
    let mut term = Terminal::new(TestBackend::new(w, h)).unwrap();
    term.draw(|f| render(f, ui, &names(), posts, t(0.0), &log())).unwrap();
    let buf = term.backend().buffer().clone();
    let rows = (0..h).map(|y| (0..w).map(|x| buf[(x, y)].symbol().to_owned()).collect::<String>()).collect();
    (rows, buf)
}

fn has(rows: &[String], s: &str) -> bool {
    rows.iter().any(|r| r.contains(s))
}

fn assert_shows(rows: &[String], needles: &[&str]) {
    for n in needles {
        assert!(has(rows, n), "screen lacks {n:?}:\n{}", rows.join("\n"));
    }
}

fn key(code: KeyCode) -> KeyEvent {
    KeyEvent::new(code, KeyModifiers::NONE)
}

fn ch(c: char) -> KeyEvent {
    key(KeyCode::Char(c))
}

fn type_in(ui: &mut UiState, posts: &[Post], text: &str) {
    for c in text.chars() {
        assert_eq!(on_key(ui, ch(c), posts), None);
    }
}

#[test]
fn the_whole_picture_at_120_by_40() {
    let posts = [post(false), Post::new(POST, 10.0, 20.0)];
    let ui = UiState::new(names());
    let (rows, buf) = screen(&ui, &posts, 120, 40);
    assert_shows(
        &rows,
        &[
            // Header: both vessels, mode, holder, link.
            "/usv ",
            "/usv2",
            "cmd Odesa-1 (you)",
            "link up RTT 120 ms loss 0 %",
            "1 ALARM",
            "1 warning",
            // Navigation.
            "46°29.123'N 030°45.678'E",
            "HDG     045.0°  COG 047.0°  SOG 8.2 kn  ROT +0°/min",
            "track by Odesa-1",
            "trial rev 3, leg to WP2",
            "62 m stbd  1:15 behind  W/O 4.0 cb in 3 min",
            "set 120.0° drift 0.8 kn",
            "order 3.0° port, feedback 2.5° port",
            "043.5°",
            // Chart with its scale in cables.
            "Plan & track  width",
            " cb",
            // Alerts with their BAM states; the normal one is not listed.
            "Alerts: 3 active, 2 unacknowledged",
            "ALARM",
            "WARNING",
            "CAUTION",
            "active unack",
            "active acked",
            "cross-track error 62 m stbd (limit 50 m)",
            "wheel_over/WP2",
            "time_lag",
            // Log and the vessel's answers.
            "operator log line 29",
            "command #2 accepted: track on",
            // Help on the bottom line.
            "a ack",
        ],
    );
    assert!(!has(&rows, "position_lost"), "a normal alert is not listed");
    assert!(!has(&rows, "MINIMAL RISK"));
    assert!(!has(&rows, "resynchronising"), "the post has all it needs:\n{}", rows.join("\n"));
    // The second vessel has told nothing yet.
    assert!(has(&rows, "no vessel heartbeat yet"));

    // The unacknowledged alarm is red, bold and blinking; the warning yellow.
    let cell_of = |needle: &str| {
        let y = rows.iter().position(|r| r.contains(needle) && r.contains("active")).expect(needle);
        let col = rows[y][..rows[y].find(needle).unwrap()].chars().count();
        buf[(col as u16, y as u16)].clone()
    };
    let xte = cell_of("cross-track");
    assert_eq!(xte.fg, Color::Red);
    assert!(xte.modifier.contains(Modifier::BOLD | Modifier::SLOW_BLINK), "{:?}", xte.modifier);
    let warn = cell_of("wheel over WP2");
    assert_eq!(warn.fg, Color::Yellow);
    assert!(!warn.modifier.contains(Modifier::SLOW_BLINK));
    let caution = cell_of("1:15 behind the plan");
    assert_eq!(caution.fg, Color::Reset);
}

#[test]
fn minimal_risk_and_resynchronisation_are_shown() {
    let mut p = post(true);
    let (rows, buf) = screen(&UiState::new(names()), std::slice::from_ref(&p), 120, 40);
    assert_shows(&rows, &["MINIMAL RISK: link lost 30 s: holding heading 045°"]);
    let y = rows.iter().position(|r| r.contains("MINIMAL RISK")).unwrap();
    let x = rows[y][..rows[y].find("MINIMAL").unwrap()].chars().count();
    assert_eq!(buf[(x as u16, y as u16)].bg, Color::Red);

    // A new plan revision declared by the vessel that the post does not hold yet.
    let mut hb = heartbeat(1.0, true);
    hb.plan_revision = 4;
    p.step(Input::VesselHeartbeat(Box::new(hb)), t(1.0));
    let mut term = Terminal::new(TestBackend::new(160, 40)).unwrap();
    term.draw(|f| render(f, &UiState::new(names()), &names(), std::slice::from_ref(&p), t(1.0), &log())).unwrap();
    let text: String = term.backend().buffer().content().iter().map(|c| c.symbol()).collect();
    assert!(text.contains("resynchronising (missing plan trial revision 4)"), "{text}");

    // Link down after the timeout.
    let mut term = Terminal::new(TestBackend::new(120, 40)).unwrap();
    term.draw(|f| render(f, &UiState::new(names()), &names(), std::slice::from_ref(&p), t(30.0), &log())).unwrap();
    let text: String = term.backend().buffer().content().iter().map(|c| c.symbol()).collect();
    assert!(text.contains("link DOWN 29 s"), "{text}");
}

#[test]
fn an_80_by_24_terminal_still_shows_the_essentials() {
    let posts = [post(true)];
    let (rows, _) = screen(&UiState::new(names()), &posts, 80, 24);
    assert_shows(
        &rows,
        &[
            "MINIMAL RISK",
            "track",
            "cmd Odesa-1",
            "46°29.123'N 030°45.678'E",
            "SOG 8.2 kn",
            "XTE",
            "order 3.0° port",
            "xte",
            "wheel_over/WP2",
            "active unack",
        ],
    );
}

#[test]
fn tiny_and_odd_sizes_do_not_panic() {
    let posts = [post(true), post(false)];
    let mut uis = vec![UiState::new(names())];
    let mut cmd = UiState::new(names());
    on_key(&mut cmd, ch(':'), &posts);
    type_in(&mut cmd, &posts, "mode heading 270; take; ack \"a very long alert id with spaces\" # and more");
    uis.push(cmd.clone());
    on_key(&mut cmd, key(KeyCode::Home), &posts);
    uis.push(cmd);
    let mut confirm = UiState::new(names());
    on_key(&mut confirm, ch('a'), &posts);
    uis.push(confirm);
    let mut err = UiState::new(names());
    on_key(&mut err, ch(':'), &posts);
    type_in(&mut err, &posts, "fly");
    on_key(&mut err, key(KeyCode::Enter), &posts);
    uis.push(err);
    for ui in &uis {
        for w in 0..=16u16 {
            for h in 0..=9u16 {
                let mut term = Terminal::new(TestBackend::new(w, h)).unwrap();
                term.draw(|f| render(f, ui, &names(), &posts, t(0.0), &log())).unwrap();
                term.draw(|f| render(f, ui, &[], &[], t(0.0), &VecDeque::new())).unwrap();
            }
        }
        for (w, h) in [(10, 5), (40, 10), (69, 13), (70, 14), (99, 30), (200, 60), (300, 3)] {
            let mut term = Terminal::new(TestBackend::new(w, h)).unwrap();
            term.draw(|f| render(f, ui, &names(), &posts, t(0.0), &log())).unwrap();
        }
    }
    // A post with nothing at all, and a chart zoomed far in and out.
    let mut ui = UiState::new(names());
    for _ in 0..20 {
        on_key(&mut ui, ch('+'), &posts);
    }
    let empty = [Post::new(POST, 10.0, 20.0)];
    screen(&ui, &empty, 120, 40);
    screen(&ui, &posts, 120, 40);
    for _ in 0..40 {
        on_key(&mut ui, ch('-'), &posts);
    }
    screen(&ui, &posts, 120, 40);
}

#[test]
fn a_acknowledges_the_selected_alert_after_y() {
    let posts = [post(false)];
    let mut ui = UiState::new(names());
    // The most urgent alert is selected to begin with.
    assert_eq!(ui.selected_alert(&posts).as_deref(), Some("xte"));
    assert_eq!(on_key(&mut ui, ch('a'), &posts), None);
    assert_eq!(ui.prompt().as_deref(), Some("Send `ack xte` to /usv? [y/n]"));
    let (rows, _) = screen(&ui, &posts, 120, 40);
    assert_shows(&rows, &["Send `ack xte` to /usv? [y/n]"]);
    assert_eq!(on_key(&mut ui, ch('y'), &posts), Some(UiEvent::Command { vessel: 0, text: "ack xte".into() }));
    assert_eq!(ui.mode(), &Mode::Normal);
    assert_eq!(ui.prompt(), None);
}

#[test]
fn n_or_any_other_key_sends_nothing() {
    let posts = [post(false)];
    for answer in [
        ch('n'),
        ch('x'),
        key(KeyCode::Esc),
        key(KeyCode::Enter),
        KeyEvent::new(KeyCode::Char('y'), KeyModifiers::CONTROL),
    ] {
        let mut ui = UiState::new(names());
        on_key(&mut ui, ch('a'), &posts);
        assert!(ui.prompt().is_some());
        assert_eq!(on_key(&mut ui, answer, &posts), None, "{answer:?}");
        assert_eq!(ui.mode(), &Mode::Normal);
        assert!(ui.message().unwrap().text.contains("not sent"));
    }
}

#[test]
fn down_and_s_silence_the_next_alert() {
    let posts = [post(false)];
    let mut ui = UiState::new(names());
    on_key(&mut ui, key(KeyCode::Down), &posts);
    assert_eq!(ui.selected_alert(&posts).as_deref(), Some("wheel_over/WP2"));
    // Down stops at the last one; Up goes back.
    for _ in 0..5 {
        on_key(&mut ui, key(KeyCode::Down), &posts);
    }
    assert_eq!(ui.selected_alert(&posts).as_deref(), Some("time_lag"));
    on_key(&mut ui, key(KeyCode::Up), &posts);
    on_key(&mut ui, ch('s'), &posts);
    assert_eq!(ui.prompt().as_deref(), Some("Send `silence wheel_over/WP2` to /usv? [y/n]"));
    assert_eq!(
        on_key(&mut ui, ch('y'), &posts),
        Some(UiEvent::Command { vessel: 0, text: "silence wheel_over/WP2".into() })
    );
    // An acknowledged alert is not acknowledged again.
    on_key(&mut ui, key(KeyCode::End), &posts);
    assert_eq!(on_key(&mut ui, ch('a'), &posts), None);
    assert_eq!(ui.mode(), &Mode::Normal);
    assert!(ui.message().unwrap().error);
}

#[test]
fn the_selection_follows_the_alert_when_the_list_changes() {
    let mut p = post(false);
    let mut ui = UiState::new(names());
    on_key(&mut ui, key(KeyCode::Down), std::slice::from_ref(&p));
    assert_eq!(ui.selected_alert(std::slice::from_ref(&p)).as_deref(), Some("wheel_over/WP2"));
    // xte goes normal: the warning moves up a row but stays selected.
    let mut list = alerts();
    list.header.stamp = t(2.0);
    list.alerts[1].state = Alert::STATE_NORMAL;
    p.step(Input::Alerts(Box::new(list)), t(2.0));
    assert_eq!(ui.selected_alert(std::slice::from_ref(&p)).as_deref(), Some("wheel_over/WP2"));
}

#[test]
fn a_command_line_is_confirmed_then_sent() {
    let posts = [post(false)];
    let mut ui = UiState::new(names());
    on_key(&mut ui, ch(':'), &posts);
    assert_eq!(ui.mode(), &Mode::Command);
    type_in(&mut ui, &posts, "mode heading 270");
    let (rows, _) = screen(&ui, &posts, 120, 40);
    assert_shows(&rows, &[":mode heading 270"]);
    assert_eq!(on_key(&mut ui, key(KeyCode::Enter), &posts), None);
    assert_eq!(ui.prompt().as_deref(), Some("Send `mode heading 270` to /usv? [y/n]"));
    assert_eq!(on_key(&mut ui, ch('y'), &posts), Some(UiEvent::Command { vessel: 0, text: "mode heading 270".into() }));
    // Up recalls it; Esc cancels.
    on_key(&mut ui, ch(':'), &posts);
    on_key(&mut ui, key(KeyCode::Up), &posts);
    assert_eq!(ui.command_line(), "mode heading 270");
    assert_eq!(on_key(&mut ui, key(KeyCode::Esc), &posts), None);
    assert_eq!(ui.mode(), &Mode::Normal);
    assert_eq!(ui.command_line(), "");
}

#[test]
fn a_typo_is_shown_in_place_and_nothing_is_sent() {
    let posts = [post(false)];
    let mut ui = UiState::new(names());
    on_key(&mut ui, ch(':'), &posts);
    type_in(&mut ui, &posts, "mdoe heading 270");
    assert_eq!(on_key(&mut ui, key(KeyCode::Enter), &posts), None);
    assert_eq!(ui.mode(), &Mode::Command, "the line stays open to be corrected");
    assert_eq!(ui.command_line(), "mdoe heading 270");
    let m = ui.message().unwrap();
    assert!(m.error && m.text.contains("unknown command \"mdoe\""), "{m:?}");
    let (rows, _) = screen(&ui, &posts, 120, 40);
    assert_shows(&rows, &[":mdoe heading 270", "unknown command \"mdoe\""]);
    // y now is just a letter typed, not a confirmation.
    assert_eq!(on_key(&mut ui, ch('y'), &posts), None);
    // Corrected in place: Home, fix the word, Enter.
    on_key(&mut ui, key(KeyCode::Home), &posts);
    for _ in 0..4 {
        on_key(&mut ui, key(KeyCode::Delete), &posts);
    }
    type_in(&mut ui, &posts, "mode");
    on_key(&mut ui, key(KeyCode::End), &posts);
    on_key(&mut ui, key(KeyCode::Backspace), &posts);
    assert_eq!(ui.command_line(), "mode heading 270");
    on_key(&mut ui, key(KeyCode::Enter), &posts);
    assert!(ui.prompt().is_some());
    // A value out of range is an error too.
    let mut ui = UiState::new(names());
    on_key(&mut ui, ch(':'), &posts);
    type_in(&mut ui, &posts, "mode heading 400");
    assert_eq!(on_key(&mut ui, key(KeyCode::Enter), &posts), None);
    assert!(ui.message().unwrap().text.contains("not in 0..360"));
}

#[test]
fn commands_that_send_nothing_need_no_confirmation() {
    let posts = [post(false)];
    let mut ui = UiState::new(names());
    on_key(&mut ui, ch(':'), &posts);
    type_in(&mut ui, &posts, "status");
    assert_eq!(
        on_key(&mut ui, key(KeyCode::Enter), &posts),
        Some(UiEvent::Command { vessel: 0, text: "status".into() })
    );
    // `vessel` selects locally.
    on_key(&mut ui, ch(':'), &posts);
    type_in(&mut ui, &posts, "vessel /usv2");
    assert_eq!(on_key(&mut ui, key(KeyCode::Enter), &posts), None);
    assert_eq!(ui.selected_vessel(), 1);
    on_key(&mut ui, ch(':'), &posts);
    type_in(&mut ui, &posts, "vessel /nowhere");
    assert_eq!(on_key(&mut ui, key(KeyCode::Enter), &posts), None);
    assert!(ui.message().unwrap().text.contains("not watched"));
}

#[test]
fn tab_cycles_the_vessels_and_commands_go_to_the_selected_one() {
    let posts = [post(false), post(true)];
    let mut ui = UiState::new(names());
    assert_eq!(ui.selected_vessel(), 0);
    on_key(&mut ui, key(KeyCode::Tab), &posts);
    assert_eq!(ui.selected_vessel(), 1);
    on_key(&mut ui, key(KeyCode::Tab), &posts);
    assert_eq!(ui.selected_vessel(), 0);
    on_key(&mut ui, key(KeyCode::BackTab), &posts);
    assert_eq!(ui.selected_vessel(), 1);
    on_key(&mut ui, KeyEvent::new(KeyCode::Tab, KeyModifiers::SHIFT), &posts);
    assert_eq!(ui.selected_vessel(), 0);
    on_key(&mut ui, ch('2'), &posts);
    assert_eq!(ui.selected_vessel(), 1);
    let (rows, _) = screen(&ui, &posts, 120, 40);
    assert!(rows[1].starts_with('▶') && rows[1].contains("/usv2"), "{}", rows[1]);
    on_key(&mut ui, ch(':'), &posts);
    type_in(&mut ui, &posts, "take");
    on_key(&mut ui, key(KeyCode::Enter), &posts);
    assert_eq!(ui.prompt().as_deref(), Some("Send `take` to /usv2? [y/n]"));
    assert_eq!(on_key(&mut ui, ch('y'), &posts), Some(UiEvent::Command { vessel: 1, text: "take".into() }));
}

#[test]
fn q_asks_before_quitting() {
    let posts = [post(false)];
    let mut ui = UiState::new(names());
    assert_eq!(on_key(&mut ui, ch('q'), &posts), None);
    assert_eq!(ui.prompt().as_deref(), Some("Quit? [y/n]"));
    let (rows, _) = screen(&ui, &posts, 80, 24);
    assert_shows(&rows, &["Quit? [y/n]"]);
    assert_eq!(on_key(&mut ui, ch('n'), &posts), None);
    assert_eq!(ui.mode(), &Mode::Normal);
    on_key(&mut ui, KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL), &posts);
    assert_eq!(on_key(&mut ui, ch('y'), &posts), Some(UiEvent::Quit));
}

#[test]
fn key_releases_are_ignored() {
    let posts = [post(false)];
    let mut ui = UiState::new(names());
    let mut release = ch('q');
    release.kind = KeyEventKind::Release;
    on_key(&mut ui, release, &posts);
    assert_eq!(ui.mode(), &Mode::Normal);
}

#[test]
fn a_paste_goes_into_the_command_line_only() {
    let posts = [post(false)];
    let mut ui = UiState::new(names());
    on_paste(&mut ui, "ay");
    assert_eq!(ui.mode(), &Mode::Normal);
    on_key(&mut ui, ch('a'), &posts);
    on_paste(&mut ui, "y");
    assert!(ui.prompt().is_some(), "a paste does not answer the prompt");
    on_key(&mut ui, ch('n'), &posts);
    on_key(&mut ui, ch(':'), &posts);
    on_paste(&mut ui, "take\nmode heading 270\n");
    assert_eq!(ui.command_line(), "take; mode heading 270");
    assert_eq!(on_key(&mut ui, key(KeyCode::Enter), &posts), None);
    assert_eq!(ui.prompt().as_deref(), Some("Send `take; mode heading 270` to /usv? [y/n]"));
}

#[test]
fn control_characters_from_the_vessel_do_not_reach_the_terminal() {
    let mut p = post(false);
    let mut list = alerts();
    list.header.stamp = t(1.0);
    list.alerts[1].text = "cross-track\u{1b}[2J error\u{7}".into();
    p.step(Input::Alerts(Box::new(list)), t(1.0));
    let (rows, _) = screen(&UiState::new(names()), &[p], 120, 40);
    assert!(rows.iter().all(|r| !r.chars().any(char::is_control)));
}

/// The traffic monitor's picture around the post's CG (46°29.123'N
/// 030°45.678'E): CROSSER dangerous 1.03 nm off with two proposals, a
/// lost target, and one 6 nm away that is neither near nor dangerous.
fn traffic(at: f64) -> TrafficPicture {
    let (lat0, lon0) = (46.485_383_f64, 30.761_3_f64);
    // Offsets [nm] north/east to degrees (1' of latitude = 1 nm).
    let pos = |n_nm: f64, e_nm: f64| (deg(lat0 + n_nm / 60.0), deg(lon0 + e_nm / (60.0 * deg(lat0).cos())));
    // √(0.5² + 0.9²) = 1.030 nm = 1907 m on atan(0.9/0.5) = 060.9°.
    let (lat, lon) = pos(0.5, 0.9);
    let crosser = TrafficTarget {
        mmsi: 272_000_001,
        name: "CROSSER".into(),
        latitude_rad: lat,
        longitude_rad: lon,
        relative_valid: true,
        range_m: 1907.0,
        bearing_rad: deg(60.9),
        cpa_valid: true,
        cpa_m: 240.0,
        tcpa_s: 283.0,
        dangerous: true,
        advice_valid: true,
        manoeuvre_needed: true,
        goal_m: 1852.0,
        starboard_valid: true,
        starboard_alteration_rad: deg(71.3),
        starboard_course_rad: deg(116.3),
        starboard_cpa_m: 1852.4,
        port_valid: false,
        reduced_speed_valid: true,
        reduced_speed_mps: 0.9,
        reduced_speed_cpa_m: 1855.0,
        ..TrafficTarget::default()
    };
    // √(1.5² + 0.5²) = 1.581 nm = 2928 m on 180° − atan(0.5/1.5) = 161.6°.
    let (lat, lon) = pos(-1.5, 0.5);
    let lost = TrafficTarget {
        mmsi: 211_000_007,
        latitude_rad: lat,
        longitude_rad: lon,
        relative_valid: true,
        range_m: 2928.0,
        bearing_rad: deg(161.6),
        cpa_valid: true,
        cpa_m: 2500.0,
        tcpa_s: -30.0,
        age_s: 75.0,
        lost: true,
        lost_warning: true,
        ..TrafficTarget::default()
    };
    let (lat, lon) = pos(6.0, 0.0);
    let far = TrafficTarget {
        mmsi: 273_555_555,
        name: "FAR AWAY".into(),
        latitude_rad: lat,
        longitude_rad: lon,
        relative_valid: true,
        range_m: 6.0 * 1852.0,
        cpa_valid: true,
        cpa_m: 5000.0,
        tcpa_s: 1800.0,
        ..TrafficTarget::default()
    };
    TrafficPicture {
        header: Header::new(t(at), ""),
        seq: 12,
        own_valid: true,
        own_latitude_rad: deg(lat0),
        own_longitude_rad: deg(lon0),
        own_course_rad: deg(45.0),
        own_speed_mps: 4.2,
        velocity_source: TrafficPicture::VELOCITY_OVER_GROUND,
        cpa_limit_m: 1852.0,
        tcpa_limit_s: 720.0,
        cpa_hysteresis_m: 185.2,
        tcpa_hysteresis_s: 30.0,
        tracked_count: 3,
        targets: vec![crosser, lost, far],
    }
}

#[test]
fn the_traffic_panel_shows_the_dangerous_target_its_proposals_and_the_lost_one() {
    let mut p = post(false);
    p.step(Input::Traffic(Box::new(traffic(0.0))), t(0.0));
    let posts = [p];
    let (rows, buf) = screen(&UiState::new(names()), &posts, 120, 40);
    assert_shows(
        &rows,
        &[
            "Traffic: 3 targets, 1 dangerous (D_min 1.00 nm, T_min 12 min)",
            "DANGER CROSSER (272000001)  1.03 nm 060.9°  CPA 0.13 nm (1.3 cb) in 4:43",
            // 71.3° up to 72°, the new course 116.3° + 0.7°; 0.9 m/s = 1.75 kn down to 1.7 kn.
            "proposal: alter 72° to starboard → 117° opens CPA to 1.00 nm",
            "reduce to 1.7 kn opens CPA to 1.00 nm",
            "LOST   211000007  1.58 nm 161.6°  CPA 1.35 nm (13.5 cb) passed 0:30 ago  (no AIS report for 75 s)",
            "proposals only: the operator decides, nothing is sent",
            // The alerts keep their panel above it.
            "Alerts: 3 active, 2 unacknowledged",
            "cross-track error 62 m stbd (limit 50 m)",
        ],
    );
    assert!(!has(&rows, "FAR AWAY"), "a target neither near nor dangerous is not listed:\n{}", rows.join("\n"));
    assert!(!has(&rows, "to port"), "no port option was given");
    // The dangerous line red and bold, the lost one yellow.
    let cell_of = |needle: &str| {
        let y = rows.iter().position(|r| r.contains(needle)).expect(needle);
        let col = rows[y][..rows[y].find(needle).unwrap()].chars().count();
        buf[(col as u16, y as u16)].clone()
    };
    let danger = cell_of("DANGER CROSSER");
    assert_eq!(danger.fg, Color::Red);
    assert!(danger.modifier.contains(Modifier::BOLD));
    assert_eq!(cell_of("LOST   211000007").fg, Color::Yellow);
    assert_eq!(cell_of("alter 72°").fg, Color::Cyan);
    // The dangerous target on the chart, in red.
    let marker = rows.iter().enumerate().find_map(|(y, r)| r.chars().position(|c| c == '▲').map(|x| (x, y)));
    let (x, y) = marker.expect("CROSSER on the chart");
    assert_eq!(buf[(x as u16, y as u16)].fg, Color::Red);

    // An old picture is marked; an empty one says so; small screens do not panic.
    let (rows, _) = {
        let mut term = Terminal::new(TestBackend::new(120, 40)).unwrap();
        term.draw(|f| render(f, &UiState::new(names()), &names(), &posts, t(20.0), &log())).unwrap();
        let buf = term.backend().buffer().clone();
        let rows: Vec<String> =
            (0..40).map(|y| (0..120).map(|x| buf[(x, y)].symbol().to_owned()).collect::<String>()).collect();
        (rows, buf)
    };
    assert_shows(&rows, &["picture 20 s old"]);
    let mut quiet = post(false);
    quiet.step(Input::Traffic(Box::new(TrafficPicture { targets: vec![], ..traffic(0.0) })), t(0.0));
    let (rows, _) = screen(&UiState::new(names()), std::slice::from_ref(&quiet), 120, 40);
    assert_shows(&rows, &["no dangerous, lost or near target"]);
    for (w, h) in [(0, 0), (20, 6), (40, 10), (80, 24), (69, 13), (200, 60)] {
        let mut term = Terminal::new(TestBackend::new(w, h)).unwrap();
        term.draw(|f| render(f, &UiState::new(names()), &names(), &posts, t(0.0), &log())).unwrap();
    }
}
