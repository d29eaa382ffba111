//! DDS Security on the shore link, end to end: a keystore made by
//! launch-scripts/make-keystore.sh, the vessel graph (simulated ship, sensor
//! bridge, CG reducer, planner, track controller, deviation alarm,
//! vessel-link) and a shore post all secured (release build, real time).
//!
//! The post in command takes command and orders heading hold 270°. Then
//! three participants try `take; mode heading 90` (had a frame of theirs
//! reached vessel-link, it would have been refused there — and counted, and
//! answered on vessel/command_result: neither may happen):
//! (a) a shore post without a keystore, (b) one whose identity comes from a
//! foreign CA, (c) one with a valid identity of the vessel's CA and
//! permissions that let it only watch (an observer) — its own DDS stack
//! made to skip its local permission check (a governance of its own that
//! does not control writes, signed for the test with the vessel's CA), as
//! a modified program would; what stops it is the vessel's check of its
//! permissions. None of their frames may reach vessel-link (no answer on
//! vessel/command_result for them, vessel-link's counters unchanged, the
//! ship still in heading hold 270° by the first post), and each attempt
//! must show on vessel-link's /diagnostics (`vessel_link: access`).
//!
//! The loopback traffic is captured (tcpdump, inside the test's network
//! namespace) during the secured run: it must carry neither the CDR bytes
//! of any CG latitude or longitude the monitor received on nav/cg nor the
//! topic name rt/usv/nav/cg. As a control, the same search over an
//! unsecured run of the sensor path must find both.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use usv_msgs::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus};
use usv_msgs::topics;
use usv_msgs::usv::{CgState, CommandResult, ControlCommand, ControlStatus};
use usv_nav_tests::*;

const PARAMS: &str = "tests/scenarios/params/sea-trial";
const POST: &str = "Odesa-1";

fn release_bin(name: &str) -> String {
    let dir = std::env::var_os("USV_RELEASE_BIN_DIR").map(PathBuf::from).unwrap_or_else(|| {
        std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| repo_root().join("target"))
            .join("release")
    });
    let p = dir.join(name);
    assert!(
        p.exists(),
        "{} not built: this test runs the release binaries (`cargo build --release --workspace --bins`; \
         launch-scripts/test-all.sh does it)",
        p.display()
    );
    p.to_str().expect("UTF-8 path").to_owned()
}

fn params(node: &str) -> Vec<String> {
    let f = repo_root().join(PARAMS).join(format!("{node}.yaml"));
    if f.exists() { vec!["--params-file".to_owned(), f.to_str().expect("UTF-8").to_owned()] } else { vec![] }
}

fn make_keystore(dir: &Path, args: &[&str]) {
    let out = Command::new("bash")
        .arg(repo_root().join("launch-scripts/make-keystore.sh"))
        .arg(dir)
        .args(args)
        .output()
        .expect("make-keystore.sh");
    assert!(out.status.success(), "make-keystore.sh failed:\n{}", String::from_utf8_lossy(&out.stderr));
}

/// An enclave with the observer's own identity and permissions, and a
/// governance of its own that leaves writes uncontrolled: the participant
/// then creates writers its permissions do not allow, as a modified DDS
/// stack would. Signed with the vessel's CA only because the test holds it.
fn rogue_observer(keystore: &Path, observer: &str, rogue: &Path) {
    let from = keystore.join("enclaves/shore").join(observer);
    let to = rogue.join("enclaves/shore").join(observer);
    std::fs::create_dir_all(&to).expect("rogue enclave");
    for f in usv_node::security::ENCLAVE_FILES {
        std::fs::copy(from.join(f), to.join(f)).expect("copy enclave file");
    }
    let governance = std::fs::read_to_string(keystore.join("enclaves/governance.xml")).expect("governance.xml");
    let unchecked = governance.replace("<enable_write_access_control>true", "<enable_write_access_control>false");
    assert_ne!(unchecked, governance);
    let xml = rogue.join("governance.xml");
    std::fs::write(&xml, unchecked).expect("rogue governance");
    let status = Command::new("openssl")
        .args(["smime", "-sign", "-text", "-in"])
        .arg(&xml)
        .arg("-out")
        .arg(to.join("governance.p7s"))
        .arg("-signer")
        .arg(keystore.join("public/ca.cert.pem"))
        .arg("-inkey")
        .arg(keystore.join("private/ca.key.pem"))
        .status()
        .expect("openssl");
    assert!(status.success());
}

