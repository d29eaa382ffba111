//! DDS Security 1.1 (as SROS2 uses it) for every participant of the stack:
//! which keystore and enclave a node joins with, the loud report when it
//! runs without, and [`SecurityWatch`], which counts the participants the
//! security plugins refuse.
//!
//! Configuration follows ROS 2 (rcl): `ROS_SECURITY_KEYSTORE`,
//! `ROS_SECURITY_ENABLE=true`, `ROS_SECURITY_STRATEGY=Enforce|Permissive`,
//! `ROS_SECURITY_ENCLAVE_OVERRIDE`, plus `--keystore` and `--enclave`; the
//! enclave's files are SROS2's (`KEYSTORE/enclaves/<enclave>/cert.pem`, ...).
//! One difference from rcl: when security is asked for, the default
//! strategy is Enforce — a vessel whose keystore path has a typo must not
//! sail open without anyone noticing.

use crate::cli::CommonArgs;
use ros2_client::dds::rustdds::DomainParticipantSecurityConfigFiles;
use std::collections::{BTreeMap, HashMap, VecDeque};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

/// What every node says, in its log and on /diagnostics, when it runs
/// without DDS Security.
pub const OFF_WARNING: &str = "DDS security off: any participant on this network can command the vessel";

/// The files of an enclave, as rmw_dds_common names them.
pub const ENCLAVE_FILES: [&str; 6] =
    ["identity_ca.cert.pem", "cert.pem", "key.pem", "permissions_ca.cert.pem", "governance.p7s", "permissions.p7s"];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strategy {
    /// A missing or unreadable file stops the node.
    Enforce,
    /// A missing or unreadable file: the node runs without security (loudly).
    Permissive,
}

/// How this node's participant joined DDS.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SecurityState {
    Secured { keystore: PathBuf, enclave: String },
    Off { why: String },
}

impl SecurityState {
    pub fn is_secured(&self) -> bool {
        matches!(self, SecurityState::Secured { .. })
    }
}

/// The decision for one participant: its state, and with security the
/// directory of its enclave's files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Plan {
    pub state: SecurityState,
    pub enclave_dir: Option<PathBuf>,
}

impl Plan {
    /// The RustDDS configuration for a secured plan. SROS2 keys carry no
    /// password.
    pub fn config_files(&self) -> Option<DomainParticipantSecurityConfigFiles> {
        self.enclave_dir
            .as_ref()
            .map(|d| DomainParticipantSecurityConfigFiles::with_ros_default_names(d, String::new()))
    }
}

/// The enclave a node uses when none is given: `/<namespace>/<node>`, as
/// `ros2 security create_enclave` names them (`/usv/track_controller`).
pub fn default_enclave(namespace: &str, node: &str) -> String {
    format!("/{}/{node}", namespace.trim_matches('/')).replace("//", "/")
}

/// Decides from the command line and the environment (`env`, so that tests
/// need not change the process's) whether and how this participant is
/// secured; checks that the enclave's files can be read. An error names
/// what is wrong, and the node does not start.
pub fn plan(args: &CommonArgs, default_enclave: &str, env: impl Fn(&str) -> Option<String>) -> Result<Plan, String> {
    let enable = env("ROS_SECURITY_ENABLE");
    let enabled_by_env = enable.as_deref().map(|v| v.trim().eq_ignore_ascii_case("true")).unwrap_or(false);
    let strategy = match env("ROS_SECURITY_STRATEGY").as_deref().map(str::trim) {
        None | Some("") | Some("Enforce") => Strategy::Enforce,
        Some("Permissive") => Strategy::Permissive,
        Some(other) => return Err(format!("ROS_SECURITY_STRATEGY={other:?}: Enforce or Permissive")),
    };
    let env_keystore = env("ROS_SECURITY_KEYSTORE").filter(|s| !s.trim().is_empty()).map(PathBuf::from);
    let keystore = match (&args.keystore, enabled_by_env) {
        (Some(k), _) => Some(k.clone()),
        (None, true) => env_keystore.clone(),
        (None, false) => None,
    };
    let off = |why: String| Ok(Plan { state: SecurityState::Off { why }, enclave_dir: None });
    let Some(keystore) = keystore else {
        if enabled_by_env {
            let why = "ROS_SECURITY_ENABLE=true but no keystore (ROS_SECURITY_KEYSTORE or --keystore)".to_owned();
            return match strategy {
                Strategy::Enforce => Err(why),
                Strategy::Permissive => off(format!("{why}; ROS_SECURITY_STRATEGY=Permissive")),
            };
        }
        let why = match env_keystore {
            Some(k) => format!("ROS_SECURITY_KEYSTORE={} is ignored without ROS_SECURITY_ENABLE=true", k.display()),
            None => "no keystore (--keystore, or ROS_SECURITY_KEYSTORE with ROS_SECURITY_ENABLE=true)".to_owned(),
        };
        return off(why);
    };
    if enable.as_deref().is_some_and(|v| v.trim().eq_ignore_ascii_case("false")) {
        return Err(format!("--keystore {} and ROS_SECURITY_ENABLE=false contradict each other", keystore.display()));
    }
    let enclave = env("ROS_SECURITY_ENCLAVE_OVERRIDE")
        .filter(|s| !s.trim().is_empty())
        .or_else(|| args.enclave.clone())
        .unwrap_or_else(|| default_enclave.to_owned());
    check_enclave_name(&enclave)?;
    let dir = keystore.join("enclaves").join(enclave.trim_start_matches('/'));
    match unreadable_file(&dir) {
        None => Ok(Plan { state: SecurityState::Secured { keystore, enclave }, enclave_dir: Some(dir) }),
        Some(problem) => match strategy {
            Strategy::Enforce => Err(format!("enclave {enclave}: {problem} (ROS_SECURITY_STRATEGY=Enforce)")),
            Strategy::Permissive => off(format!("enclave {enclave}: {problem}; ROS_SECURITY_STRATEGY=Permissive")),
        },
    }
}

