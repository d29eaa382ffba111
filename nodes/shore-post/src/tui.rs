//! The operator's terminal UI (ratatui on crossterm): a header line per
//! watched vessel, and for the selected one the navigation picture, a small
//! chart of the plan, the track made good and the AIS targets, the alert
//! list with its BAM states, the traffic (dangerous, lost and near targets
//! with their CPA and the traffic monitor's proposals — shown, never sent:
//! the operator decides), the operator's log and the vessel's answers, and a
//! command line in the [`crate::script`] language.
//!
//! Nothing is sent without a confirmation: every key or command line that
//! would send something to a vessel first asks "Send `ack xte` to /usv?
//! [y/n]", and only `y` confirms; then a [`UiEvent::Command`] goes to the
//! shell, which runs it as a script line for that vessel.
//!
//! Keys: Tab / Shift-Tab (or 1..9) select the vessel; Up/Down (Home/End,
//! PgUp/PgDn) select an alert; `a` acknowledges it, `s` silences it; `:`
//! opens the command line (Enter submits, Esc cancels, Up/Down recall
//! earlier lines); `+` / `-` / `=` zoom the chart in, out, to fit; `q` (or
//! Ctrl-C) asks "Quit? [y/n]". Pasted text (bracketed paste) goes into an
//! open command line only: a paste never answers a prompt.
//!
//! [`render`] and [`on_key`] are pure functions of [`UiState`] and the
//! posts, so they are tested without a terminal; [`Tui`] owns the terminal
//! and the key-reading thread.

use crate::post::{Action, Post};
use crate::script::{self, Step};
use crate::view::{
    CABLE_M, bearing, distance, knots, lag, latitude, longitude, mode_name, priority_name, proposals, shown_targets,
    target_line, xte,
};
use ratatui::Frame;
use ratatui::Terminal;
use ratatui::backend::CrosstermBackend;
use ratatui::crossterm::event::{
    self, DisableBracketedPaste, EnableBracketedPaste, Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers,
};
use ratatui::crossterm::execute;
use ratatui::crossterm::terminal::{EnterAlternateScreen, LeaveAlternateScreen, disable_raw_mode, enable_raw_mode};
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Line as CanvasLine, Points};
use ratatui::widgets::{Block, Cell, Paragraph, Row, Table, TableState, Wrap};
use std::collections::VecDeque;
use std::io::{self, Stdout};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, Once};
use std::thread::JoinHandle;
use std::time::Duration;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::usv::{Alert, CommandResult, ControlStatus, TrajectorySegment, VesselHeartbeat};

/// What the UI asks the shell to do (only after the operator confirmed it).
#[derive(Debug, Clone, PartialEq)]
pub enum UiEvent {
    /// Run this script text (already parsed once by the UI) for the vessel
    /// of this index (in the order of the names given to [`Tui::start`]).
    Command { vessel: usize, text: String },
    /// The operator confirmed "Quit?".
    Quit,
}

/// What the bottom line is doing.
#[derive(Debug, Clone, PartialEq)]
pub enum Mode {
    /// Watching; keys select and act.
    Normal,
    /// The command line is open (its text in [`UiState::command_line`]).
    Command,
    /// Asking "Send `text` to vessel? [y/n]".
    Confirm { vessel: usize, text: String },
    /// Asking "Quit? [y/n]".
    ConfirmQuit,
}

/// A line for the operator on the bottom line: an outcome or an error.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub text: String,
    pub error: bool,
}

/// Command lines remembered for Up/Down.
const HISTORY: usize = 100;
/// Log lines kept for redraws from the key thread.
const LOG_KEPT: usize = 500;
/// Mean Earth radius for the chart's equirectangular projection [m].
const EARTH_RADIUS_M: f64 = 6_371_000.0;
/// The CG fix is shown as old after this long [s].
const STALE_FIX_S: f64 = 10.0;

/// The UI's own state: selections, the command line, the prompt.
#[derive(Debug, Clone)]
pub struct UiState {
    names: Vec<String>,
    vessel: usize,
    /// Per vessel: the selected alert's id and its row (the row is the
    /// fallback when the id has left the list).
    alert_sel: Vec<(Option<String>, usize)>,
    mode: Mode,
    line: String,
    /// Cursor in the command line, in chars.
    cursor: usize,
    history: Vec<String>,
    history_pos: Option<usize>,
    message: Option<Message>,
    /// Chart zoom: the fitted range halves per step in (0 = fit).
    zoom: i32,
}

impl UiState {
    pub fn new(vessel_names: Vec<String>) -> UiState {
        let n = vessel_names.len();
        UiState {
            names: vessel_names,
            vessel: 0,
            alert_sel: vec![(None, 0); n],
            mode: Mode::Normal,
            line: String::new(),
            cursor: 0,
            history: Vec::new(),
            history_pos: None,
            message: None,
            zoom: 0,
        }
    }

    pub fn selected_vessel(&self) -> usize {
        self.vessel
    }

    pub fn mode(&self) -> &Mode {
        &self.mode
    }

    /// The text typed on the command line.
    pub fn command_line(&self) -> &str {
        &self.line
    }

    pub fn message(&self) -> Option<&Message> {
        self.message.as_ref()
    }

    /// The question on the bottom line, if one is asked.
    pub fn prompt(&self) -> Option<String> {
        match &self.mode {
            Mode::Confirm { vessel, text } => Some(format!("Send `{text}` to {}? [y/n]", self.name(*vessel))),
            Mode::ConfirmQuit => Some("Quit? [y/n]".into()),
            _ => None,
        }
    }

    /// The id of the alert the keys act on for the selected vessel.
    pub fn selected_alert(&self, posts: &[Post]) -> Option<String> {
        self.selected_row(posts).map(|(_, a)| a.id.clone())
    }

    fn name(&self, vessel: usize) -> String {
        self.names.get(vessel).cloned().unwrap_or_else(|| format!("vessel {}", vessel + 1))
    }

    fn info(&mut self, text: impl Into<String>) {
        self.message = Some(Message { text: text.into(), error: false });
    }

    fn error(&mut self, text: impl Into<String>) {
        self.message = Some(Message { text: text.into(), error: true });
    }

    fn vessel_count(&self, posts: &[Post]) -> usize {
        self.names.len().max(posts.len())
    }

    fn sel(&self, vessel: usize) -> (Option<String>, usize) {
        self.alert_sel.get(vessel).cloned().unwrap_or((None, 0))
    }

    fn set_sel(&mut self, vessel: usize, id: Option<String>, row: usize) {
        if self.alert_sel.len() <= vessel {
            self.alert_sel.resize(vessel + 1, (None, 0));
        }
        self.alert_sel[vessel] = (id, row);
    }

    /// The selected row of the live alerts and its alert: the selected id
    /// while it is listed, else the same row (or the last).
    fn selected_row<'p>(&self, posts: &'p [Post]) -> Option<(usize, &'p Alert)> {
        let live = posts.get(self.vessel)?.view.live_alerts();
        selected_in(&live, &self.sel(self.vessel)).map(|i| (i, live[i]))
    }
}

