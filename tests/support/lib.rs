//! Support for the end-to-end tests in `tests/*.rs`: node processes started
//! from the built binaries, unique DDS domains, a DDS listener, and the
//! Python checkers. See `launch-scripts/test-all.sh` for how they are run.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU16, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn test_data(rel: &str) -> PathBuf {
    repo_root().join("tests/data").join(rel)
}

/// Refuses to run a DDS test unless DDS is kept on this machine: inside the
/// namespace of `launch-scripts/test-all.sh`, or with participants restricted
/// to loopback. A plain `cargo test` on a developer's machine would otherwise
/// multicast discovery onto the office network.
pub fn require_isolated_dds() {
    let in_netns = std::env::var_os("USV_NETNS").is_some();
    let restricted = std::env::var("USV_DDS_INTERFACES")
        .map(|v| v.split(',').all(|a| a.trim().starts_with("127.")))
        .unwrap_or(false);
    assert!(
        in_netns || restricted,
        "DDS tests must not multicast off this machine: run them with launch-scripts/test-all.sh \
         (network namespace), or set USV_DDS_INTERFACES=127.0.0.1"
    );
}

/// A DDS domain id no other test on this machine uses while this test
/// process lives: tests run in parallel within a test binary and several test
/// binaries at once (launch-scripts/run-tests.sh). Each id is claimed with an
/// advisory lock on a file in the temporary directory, held until the process
/// exits (the kernel drops it even after a crash, so nothing goes stale).
pub fn unique_domain() -> u16 {
    static NEXT: AtomicU16 = AtomicU16::new(0);
    static HELD: Mutex<Vec<std::fs::File>> = Mutex::new(Vec::new());
    let dir = std::env::temp_dir().join("usv-nav-test-domains");
    std::fs::create_dir_all(&dir).expect("domain lock directory");
    let base = (std::process::id() % 100) as u16;
    // Domain ids map to UDP ports 7400 + 250·id; ids up to 232 are valid.
    // A step of 7 is prime to 200, so 200 tries visit every id of 20..220.
    for _ in 0..200 {
        let domain = (base + NEXT.fetch_add(1, Ordering::Relaxed) * 7) % 200 + 20;
        let file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(dir.join(format!("{domain}.lock")))
            .expect("domain lock file");
        // Locks belong to the open file, so a second claim of the same id by
        // this process fails too.
        if file.try_lock().is_ok() {
            HELD.lock().unwrap_or_else(|e| e.into_inner()).push(file);
            return domain;
        }
    }
    panic!("all 200 test DDS domains are claimed by running test processes ({})", dir.display());
}

/// The binary `name` of the build under test (`USV_BIN_DIR`, by default the
/// debug build), or `name` itself when it is a path (a test that runs
/// another build, e.g. the release one).
pub fn bin_path(name: &str) -> PathBuf {
    if name.contains('/') {
        let p = PathBuf::from(name);
        assert!(p.exists(), "{} not built", p.display());
        return p;
    }
    let dir = std::env::var_os("USV_BIN_DIR").map(PathBuf::from).unwrap_or_else(|| repo_root().join("target/debug"));
    let p = dir.join(name);
    assert!(p.exists(), "{} not built: run `cargo build --workspace` (launch-scripts/test-all.sh does)", p.display());
    p
}

/// A node process, stopped with SIGTERM (then SIGKILL) when dropped; its
/// stderr/stdout go to a log file that is printed if the test fails.
pub struct NodeProcess {
    pub name: String,
    child: Option<Child>,
    pub log: PathBuf,
}

impl NodeProcess {
    pub fn start(bin: &str, args: &[&str], domain: u16, log_dir: &Path) -> NodeProcess {
        require_isolated_dds();
        Self::start_in(None, bin, args, domain, log_dir, &[])
    }