/// An enclave is an absolute path of plain names: never `..`, which would
/// reach outside the keystore.
fn check_enclave_name(enclave: &str) -> Result<(), String> {
    let ok = enclave.starts_with('/')
        && enclave.len() > 1
        && enclave[1..].split('/').all(|c| !c.is_empty() && c != "." && c != "..");
    if ok { Ok(()) } else { Err(format!("enclave {enclave:?}: an absolute path such as /usv/track_controller")) }
}

/// The first enclave file that cannot be read, with the reason.
fn unreadable_file(dir: &Path) -> Option<String> {
    ENCLAVE_FILES.iter().find_map(|f| {
        let p = dir.join(f);
        match std::fs::File::open(&p) {
            Ok(_) => None,
            Err(e) => Some(format!("cannot read {}: {e}", p.display())),
        }
    })
}

/// What a refused participant tried.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum AttemptKind {
    /// Announced itself without DDS Security.
    Unsecured,
    /// Its identity failed authentication (a foreign CA, a bad signature).
    AuthenticationFailed,
    /// Authentication started but has not completed for long: the other end
    /// refused our identity, or answers nothing a handshake can use.
    AuthenticationStalled,
    /// Its permissions document is not signed by our permissions CA, or invalid.
    PermissionsInvalid,
    /// Its permissions do not let it join the domain.
    JoinDenied,
    /// A writer its permissions do not allow (e.g. commands from an observer).
    WriteDenied,
    /// A reader its permissions do not allow.
    ReadDenied,
}

impl AttemptKind {
    pub const ALL: [AttemptKind; 7] = [
        AttemptKind::Unsecured,
        AttemptKind::AuthenticationFailed,
        AttemptKind::AuthenticationStalled,
        AttemptKind::PermissionsInvalid,
        AttemptKind::JoinDenied,
        AttemptKind::WriteDenied,
        AttemptKind::ReadDenied,
    ];

    pub fn name(self) -> &'static str {
        match self {
            AttemptKind::Unsecured => "unsecured_participant",
            AttemptKind::AuthenticationFailed => "authentication_failed",
            AttemptKind::AuthenticationStalled => "authentication_stalled",
            AttemptKind::PermissionsInvalid => "permissions_invalid",
            AttemptKind::JoinDenied => "join_denied",
            AttemptKind::WriteDenied => "write_denied",
            AttemptKind::ReadDenied => "read_denied",
        }
    }
}

/// One refused participant (by GUID prefix) and what it tried; repeats of the
/// same refusal (handshake resends, rediscovery) are counted, not listed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Attempt {
    pub kind: AttemptKind,
    pub participant: String,
    pub topic: Option<String>,
    pub detail: String,
    pub repeats: u64,
}

impl std::fmt::Display for Attempt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} from participant {}", self.kind.name(), self.participant)?;
        if let Some(t) = &self.topic {
            write!(f, " on {t}")?;
        }
        Ok(())
    }
}

/// How long an authentication may take before it counts as stalled. Secure
/// discovery on loopback takes well under a second; handshake messages are
/// resent about every second.
pub const AUTHENTICATION_STALL: Duration = Duration::from_secs(10);
const RECENT: usize = 8;