fn selected_in(live: &[&Alert], (id, row): &(Option<String>, usize)) -> Option<usize> {
    if live.is_empty() {
        return None;
    }
    id.as_ref().and_then(|id| live.iter().position(|a| &a.id == id)).or(Some((*row).min(live.len() - 1)))
}

fn is_yes(key: &KeyEvent) -> bool {
    matches!(key.code, KeyCode::Char('y' | 'Y')) && !key.modifiers.intersects(KeyModifiers::CONTROL | KeyModifiers::ALT)
}

fn is_ctrl_c(key: &KeyEvent) -> bool {
    key.code == KeyCode::Char('c') && key.modifiers.contains(KeyModifiers::CONTROL)
}

/// Handles one key: moves the selection, edits the command line, asks and
/// answers the prompts. Returns what the shell is to do once the operator
/// confirmed it.
pub fn on_key(ui: &mut UiState, key: KeyEvent, posts: &[Post]) -> Option<UiEvent> {
    if key.kind == KeyEventKind::Release {
        return None;
    }
    match ui.mode.clone() {
        Mode::Confirm { vessel, text } => {
            ui.mode = Mode::Normal;
            if is_yes(&key) {
                ui.info(format!("submitted `{text}` for {}", ui.name(vessel)));
                Some(UiEvent::Command { vessel, text })
            } else {
                ui.info(format!("not sent: `{text}`"));
                None
            }
        }
        Mode::ConfirmQuit => {
            ui.mode = Mode::Normal;
            if is_yes(&key) {
                Some(UiEvent::Quit)
            } else {
                ui.message = None;
                None
            }
        }
        Mode::Command => edit_line(ui, key),
        Mode::Normal => normal_key(ui, key, posts),
    }
}

/// Handles pasted text (bracketed paste): typed into the command line when
/// it is open, ignored otherwise — a paste never answers a prompt nor acts
/// as keys. Line breaks become `;`; nothing is submitted.
pub fn on_paste(ui: &mut UiState, text: &str) {
    if ui.mode != Mode::Command {
        return;
    }
    let text: String = text.trim_end_matches(['\r', '\n']).replace("\r\n", "; ").replace(['\r', '\n'], "; ");
    let text: String = text.chars().map(|c| if c.is_control() { ' ' } else { c }).collect();
    let at = byte_at(&ui.line, ui.cursor);
    ui.line.insert_str(at, &text);
    ui.cursor += text.chars().count();
    ui.message = None;
}

fn normal_key(ui: &mut UiState, key: KeyEvent, posts: &[Post]) -> Option<UiEvent> {
    if is_ctrl_c(&key) {
        ui.mode = Mode::ConfirmQuit;
        return None;
    }
    if key.modifiers.intersects(KeyModifiers::CONTROL | KeyModifiers::ALT) {
        return None;
    }
    let n = ui.vessel_count(posts).max(1);
    ui.message = None;
    match key.code {
        KeyCode::BackTab => ui.vessel = (ui.vessel + n - 1) % n,
        KeyCode::Tab if key.modifiers.contains(KeyModifiers::SHIFT) => ui.vessel = (ui.vessel + n - 1) % n,
        KeyCode::Tab => ui.vessel = (ui.vessel + 1) % n,
        KeyCode::Char(c @ '1'..='9') => {
            let i = c as usize - '1' as usize;
            if i < n {
                ui.vessel = i;
            }
        }
        KeyCode::Up => move_alert(ui, posts, -1),
        KeyCode::Down => move_alert(ui, posts, 1),
        KeyCode::PageUp => move_alert(ui, posts, -10),
        KeyCode::PageDown => move_alert(ui, posts, 10),
        KeyCode::Home => move_alert(ui, posts, i64::MIN / 2),
        KeyCode::End => move_alert(ui, posts, i64::MAX / 2),
        KeyCode::Char('a') => alert_action(ui, posts, false),
        KeyCode::Char('s') => alert_action(ui, posts, true),
        KeyCode::Char(':') => {
            ui.mode = Mode::Command;
            ui.line.clear();
            ui.cursor = 0;
            ui.history_pos = None;
        }
        KeyCode::Char('q') => ui.mode = Mode::ConfirmQuit,
        KeyCode::Char('+') => ui.zoom = (ui.zoom + 1).min(12),
        KeyCode::Char('-') => ui.zoom = (ui.zoom - 1).max(-8),
        KeyCode::Char('=') => ui.zoom = 0,
        _ => {}
    }
    None
}

fn move_alert(ui: &mut UiState, posts: &[Post], by: i64) {
    let Some(post) = posts.get(ui.vessel) else { return };
    let live = post.view.live_alerts();
    let Some(i) = selected_in(&live, &ui.sel(ui.vessel)) else { return };
    let j = (i as i64).saturating_add(by).clamp(0, live.len() as i64 - 1) as usize;
    ui.set_sel(ui.vessel, Some(live[j].id.clone()), j);
}

/// An alert id as one word of the command language.
fn quoted(id: &str) -> String {
    if id.is_empty() || id.chars().any(char::is_whitespace) { format!("\"{id}\"") } else { id.to_owned() }
}

fn alert_action(ui: &mut UiState, posts: &[Post], silence: bool) {
    let Some((row, a)) = ui.selected_row(posts) else {
        ui.error(if silence { "no alert to silence" } else { "no alert to acknowledge" });
        return;
    };
    ui.set_sel(ui.vessel, Some(a.id.clone()), row);
    let already = if silence {
        matches!(a.state, Alert::STATE_ACTIVE_SILENCED | Alert::STATE_ACTIVE_ACKNOWLEDGED | Alert::STATE_NORMAL)
    } else {
        matches!(a.state, Alert::STATE_ACTIVE_ACKNOWLEDGED | Alert::STATE_NORMAL)
    };
    if already {
        ui.error(format!(
            "{} is {}: nothing to {}",
            a.id,
            state_short(a.state),
            if silence { "silence" } else { "acknowledge" }
        ));
        return;
    }
    let text = format!("{} {}", if silence { "silence" } else { "ack" }, quoted(&a.id));
    // An id the command language cannot carry (`"`, `;`, `#`) is refused here.
    let expected = if silence { Action::Silence(a.id.clone()) } else { Action::Ack(a.id.clone()) };
    match script::parse(&text) {
        Ok(steps) if steps == [Step::Action(expected)] => ui.mode = Mode::Confirm { vessel: ui.vessel, text },
        _ => ui.error(format!("alert id {:?} cannot be written as a command: use the vessel's own console", a.id)),
    }
}

/// Whether a step sends something to the vessel. Anything but a plain
/// wait, `status` or `vessel` (route files, retries, steps the language may
/// gain) counts as sending: asking once too often is the safe side.
fn sends(step: &Step) -> bool {
    match step {
        Step::Vessel(_) => false,
        Step::Action(a) => !matches!(
            a,
            Action::Wait(_) | Action::WaitSync | Action::WaitAlert { .. } | Action::WaitMode(_) | Action::Status
        ),
        _ => true,
    }
}