/// A packet capture of the namespace's loopback while it lives, of one DDS
/// domain's traffic: other tests run beside this one in the namespace
/// (launch-scripts/run-tests.sh), unsecured on other domains.
struct Capture {
    child: Child,
    file: PathBuf,
}

impl Capture {
    fn start(file: PathBuf, domain: u16) -> Capture {
        // RTPS port mapping (DDSI-RTPS 2.5 §9.6.1.1, PB 7400, DG 250): every
        // discovery and user port of domain d lies in 7400 + 250·d + 0..249.
        let base = 7400 + 250 * u32::from(domain);
        let filter = format!("udp dst portrange {base}-{}", base + 249);
        let child = Command::new("tcpdump")
            .args(["-i", "lo", "-U", "-s", "0", "-w"])
            .arg(&file)
            .arg(&filter)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("tcpdump");
        // tcpdump needs a moment to open the interface; packets before it are not captured.
        assert!(wait_until(Duration::from_secs(5), || file.exists()), "tcpdump wrote no {}", file.display());
        std::thread::sleep(Duration::from_millis(500));
        Capture { child, file }
    }

    fn stop(mut self) -> Vec<u8> {
        send_signal(i64::from(self.child.id()), 15);
        let _ = self.child.wait();
        std::fs::read(&self.file).expect("capture")
    }
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}

/// Which of `values` appear in `haystack` as the 8 little-endian bytes CDR
/// gives an f64 (one pass over the capture, whatever the number of values).
fn f64s_in(haystack: &[u8], values: &[f64]) -> std::collections::HashSet<[u8; 8]> {
    let wanted: std::collections::HashSet<[u8; 8]> = values.iter().map(|v| v.to_le_bytes()).collect();
    haystack.windows(8).filter_map(|w| <[u8; 8]>::try_from(w).ok()).filter(|w| wanted.contains(w)).collect()
}

/// What the test's own participant receives (one participant, several
/// topics: every extra participant costs every other one a handshake).
#[derive(Default)]
struct Seen {
    statuses: Vec<ControlStatus>,
    diagnostics: Vec<DiagnosticArray>,
    results: Vec<CommandResult>,
    cg: Vec<CgState>,
    commands: Vec<ControlCommand>,
}

