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
    let restricted = std::env::var("USV_DDS_INTERFACES").map(|v| v.split(',').all(|a| a.trim().starts_with("127."))).unwrap_or(false);
    assert!(
        in_netns || restricted,
        "DDS tests must not multicast off this machine: run them with launch-scripts/test-all.sh \
         (network namespace), or set USV_DDS_INTERFACES=127.0.0.1"
    );
}

/// A DDS domain id no other test of this run uses (tests run in parallel).
pub fn unique_domain() -> u16 {
    static NEXT: AtomicU16 = AtomicU16::new(0);
    let base = (std::process::id() % 100) as u16;
    // Domain ids map to UDP ports 7400 + 250·id; ids up to 232 are valid.
    (base + NEXT.fetch_add(1, Ordering::Relaxed) * 7) % 200 + 20
}

pub fn bin_path(name: &str) -> PathBuf {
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
    /// environment. The log is `<log_dir>/<bin>[-<tag>].log`.
    pub fn start_in(netns: Option<&str>, bin: &str, args: &[&str], domain: u16, log_dir: &Path, env: &[(&str, &str)]) -> NodeProcess {
        let tag = env.iter().find(|(k, _)| *k == "USV_TEST_TAG").map(|(_, v)| format!("-{v}")).unwrap_or_default();
        let log = log_dir.join(format!("{bin}{tag}.log"));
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
        for (k, v) in env {
            if *v == "<unset>" {
                cmd.env_remove(k);
            } else {
                cmd.env(k, v);
            }
        }
        let child = cmd
            .args(args)
            .env("ROS_DOMAIN_ID", domain.to_string())
            .env("ROS_DISTRO", "jazzy")
            .env("RUST_LOG", std::env::var("RUST_LOG").unwrap_or_else(|_| "info,rustdds=warn".into()))
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err)
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {bin}: {e}"));
        NodeProcess { name: bin.to_owned(), child: Some(child), log }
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

/// Collects messages of one topic on a background thread with its own DDS
/// participant, as an independent subscriber would.
pub struct Listener<M: usv_msgs::RosMessage> {
    received: Arc<Mutex<Vec<(Instant, M)>>>,
    stop: Arc<std::sync::atomic::AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl<M: usv_msgs::RosMessage> Listener<M> {
    pub fn start(topic: usv_msgs::topics::Topic<M>, domain: u16, namespace: &str) -> Listener<M> {
        require_isolated_dds();
        let received = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(std::sync::atomic::AtomicBool::new(false));
        let (r, s) = (received.clone(), stop.clone());
        let namespace = namespace.to_owned();
        let (ready_tx, ready_rx) = std::sync::mpsc::channel();
        let thread = std::thread::spawn(move || {
            let node = {
                let args = usv_node::CommonArgs {
                    params_file: None,
                    namespace,
                    dds_interfaces: std::env::var("USV_DDS_INTERFACES")
                        .ok()
                        .map(|v| v.split(',').filter_map(|a| a.trim().parse().ok()).collect())
                        .unwrap_or_default(),
                    print_defaults: false,
                    interface: false,
                };
                usv_node::NodeHandle::with_domain(&format!("test_listener_{}", std::process::id()), &args, domain)
            };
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
                    let next = futures::future::select(stream.next(), smol::Timer::after(Duration::from_millis(100))).await;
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
    assert!(p.exists(), "{} missing: run launch-scripts/setup-python.sh (launch-scripts/test-all.sh does)", p.display());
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