fn byte_at(s: &str, chars: usize) -> usize {
    s.char_indices().nth(chars).map_or(s.len(), |(i, _)| i)
}

fn edit_line(ui: &mut UiState, key: KeyEvent) -> Option<UiEvent> {
    let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
    let len = ui.line.chars().count();
    match key.code {
        KeyCode::Esc => {
            ui.mode = Mode::Normal;
            ui.line.clear();
            ui.cursor = 0;
            ui.message = None;
        }
        KeyCode::Char('c') if ctrl => {
            ui.mode = Mode::Normal;
            ui.line.clear();
            ui.cursor = 0;
            ui.message = None;
        }
        KeyCode::Char('u') if ctrl => {
            ui.line.clear();
            ui.cursor = 0;
        }
        KeyCode::Char('a') if ctrl => ui.cursor = 0,
        KeyCode::Char('e') if ctrl => ui.cursor = len,
        KeyCode::Char(c) if !ctrl && !key.modifiers.contains(KeyModifiers::ALT) => {
            let at = byte_at(&ui.line, ui.cursor);
            ui.line.insert(at, c);
            ui.cursor += 1;
            ui.message = None;
        }
        KeyCode::Backspace if ui.cursor > 0 => {
            let at = byte_at(&ui.line, ui.cursor - 1);
            ui.line.remove(at);
            ui.cursor -= 1;
            ui.message = None;
        }
        KeyCode::Delete if ui.cursor < len => {
            let at = byte_at(&ui.line, ui.cursor);
            ui.line.remove(at);
            ui.message = None;
        }
        KeyCode::Left => ui.cursor = ui.cursor.saturating_sub(1),
        KeyCode::Right => ui.cursor = (ui.cursor + 1).min(len),
        KeyCode::Home => ui.cursor = 0,
        KeyCode::End => ui.cursor = len,
        KeyCode::Up if !ui.history.is_empty() => {
            let pos = ui.history_pos.map_or(ui.history.len() - 1, |p| p.saturating_sub(1));
            ui.history_pos = Some(pos);
            ui.line = ui.history[pos].clone();
            ui.cursor = ui.line.chars().count();
        }
        KeyCode::Down => {
            if let Some(p) = ui.history_pos {
                if p + 1 < ui.history.len() {
                    ui.history_pos = Some(p + 1);
                    ui.line = ui.history[p + 1].clone();
                } else {
                    ui.history_pos = None;
                    ui.line.clear();
                }
                ui.cursor = ui.line.chars().count();
            }
        }
        KeyCode::Enter => return submit(ui),
        _ => {}
    }
    None
}

fn remember(ui: &mut UiState, text: &str) {
    if ui.history.last().is_none_or(|l| l != text) {
        ui.history.push(text.to_owned());
        if ui.history.len() > HISTORY {
            ui.history.remove(0);
        }
    }
    ui.history_pos = None;
}

/// Enter on the command line: parse; an error stays in place, nothing is
/// sent; a line that sends asks first.
fn submit(ui: &mut UiState) -> Option<UiEvent> {
    let text = ui.line.trim().to_owned();
    if text.is_empty() {
        ui.mode = Mode::Normal;
        return None;
    }
    let steps = match script::parse(&text) {
        Ok(s) => s,
        Err(e) => {
            ui.error(e.to_string());
            return None;
        }
    };
    if steps.is_empty() {
        ui.mode = Mode::Normal;
        ui.line.clear();
        ui.cursor = 0;
        return None;
    }
    let vessels: Vec<&String> =
        steps.iter().filter_map(|s| if let Step::Vessel(v) = s { Some(v) } else { None }).collect();
    if !vessels.is_empty() {
        if vessels.len() < steps.len() || vessels.len() > 1 {
            ui.error("`vessel` goes alone on the command line (or select the vessel with Tab)");
            return None;
        }
        let Some(i) = ui.names.iter().position(|n| n == vessels[0]) else {
            ui.error(format!("vessel {} is not watched (watched: {})", vessels[0], ui.names.join(", ")));
            return None;
        };
        remember(ui, &text);
        ui.vessel = i;
        ui.mode = Mode::Normal;
        ui.line.clear();
        ui.cursor = 0;
        ui.message = None;
        return None;
    }
    remember(ui, &text);
    ui.line.clear();
    ui.cursor = 0;
    let vessel = ui.vessel;
    if steps.iter().any(sends) {
        ui.message = None;
        ui.mode = Mode::Confirm { vessel, text };
        None
    } else {
        ui.mode = Mode::Normal;
        ui.info(format!("submitted `{text}` for {}", ui.name(vessel)));
        Some(UiEvent::Command { vessel, text })
    }
}

// ---------------------------------------------------------------- rendering

/// BAM state in few words (15 characters at most).
fn state_short(s: u8) -> &'static str {
    match s {
        Alert::STATE_ACTIVE_UNACKNOWLEDGED => "active unack",
        Alert::STATE_ACTIVE_SILENCED => "active silenced",
        Alert::STATE_ACTIVE_ACKNOWLEDGED => "active acked",
        Alert::STATE_RECTIFIED_UNACKNOWLEDGED => "rectified unack",
        Alert::STATE_NORMAL => "normal",
        _ => "unknown",
    }
}

fn unacknowledged(s: u8) -> bool {
    matches!(
        s,
        Alert::STATE_ACTIVE_UNACKNOWLEDGED | Alert::STATE_ACTIVE_SILENCED | Alert::STATE_RECTIFIED_UNACKNOWLEDGED
    )
}

/// How an alert row looks: alarms red (active unacknowledged ones bold and
/// blinking where the terminal can), warnings yellow, cautions plain.
fn alert_style(a: &Alert) -> Style {
    let base = match a.priority {
        Alert::PRIORITY_ALARM => Style::new().fg(Color::Red),
        Alert::PRIORITY_WARNING => Style::new().fg(Color::Yellow),
        _ => Style::new(),
    };
    match a.state {
        Alert::STATE_ACTIVE_UNACKNOWLEDGED if a.priority == Alert::PRIORITY_ALARM => {
            base.add_modifier(Modifier::BOLD | Modifier::SLOW_BLINK)
        }
        Alert::STATE_ACTIVE_UNACKNOWLEDGED | Alert::STATE_ACTIVE_SILENCED => base.add_modifier(Modifier::BOLD),
        Alert::STATE_RECTIFIED_UNACKNOWLEDGED => base.add_modifier(Modifier::ITALIC),
        _ => base,
    }
}

/// A rudder angle as "5.0° stbd", "3.2° port", "midships".
fn rudder(rad: f64) -> String {
    if !rad.is_finite() {
        return "—".into();
    }
    let d = rad.to_degrees();
    if d.abs() < 0.05 {
        "midships".into()
    } else {
        format!("{:.1}° {}", d.abs(), if d > 0.0 { "stbd" } else { "port" })
    }
}