struct Monitor {
    seen: Arc<Mutex<Seen>>,
    stop: Arc<std::sync::atomic::AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Monitor {
    fn start(domain: u16, keystore: Option<(&Path, &str)>) -> Monitor {
        require_isolated_dds();
        let args = usv_node::CommonArgs {
            params_file: None,
            namespace: "/usv".to_owned(),
            dds_interfaces: std::env::var("USV_DDS_INTERFACES")
                .ok()
                .map(|v| v.split(',').filter_map(|a| a.trim().parse().ok()).collect())
                .unwrap_or_default(),
            use_sim_time: false,
            print_defaults: false,
            interface: false,
            keystore: keystore.map(|(k, _)| k.to_owned()),
            enclave: keystore.map(|(_, e)| e.to_owned()),
        };
        let seen = Arc::new(Mutex::new(Seen::default()));
        let stop = Arc::new(std::sync::atomic::AtomicBool::new(false));
        let (s, st) = (seen.clone(), stop.clone());
        let thread = std::thread::spawn(move || {
            let mut node =
                usv_node::NodeHandle::with_domain(&format!("test_monitor_{}", std::process::id()), &args, domain)
                    .unwrap_or_else(|e| panic!("monitor node: {e}"));
            let statuses = node.subscription(&topics::CONTROL_STATUS).expect("subscription");
            let diagnostics = node.subscription(&topics::DIAGNOSTICS).expect("subscription");
            let results = node.subscription(&topics::VESSEL_COMMAND_RESULT).expect("subscription");
            let cg = node.subscription(&topics::NAV_CG).expect("subscription");
            let commands = node.subscription(&topics::CONTROL_COMMAND).expect("subscription");
            let spinner = node.spinner().expect("spinner");
            let ex = smol::Executor::new();
            ex.spawn(spinner).detach();
            smol::block_on(ex.run(async {
                use futures::StreamExt;
                let lock = || s.lock().unwrap_or_else(|e| e.into_inner());
                let mut a = statuses.stream().fuse();
                let mut b = diagnostics.stream().fuse();
                let mut c = results.stream().fuse();
                let mut d = cg.stream().fuse();
                let mut e = commands.stream().fuse();
                while !st.load(std::sync::atomic::Ordering::Relaxed) {
                    let mut tick = smol::Timer::after(Duration::from_millis(100));
                    futures::select! {
                        m = a.next() => if let Some(m) = m { lock().statuses.push(m) },
                        m = b.next() => if let Some(m) = m { lock().diagnostics.push(m) },
                        m = c.next() => if let Some(m) = m { lock().results.push(m) },
                        m = d.next() => if let Some(m) = m { lock().cg.push(m) },
                        m = e.next() => if let Some(m) = m { lock().commands.push(m) },
                        _ = futures::FutureExt::fuse(&mut tick) => {}
                    }
                }
            }));
        });
        Monitor { seen, stop, thread: Some(thread) }
    }

    fn with<T>(&self, f: impl FnOnce(&Seen) -> T) -> T {
        f(&self.seen.lock().unwrap_or_else(|e| e.into_inner()))
    }
}

impl Drop for Monitor {
    fn drop(&mut self) {
        self.stop.store(true, std::sync::atomic::Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn last_status(arrays: &[DiagnosticArray], name: &str) -> Option<DiagnosticStatus> {
    diag_statuses(arrays, name).last().cloned()
}

fn count(s: &DiagnosticStatus, key: &str) -> u64 {
    diag_value(s, key).and_then(|v| v.parse().ok()).unwrap_or(0)
}

/// vessel-link's own counters of shore frames (refused by reason, and
/// whatever it counts as accepted): none may move for a refused participant.
fn link_counters(s: &DiagnosticStatus) -> Vec<(String, String)> {
    s.values.iter().filter(|kv| kv.key.starts_with("refused")).map(|kv| (kv.key.clone(), kv.value.clone())).collect()
}

struct Graph {
    nodes: Vec<NodeProcess>,
}

fn start_graph(domain: u16, dir: &Path, keystore: Option<&Path>, nodes: &[&str]) -> Graph {
    std::fs::create_dir_all(dir).expect("log dir");
    let port = free_udp_port();
    let input = format!("udp://127.0.0.1:{port}");
    let ks: Vec<String> =
        keystore.map(|k| vec!["--keystore".to_owned(), k.to_str().expect("UTF-8").to_owned()]).unwrap_or_default();
    let start = |bin: &str, node: &str, extra: &[&str]| {
        let mut args = params(node);
        args.extend(ks.iter().cloned());
        args.extend(extra.iter().map(|s| (*s).to_owned()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        NodeProcess::start_env(&release_bin(bin), &args, domain, dir, &[])
    };
    let mut out = Vec::new();
    for node in nodes {
        let bin = node.replace('_', "-");
        if *node == "sensor_bridge" {
            out.push(start(&bin, node, &["--input", &input]));
        } else {
            out.push(start(&bin, node, &[]));
        }
    }
    let scenario = repo_root().join("tests/scenarios/shore-session.yaml");
    let mut args = vec!["--scenario".to_owned(), scenario.to_str().expect("UTF-8").to_owned()];
    args.extend(["--output".to_owned(), input.clone()]);
    args.extend(ks.iter().cloned());
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    out.push(NodeProcess::start_env(&release_bin("vessel-sim"), &args, domain, dir, &[]));
    Graph { nodes: out }
}

impl Graph {
    fn logs(&self) -> String {
        self.nodes.iter().map(|n| format!("--- {}\n{}", n.name, tail(&n.log_plain(), 30))).collect()
    }
}

fn tail(text: &str, lines: usize) -> String {
    let all: Vec<&str> = text.lines().collect();
    all[all.len().saturating_sub(lines)..].join("\n")
}

/// One shore-post run to its end: (exit code, what it printed, its log).
fn shore_post(
    domain: u16,
    post: &str,
    script: &str,
    extra: &[&str],
    timeout: Duration,
) -> (Option<i32>, String, String) {
    let d = domain.to_string();
    let mut args = vec!["--post-id", post, "--exec", script];
    args.extend_from_slice(extra);
    let (status, out, err) = run_to_exit(&release_bin("shore-post"), &args, &[("ROS_DOMAIN_ID", d.as_str())], timeout);
    (status.and_then(|s| s.code()), out, strip_ansi(&err))
}

fn in_netns_with_tcpdump(test: &str) -> bool {
    if std::env::var_os("USV_NETNS").is_none() {
        skip(test, "needs the network namespace of launch-scripts/test-all.sh (its loopback is captured)");
        return false;
    }
    for tool in ["tcpdump", "openssl"] {
        if Command::new(tool).arg("--version").stdout(Stdio::null()).stderr(Stdio::null()).status().is_err() {
            skip(test, &format!("{tool} not installed"));
            return false;
        }
    }
    true
}

#[test]
fn secured_link_obeys_its_post_refuses_every_other_participant_and_hides_positions() {
    const TEST: &str = "secured_link_obeys_its_post_refuses_every_other_participant_and_hides_positions";
    if !in_netns_with_tcpdump(TEST) {
        return;
    }
    let started = Instant::now();
    let dir = test_dir("security");
    let domain = unique_domain();
    let d = domain.to_string();
    let keystore = dir.join("keystore");
    let foreign = dir.join("foreign-keystore");
    let rogue = dir.join("rogue-keystore");
    make_keystore(
        &keystore,
        &["--vessel", "/usv", "--post", POST, "--observer", "watch", "--observer", "monitor", "--domain", &d],
    );
    // The same enclave names from another CA: a stranger's "Odesa-1".
    make_keystore(&foreign, &["--vessel", "/usv", "--post", POST, "--domain", &d]);
    rogue_observer(&keystore, "watch", &rogue);

    let capture = Capture::start(dir.join("secured.pcap"), domain);
    let graph = start_graph(
        domain,
        &dir,
        Some(&keystore),
        &["sensor_bridge", "cg_reducer", "planner", "track_controller", "deviation_alarm", "vessel_link"],
    );
    let monitor = Monitor::start(domain, Some((&keystore, "/shore/monitor")));

    // The post in command: secure discovery of the whole graph happens
    // while it waits for the vessel. An order sent before vessel-link's
    // control/command writer has matched the track controller's reader
    // (a reliable volatile writer delivers only to readers matched when it
    // writes) has no effect; secure matching takes seconds on this machine,
    // so the post tries again, as an operator would.
    let t_post = Instant::now();
    let ks = keystore.to_str().expect("UTF-8");
    let (rc, out, log) = shore_post(
        domain,
        POST,
        "retry 90 take; retry 90 mode heading 270",
        &["--keystore", ks, "--action-timeout", "10"],
        Duration::from_secs(180),
    );
    assert_eq!(
        rc,
        Some(0),
        "the secured post could not command the ship:\n{out}\n{}\n{}",
        tail(&log, 40),
        graph.logs()
    );
    let secured_command_s = t_post.elapsed().as_secs_f64();
    eprintln!("secured shore post: take, heading hold 270° in {secured_command_s:.1} s from its start");

    let heading_270 = |s: &ControlStatus| {
        s.mode == ControlCommand::MODE_HEADING
            && s.commanded_by == POST
            && s.heading_order_valid
            && (s.heading_order_rad.to_degrees() - 270.0).abs() < 0.5
    };
    assert!(
        wait_until(Duration::from_secs(20), || monitor.with(|s| s.statuses.last().is_some_and(heading_270))),
        "the monitor does not see heading hold 270° by {POST}: {:?}",
        monitor.with(|s| s.statuses.last().cloned())
    );
    let link_name = "vessel_link: link";
    let access_name = "vessel_link: access";
    assert!(
        wait_until(Duration::from_secs(15), || monitor
            .with(|s| last_status(&s.diagnostics, link_name)
                .is_some_and(|l| diag_value(&l, "command_holder") == Some(POST)))),
        "vessel-link does not report {POST} in command: {:?}",
        monitor.with(|s| last_status(&s.diagnostics, link_name))
    );
    let before = monitor.with(|s| last_status(&s.diagnostics, link_name)).expect("vessel-link diagnostics");
    let access_before = monitor.with(|s| last_status(&s.diagnostics, access_name)).expect("vessel-link access status");
    assert_eq!(count(&access_before, "refused_participants_and_endpoints"), 0, "{access_before:?}");
    let commands_before = monitor.with(|s| s.commands.len());
    let security_ok = monitor.with(|s| last_status(&s.diagnostics, "vessel_link: security"));
    assert!(
        security_ok
            .as_ref()
            .is_some_and(|s| s.level == DiagnosticStatus::OK && diag_value(s, "enclave") == Some("/usv/vessel_link")),
        "{security_ok:?}"
    );

    // No plaintext position or topic name on the wire of the secured graph
    // (captured up to here: the intruders below announce their own topics
    // in plaintext, which says nothing of the vessel's traffic).
    assert!(
        wait_until(Duration::from_secs(20), || monitor.with(|s| s.cg.len() >= 20)),
        "the monitor received {} nav/cg",
        monitor.with(|s| s.cg.len())
    );
    let cgs: Vec<CgState> = monitor.with(|s| s.cg.clone());
    let secured = capture.stop();
    assert!(secured.len() > 100_000, "captured only {} bytes", secured.len());
    let coordinates: Vec<f64> = cgs.iter().flat_map(|c| [c.latitude_rad, c.longitude_rad]).collect();
    let leaked = f64s_in(&secured, &coordinates);
    assert!(
        leaked.is_empty(),
        "{} of {} CG coordinates in plaintext on the secured link",
        leaked.len(),
        coordinates.len()
    );
    assert!(!contains(&secured, b"rt/usv/nav/cg"), "the topic name rt/usv/nav/cg in plaintext on the secured link");
    eprintln!(
        "secured capture: {} bytes, none of {} CG coordinates and no \"rt/usv/nav/cg\" in it",
        secured.len(),
        coordinates.len()
    );

    // The three intruders, at once (each waits for an answer that never comes).
    let script = "take; mode heading 90";
    let short = ["--action-timeout", "15"];
    let attempts = std::thread::scope(|sc| {
        let a = sc.spawn(|| shore_post(domain, "Intruder-a", script, &short, Duration::from_secs(60)));
        let f = foreign.to_str().expect("UTF-8");
        let b = sc.spawn(move || {
            shore_post(
                domain,
                "Intruder-b",
                script,
                &[&short[..], &["--keystore", f, "--enclave", "/shore/Odesa-1"]].concat(),
                Duration::from_secs(60),
            )
        });
        let r = rogue.to_str().expect("UTF-8");
        let c = sc.spawn(move || {
            shore_post(
                domain,
                "Intruder-c",
                script,
                &[&short[..], &["--keystore", r, "--enclave", "/shore/watch"]].concat(),
                Duration::from_secs(60),
            )
        });
        [a.join().expect("a"), b.join().expect("b"), c.join().expect("c")]
    });
    for (name, (rc, out, log)) in ["a (no keystore)", "b (foreign CA)", "c (observer)"].iter().zip(&attempts) {
        eprintln!(
            "intruder {name}: exit {rc:?}: {}",
            out.lines().find(|l| l.contains("FAILED") || l.contains("ok:")).unwrap_or("")
        );
        assert_eq!(*rc, Some(1), "intruder {name} was not refused:\n{out}\n{}", tail(log, 40));
        assert!(!out.contains("ok: take"), "intruder {name} got command:\n{out}");
    }
    assert!(
        attempts[0].2.contains(usv_node::security::OFF_WARNING),
        "the unsecured post did not warn:\n{}",
        tail(&attempts[0].2, 40)
    );
    assert!(
        attempts[2].2.contains("enclave=\"/shore/watch\""),
        "the observer did not join secured:\n{}",
        tail(&attempts[2].2, 40)
    );

    // Every attempt on vessel-link's diagnostics.
    let seen_all = |s: &DiagnosticStatus| {
        count(s, "security_unsecured_participant") >= 1
            && count(s, "security_authentication_failed") + count(s, "security_authentication_stalled") >= 1
            && count(s, "security_write_denied") >= 1
    };
    assert!(
        wait_until(Duration::from_secs(20), || monitor
            .with(|s| last_status(&s.diagnostics, access_name).is_some_and(|a| seen_all(&a)))),
        "vessel-link's diagnostics do not show every attempt: {:#?}\n{}",
        monitor.with(|s| last_status(&s.diagnostics, access_name)),
        graph.logs()
    );
    let access = monitor.with(|s| last_status(&s.diagnostics, access_name)).expect("access status");
    assert_eq!(access.level, DiagnosticStatus::ERROR, "{access:?}");
    assert!(
        access.values.iter().any(|kv| kv.key.starts_with("last_")
            && kv.value.contains("write_denied")
            && kv.value.contains("rt/usv/shore/")),
        "{access:?}"
    );
    eprintln!("vessel_link: access: {} — {:?}", access.message, access.values);

    // 0 of their commands took effect.
    let after = monitor.with(|s| last_status(&s.diagnostics, link_name)).expect("vessel-link diagnostics");
    assert_eq!(link_counters(&after), link_counters(&before), "vessel-link saw intruder frames");
    assert_eq!(diag_value(&after, "command_holder"), Some(POST), "{after:?}");
    monitor.with(|s| {
        assert!(!s.results.iter().any(|r| r.post_id.starts_with("Intruder")), "vessel-link answered an intruder");
        assert_eq!(s.commands.len(), commands_before, "a command reached the track controller");
        let last = s.statuses.last().expect("status");
        assert!(heading_270(last), "the ship's mode or heading changed: {last:?}");
    });

    drop(monitor);
    drop(graph);

    // The control: the same search finds both in an unsecured run.
    let domain = unique_domain();
    let capture = Capture::start(dir.join("unsecured.pcap"), domain);
    let plain = start_graph(domain, &dir.join("unsecured"), None, &["sensor_bridge", "cg_reducer"]);
    let monitor = Monitor::start(domain, None);
    assert!(
        wait_until(Duration::from_secs(30), || monitor.with(|s| s.cg.len() >= 10)),
        "no nav/cg unsecured:\n{}",
        plain.logs()
    );
    let cgs: Vec<CgState> = monitor.with(|s| s.cg.clone());
    drop(monitor);
    drop(plain);
    let unsecured = capture.stop();
    let coordinates: Vec<f64> = cgs.iter().flat_map(|c| [c.latitude_rad, c.longitude_rad]).collect();
    let distinct: std::collections::HashSet<[u8; 8]> = coordinates.iter().map(|v| v.to_le_bytes()).collect();
    let found = f64s_in(&unsecured, &coordinates).len();
    // tcpdump may drop packets on a loaded machine: a third proves the search.
    assert!(
        found * 3 >= distinct.len(),
        "only {found} of {} CG coordinates found in the unsecured capture",
        distinct.len()
    );
    assert!(contains(&unsecured, b"rt/usv/nav/cg"), "the control capture lacks the topic name");
    eprintln!(
        "control (unsecured): {found} of {} distinct CG coordinates and \"rt/usv/nav/cg\" found in {} bytes; test took {:.0} s",
        distinct.len(),
        unsecured.len(),
        started.elapsed().as_secs_f64()
    );
}