    /// Starts `bin` inside network namespace `netns` (when given), with extra
    /// environment (which overrides the defaults `ROS_DOMAIN_ID` = `domain`,
    /// `ROS_DISTRO`, `RUST_LOG`; `"<unset>"` removes a variable). The log is
    /// `<log_dir>/<bin>[-<tag>].log`, the tag being `USV_TEST_TAG` of `env`.
    pub fn start_in(
        netns: Option<&str>,
        bin: &str,
        args: &[&str],
        domain: u16,
        log_dir: &Path,
        env: &[(&str, &str)],
    ) -> NodeProcess {
        let tag = env.iter().find(|(k, _)| *k == "USV_TEST_TAG").map(|(_, v)| format!("-{v}")).unwrap_or_default();
        let name = Path::new(bin).file_name().and_then(|n| n.to_str()).unwrap_or(bin);
        let log = log_dir.join(format!("{name}{tag}.log"));
        let out = std::fs::File::create(&log).expect("log file");
        let err = out.try_clone().expect("log file");
        let mut cmd = match netns {
            Some(ns) => {
                let mut c = Command::new("ip");
                c.args(["netns", "exec", ns]).arg(bin_path(bin));
                c
            }
            None => Command::new(bin_path(bin)),
        };
        cmd.env("ROS_DOMAIN_ID", domain.to_string())
            .env("ROS_DISTRO", "jazzy")
            .env("RUST_LOG", std::env::var("RUST_LOG").unwrap_or_else(|_| "info,rustdds=warn".into()));
        // After the defaults: `env` may override them (e.g. RUST_LOG).
        for (k, v) in env {
            if *v == "<unset>" {
                cmd.env_remove(k);
            } else {
                cmd.env(k, v);
            }
        }
        let child = cmd
            .args(args)
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err)
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {bin}: {e}"));
        NodeProcess { name: name.to_owned(), child: Some(child), log }
    }

    pub fn pid(&self) -> u32 {
        self.child.as_ref().map(|c| c.id()).unwrap_or(0)
    }

    /// Still running?
    pub fn alive(&mut self) -> bool {
        matches!(self.child.as_mut().map(|c| c.try_wait()), Some(Ok(None)))
    }

    /// SIGTERM, and the exit status within `timeout` (None if it had to be killed).
    pub fn stop(&mut self, timeout: Duration) -> Option<std::process::ExitStatus> {
        let mut child = self.child.take()?;
        unsafe_kill(child.id(), 15);
        let deadline = Instant::now() + timeout;
        while Instant::now() < deadline {
            if let Ok(Some(status)) = child.try_wait() {
                return Some(status);
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = child.kill();
        let _ = child.wait();
        None
    }

    pub fn log_text(&self) -> String {
        let mut s = String::new();
        if let Ok(mut f) = std::fs::File::open(&self.log) {
            let _ = f.read_to_string(&mut s);
        }
        s
    }
}

impl Drop for NodeProcess {
    fn drop(&mut self) {
        if self.child.is_some() {
            self.stop(Duration::from_secs(3));
            if std::thread::panicking() {
                eprintln!("----- log of {} -----\n{}", self.name, self.log_text());
            }
        }
    }
}

fn unsafe_kill(pid: u32, sig: i32) {
    // `kill` from procps: no libc dependency for one call in test support.
    let _ = Command::new("kill").arg(format!("-{sig}")).arg(pid.to_string()).status();
}

/// The command-line arguments of a test's own DDS participant: the vessel
/// namespace and the interfaces the test run restricts DDS to.
fn test_node_args(namespace: &str) -> usv_node::CommonArgs {
    usv_node::CommonArgs {
        params_file: None,
        namespace: namespace.to_owned(),
        dds_interfaces: std::env::var("USV_DDS_INTERFACES")
            .ok()
            .map(|v| v.split(',').filter_map(|a| a.trim().parse().ok()).collect())
            .unwrap_or_default(),
        use_sim_time: false,
        print_defaults: false,
        interface: false,
        keystore: None,
        enclave: None,
    }
}

/// Collects messages of one topic on a background thread with its own DDS
/// participant, as an independent subscriber would.
pub struct Listener<M: usv_msgs::RosMessage> {
    received: Arc<Mutex<Vec<(Instant, M)>>>,
    stop: Arc<std::sync::atomic::AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl<M: usv_msgs::RosMessage> Listener<M> {
    pub fn start(topic: usv_msgs::topics::Topic<M>, domain: u16, namespace: &str) -> Listener<M> {
        Self::start_with(topic, domain, test_node_args(namespace))
    }

    /// As [`Listener::start`], as a DDS Security participant with `enclave` of `keystore`.
    pub fn start_secured(
        topic: usv_msgs::topics::Topic<M>,
        domain: u16,
        namespace: &str,
        keystore: &Path,
        enclave: &str,
    ) -> Listener<M> {
        let mut args = test_node_args(namespace);
        args.keystore = Some(keystore.to_owned());
        args.enclave = Some(enclave.to_owned());
        Self::start_with(topic, domain, args)
    }

    fn start_with(topic: usv_msgs::topics::Topic<M>, domain: u16, args: usv_node::CommonArgs) -> Listener<M> {
        require_isolated_dds();
        let received = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(std::sync::atomic::AtomicBool::new(false));
        let (r, s) = (received.clone(), stop.clone());
        let (ready_tx, ready_rx) = std::sync::mpsc::channel();
        let thread = std::thread::spawn(move || {
            let node =
                usv_node::NodeHandle::with_domain(&format!("test_listener_{}", std::process::id()), &args, domain);
            let mut node = match node {
                Ok(n) => n,
                Err(e) => panic!("listener node: {e}"),
            };
            let sub = node.subscription(&topic).expect("subscription");
            let spinner = node.spinner().expect("spinner");
            let ex = smol::Executor::new();
            ex.spawn(spinner).detach();
            let _ = ready_tx.send(());
            smol::block_on(ex.run(async {
                use futures::StreamExt;
                let mut stream = sub.stream();
                while !s.load(Ordering::Relaxed) {
                    let next =
                        futures::future::select(stream.next(), smol::Timer::after(Duration::from_millis(100))).await;
                    if let futures::future::Either::Left((Some(msg), _)) = next {
                        r.lock().unwrap_or_else(|e| e.into_inner()).push((Instant::now(), msg));
                    }
                }
            }));
        });
        let _ = ready_rx.recv_timeout(Duration::from_secs(10));
        Listener { received, stop, thread: Some(thread) }
    }

    pub fn count(&self) -> usize {
        self.received.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    pub fn snapshot(&self) -> Vec<M> {
        self.received.lock().unwrap_or_else(|e| e.into_inner()).iter().map(|(_, m)| m.clone()).collect()
    }

    /// The messages with the instant each arrived in this process.
    pub fn snapshot_timed(&self) -> Vec<(Instant, M)> {
        self.received.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    /// Waits until `pred` holds for the messages so far, or `timeout` passes.
    pub fn wait_for(&self, timeout: Duration, pred: impl Fn(&[M]) -> bool) -> Vec<M> {
        let deadline = Instant::now() + timeout;
        loop {
            let snap = self.snapshot();
            if pred(&snap) || Instant::now() >= deadline {
                return snap;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl<M: usv_msgs::RosMessage> Drop for Listener<M> {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// `$<body>*hh` with the NMEA checksum.
pub fn nmea(body: &str) -> String {
    let sum = body.bytes().fold(0u8, |a, b| a ^ b);
    format!("${body}*{sum:02X}")
}

/// The Python interpreter of the test venv (`launch-scripts/setup-python.sh`).
pub fn python() -> PathBuf {
    let p = std::env::var_os("USV_PYTHON").map(PathBuf::from).unwrap_or_else(|| repo_root().join(".venv/bin/python"));
    assert!(
        p.exists(),
        "{} missing: run launch-scripts/setup-python.sh (launch-scripts/test-all.sh does)",
        p.display()
    );
    p
}

/// A fresh directory for one test's logs and files, kept under target/ so a
/// failed run can be inspected.
pub fn test_dir(name: &str) -> PathBuf {
    let d = repo_root().join("target/test-runs").join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("test dir");
    d
}

// ---------------------------------------------------------------------------
// Helpers of the input, bad-input, stale, start-up and supervisor tests.

/// A local port that was free a moment ago (the OS's choice of an ephemeral
/// port), for a UDP input the bridge binds itself. Ephemeral ports lie above
/// the fixed 20000 + 10·domain range some tests use.
pub fn free_udp_port() -> u16 {
    std::net::UdpSocket::bind("127.0.0.1:0").and_then(|s| s.local_addr()).map(|a| a.port()).expect("free UDP port")
}

/// As [`free_udp_port`], for TCP.
pub fn free_tcp_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0").and_then(|s| s.local_addr()).map(|a| a.port()).expect("free TCP port")
}

/// Polls `cond` every 20 ms until it holds (true) or `timeout` passes (false).
pub fn wait_until(timeout: Duration, mut cond: impl FnMut() -> bool) -> bool {
    let deadline = Instant::now() + timeout;
    loop {
        if cond() {
            return true;
        }
        if Instant::now() >= deadline {
            return false;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The JSON paths of every non-finite f64 in a message. serde_json turns a
/// NaN or an infinity into `null`, and no ROS message type of this stack has
/// an optional field, so every `null` is a non-finite number.
pub fn non_finite_fields<M: serde::Serialize>(msg: &M) -> Vec<String> {
    fn walk(v: &serde_json::Value, path: &str, out: &mut Vec<String>) {
        match v {
            serde_json::Value::Null => out.push(path.to_owned()),
            serde_json::Value::Array(a) => {
                a.iter().enumerate().for_each(|(i, x)| walk(x, &format!("{path}[{i}]"), out))
            }
            serde_json::Value::Object(o) => o.iter().for_each(|(k, x)| walk(x, &format!("{path}.{k}"), out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    match serde_json::to_value(msg) {
        Ok(v) => walk(&v, "", &mut out),
        Err(e) => out.push(format!("<not serializable: {e}>")),
    }
    out
}

/// The value of `key` in a diagnostic status.
pub fn diag_value<'a>(status: &'a usv_msgs::diagnostic_msgs::DiagnosticStatus, key: &str) -> Option<&'a str> {
    status.values.iter().find(|kv| kv.key == key).map(|kv| kv.value.as_str())
}

/// Every status named `name` in the arrays received so far, oldest first.
pub fn diag_statuses(
    arrays: &[usv_msgs::diagnostic_msgs::DiagnosticArray],
    name: &str,
) -> Vec<usv_msgs::diagnostic_msgs::DiagnosticStatus> {
    arrays.iter().flat_map(|a| a.status.iter()).filter(|s| s.name == name).cloned().collect()
}

/// Runs a node binary to its exit (killed after `timeout`), with
/// `ROS_DISTRO` set and `env` added (`"<unset>"` removes a variable).
/// Returns the exit status (None when it had to be killed) and its stdout
/// and stderr. For the command-line checks that exit before DDS starts; the
/// isolation check still applies in case one does not.
pub fn run_to_exit(
    bin: &str,
    args: &[&str],
    env: &[(&str, &str)],
    timeout: Duration,
) -> (Option<std::process::ExitStatus>, String, String) {
    require_isolated_dds();
    let dir = std::env::temp_dir().join(format!(
        "usv-run-{}-{}",
        std::process::id(),
        NEXT_RUN.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let (out_path, err_path) = (dir.join("stdout"), dir.join("stderr"));
    let mut cmd = Command::new(bin_path(bin));
    cmd.args(args).env("ROS_DISTRO", "jazzy").env("NO_COLOR", "1");
    for (k, v) in env {
        if *v == "<unset>" {
            cmd.env_remove(k);
        } else {
            cmd.env(k, v);
        }
    }
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path).expect("stdout file"))
        .stderr(std::fs::File::create(&err_path).expect("stderr file"))
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start {bin}: {e}"));
    let deadline = Instant::now() + timeout;
    let status = loop {
        if let Ok(Some(s)) = child.try_wait() {
            break Some(s);
        }
        if Instant::now() >= deadline {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let read = |p: &Path| std::fs::read_to_string(p).unwrap_or_default();
    let (out, err) = (read(&out_path), read(&err_path));
    let _ = std::fs::remove_dir_all(&dir);
    (status, out, err)
}

static NEXT_RUN: AtomicU16 = AtomicU16::new(0);

/// Whether process `pid` exists and is not a zombie.
pub fn process_alive(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        // Field 3, after the parenthesised command name, is the state.
        Ok(stat) => stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.split_whitespace().next())
            .is_some_and(|state| state != "Z" && state != "X"),
        Err(_) => false,
    }
}

/// The pids of the live processes in process group `pgid`.
pub fn process_group_members(pgid: u32) -> Vec<u32> {
    let mut pids = Vec::new();
    let Ok(entries) = std::fs::read_dir("/proc") else { return pids };
    for e in entries.flatten() {
        let Some(pid) = e.file_name().to_str().and_then(|s| s.parse::<u32>().ok()) else { continue };
        let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else { continue };
        let Some((_, rest)) = stat.rsplit_once(')') else { continue };
        let fields: Vec<&str> = rest.split_whitespace().collect();
        // state ppid pgrp ...
        if fields.len() > 2 && fields[2].parse::<u32>().ok() == Some(pgid) && fields[0] != "Z" && fields[0] != "X" {
            pids.push(pid);
        }
    }
    pids
}

/// Sends signal `sig` (a number) to `pid`; a negative pid names a process group.
pub fn send_signal(pid: i64, sig: i32) -> bool {
    Command::new("kill")
        .arg(format!("-{sig}"))
        .arg("--")
        .arg(pid.to_string())
        .stderr(Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
}

/// `text` without ANSI escape sequences (the nodes' `tracing` output colours
/// its fields unless `NO_COLOR` is set).
pub fn strip_ansi(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' && chars.peek() == Some(&'[') {
            chars.next();
            for c in chars.by_ref() {
                if c.is_ascii_alphabetic() {
                    break;
                }
            }
        } else {
            out.push(c);
        }
    }
    out
}

impl NodeProcess {
    /// As [`NodeProcess::start`], with extra environment (see `start_in`) and
    /// `NO_COLOR=1`, so that the log can be searched for field values.
    pub fn start_env(bin: &str, args: &[&str], domain: u16, log_dir: &Path, env: &[(&str, &str)]) -> NodeProcess {
        require_isolated_dds();
        let mut all: Vec<(&str, &str)> = vec![("NO_COLOR", "1")];
        all.extend_from_slice(env);
        Self::start_in(None, bin, args, domain, log_dir, &all)
    }

    /// The log so far, without ANSI colours.
    pub fn log_plain(&self) -> String {
        strip_ansi(&self.log_text())
    }

    /// Waits until the log contains `needle` `times` times or more.
    pub fn wait_for_log(&self, needle: &str, times: usize, timeout: Duration) -> bool {
        wait_until(timeout, || self.log_plain().matches(needle).count() >= times)
    }
}

/// Publishes on one topic from the test process, on a participant of its own
/// (as a shore post or another node would), with the spinner running so the
/// graph works.
pub struct TestPublisher<M: usv_msgs::RosMessage> {
    publisher: Option<usv_node::TopicPublisher<M>>,
    node: Option<usv_node::NodeHandle>,
    stop: Arc<std::sync::atomic::AtomicBool>,
    spinner: Option<std::thread::JoinHandle<()>>,
}

impl<M: usv_msgs::RosMessage> TestPublisher<M> {
    pub fn start(topic: usv_msgs::topics::Topic<M>, domain: u16, namespace: &str) -> TestPublisher<M> {
        require_isolated_dds();
        let args = test_node_args(namespace);
        let mut node =
            usv_node::NodeHandle::with_domain(&format!("test_publisher_{}", std::process::id()), &args, domain)
                .expect("publisher node");
        let publisher = node.publisher(&topic).expect("publisher");
        let spinner = node.spinner().expect("spinner");
        let stop = Arc::new(std::sync::atomic::AtomicBool::new(false));
        let s = stop.clone();
        let thread = std::thread::spawn(move || {
            let ex = smol::Executor::new();
            let _task = ex.spawn(spinner);
            smol::block_on(ex.run(async {
                while !s.load(Ordering::Relaxed) {
                    smol::Timer::after(Duration::from_millis(50)).await;
                }
            }));
        });
        TestPublisher { publisher: Some(publisher), node: Some(node), stop, spinner: Some(thread) }
    }

    pub fn publish(&self, msg: M) {
        if let Some(p) = &self.publisher {
            p.publish(msg);
        }
    }

    /// Matched subscriptions (needs a moment after start for discovery).
    pub fn subscription_count(&self) -> usize {
        match (&self.publisher, &self.node) {
            (Some(p), Some(n)) => p.subscription_count(n),
            _ => 0,
        }
    }
}

impl<M: usv_msgs::RosMessage> Drop for TestPublisher<M> {
    fn drop(&mut self) {
        self.publisher.take();
        self.node.take();
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.spinner.take() {
            let _ = t.join();
        }
    }
}

// ---------------------------------------------------------------------------
// Routes and planner parameters for the closed-loop tests.

/// The planner's example ship file.
pub fn example_ship_file() -> PathBuf {
    repo_root().join("nodes/planner/engine/ships/example_container_2100teu.yaml")
}

/// Degrees and decimal minutes as the route CSV writes them ("46 18.000 N").
fn csv_dm(deg: f64, pos: char, neg: char) -> String {
    let h = if deg >= 0.0 { pos } else { neg };
    let a = deg.abs();
    format!("{} {:06.3} {h}", a.trunc(), (a - a.trunc()) * 60.0)
}

/// Writes `<dir>/route.csv` from `start` by legs of (course [deg], length
/// [m], speed [kn]) with the same XTE limit on every leg, and
/// `<dir>/planner.yaml` planning it for the example ship at 10 m draught
/// under `plan_id`. Returns (route file, planner parameter file) and the
/// waypoints.
pub fn write_route_and_planner(
    dir: &Path,
    start: usv_navmath::GeoPoint,
    legs: &[(f64, f64, f64)],
    xtd_m: f64,
    plan_id: &str,
) -> (PathBuf, PathBuf, Vec<usv_navmath::GeoPoint>) {
    let ell = usv_navmath::Ellipsoid::WGS84;
    let mut waypoints = vec![start];
    let mut text = String::from("id,lat,lon,speed_kn,deviation_m\n");
    let row = |id: usize, p: &usv_navmath::GeoPoint, kn: f64| {
        format!(
            "{id},{},{},{kn},{xtd_m}\n",
            csv_dm(p.lat_rad.to_degrees(), 'N', 'S'),
            csv_dm(p.lon_rad.to_degrees(), 'E', 'W')
        )
    };
    text.push_str(&row(1, &start, legs.first().map_or(0.0, |l| l.2)));
    for (k, (course_deg, length_m, kn)) in legs.iter().enumerate() {
        let from = waypoints[waypoints.len() - 1];
        let p = usv_navmath::rhumb::rhumb_direct(&ell, &from, course_deg.to_radians(), *length_m).expect("leg");
        text.push_str(&row(k + 2, &p, *kn));
        waypoints.push(p);
    }
    let route = dir.join("route.csv");
    std::fs::write(&route, text).expect("route file");
    let params = dir.join("planner.yaml");
    std::fs::write(
        &params,
        format!(
            "planner:\n  ros__parameters:\n    ship_file: {}\n    route_file: {}\n    draught_m: 10.0\n    plan_id: {plan_id}\n",
            example_ship_file().display(),
            route.display()
        ),
    )
    .expect("planner params");
    (route, params, waypoints)
}

// ---------------------------------------------------------------------------
// A vessel and a shore network: two network namespaces joined by a veth pair
// (`netns_pair_up` of launch-scripts/netns.sh), for the tests of what DDS
// does when the shore link is cut and restored.

/// Why network namespaces cannot be made on this machine (not root, no
/// iproute2, or `ip netns add` refused), or None when they can.
pub fn netns_unavailable() -> Option<String> {
    // The effective uid: second field of `Uid:` in /proc/self/status.
    let euid = std::fs::read_to_string("/proc/self/status").ok().and_then(|s| {
        s.lines().find_map(|l| l.strip_prefix("Uid:").and_then(|r| r.split_whitespace().nth(1)?.parse::<u32>().ok()))
    });
    if euid != Some(0) {
        return Some(format!(
            "not root (effective uid {}): network namespaces need root",
            euid.map_or("unknown".to_owned(), |u| u.to_string())
        ));
    }
    if !Command::new("ip").arg("-V").stdout(Stdio::null()).stderr(Stdio::null()).status().is_ok_and(|s| s.success()) {
        return Some("iproute2 (`ip`) is not installed".to_owned());
    }
    let probe = format!("usvprobe{}-{}", std::process::id(), NEXT_PAIR.fetch_add(1, Ordering::Relaxed));
    match Command::new("ip").args(["netns", "add", &probe]).output() {
        Ok(out) if out.status.success() => {
            let _ = Command::new("ip").args(["netns", "del", &probe]).status();
            None
        }
        Ok(out) => Some(format!("`ip netns add` refused: {}", String::from_utf8_lossy(&out.stderr).trim())),
        Err(e) => Some(format!("cannot run `ip netns add`: {e}")),
    }
}

/// Prints the one line that says a test was skipped, and why.
pub fn skip(test: &str, why: &str) {
    eprintln!("SKIPPED {test}: {why}");
}

static NEXT_PAIR: AtomicU16 = AtomicU16::new(0);

/// Runs `function args...` of launch-scripts/netns.sh in bash; Err(stderr).
pub fn netns_sh(function: &str, args: &[&str]) -> Result<(), String> {
    let script = repo_root().join("launch-scripts/netns.sh");
    let out = Command::new("bash")
        .arg("-c")
        .arg(format!(". \"$0\" && {function} \"$@\""))
        .arg(&script)
        .args(args)
        .stdin(Stdio::null())
        .output()
        .map_err(|e| format!("cannot run bash: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "{function} {} failed ({}): {}",
            args.join(" "),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ))
    }
}

/// Two network namespaces, a vessel's and a shore post's, joined by a veth
/// pair and nothing else (see `netns_pair_up` in launch-scripts/netns.sh):
/// `veth-vessel` 10.213.0.1/24 and `veth-shore` 10.213.0.2/24, lo up and
/// multicast on everywhere. No packet can leave the machine: nothing is
/// attached to an interface of the namespace the test runs in. Removed with
/// every process inside on drop, also when the test panics; declare it
/// before the [`NodeProcess`]es that run in it, so that they stop first.
pub struct VethPair {
    vessel: String,
    shore: String,
}

impl VethPair {
    pub const VESSEL_ADDR: std::net::Ipv4Addr = std::net::Ipv4Addr::new(10, 213, 0, 1);
    pub const SHORE_ADDR: std::net::Ipv4Addr = std::net::Ipv4Addr::new(10, 213, 0, 2);
    pub const VESSEL_VETH: &'static str = "veth-vessel";
    pub const SHORE_VETH: &'static str = "veth-shore";

    /// Creates a pair under names no other test or run uses
    /// (`usvveth-v<pid>-<n>`, `usvveth-s<pid>-<n>`), after removing the pairs
    /// of test processes that died without cleaning up.
    pub fn create() -> Result<VethPair, String> {
        remove_stale_pairs();
        let n = NEXT_PAIR.fetch_add(1, Ordering::Relaxed);
        let (vessel, shore) =
            (format!("usvveth-v{}-{n}", std::process::id()), format!("usvveth-s{}-{n}", std::process::id()));
        netns_sh("netns_pair_up", &[&vessel, &shore])?;
        let pair = VethPair { vessel, shore };
        pair.write_sidecar();
        // The addresses the shell functions gave are the ones tests use.
        for (ns, dev, addr) in
            [(&pair.vessel, Self::VESSEL_VETH, Self::VESSEL_ADDR), (&pair.shore, Self::SHORE_VETH, Self::SHORE_ADDR)]
        {
            let out = Command::new("ip")
                .args(["-n", ns, "-o", "-4", "addr", "show", "dev", dev])
                .output()
                .map_err(|e| format!("ip addr: {e}"))?;
            let text = String::from_utf8_lossy(&out.stdout);
            if !text.contains(&format!(" {addr}/24 ")) {
                return Err(format!("{dev} in {ns} should have {addr}/24: {}", text.trim()));
            }
        }
        Ok(pair)
    }

    /// [`VethPair::create`], or None after printing why the test is skipped
    /// when this machine forbids namespaces. Any other failure panics.
    pub fn create_or_skip(test: &str) -> Option<VethPair> {
        if let Some(why) = netns_unavailable() {
            skip(test, &why);
            return None;
        }
        Some(VethPair::create().unwrap_or_else(|e| panic!("cannot build the vessel/shore namespaces: {e}")))
    }

    /// The vessel's namespace (for [`NodeProcess::start_in`]).
    pub fn vessel(&self) -> &str {
        &self.vessel
    }

    /// The shore post's namespace.
    pub fn shore(&self) -> &str {
        &self.shore
    }

    /// Cuts the link: both veth ends down (`netns_link VESSEL SHORE down`).
    pub fn cut(&self) {
        netns_sh("netns_link", &[&self.vessel, &self.shore, "down"]).unwrap_or_else(|e| panic!("{e}"));
    }

    /// Restores the link: both veth ends up again.
    pub fn restore(&self) {
        netns_sh("netns_link", &[&self.vessel, &self.shore, "up"]).unwrap_or_else(|e| panic!("{e}"));
    }

    /// Both veth ends up and with carrier.
    pub fn link_is_up(&self) -> bool {
        [(&self.vessel, Self::VESSEL_VETH), (&self.shore, Self::SHORE_VETH)].iter().all(|(ns, dev)| {
            Command::new("ip")
                .args(["-n", ns, "-o", "link", "show", "dev", dev])
                .output()
                .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).contains(",LOWER_UP"))
        })
    }

    /// The links of a namespace besides lo (`netns_foreign_links`).
    pub fn links(ns: &str) -> Vec<String> {
        Command::new("ip")
            .args(["-n", ns, "-o", "link", "show"])
            .output()
            .map(|o| {
                String::from_utf8_lossy(&o.stdout)
                    .lines()
                    .filter_map(|l| l.split(": ").nth(1))
                    .map(|n| n.split('@').next().unwrap_or(n).to_owned())
                    .filter(|n| n != "lo")
                    .collect()
            })
            .unwrap_or_default()
    }
}

impl VethPair {
    /// `<tmp>/usvveth-<pid>-<n>.netns`: the namespace inodes of the pair.
    /// A namespace made from inside `ip netns exec` (as test-all.sh runs the
    /// tests) is mounted under its name only in this process's mount
    /// namespace: were this process killed, another could not reach it by
    /// name, but can find the processes left inside by inode.
    fn sidecar(&self) -> PathBuf {
        std::env::temp_dir().join(format!("{}.netns", self.vessel.replacen("usvveth-v", "usvveth-", 1)))
    }

    fn write_sidecar(&self) {
        use std::os::unix::fs::MetadataExt;
        let inodes: Vec<String> = [&self.vessel, &self.shore]
            .iter()
            .filter_map(|ns| std::fs::metadata(format!("/run/netns/{ns}")).ok().map(|m| m.ino().to_string()))
            .collect();
        let _ = std::fs::write(self.sidecar(), inodes.join(" "));
    }
}

impl Drop for VethPair {
    fn drop(&mut self) {
        if let Err(e) = netns_sh("netns_pair_down", &[&self.vessel, &self.shore]) {
            eprintln!("removing the vessel/shore namespaces: {e}");
        }
        let _ = std::fs::remove_file(self.sidecar());
    }
}

/// Every network namespace, by name.
pub fn netns_list() -> Vec<String> {
    Command::new("ip")
        .args(["netns", "list"])
        .output()
        .map(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .filter_map(|l| l.split_whitespace().next())
                .map(str::to_owned)
                .collect()
        })
        .unwrap_or_default()
}

/// The pid of the test process in a name `usvveth-[vs]<pid>-<n>...`.
fn pair_owner(name: &str) -> Option<u32> {
    let rest = name.strip_prefix("usvveth-")?;
    let rest = rest.strip_prefix('v').or_else(|| rest.strip_prefix('s')).unwrap_or(rest);
    rest.split('-').next()?.parse().ok()
}

/// Removes what test processes killed before their [`VethPair`] was
/// dropped left behind: the processes still inside their namespaces
/// (found by namespace inode, SIGKILL), and the names.
fn remove_stale_pairs() {
    if let Ok(entries) = std::fs::read_dir(std::env::temp_dir()) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if !name.starts_with("usvveth-") || !name.ends_with(".netns") {
                continue;
            }
            if pair_owner(&name).is_none_or(process_alive) {
                continue;
            }
            let inodes: Vec<String> = std::fs::read_to_string(e.path())
                .unwrap_or_default()
                .split_whitespace()
                .map(|i| format!("net:[{i}]"))
                .collect();
            for pid in std::fs::read_dir("/proc").into_iter().flatten().flatten() {
                let Some(pid) = pid.file_name().to_str().and_then(|p| p.parse::<i64>().ok()) else { continue };
                let ns = std::fs::read_link(format!("/proc/{pid}/ns/net")).unwrap_or_default();
                if inodes.iter().any(|i| ns.as_os_str() == i.as_str()) {
                    send_signal(pid, 9);
                }
            }
            let _ = std::fs::remove_file(e.path());
        }
    }
    for ns in netns_list() {
        if pair_owner(&ns).is_some_and(|pid| !process_alive(pid)) {
            let _ = netns_sh("netns_down", &[&ns]);
        }
    }
}