/// A duration for people: 45 s, 12 min, 3 h 05.
fn age(s: f64) -> String {
    if !s.is_finite() || s < 0.0 {
        return "—".into();
    }
    let s = s.round() as u64;
    match s {
        0..=119 => format!("{s} s"),
        120..=5999 => format!("{} min", s / 60),
        _ => format!("{} h {:02}", s / 3600, s / 60 % 60),
    }
}

/// A time of day (UTC) of a stamp: 14:03:27.
fn clock(t: Time) -> String {
    let s = i64::from(t.sec).rem_euclid(86_400);
    format!("{:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

fn topic_name(t: u8) -> &'static str {
    match t {
        CommandResult::TOPIC_COMMAND => "command",
        CommandResult::TOPIC_AUTHORITY => "authority",
        CommandResult::TOPIC_ALARM_ACK => "alarm ack",
        CommandResult::TOPIC_ROUTE => "route",
        _ => "?",
    }
}

fn label(s: &str) -> Span<'static> {
    Span::styled(format!("{s:<7} "), Style::new().fg(Color::DarkGray))
}

fn banner_style() -> Style {
    Style::new().fg(Color::White).bg(Color::Red).add_modifier(Modifier::BOLD)
}

/// The minimal risk banner of a vessel in its minimal risk condition.
fn minimal_risk(post: &Post) -> Option<Line<'static>> {
    let h = post.link.vessel().filter(|h| h.minimal_risk_active)?;
    let text = if h.minimal_risk_text.is_empty() { String::new() } else { format!(": {}", h.minimal_risk_text) };
    Some(Line::from(Span::styled(format!(" MINIMAL RISK{text} "), banner_style())))
}

fn sep() -> Span<'static> {
    Span::styled(" │ ", Style::new().fg(Color::DarkGray))
}

/// Draws the whole screen from the UI state and the posts' pictures.
pub fn render(frame: &mut Frame, ui: &UiState, names: &[String], posts: &[Post], now: Time, log: &VecDeque<String>) {
    let area = frame.area();
    if area.width == 0 || area.height == 0 {
        return;
    }
    let n = names.len().max(posts.len()).max(1);
    let header_h = (n as u16).min((area.height / 4).max(1));
    let bottom_h = if area.height >= 12 { 2 } else { 1 }.min(area.height.saturating_sub(header_h));
    let banner = posts.get(ui.vessel).and_then(minimal_risk);
    let banner_h = u16::from(banner.is_some()).min(area.height.saturating_sub(header_h + bottom_h));
    let [header, banner_area, body, bottom] = Layout::vertical([
        Constraint::Length(header_h),
        Constraint::Length(banner_h),
        Constraint::Min(0),
        Constraint::Length(bottom_h),
    ])
    .areas(area);
    render_header(frame, header, ui, names, posts, now, n);
    if let Some(b) = banner {
        frame.render_widget(Paragraph::new(b).style(Style::new().bg(Color::Red)), banner_area);
    }
    if let Some(post) = posts.get(ui.vessel) {
        render_body(frame, body, ui, post, now, log);
    } else {
        frame.render_widget(Paragraph::new("no vessel"), body);
    }
    render_bottom(frame, bottom, ui);
}

fn render_header(frame: &mut Frame, area: Rect, ui: &UiState, names: &[String], posts: &[Post], now: Time, n: usize) {
    let rows = area.height as usize;
    if rows == 0 {
        return;
    }
    // Keep the selected vessel in sight when there are more vessels than lines.
    let first = ui.vessel.saturating_sub(rows - 1).min(n.saturating_sub(rows));
    let lines: Vec<Line> = (first..n.min(first + rows))
        .map(|i| {
            let name = names.get(i).cloned().unwrap_or_else(|| format!("vessel {}", i + 1));
            vessel_line(i, &name, i == ui.vessel, posts.get(i), now)
        })
        .collect();
    frame.render_widget(Paragraph::new(lines), area);
}

fn vessel_line(i: usize, name: &str, selected: bool, post: Option<&Post>, now: Time) -> Line<'static> {
    let mut s = Vec::new();
    let name_style = if selected {
        Style::new().fg(Color::Black).bg(Color::Cyan).add_modifier(Modifier::BOLD)
    } else {
        Style::new().add_modifier(Modifier::BOLD)
    };
    s.push(Span::raw(if selected { "▶" } else { " " }));
    s.push(Span::styled(format!(" {} {name} ", i + 1), name_style));
    let Some(post) = post else { return Line::from(s) };
    let link = &post.link;
    let hb: Option<&VesselHeartbeat> = link.vessel();
    if hb.is_some_and(|h| h.minimal_risk_active) {
        // The text is on the banner line under the header (selected vessel).
        s.push(Span::raw(" "));
        s.push(Span::styled(" MINIMAL RISK ", banner_style()));
    }
    // Unacknowledged alarms and warnings next to the name, so that they are
    // seen for every vessel however narrow the terminal.
    let live = post.view.live_alerts();
    let alarms = live.iter().filter(|a| a.priority == Alert::PRIORITY_ALARM && unacknowledged(a.state)).count();
    let warnings = live.iter().filter(|a| a.priority == Alert::PRIORITY_WARNING && unacknowledged(a.state)).count();
    if alarms > 0 {
        s.push(Span::styled(
            format!(" {alarms} ALARM{}", if alarms > 1 { "S" } else { "" }),
            Style::new().fg(Color::Red).add_modifier(Modifier::BOLD),
        ));
    }
    if warnings > 0 {
        s.push(Span::styled(
            format!(" {warnings} warning{}", if warnings > 1 { "s" } else { "" }),
            Style::new().fg(Color::Yellow),
        ));
    }
    s.push(sep());
    match &post.view.status {
        Some(st) => s.push(Span::styled(mode_name(st.mode).to_owned(), Style::new().add_modifier(Modifier::BOLD))),
        None => s.push(Span::styled("no status", Style::new().fg(Color::Yellow))),
    }
    s.push(sep());
    match hb {
        Some(h) => {
            let me = h.command_holder == link.post_id();
            let who = if h.command_holder.is_empty() {
                "nobody".to_owned()
            } else if me {
                format!("{} (you)", h.command_holder)
            } else {
                h.command_holder.clone()
            };
            let style = if me { Style::new().fg(Color::Green) } else { Style::new() };
            s.push(Span::raw("cmd "));
            s.push(Span::styled(who, style));
            if !h.handover_to.is_empty() {
                s.push(Span::styled(format!(" → offered to {}", h.handover_to), Style::new().fg(Color::Yellow)));
            }
        }
        None => s.push(Span::raw("cmd ?")),
    }
    s.push(sep());
    if link.is_up(now) {
        let rtt = link.round_trip_s();
        let rtt = if rtt.is_finite() { format!("{:.0} ms", rtt * 1e3) } else { "—".into() };
        let loss = link.loss_ratio();
        let style = if loss > 0.2 { Style::new().fg(Color::Yellow) } else { Style::new().fg(Color::Green) };
        s.push(Span::styled(format!("link up RTT {rtt} loss {:.0} %", loss * 100.0), style));
    } else if hb.is_some() {
        s.push(Span::styled(
            format!("link DOWN {}", age(link.silent_s(now))),
            Style::new().fg(Color::Red).add_modifier(Modifier::BOLD),
        ));
    } else {
        s.push(Span::styled("no vessel heartbeat yet", Style::new().fg(Color::Yellow)));
    }
    if hb.is_some_and(|h| h.link_state == VesselHeartbeat::LINK_LOST) && link.is_up(now) {
        s.push(Span::styled(" (vessel: holder's link LOST)", Style::new().fg(Color::Red)));
    }
    if link.is_up(now) && !link.synchronised(now) {
        s.push(sep());
        s.push(Span::styled(
            format!("resynchronising (missing {})", link.missing(now).join(", ")),
            Style::new().fg(Color::Yellow),
        ));
    }
    if post.busy() {
        s.push(sep());
        s.push(Span::styled("busy", Style::new().fg(Color::Cyan)));
    }
    Line::from(s)
}

