//! `launch-scripts/run-vessel.sh` as a vessel computer runs it: both nodes
//! start; a node that dies (SIGKILL) is reported and restarted with a new
//! pid, and works again on DDS; SIGTERM to the script stops every node
//! cleanly, and nothing of the graph is left running.
//!
//! The script runs in a process group of its own, so that whatever happens
//! the test can end all of it (script, supervising subshells, nodes, sleeps).

use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use usv_msgs::topics;
use usv_nav_tests::*;

/// run-vessel.sh in its own process group; SIGKILLs the whole group on drop.
struct Vessel {
    child: Option<Child>,
    pgid: u32,
    log_dir: PathBuf,
}

impl Vessel {
    fn start(log_dir: &Path, domain: u16, bridge_args: &[&str]) -> Vessel {
        require_isolated_dds();
        let bin_dir =
            std::env::var_os("USV_BIN_DIR").map(PathBuf::from).unwrap_or_else(|| repo_root().join("target/debug"));
        let _ = bin_path("sensor-bridge");
        let _ = bin_path("cg-reducer");
        let out = std::fs::File::create(log_dir.join("run-vessel.out")).expect("log");
        let child = Command::new("bash")
            .arg(repo_root().join("launch-scripts/run-vessel.sh"))
            .arg("--bin-dir")
            .arg(&bin_dir)
            .arg("--log-dir")
            .arg(log_dir)
            .args(["--domain", &domain.to_string(), "--"])
            .args(bridge_args)
            .env("NO_COLOR", "1")
            .env("ROS_DISTRO", "jazzy")
            .stdin(Stdio::null())
            .stdout(out.try_clone().expect("log"))
            .stderr(out)
            .process_group(0)
            .spawn()
            .expect("bash launch-scripts/run-vessel.sh");
        let pgid = child.id();
        Vessel { child: Some(child), pgid, log_dir: log_dir.to_owned() }
    }

    fn supervisor_log(&self) -> String {
        std::fs::read_to_string(self.log_dir.join("supervisor.log")).unwrap_or_default()
    }

    /// The pids of `node` in "started <node> (pid N)" lines, in order.
    fn started_pids(&self, node: &str) -> Vec<u32> {
        let prefix = format!("started {node} (pid ");
        self.supervisor_log()
            .lines()
            .filter_map(|l| l.split_once(&prefix).and_then(|(_, rest)| rest.trim_end_matches(')').parse().ok()))
            .collect()
    }