#[derive(Default)]
struct WatchState {
    counts: BTreeMap<AttemptKind, u64>,
    index: HashMap<(AttemptKind, String, Option<String>), usize>,
    attempts: Vec<Attempt>,
    unreported: VecDeque<usize>,
    last: Option<Instant>,
    authenticating: HashMap<String, Instant>,
}

/// Refusals by this participant's security plugins, as RustDDS reports
/// them. RustDDS gives remote authentication results to the participant's
/// status listener, whose one channel ros2-client's spinner drains (and
/// drops them), and reports access-control denials only in its log; so
/// the watch reads RustDDS's log records (see [`crate::logging`]), whatever
/// the log filter prints.
pub struct SecurityWatch {
    state: Mutex<WatchState>,
}

/// The process's watch (the log is process-wide, and so is the participant).
pub fn watch() -> &'static SecurityWatch {
    static WATCH: OnceLock<SecurityWatch> = OnceLock::new();
    WATCH.get_or_init(|| SecurityWatch { state: Mutex::new(WatchState::default()) })
}

/// What the watch holds at one moment.
#[derive(Debug, Clone, Default)]
pub struct WatchSnapshot {
    /// Distinct attempts by kind.
    pub counts: BTreeMap<AttemptKind, u64>,
    /// The latest attempts, newest last.
    pub recent: Vec<Attempt>,
    /// Since the latest new attempt.
    pub since_last: Option<Duration>,
}

impl WatchSnapshot {
    pub fn total(&self) -> u64 {
        self.counts.values().sum()
    }
}

impl SecurityWatch {
    fn lock(&self) -> std::sync::MutexGuard<'_, WatchState> {
        // A panic elsewhere while holding the lock leaves counters that are
        // still worth reporting.
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// One RustDDS log line (its target and text).
    pub fn observe(&self, target: &str, text: &str) {
        if !target.starts_with("rustdds") {
            return;
        }
        if let Some(p) = between(text, "Validated identity of remote participant ", None) {
            self.lock().authenticating.entry(p.to_owned()).or_insert_with(Instant::now);
            return;
        }
        if self.authenticated(text) {
            return;
        }
        if let Some((kind, participant, topic)) = classify(text) {
            self.record(kind, participant, topic, text);
        }
    }

    /// A participant whose access-control checks passed has completed
    /// authentication: it no longer counts as stalled.
    fn authenticated(&self, text: &str) -> bool {
        let Some(p) = between(text, "Access control check passed for authenticated participant ", Some(" ")) else {
            return false;
        };
        self.lock().authenticating.remove(p);
        true
    }

    fn record(&self, kind: AttemptKind, participant: &str, topic: Option<&str>, text: &str) {
        let mut s = self.lock();
        let key = (kind, participant.to_owned(), topic.map(str::to_owned));
        if let Some(&i) = s.index.get(&key) {
            s.attempts[i].repeats += 1;
            return;
        }
        let i = s.attempts.len();
        s.attempts.push(Attempt {
            kind,
            participant: participant.to_owned(),
            topic: topic.map(str::to_owned),
            detail: text.chars().take(300).collect(),
            repeats: 0,
        });
        s.index.insert(key, i);
        s.unreported.push_back(i);
        *s.counts.entry(kind).or_insert(0) += 1;
        s.last = Some(Instant::now());
        if kind != AttemptKind::AuthenticationStalled {
            s.authenticating.remove(participant);
        }
    }

    /// Turns authentications older than [`AUTHENTICATION_STALL`] into
    /// attempts; called before every report.
    fn check_stalled(&self) {
        let stalled: Vec<String> = {
            let mut s = self.lock();
            let now = Instant::now();
            let old: Vec<String> = s
                .authenticating
                .iter()
                .filter(|(_, t)| now.duration_since(**t) >= AUTHENTICATION_STALL)
                .map(|(p, _)| p.clone())
                .collect();
            old.iter().for_each(|p| {
                s.authenticating.remove(p);
            });
            old
        };
        for p in stalled {
            let text = format!("authentication with participant {p} did not complete within {AUTHENTICATION_STALL:?}");
            self.record(AttemptKind::AuthenticationStalled, &p, None, &text);
        }
    }

    pub fn snapshot(&self) -> WatchSnapshot {
        self.check_stalled();
        let s = self.lock();
        let recent = s.attempts.iter().rev().take(RECENT).rev().cloned().collect();
        WatchSnapshot { counts: s.counts.clone(), recent, since_last: s.last.map(|t| t.elapsed()) }
    }