/// The navigation panel, most important first (the panel cuts the tail on
/// small terminals): position, heading and speed, mode, plan and XTE, the
/// orders, the current.
fn nav_lines(post: &Post, now: Time) -> Vec<Line<'static>> {
    let v = &post.view;
    let mut l = Vec::new();
    let warn = Style::new().fg(Color::Yellow);
    let bad = Style::new().fg(Color::Red).add_modifier(Modifier::BOLD);
    let bold = Style::new().add_modifier(Modifier::BOLD);
    match &v.cg {
        Some(c) => {
            let mut pos = vec![
                label("Pos"),
                Span::styled(format!("{} {}", latitude(c.latitude_rad), longitude(c.longitude_rad)), bold),
            ];
            let old = now.seconds_since(v.cg_at.unwrap_or(c.header.stamp));
            if old > STALE_FIX_S {
                pos.push(Span::styled(format!(" ({} old)", age(old)), warn));
            }
            l.push(Line::from(pos));
            let mut hdg = vec![label("HDG"), Span::styled(bearing(c.heading_rad), bold)];
            if c.velocity_valid {
                hdg.push(Span::raw(format!("  COG {}  SOG ", bearing(c.course_over_ground_rad))));
                hdg.push(Span::styled(knots(c.speed_over_ground_mps), bold));
            } else {
                hdg.push(Span::raw("  COG —  SOG —"));
            }
            if c.rate_of_turn_valid && c.rate_of_turn_radps.is_finite() {
                hdg.push(Span::raw(format!("  ROT {:+.0}°/min", c.rate_of_turn_radps.to_degrees() * 60.0)));
            }
            l.push(Line::from(hdg));
        }
        None => l.push(Line::from(vec![label("Pos"), Span::styled("no position yet", warn)])),
    }
    match &v.status {
        Some(s) => {
            match s.position_source {
                ControlStatus::POSITION_NONE => {
                    l.push(Line::from(vec![label(""), Span::styled("CONTROLLER HAS NO POSITION", bad)]))
                }
                ControlStatus::POSITION_DEAD_RECKONING => l.push(Line::from(vec![
                    label(""),
                    Span::styled(format!("DEAD RECKONING for {}", age(s.dead_reckoning_s)), warn),
                ])),
                _ => {}
            }
            if !s.heading_valid {
                l.push(Line::from(vec![label(""), Span::styled("HEADING INVALID: rudder held", bad)]));
            }
            let mut mode = vec![label("Mode"), Span::styled(mode_name(s.mode).to_owned(), bold)];
            if !s.commanded_by.is_empty() {
                mode.push(Span::raw(format!(" by {}", s.commanded_by)));
            }
            l.push(Line::from(mode));
            if !s.mode_reason.is_empty() {
                l.push(Line::from(vec![label(""), Span::styled(s.mode_reason.clone(), warn)]));
            }
            if s.mode == ControlStatus::MODE_TRACK && s.track_valid {
                let kind = if s.segment_kind == TrajectorySegment::KIND_ARC { "turn" } else { "leg" };
                l.push(Line::from(vec![
                    label("Plan"),
                    Span::raw(format!("{} rev {}, {kind} to WP{}", s.plan_id, s.plan_revision, s.waypoint_index)),
                ]));
                let mut x = vec![
                    label("XTE"),
                    Span::styled(xte(s.xte_m), bold),
                    Span::raw(format!("  {}", lag(s.time_ahead_s))),
                ];
                if s.distance_to_wheel_over_m >= 0.0 {
                    x.push(Span::raw(format!(
                        "  W/O {} in {}",
                        distance(s.distance_to_wheel_over_m),
                        age(s.time_to_wheel_over_s)
                    )));
                }
                l.push(Line::from(x));
            } else if let Some(p) = &v.plan {
                l.push(Line::from(vec![
                    label("Plan"),
                    Span::raw(format!("{} rev {} ({}), not followed", p.plan_id, p.revision, p.route_name)),
                ]));
            }
        }
        None => l.push(Line::from(vec![label("Mode"), Span::styled("no controller status", warn)])),
    }
    let order = v
        .rudder_order
        .as_ref()
        .map(|r| r.rudder_rad)
        .or(v.status.as_ref().map(|s| s.rudder_order_rad))
        .map_or("—".to_owned(), rudder);
    let fb = v.rudder.as_ref().filter(|r| r.starboard_valid).map_or("—".to_owned(), |r| rudder(r.starboard_rad));
    l.push(Line::from(vec![label("Rudder"), Span::raw(format!("order {order}, feedback {fb}"))]));
    let hdg_order = match (&v.heading_order, &v.status) {
        (Some(h), _) if h.valid => bearing(h.heading_rad),
        (_, Some(s)) if s.heading_order_valid => bearing(s.heading_order_rad),
        _ => "—".into(),
    };
    l.push(Line::from(vec![label("Hdg ord"), Span::raw(hdg_order)]));
    let current = match v.drift.as_ref().filter(|d| d.initialised) {
        Some(d) => {
            let mut c =
                vec![label("Current"), Span::raw(format!("set {} drift {}", bearing(d.set_rad), knots(d.drift_mps)))];
            if !d.observable {
                c.push(Span::styled(" (held: not observable)", warn));
            }
            c
        }
        None => vec![label("Current"), Span::raw("—")],
    };
    l.push(Line::from(current));
    l
}