    fn exit_status(&mut self, timeout: Duration) -> Option<std::process::ExitStatus> {
        let child = self.child.as_mut()?;
        let deadline = Instant::now() + timeout;
        while Instant::now() < deadline {
            if let Ok(Some(s)) = child.try_wait() {
                return Some(s);
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        None
    }
}

impl Drop for Vessel {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("----- supervisor.log -----\n{}", self.supervisor_log());
            for f in ["run-vessel.out", "sensor_bridge.log", "cg_reducer.log"] {
                eprintln!("----- {f} -----\n{}", std::fs::read_to_string(self.log_dir.join(f)).unwrap_or_default());
            }
        }
        send_signal(-(self.pgid as i64), 9);
        if let Some(mut c) = self.child.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// The executable a pid runs, by its file name.
fn exe_name(pid: u32) -> String {
    std::fs::read_link(format!("/proc/{pid}/exe"))
        .ok()
        .and_then(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_default()
}

#[test]
fn run_vessel_restarts_a_killed_node_and_stops_the_graph_on_sigterm() {
    let dir = test_dir("supervisor");
    let domain = unique_domain();
    let port = free_udp_port();
    let input = format!("udp://127.0.0.1:{port}");
    let diagnostics = Listener::start(topics::DIAGNOSTICS, domain, "/usv");
    let mut vessel = Vessel::start(&dir, domain, &["--input", &input]);

    // Both nodes run.
    let up = wait_until(Duration::from_secs(15), || {
        let (b, c) = (vessel.started_pids("sensor_bridge"), vessel.started_pids("cg_reducer"));
        b.len() == 1
            && c.len() == 1
            && process_alive(b[0])
            && process_alive(c[0])
            && vessel.supervisor_log().contains("vessel graph up")
    });
    assert!(up, "the graph did not come up");
    let bridge = vessel.started_pids("sensor_bridge")[0];
    let reducer = vessel.started_pids("cg_reducer")[0];
    assert_eq!(exe_name(bridge), "sensor-bridge");
    assert_eq!(exe_name(reducer), "cg-reducer");
    let members = process_group_members(vessel.pgid);
    assert!(
        members.contains(&bridge) && members.contains(&reducer),
        "nodes outside the script's process group: {members:?}"
    );
    // The bridge got the extra arguments after `--`.
    let cmdline = std::fs::read_to_string(format!("/proc/{bridge}/cmdline")).unwrap_or_default().replace('\0', " ");
    assert!(cmdline.contains(&format!("--input {input}")), "{cmdline}");
    // Both report on /diagnostics, in the domain given.
    let both = |d: &[usv_msgs::diagnostic_msgs::DiagnosticArray]| {
        let names: Vec<&str> = d.iter().flat_map(|a| a.status.iter().map(|s| s.name.as_str())).collect();
        names.iter().any(|n| n.starts_with("sensor_bridge:")) && names.iter().any(|n| n.starts_with("cg_reducer:"))
    };
    assert!(
        both(&diagnostics.wait_for(Duration::from_secs(10), both)),
        "no diagnostics from both nodes on domain {domain}"
    );

    // SIGKILL the reducer: reported, restarted with a new pid.
    let t_kill = Instant::now();
    assert!(send_signal(reducer as i64, 9), "kill -9 {reducer}");
    let restarted = wait_until(Duration::from_secs(10), || vessel.started_pids("cg_reducer").len() >= 2);
    assert!(restarted, "cg_reducer was not restarted");
    eprintln!("cg_reducer restarted {:.2} s after SIGKILL", t_kill.elapsed().as_secs_f64());
    let log = vessel.supervisor_log();
    assert!(log.contains("cg_reducer exited with status 137; restarting in 1s"), "{log}");
    let new_reducer = vessel.started_pids("cg_reducer")[1];
    assert_ne!(new_reducer, reducer);
    assert!(wait_until(Duration::from_secs(3), || process_alive(new_reducer)), "the new cg_reducer is not running");
    assert!(!process_alive(reducer), "the killed cg_reducer still runs");
    assert_eq!(exe_name(new_reducer), "cg-reducer");
    assert_eq!(vessel.started_pids("sensor_bridge"), vec![bridge], "the bridge must not be touched: {log}");
    // The new reducer is on DDS again.
    let since = usv_node::clock::now();
    let back = diagnostics.wait_for(Duration::from_secs(10), |d| {
        d.iter().any(|a| a.header.stamp > since && a.status.iter().any(|s| s.name.starts_with("cg_reducer:")))
    });
    assert!(
        back.iter().any(|a| a.header.stamp > since && a.status.iter().any(|s| s.name.starts_with("cg_reducer:"))),
        "the restarted cg_reducer does not publish diagnostics"
    );

    // SIGTERM the script: every node gone within 8 s, cleanly.
    let t_term = Instant::now();
    assert!(send_signal(vessel.pgid as i64, 15));
    let gone = wait_until(Duration::from_secs(8), || !process_alive(bridge) && !process_alive(new_reducer));
    let took = t_term.elapsed().as_secs_f64();
    assert!(
        gone,
        "nodes still running 8 s after SIGTERM: bridge {} reducer {}",
        process_alive(bridge),
        process_alive(new_reducer)
    );
    eprintln!("nodes gone {took:.2} s after SIGTERM to run-vessel.sh");
    let status = vessel.exit_status(Duration::from_secs(8));
    assert!(matches!(status, Some(s) if s.success()), "run-vessel.sh exit: {status:?}");
    let left = process_group_members(vessel.pgid);
    assert!(
        left.is_empty(),
        "processes of the graph left running: {:?}",
        left.iter().map(|p| (p, exe_name(*p))).collect::<Vec<_>>()
    );
    let log = vessel.supervisor_log();
    assert!(log.contains("stopping the vessel graph") && log.contains("vessel graph stopped"), "{log}");
    assert!(log.contains("stopped sensor_bridge") && log.contains("stopped cg_reducer"), "{log}");
    assert!(!log.contains("did not stop within 4 s"), "a node had to be killed: {log}");
    // The nodes themselves shut down on the signal (not killed).
    for node in ["sensor_bridge", "cg_reducer"] {
        let text = strip_ansi(&std::fs::read_to_string(dir.join(format!("{node}.log"))).unwrap_or_default());
        assert!(text.contains("shutting down"), "{node} did not see SIGTERM:\n{text}");
    }
}

/// SIGTERM while a node waits out its restart back-off: nothing may be
/// started after "stopping", and nothing of the graph may outlive the
/// script — in particular not the back-off `sleep`, which holds the script's
/// stdout/stderr and would linger for up to 30 s if the trap missed it.
#[test]
fn sigterm_during_a_restart_back_off_leaves_nothing_running() {
    let dir = test_dir("supervisor_backoff");
    let domain = unique_domain();
    let input = format!("udp://127.0.0.1:{}", free_udp_port());
    let mut vessel = Vessel::start(&dir, domain, &["--input", &input]);
    assert!(
        wait_until(Duration::from_secs(15), || vessel.started_pids("cg_reducer").len() == 1),
        "the graph did not come up"
    );
    // Two crashes: the second back-off is 2 s.
    for n in 1..=2 {
        let pid = *vessel.started_pids("cg_reducer").last().unwrap();
        assert!(wait_until(Duration::from_secs(5), || process_alive(pid)));
        std::thread::sleep(Duration::from_millis(300));
        assert!(send_signal(pid as i64, 9));
        let want = if n == 1 { "restarting in 1s" } else { "restarting in 2s" };
        assert!(
            wait_until(Duration::from_secs(5), || vessel.supervisor_log().contains(want)),
            "{}",
            vessel.supervisor_log()
        );
        if n == 1 {
            assert!(
                wait_until(Duration::from_secs(5), || vessel.started_pids("cg_reducer").len() == 2),
                "{}",
                vessel.supervisor_log()
            );
        }
    }
    assert!(send_signal(vessel.pgid as i64, 15));
    let status = vessel.exit_status(Duration::from_secs(10));
    assert!(matches!(status, Some(s) if s.success()), "run-vessel.sh exit: {status:?}");
    let log = vessel.supervisor_log();
    assert!(log.contains("vessel graph stopped"), "{log}");
    let after_stop = log.split("stopping the vessel graph").nth(1).unwrap_or("");
    assert!(!after_stop.contains("started "), "a node was started after stopping began: {log}");
    let left: Vec<(u32, String)> = process_group_members(vessel.pgid).into_iter().map(|p| (p, exe_name(p))).collect();
    assert!(left.is_empty(), "left running after run-vessel.sh exited: {left:?}");
}

/// SIGTERM at any moment of start-up must stop what was started: a stop trap
/// installed after the supervisors are forked would leave them (restarting
/// their nodes forever) and the nodes running. The window is some
/// milliseconds wide, so this test tries several moments.
#[test]
fn sigterm_during_start_up_leaves_nothing_running() {
    let mut orphans = Vec::new();
    for delay_ms in [2u64, 5, 8, 10, 12, 15, 20, 30] {
        let dir = test_dir(&format!("supervisor_startup_{delay_ms}"));
        let domain = unique_domain();
        let input = format!("udp://127.0.0.1:{}", free_udp_port());
        let mut vessel = Vessel::start(&dir, domain, &["--input", &input]);
        std::thread::sleep(Duration::from_millis(delay_ms));
        send_signal(vessel.pgid as i64, 15);
        let status = vessel.exit_status(Duration::from_secs(10));
        assert!(status.is_some(), "run-vessel.sh did not exit after SIGTERM");
        std::thread::sleep(Duration::from_millis(500));
        let left: Vec<(u32, String)> =
            process_group_members(vessel.pgid).into_iter().map(|p| (p, exe_name(p))).collect();
        if !left.is_empty() {
            orphans.push((delay_ms, status, left));
        }
    }
    assert!(orphans.is_empty(), "SIGTERM after (ms, script exit, left running): {orphans:?}");
}