    /// The attempts not taken before, oldest first: for a node that logs
    /// every attempt once.
    pub fn take_new(&self) -> Vec<Attempt> {
        self.check_stalled();
        let mut s = self.lock();
        let new: Vec<usize> = s.unreported.drain(..).collect();
        new.into_iter().filter_map(|i| s.attempts.get(i).cloned()).collect()
    }
}

/// The text between `start` and `end` (or the end of the line), trimmed of
/// the sentence's full stop.
fn between<'a>(text: &'a str, start: &str, end: Option<&str>) -> Option<&'a str> {
    let from = text.find(start)? + start.len();
    let rest = &text[from..];
    let to = match end {
        Some(e) => rest.find(e).unwrap_or(rest.len()),
        None => rest.len(),
    };
    Some(rest[..to].trim().trim_end_matches('.'))
}

/// RustDDS 0.15.1's log lines for a refused participant (discovery/
/// secure_discovery.rs): kind, participant (GUID prefix, or GUID), topic.
fn classify(text: &str) -> Option<(AttemptKind, &str, Option<&str>)> {
    use AttemptKind::*;
    const DENIED: &str = "Access control check did not pass for authenticated participant ";
    if let Some(p) = between(text, DENIED, Some(" ")) {
        if let Some(t) = between(text, " to publish to topic ", Some(". Rejecting")) {
            return Some((WriteDenied, p, Some(t)));
        }
        if let Some(t) = between(text, " to read topic ", Some(". Rejecting")) {
            return Some((ReadDenied, p, Some(t)));
        }
    }
    if let Some(p) = between(text, "Unauthenticated participant ", Some(" ")) {
        if let Some(t) = between(text, " attempted to publish to protected topic ", Some(". Rejecting")) {
            return Some((WriteDenied, p, Some(t)));
        }
        if let Some(t) = between(text, " attempted to read protected topic ", Some(". Rejecting")) {
            return Some((ReadDenied, p, Some(t)));
        }
    }
    if text.contains("Remote participant has incompatible Security, not matching with it") {
        let guid = between(text, "Remote guid: ", None)?;
        // "GUID {0102… entity}": the prefix names the participant.
        let prefix = guid.trim_start_matches("GUID {").split(' ').next().unwrap_or(guid);
        return Some((Unsecured, prefix, None));
    }
    if let Some(p) = between(text, "Failed to validate the identity of the remote participant ", Some(". Info:")) {
        return Some((AuthenticationFailed, p, None));
    }
    for start in [
        "Replying to a handshake request failed",
        "Validating handshake reply message failed",
        "Validating final handshake message failed",
    ] {
        if text.contains(start) {
            return Some((AuthenticationFailed, between(text, "Remote guid prefix: ", None)?, None));
        }
    }
    if text.contains("Validating permissions for remote failed") {
        return Some((PermissionsInvalid, between(text, "Guid prefix: ", None)?, None));
    }
    if let Some(p) = between(text, "Remote participant ", Some(" is not allowed to join the domain")) {
        return Some((JoinDenied, p, None));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(keystore: Option<&str>, enclave: Option<&str>) -> CommonArgs {
        CommonArgs {
            params_file: None,
            namespace: "/usv".into(),
            dds_interfaces: vec![],
            use_sim_time: false,
            print_defaults: false,
            interface: false,
            keystore: keystore.map(PathBuf::from),
            enclave: enclave.map(str::to_owned),
        }
    }

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| vars.iter().find(|(n, _)| *n == k).map(|(_, v)| (*v).to_owned())
    }

    fn enclave_dir(files: &[&str]) -> tempfile::TempDir {
        let d = tempfile::tempdir().unwrap();
        let e = d.path().join("enclaves/usv/track_controller");
        std::fs::create_dir_all(&e).unwrap();
        for f in files {
            std::fs::write(e.join(f), "x").unwrap();
        }
        d
    }

    #[test]
    fn default_enclave_is_namespace_and_node() {
        assert_eq!(default_enclave("/usv", "track_controller"), "/usv/track_controller");
        assert_eq!(default_enclave("/", "shore_post"), "/shore_post");
    }

    #[test]
    fn without_a_keystore_security_is_off_and_says_why() {
        let p = plan(&args(None, None), "/usv/track_controller", env(&[])).unwrap();
        assert!(matches!(p.state, SecurityState::Off { .. }));
        let p = plan(&args(None, None), "/usv/x", env(&[("ROS_SECURITY_KEYSTORE", "/k")])).unwrap();
        assert!(matches!(&p.state, SecurityState::Off { why } if why.contains("ignored")), "{p:?}");
    }

    #[test]
    fn enabled_without_keystore_is_refused_when_enforced() {
        let e = plan(&args(None, None), "/usv/x", env(&[("ROS_SECURITY_ENABLE", "true")])).unwrap_err();
        assert!(e.contains("no keystore"), "{e}");
        let p = plan(
            &args(None, None),
            "/usv/x",
            env(&[("ROS_SECURITY_ENABLE", "true"), ("ROS_SECURITY_STRATEGY", "Permissive")]),
        )
        .unwrap();
        assert!(!p.state.is_secured());
    }

    #[test]
    fn a_complete_enclave_is_used_from_the_environment_or_the_flag() {
        let d = enclave_dir(&ENCLAVE_FILES);
        let ks = d.path().to_str().unwrap();
        let p = plan(
            &args(None, None),
            "/usv/track_controller",
            env(&[("ROS_SECURITY_ENABLE", "true"), ("ROS_SECURITY_KEYSTORE", ks)]),
        )
        .unwrap();
        assert_eq!(
            p.state,
            SecurityState::Secured { keystore: d.path().into(), enclave: "/usv/track_controller".into() }
        );
        assert!(p.config_files().is_some());
        let p = plan(&args(Some(ks), Some("/usv/track_controller")), "/usv/other", env(&[])).unwrap();
        assert!(p.state.is_secured());
    }

    #[test]
    fn a_missing_file_is_named_and_stops_the_node_unless_permissive() {
        let d = enclave_dir(&ENCLAVE_FILES[..5]);
        let ks = d.path().to_str().unwrap();
        let e = plan(&args(Some(ks), None), "/usv/track_controller", env(&[])).unwrap_err();
        assert!(e.contains("permissions.p7s"), "{e}");
        let p = plan(&args(Some(ks), None), "/usv/track_controller", env(&[("ROS_SECURITY_STRATEGY", "Permissive")]))
            .unwrap();
        assert!(matches!(&p.state, SecurityState::Off { why } if why.contains("permissions.p7s")), "{p:?}");
        let e =
            plan(&args(Some(ks), None), "/usv/track_controller", env(&[("ROS_SECURITY_STRATEGY", "Lax")])).unwrap_err();
        assert!(e.contains("Enforce or Permissive"), "{e}");
    }

    #[test]
    fn the_override_wins_and_enclaves_cannot_leave_the_keystore() {
        let d = enclave_dir(&ENCLAVE_FILES);
        let ks = d.path().to_str().unwrap();
        let p = plan(
            &args(Some(ks), Some("/shore/x")),
            "/usv/y",
            env(&[("ROS_SECURITY_ENCLAVE_OVERRIDE", "/usv/track_controller")]),
        )
        .unwrap();
        assert!(matches!(&p.state, SecurityState::Secured { enclave, .. } if enclave == "/usv/track_controller"));
        for bad in ["usv/x", "/usv/../../etc", "/", "/usv//x"] {
            assert!(plan(&args(Some(ks), Some(bad)), "/usv/y", env(&[])).is_err(), "{bad}");
        }
    }

    #[test]
    fn rustdds_refusals_are_classified_and_counted_once() {
        let w = SecurityWatch { state: Mutex::new(WatchState::default()) };
        let t = "rustdds::discovery::secure_discovery";
        w.observe(
            t,
            "Access control check did not pass for authenticated participant 0102030405060708090a0b0c to publish \
             to topic rt/usv/shore/command. Rejecting.",
        );
        w.observe(
            t,
            "Access control check did not pass for authenticated participant 0102030405060708090a0b0c to publish \
             to topic rt/usv/shore/command. Rejecting.",
        );
        w.observe(
            t,
            "Remote participant has incompatible Security, not matching with it. Remote guid: GUID {aabbccddeeff001122334455 EntityId::PARTICIPANT}",
        );
        w.observe(t, "Replying to a handshake request failed: x. Remote guid prefix: 99aa");
        w.observe("other_crate", "Replying to a handshake request failed: x. Remote guid prefix: 77");
        let s = w.snapshot();
        assert_eq!(s.total(), 3, "{s:?}");
        assert_eq!(s.counts[&AttemptKind::WriteDenied], 1);
        assert_eq!(s.recent[0].topic.as_deref(), Some("rt/usv/shore/command"));
        assert_eq!(s.recent[0].repeats, 1);
        assert_eq!(s.recent[1].participant, "aabbccddeeff001122334455");
        assert_eq!(s.recent[2].participant, "99aa");
        assert_eq!(w.take_new().len(), 3);
        assert!(w.take_new().is_empty());
    }
}