fn render_body(frame: &mut Frame, area: Rect, ui: &UiState, post: &Post, now: Time, log: &VecDeque<String>) {
    if area.height == 0 || area.width == 0 {
        return;
    }
    let nav = nav_lines(post, now);
    let nav_needed = nav.len() as u16 + 2;
    let h = area.height;
    let (top_h, log_h) = if h >= 14 {
        // At least 9 rows left for the alerts and the log.
        let top = nav_needed.max(h * 2 / 5).min(h - 9);
        let log = ((h - top) / 3).clamp(3, 12);
        (top, log)
    } else if h >= 6 {
        (h / 2, 0)
    } else {
        (0, 0)
    };
    let [top, alerts, bottom] =
        Layout::vertical([Constraint::Length(top_h), Constraint::Min(0), Constraint::Length(log_h)]).areas(area);
    if top.height > 0 {
        if top.width >= 70 {
            let nav_w = (top.width / 2).clamp(46, 60);
            let [left, right] = Layout::horizontal([Constraint::Length(nav_w), Constraint::Min(0)]).areas(top);
            render_nav(frame, left, nav);
            render_chart(frame, right, ui, post);
        } else {
            render_nav(frame, top, nav);
        }
    }
    let traffic = traffic_lines(post);
    let traffic_h =
        if traffic.is_empty() || alerts.height < 8 { 0 } else { (traffic.len() as u16 + 2).min(alerts.height / 2) };
    let [alerts, traffic_area] = Layout::vertical([Constraint::Min(0), Constraint::Length(traffic_h)]).areas(alerts);
    render_alerts(frame, alerts, ui, post, now);
    if traffic_h > 0 {
        render_traffic(frame, traffic_area, post, now, traffic);
    }
    if bottom.height > 0 {
        if bottom.width >= 100 {
            let [left, right] =
                Layout::horizontal([Constraint::Percentage(60), Constraint::Percentage(40)]).areas(bottom);
            render_log(frame, left, log);
            render_results(frame, right, post);
        } else {
            render_log(frame, bottom, log);
        }
    }
}

/// The traffic panel's lines: a line per dangerous, lost or near target
/// (dangerous red and bold, lost yellow), and under a dangerous one a line
/// per proposal. Empty without a traffic picture.
fn traffic_lines(post: &Post) -> Vec<Line<'static>> {
    let Some(p) = &post.view.traffic else { return Vec::new() };
    let shown = shown_targets(p);
    if shown.is_empty() {
        return vec![Line::styled("no dangerous, lost or near target", Style::new().fg(Color::DarkGray))];
    }
    let mut lines = Vec::new();
    for t in shown {
        let style = if t.dangerous {
            Style::new().fg(Color::Red).add_modifier(Modifier::BOLD)
        } else if t.lost_warning {
            Style::new().fg(Color::Yellow)
        } else {
            Style::new()
        };
        lines.push(Line::styled(target_line(t), style));
        for (i, option) in proposals(t).into_iter().enumerate() {
            lines.push(Line::from(vec![
                Span::styled(if i == 0 { "   proposal: " } else { "             " }, Style::new().fg(Color::DarkGray)),
                Span::styled(option, Style::new().fg(Color::Cyan)),
            ]));
        }
    }
    lines
}

fn render_traffic(frame: &mut Frame, area: Rect, post: &Post, now: Time, lines: Vec<Line<'static>>) {
    let title = post.view.traffic_title(now).unwrap_or_default();
    let block = Block::bordered().title(format!(" Traffic: {title} ")).title_bottom(Span::styled(
        " proposals only: the operator decides, nothing is sent ",
        Style::new().fg(Color::DarkGray),
    ));
    frame.render_widget(Paragraph::new(lines).block(block), area);
}

fn render_nav(frame: &mut Frame, area: Rect, lines: Vec<Line<'static>>) {
    frame.render_widget(Paragraph::new(lines).block(Block::bordered().title(" Navigation ")), area);
}

/// A round length for a scale bar near `m` [m]: 1, 2 or 5 × 10^k cables.
fn scale_bar(m: f64) -> f64 {
    let cables = (m / CABLE_M).max(1e-3);
    let p = 10f64.powf(cables.log10().floor());
    let f = cables / p;
    let nice = if f >= 5.0 {
        5.0
    } else if f >= 2.0 {
        2.0
    } else {
        1.0
    };
    nice * p * CABLE_M
}

fn cables(m: f64) -> String {
    let c = m / CABLE_M;
    if c >= 1.0 { format!("{c:.0} cb") } else { format!("{c:.1} cb") }
}

fn render_chart(frame: &mut Frame, area: Rect, ui: &UiState, post: &Post) {
    let v = &post.view;
    let plan: Vec<(f64, f64)> = v
        .plan
        .iter()
        .flat_map(|p| p.segments.iter())
        .flat_map(|s| s.points.iter())
        .map(|p| (p.latitude_rad, p.longitude_rad))
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect();
    let track: Vec<(f64, f64)> =
        v.track.iter().map(|(_, a, b)| (*a, *b)).filter(|(a, b)| a.is_finite() && b.is_finite()).collect();
    let cg = v.cg.as_ref().map(|c| (c.latitude_rad, c.longitude_rad)).filter(|(a, b)| a.is_finite() && b.is_finite());
    let Some((lat0, lon0)) = cg.or(track.last().copied()).or(plan.first().copied()) else {
        frame.render_widget(Paragraph::new("no position").block(Block::bordered().title(" Plan & track ")), area);
        return;
    };
    let cos0 = lat0.cos().max(1e-6);
    let xy = |(lat, lon): (f64, f64)| {
        let dlon = (lon - lon0 + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        (dlon * cos0 * EARTH_RADIUS_M, (lat - lat0) * EARTH_RADIUS_M)
    };
    let plan: Vec<(f64, f64)> = plan.into_iter().map(xy).collect();
    let track: Vec<(f64, f64)> = track.into_iter().map(xy).collect();
    // AIS targets (dead-reckoned positions of the last picture); they do not
    // widen the fitted view, so only those within it are drawn.
    let targets: Vec<((f64, f64), bool)> = v
        .traffic
        .iter()
        .flat_map(|p| p.targets.iter())
        .filter(|t| t.latitude_rad.is_finite() && t.longitude_rad.is_finite())
        .map(|t| (xy((t.latitude_rad, t.longitude_rad)), t.dangerous))
        .collect();
    // Cells are about twice as high as wide: keep metres per dot equal on both axes.
    let w = f64::from(area.width.saturating_sub(2).max(1));
    let h = f64::from(area.height.saturating_sub(2).max(1)) * 2.0;
    let (ex, ey) =
        plan.iter().chain(track.iter()).fold((0.0f64, 0.0f64), |(ex, ey), (x, y)| (ex.max(x.abs()), ey.max(y.abs())));
    let fit = (ex.max(ey * w / h) * 1.1).max(CABLE_M / 2.0);
    let rx = (fit / 2f64.powi(ui.zoom)).clamp(10.0, 2.0e7);
    let ry = rx * h / w;
    let bar = scale_bar(rx / 2.0);
    let heading = v.cg.as_ref().map(|c| c.heading_rad).filter(|h| h.is_finite());
    let zoom = if ui.zoom == 0 { String::new() } else { format!(" zoom {:+}", ui.zoom) };
    let title = format!(" Plan & track  width {}{zoom} ", cables(2.0 * rx));
    let chart = Canvas::default()
        .block(Block::bordered().title(title))
        .marker(Marker::Braille)
        .x_bounds([-rx, rx])
        .y_bounds([-ry, ry])
        .paint(move |ctx| {
            for p in plan.windows(2) {
                ctx.draw(&CanvasLine::new(p[0].0, p[0].1, p[1].0, p[1].1, Color::Blue));
            }
            if plan.len() == 1 {
                ctx.draw(&Points { coords: &plan, color: Color::Blue });
            }
            ctx.layer();
            ctx.draw(&Points { coords: &track, color: Color::Cyan });
            ctx.layer();
            for ((x, y), dangerous) in &targets {
                if x.abs() < rx && y.abs() < ry {
                    let style = if *dangerous {
                        Style::new().fg(Color::Red).add_modifier(Modifier::BOLD)
                    } else {
                        Style::new().fg(Color::Yellow)
                    };
                    ctx.print(*x, *y, Span::styled(if *dangerous { "▲" } else { "△" }, style));
                }
            }
            ctx.layer();
            if cg.is_some() {
                if let Some(hd) = heading {
                    let len = rx * 0.2;
                    ctx.draw(&CanvasLine::new(0.0, 0.0, len * hd.sin(), len * hd.cos(), Color::Green));
                }
                ctx.print(0.0, 0.0, Span::styled("◆", Style::new().fg(Color::Green).add_modifier(Modifier::BOLD)));
            }
            // Scale bar at the bottom left.
            let (x0, y0) = (-rx * 0.92, -ry * 0.85);
            ctx.draw(&CanvasLine::new(x0, y0, x0 + bar, y0, Color::White));
            ctx.print(x0 + bar + rx * 0.04, y0, Span::raw(cables(bar)));
        });
    frame.render_widget(chart, area);
}

fn render_alerts(frame: &mut Frame, area: Rect, ui: &UiState, post: &Post, now: Time) {
    if area.height == 0 || area.width == 0 {
        return;
    }
    let live = post.view.live_alerts();
    let unack = live.iter().filter(|a| unacknowledged(a.state)).count();
    let title = if live.is_empty() {
        " Alerts ".to_owned()
    } else {
        format!(" Alerts: {} active, {unack} unacknowledged ", live.len())
    };
    let block = Block::bordered().title(title);
    if live.is_empty() {
        frame.render_widget(Paragraph::new("no alerts").block(block), area);
        return;
    }
    let selected = selected_in(&live, &ui.sel(ui.vessel));
    let id_w = live.iter().map(|a| a.id.chars().count()).max().unwrap_or(2).clamp(2, 20) as u16;
    let wide = area.width >= 90;
    let rows: Vec<Row> = live
        .iter()
        .map(|a| {
            let pri = format!("{}{}", priority_name(a.priority), if a.escalated { "↑" } else { "" });
            let mut cells = vec![
                Cell::from(pri),
                Cell::from(state_short(a.state)),
                Cell::from(a.id.clone()),
                Cell::from(a.text.clone()),
            ];
            if wide {
                let since = if a.raised_at.is_zero() { "—".into() } else { age(now.seconds_since(a.raised_at)) };
                cells.insert(3, Cell::from(since));
            }
            Row::new(cells).style(alert_style(a))
        })
        .collect();
    let mut widths = vec![Constraint::Length(8), Constraint::Length(15), Constraint::Length(id_w), Constraint::Min(0)];
    let mut header = vec!["PRI", "STATE", "ID", "TEXT"];
    if wide {
        widths.insert(3, Constraint::Length(8));
        header.insert(3, "SINCE");
    }
    let table = Table::new(rows, widths)
        .header(Row::new(header).style(Style::new().fg(Color::DarkGray)))
        .block(block)
        .row_highlight_style(Style::new().add_modifier(Modifier::REVERSED))
        .highlight_symbol("▶");
    let mut state = TableState::default().with_selected(selected);
    frame.render_stateful_widget(table, area, &mut state);
}

fn tail_lines<'a>(lines: impl DoubleEndedIterator<Item = Line<'a>>, n: usize) -> Vec<Line<'a>> {
    let mut v: Vec<Line> = lines.rev().take(n).collect();
    v.reverse();
    v
}

fn render_log(frame: &mut Frame, area: Rect, log: &VecDeque<String>) {
    let n = area.height.saturating_sub(2) as usize;
    let lines = tail_lines(log.iter().map(|s| Line::raw(s.as_str())), n);
    frame.render_widget(Paragraph::new(lines).block(Block::bordered().title(" Log ")), area);
}

fn render_results(frame: &mut Frame, area: Rect, post: &Post) {
    let n = area.height.saturating_sub(2) as usize;
    let lines = tail_lines(
        post.view.results.iter().map(|r| {
            let (word, style) = if r.accepted {
                ("accepted", Style::new().fg(Color::Green))
            } else {
                ("REFUSED", Style::new().fg(Color::Red).add_modifier(Modifier::BOLD))
            };
            Line::from(vec![
                Span::raw(format!("{} {} #{} ", clock(r.header.stamp), topic_name(r.topic), r.seq)),
                Span::styled(word, style),
                Span::raw(if r.reason.is_empty() { String::new() } else { format!(": {}", r.reason) }),
            ])
        }),
        n,
    );
    frame.render_widget(Paragraph::new(lines).block(Block::bordered().title(" Vessel answers ")), area);
}

const HELP: &str = "Tab vessel · ↑↓ alert · a ack · s silence · : command · +/-/= zoom · q quit";

fn render_bottom(frame: &mut Frame, area: Rect, ui: &UiState) {
    if area.height == 0 || area.width == 0 {
        return;
    }
    let [first, second] = if area.height >= 2 {
        Layout::vertical([Constraint::Length(1), Constraint::Length(1)]).areas(area)
    } else {
        [area, Rect::default()]
    };
    let msg = ui.message.as_ref().map(|m| {
        let style = if m.error {
            Style::new().fg(Color::Red).add_modifier(Modifier::BOLD)
        } else {
            Style::new().fg(Color::Green)
        };
        Span::styled(m.text.clone(), style)
    });
    let help = Span::styled(HELP, Style::new().fg(Color::DarkGray));
    match &ui.mode {
        Mode::Command => {
            // The line scrolls so that the cursor stays in sight.
            let width = first.width as usize;
            let before: String = ui.line.chars().take(ui.cursor).collect();
            let before_w = Span::raw(before.as_str()).width() + 1;
            let skip = (before_w + 1).saturating_sub(width);
            let shown: String = format!(":{}", ui.line).chars().skip(skip).collect();
            let mut spans = vec![Span::styled(shown, Style::new().add_modifier(Modifier::BOLD))];
            if second.height == 0
                && let Some(m) = msg.clone()
            {
                spans.push(Span::raw("  "));
                spans.push(m);
            }
            frame.render_widget(Paragraph::new(Line::from(spans)), first);
            let x = first.x.saturating_add((before_w - skip.min(before_w)) as u16).min(first.right().saturating_sub(1));
            frame.set_cursor_position((x, first.y));
            let hint = Span::styled("Enter send · Esc cancel · ↑↓ earlier lines", Style::new().fg(Color::DarkGray));
            frame.render_widget(Paragraph::new(Line::from(msg.unwrap_or(hint))), second);
        }
        Mode::Confirm { .. } | Mode::ConfirmQuit => {
            let prompt = ui.prompt().unwrap_or_default();
            let style = Style::new().fg(Color::Black).bg(Color::Yellow).add_modifier(Modifier::BOLD);
            frame.render_widget(Paragraph::new(Line::from(Span::styled(prompt, style))), first);
            frame.render_widget(
                Paragraph::new(Span::styled("y confirms · any other key cancels", Style::new().fg(Color::DarkGray))),
                second,
            );
        }
        Mode::Normal => {
            if second.height == 0 {
                frame.render_widget(Paragraph::new(Line::from(msg.unwrap_or(help))), first);
            } else {
                if let Some(m) = msg {
                    frame.render_widget(Paragraph::new(Line::from(m)).wrap(Wrap { trim: true }), first);
                }
                frame.render_widget(Paragraph::new(Line::from(help)), second);
            }
        }
    }
}

// ----------------------------------------------------------------- terminal

/// Whether this process has the terminal in raw mode / the alternate screen.
static TERMINAL_TAKEN: AtomicBool = AtomicBool::new(false);
static PANIC_HOOK: Once = Once::new();

/// Gives the terminal back (once): cooked mode, main screen, cursor shown.
fn restore_terminal() {
    if TERMINAL_TAKEN.swap(false, Ordering::SeqCst) {
        let _ = disable_raw_mode();
        let _ = execute!(io::stdout(), DisableBracketedPaste, LeaveAlternateScreen, ratatui::crossterm::cursor::Show);
    }
}

fn install_panic_hook() {
    PANIC_HOOK.call_once(|| {
        let before = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            restore_terminal();
            before(info);
        }));
    });
}

/// What the last [`Tui::draw`] was given, for redraws from the key thread.
struct Snapshot {
    posts: Vec<Post>,
    now: Time,
    log: VecDeque<String>,
}

struct Shared {
    ui: UiState,
    names: Vec<String>,
    terminal: Terminal<CrosstermBackend<Stdout>>,
    snap: Snapshot,
}

impl Shared {
    fn redraw(&mut self) -> io::Result<()> {
        let Shared { ui, names, terminal, snap } = self;
        terminal.draw(|f| render(f, ui, names, &snap.posts, snap.now, &snap.log))?;
        Ok(())
    }
}

fn lock(m: &Mutex<Shared>) -> MutexGuard<'_, Shared> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The terminal UI: owns the terminal and the thread that reads the keys.
pub struct Tui {
    shared: Arc<Mutex<Shared>>,
    stop: Arc<AtomicBool>,
    keys: Option<JoinHandle<()>>,
    stopped: bool,
}

impl Tui {
    /// Enters raw mode and the alternate screen; spawns the thread that
    /// reads the keys, keeps the UI state and sends the confirmed
    /// [`UiEvent`]s on the returned channel. The terminal is restored by
    /// [`Tui::stop`], on drop and on a panic.
    pub fn start(vessel_names: Vec<String>) -> io::Result<(Tui, smol::channel::Receiver<UiEvent>)> {
        install_panic_hook();
        enable_raw_mode()?;
        TERMINAL_TAKEN.store(true, Ordering::SeqCst);
        let terminal = (|| {
            execute!(io::stdout(), EnterAlternateScreen, EnableBracketedPaste)?;
            let mut t = Terminal::new(CrosstermBackend::new(io::stdout()))?;
            t.clear()?;
            Ok::<_, io::Error>(t)
        })();
        let terminal = match terminal {
            Ok(t) => t,
            Err(e) => {
                restore_terminal();
                return Err(e);
            }
        };
        let shared = Arc::new(Mutex::new(Shared {
            ui: UiState::new(vessel_names.clone()),
            names: vessel_names,
            terminal,
            snap: Snapshot { posts: Vec::new(), now: Time::ZERO, log: VecDeque::new() },
        }));
        let stop = Arc::new(AtomicBool::new(false));
        let (tx, rx) = smol::channel::unbounded();
        let keys = {
            let (shared, stop) = (shared.clone(), stop.clone());
            std::thread::Builder::new().name("shore-post-keys".into()).spawn(move || read_keys(&shared, &stop, &tx))
        };
        let keys = match keys {
            Ok(k) => k,
            Err(e) => {
                restore_terminal();
                return Err(e);
            }
        };
        Ok((Tui { shared, stop, keys: Some(keys), stopped: false }, rx))
    }

    /// Redraws from the posts' state (and keeps a copy of it, so that the
    /// key thread redraws at once after each key).
    pub fn draw(&mut self, posts: &[Post], now: Time, log: &VecDeque<String>) -> io::Result<()> {
        let mut s = lock(&self.shared);
        let Shared { ui, names, terminal, snap } = &mut *s;
        terminal.draw(|f| render(f, ui, names, posts, now, log))?;
        snap.posts.clear();
        snap.posts.extend_from_slice(posts);
        snap.now = now;
        snap.log.clear();
        snap.log.extend(log.iter().skip(log.len().saturating_sub(LOG_KEPT)).cloned());
        Ok(())
    }

    /// Stops the key thread and restores the terminal.
    pub fn stop(mut self) {
        self.shutdown();
    }

    fn shutdown(&mut self) {
        if std::mem::replace(&mut self.stopped, true) {
            return;
        }
        self.stop.store(true, Ordering::SeqCst);
        if let Some(k) = self.keys.take() {
            let _ = k.join();
        }
        let mut s = lock(&self.shared);
        let _ = s.terminal.show_cursor();
        drop(s);
        restore_terminal();
    }
}

impl Drop for Tui {
    fn drop(&mut self) {
        self.shutdown();
    }
}

fn read_keys(shared: &Mutex<Shared>, stop: &AtomicBool, tx: &smol::channel::Sender<UiEvent>) {
    while !stop.load(Ordering::SeqCst) {
        match event::poll(Duration::from_millis(100)) {
            Ok(true) => {}
            Ok(false) => continue,
            Err(_) => {
                std::thread::sleep(Duration::from_millis(100));
                continue;
            }
        }
        let Ok(ev) = event::read() else { continue };
        let mut s = lock(shared);
        let out = match ev {
            Event::Key(key) => {
                let Shared { ui, snap, .. } = &mut *s;
                on_key(ui, key, &snap.posts)
            }
            Event::Paste(text) => {
                on_paste(&mut s.ui, &text);
                None
            }
            Event::Resize(..) => None,
            _ => continue,
        };
        let _ = s.redraw();
        drop(s);
        if let Some(e) = out {
            let _ = tx.send_blocking(e);
        }
    }
}
