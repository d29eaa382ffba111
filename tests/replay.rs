//! Replay regression: each committed bag of `tests/data/bags/` (a closed-loop
//! scenario of `tests/scenarios/` recorded by `tests/data/bags/make.sh`) is
//! played back through the vessel graph, and what the graph publishes is
//! compared with what it published when the bag was made.
//!
//! The graph: cg_reducer, drift_estimator, planner, track_controller and
//! deviation_alarm, each its own process (the release build of `USV_RELEASE_BIN_DIR`, which
//! launch-scripts/test-all.sh builds and sets; else the debug build) on
//! simulated time (`--use-sim-time`) with the parameters the bag was made
//! with (`tests/scenarios/params/sea-trial`; the planner plans the same route
//! again from them). Not the sensor bridge (its outputs are the recorded
//! inputs) and not the simulator (the ship is the bag). `vessel-bag play
//! --clock` plays the recorded typed sensor inputs and `control/command`
//! (the shore's commands as vessel-link passed them on; vessel-link is not
//! in the replayed graph) at
//! 10 times real time (5 with the debug build; or `USV_REPLAY_RATE`) and is the graph's clock;
//! `vessel-bag record --use-sim-time` records the outputs; both bags are read
//! back with the `vessel_bag` library and compared:
//!
//! - keeping up: message counts of every output (nav/cg, alarms/deviation
//!   and nav/drift one for one; the controller's 5 Hz orders all but 4 %,
//!   no gap of more than a second) — checked first, since
//!   a graph that fell behind is not worth comparing;
//! - nav/cg message for message (same header stamps); positions equal to
//!   1e-6 m where the reducer paired the fix with the same heading, and
//!   where it did not, the difference is exactly the swing of the antenna
//!   lever arm by the difference in heading, and both headings are ones the
//!   reducer can form from the recorded heading samples (see below);
//! - the plan: the same trajectory, bit for bit, with the same stamps;
//! - XTE of alarms/deviation and of control/status, the seed 001 deviation,
//!   the rudder and heading orders and the current estimate, by
//!   interpolated time, within the bounds below (measured values beside
//!   them);
//! - the controller's modes and position sources, in the same order with
//!   times within ±1 s; the alerts, the same kinds raised (and rectified)
//!   within ±2 s.
//!
//! Why nav/cg is not bit-equal: the reducer reduces a fix the moment it
//! arrives with the heading samples it has by then. The bridge stamps the
//! GNSS fix and the heading of one NMEA burst with the same time, and they
//! come on two DDS topics; whether the heading of the fix's own stamp is
//! already in (then it is used as is) or not (then the previous one, 0.1 s
//! older, extrapolated by its rate of turn) depends on the arrival order on
//! the two topics and on which ready stream `futures::select!` in
//! `nodes/cg-reducer/node/src/main.rs` happens to poll first. It differs
//! between the live run and the replay for about half the fixes: headings up
//! to 0.6° apart (the gyro noise between two samples), the CG up to 0.4 m
//! (38 m of lever arm). Everything downstream inherits that, plus the
//! controller's tick timing (it ticks on /clock, which the player publishes
//! at each message and every 10 ms of real time) and the open loop (see
//! [`Bounds::rudder`]).
//!
//! The /clock the graph starts on is the recorded plan's stamp (the first
//! /clock the recording's graph saw; published here before the player starts)
//! rather than the first played message's time that `vessel-bag play --clock`
//! would start with (0.1 s later): so the planner stamps the plan as it did
//! (the seed 001 deviation is measured from the plan point for the present
//! time: 0.6 m apart otherwise) and the controller's 0.2 s ticks fall on the
//! recording's. The planner is started only once the other nodes have their
//! first /clock (see `replay`).
//!
//! Rate: the debug binaries keep up at 5 times real time (a controller tick
//! lost in one run in three, no gap above 0.37 s of simulated time; measured
//! speed-up 4.8–5.0, about 2 min 25 s for both bags). At 10 they do not: 1.6–1.9 %
//! of the ticks were lost, gaps up to 0.8 s, and the rudder differences
//! doubled. The release build keeps up at 20 on a quiet machine
//! (measured speed-up 17.5–20, the same differences, 45 s for both bags),
//! but not with two compilers beside it (a tick gap of 0.59 s); the test
//! command runs it at 10 (about 1 min 30 s for both bags).

use serde::de::DeserializeOwned;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::rosgraph_msgs::Clock;
use usv_msgs::topics;
use usv_msgs::usv::{Alert, AlertList, CgState, ControlStatus, CurrentEstimate, Heading, HeadingOrder, Trajectory};
use usv_nav_tests::{self as support, NodeProcess};
use usv_navmath::Ellipsoid;
use usv_navmath::angle::{interpolate_angle, wrap_2pi, wrap_pi};
use vessel_bag::voyage::{self, Voyage};
use vessel_bag::{BagMessage, BagReader};

/// Simulated seconds per real second of the replay: the release build keeps
/// up at 20 on a quiet machine, but a controller tick 0.59 s late was seen
/// there while two compilers ran beside it; 10 leaves it room (see the
/// module comment). The debug build keeps up at 5.
const RELEASE_RATE: f64 = 10.0;
const DEBUG_RATE: f64 = 5.0;

/// The release build's directory when the test command gave one
/// (`USV_RELEASE_BIN_DIR`, set by launch-scripts/test-all.sh), else `None`:
/// the debug build of `USV_BIN_DIR`.
fn release_bin_dir() -> Option<PathBuf> {
    std::env::var_os("USV_RELEASE_BIN_DIR").map(PathBuf::from).filter(|d| !d.as_os_str().is_empty())
}

/// The binary to run for `bin`: from the release build when there is one.
fn bin(bin: &str) -> String {
    match release_bin_dir() {
        Some(dir) => dir.join(bin).to_str().expect("UTF-8 path").to_owned(),
        None => bin.to_owned(),
    }
}

/// [`RELEASE_RATE`] or [`DEBUG_RATE`], or `USV_REPLAY_RATE` to measure how
/// fast a graph keeps up.
fn rate() -> f64 {
    let default = if release_bin_dir().is_some() { RELEASE_RATE } else { DEBUG_RATE };
    let given = std::env::var("USV_REPLAY_RATE").ok();
    let r = given.as_deref().map_or(default, |v| v.parse().unwrap_or_else(|_| panic!("USV_REPLAY_RATE={v}: a number")));
    assert!(r.is_finite() && r > 0.0, "USV_REPLAY_RATE={r}: a positive factor");
    r
}

const NAMESPACE: &str = "/usv";

/// The recorded inputs played: the sensor bridge's typed outputs and the
/// commands vessel-link passed on to the controller.
const INPUTS: [&str; 8] = [
    "sensors/gnss/fix",
    "sensors/gnss/velocity",
    "sensors/heading",
    "sensors/water_speed",
    "sensors/wind",
    "sensors/rudder",
    "sensors/health",
    "control/command",
];

/// The graph's outputs recorded and compared.
const OUTPUTS: [&str; 8] = [
    "nav/cg",
    "nav/drift",
    "plan/trajectory",
    "control/status",
    "control/rudder_order",
    "control/heading_order",
    "alarms/state",
    "alarms/deviation",
];

const NODES: [&str; 5] = ["cg_reducer", "drift_estimator", "planner", "track_controller", "deviation_alarm"];

/// The parameters the bags were made with (`tests/data/bags/make.sh`).
const PARAMS: &str = "tests/scenarios/params/sea-trial";

/// The GNSS antenna relative to the CG, body frame [m], and the reducer's
/// `max_heading_age_s`: `tests/scenarios/params/sea-trial/cg_reducer.yaml`.
const ANTENNA_M: [f64; 3] = [-38.0, 2.5, -24.0];
const MAX_HEADING_AGE_S: f64 = 1.0;

/// The current estimates are compared from this time of the voyage [s].
const CURRENT_FROM_S: f64 = 5.0;

/// The controller's period [s] (`track_controller.yaml`).
const CONTROL_PERIOD_S: f64 = 0.2;

/// Bounds on the differences replay − recording, (RMS, max). Measured over
/// ten runs of each bag (debug binaries at 5×, and once the release build
/// at 20×, on the 2-core test machine); the largest value seen is in the
/// comment, the bound has a margin of two to three times it.
struct Bounds {
    /// XTE of alarms/deviation [m] (one for one with nav/cg): seen 0.069, 0.40.
    deviation_xte: (f64, f64),
    /// Seed 001 deviation, the distance from the plan point for the time [m]: seen 0.054, 0.29.
    deviation_distance: (f64, f64),
    /// XTE of control/status [m]: seen 0.116, 0.39.
    status_xte: (f64, f64),
    /// Rudder orders in track control [rad]: seen 0.039, 0.067. Mostly an
    /// offset: when track control takes over, the heading PID sets its
    /// integral so that the hand-over is bumpless, from the heading error of
    /// that tick (`HeadingPid::align`); the replay engages a tick apart, and
    /// it is open loop — the ship's heading is the recorded one, whatever the
    /// replayed rudder — so nothing pulls the two integrals together again: a
    /// 1.9° offset held through a whole replay was seen, 0.45° RMS besides.
    rudder: (f64, f64),
    /// Heading orders in track control [rad]: seen 0.0031, 0.053.
    heading_order: (f64, f64),
    /// Current estimate, north and east components, from [`CURRENT_FROM_S`] [m/s]: seen 0.0054, 0.030.
    current: (f64, f64),
}

const BOUNDS: Bounds = Bounds {
    deviation_xte: (0.2, 1.0),
    deviation_distance: (0.2, 1.0),
    status_xte: (0.3, 1.0),
    rudder: (0.09, 0.15),
    heading_order: (0.01, 0.12),
    current: (0.015, 0.06),
};

/// One replay at a time: two graphs at once on the two cores of the test
/// machine would fall behind each other's clock.
static SERIAL: Mutex<()> = Mutex::new(());

#[test]
fn gnss_dropout_bag_replays_as_recorded() {
    replay_and_compare("gnss-dropout-360s");
}

#[test]
fn current_step_bag_replays_as_recorded() {
    replay_and_compare("current-step-300s");
}

// ---------------------------------------------------------------------------
// Reading a bag.

/// What a bag holds of the graph's inputs and outputs, decoded.
struct Recording {
    voyage: Voyage,
    /// Messages per topic (names relative to the namespace).
    counts: BTreeMap<String, u64>,
    /// In stamp order (stable: equal stamps in receive order).
    cg: Vec<CgState>,
    headings: Vec<Heading>,
    heading_orders: Vec<HeadingOrder>,
    drift: Vec<CurrentEstimate>,
    /// In receive order.
    plans: Vec<Trajectory>,
    /// First and last log time of the played inputs [ns].
    input_span_ns: Option<(u64, u64)>,
}

fn decode<M: DeserializeOwned>(m: &BagMessage) -> M {
    voyage::decode_cdr::<M>(&m.data).unwrap_or_else(|e| panic!("{}: {e}", m.channel.topic))
}

fn ns(t: Time) -> i64 {
    t.to_nanos()
}

fn read_bag(dir: &Path) -> Recording {
    let bag = BagReader::open(dir).unwrap_or_else(|e| panic!("{e}"));
    let voyage = voyage::load(&bag, NAMESPACE).unwrap_or_else(|e| panic!("{e}"));
    assert!(voyage.read_errors.is_empty(), "{}: {:?}", dir.display(), voyage.read_errors);
    let (all, errors) = bag.messages_by_time();
    assert!(errors.is_empty(), "{}: {errors:?}", dir.display());
    let mut r = Recording {
        voyage,
        counts: BTreeMap::new(),
        cg: Vec::new(),
        headings: Vec::new(),
        heading_orders: Vec::new(),
        drift: Vec::new(),
        plans: Vec::new(),
        input_span_ns: None,
    };
    let prefix = format!("{NAMESPACE}/");
    for m in &all {
        let Some(topic) = m.channel.topic.strip_prefix(&prefix) else { continue };
        *r.counts.entry(topic.to_owned()).or_default() += 1;
        if INPUTS.contains(&topic) {
            let (first, last) = r.input_span_ns.unwrap_or((m.log_time_ns, m.log_time_ns));
            r.input_span_ns = Some((first.min(m.log_time_ns), last.max(m.log_time_ns)));
        }
        match topic {
            "nav/cg" => r.cg.push(decode(m)),
            "sensors/heading" => r.headings.push(decode(m)),
            "control/heading_order" => r.heading_orders.push(decode(m)),
            "nav/drift" => r.drift.push(decode(m)),
            "plan/trajectory" => r.plans.push(decode(m)),
            _ => {}
        }
    }
    r.cg.sort_by_key(|m| ns(m.header.stamp));
    r.headings.sort_by_key(|m| ns(m.header.stamp));
    r.heading_orders.sort_by_key(|m| ns(m.header.stamp));
    r.drift.sort_by_key(|m| ns(m.header.stamp));
    r
}

impl Recording {
    fn count(&self, topic: &str) -> u64 {
        self.counts.get(topic).copied().unwrap_or(0)
    }

    /// Seconds from the voyage's start (its first nav/cg stamp).
    fn t(&self, stamp: Time) -> f64 {
        (ns(stamp) - self.voyage.start_stamp_ns.unwrap_or(0)) as f64 * 1e-9
    }

    /// When track control was first in force [s].
    fn engaged_s(&self) -> f64 {
        let s = self.voyage.statuses.iter().find(|s| s.mode == ControlStatus::MODE_TRACK);
        s.map(|s| s.t_s).unwrap_or(f64::INFINITY)
    }
}

// ---------------------------------------------------------------------------
// The replay.

struct Replay {
    recorded: Recording,
    replayed: Recording,
    /// Simulated seconds played, wall seconds they took.
    sim_s: f64,
    wall_s: f64,
    /// CPU seconds of each node over the whole run.
    cpu_s: Vec<(String, f64)>,
    log_dir: PathBuf,
}

fn bin_name(node: &str) -> String {
    bin(&node.replace('_', "-"))
}

/// User + system CPU seconds of a live process.
fn cpu_seconds(pid: u32) -> Option<f64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    let (_, rest) = stat.rsplit_once(')')?;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    // USER_HZ: 100 on every Linux this runs on.
    Some(ticks / 100.0)
}

fn replay(name: &str) -> Replay {
    support::require_isolated_dds();
    let bag = support::test_data(&format!("bags/{name}/bag"));
    assert!(bag.join("metadata.yaml").is_file(), "no bag {} (tests/data/bags/make.sh makes it)", bag.display());
    let recorded = read_bag(&bag);
    let dir = support::test_dir(&format!("replay-{name}"));
    let domain = support::unique_domain();
    let params = support::repo_root().join(PARAMS);
    let path = |p: &Path| p.to_str().expect("UTF-8 path").to_owned();

    let start_node = |n: &str| {
        let file = path(&params.join(format!("{n}.yaml")));
        NodeProcess::start_env(&bin_name(n), &["--use-sim-time", "--params-file", &file], domain, &dir, &[])
    };
    // Every node but the planner first: see below.
    let mut nodes: Vec<NodeProcess> = NODES.iter().filter(|n| **n != "planner").map(|n| start_node(n)).collect();
    let out = dir.join("replayed");
    let out_s = path(&out);
    let mut args = vec!["record", "--use-sim-time", "--output", &out_s];
    for t in OUTPUTS {
        args.extend(["--topic", t]);
    }
    let mut recorder = NodeProcess::start_env(&bin("vessel-bag"), &args, domain, &dir, &[("USV_TEST_TAG", "record")]);
    let matched = |recorder: &NodeProcess, t: &str| {
        let needle = format!("publisher matched topic={NAMESPACE}/{t} ");
        assert!(
            recorder.wait_for_log(&needle, 1, Duration::from_secs(60)),
            "{name}: the recorder never matched the publisher of {t}; logs in {}",
            dir.display()
        );
    };
    for t in OUTPUTS.iter().filter(|t| **t != "plan/trajectory") {
        matched(&recorder, t);
    }
    for n in nodes.iter_mut() {
        assert!(n.alive(), "{name}: {} exited at start:\n{}", n.name, n.log_plain());
    }

    // The graph's first /clock: the time the recording's graph started on.
    // On simulated time a node drops every input that comes before its
    // first /clock — the plan too, which the planner publishes the moment
    // it has its own first /clock, and announces again only every 10 s: a
    // track controller whose first /clock came a few milliseconds after the
    // plan refused the recorded track command ("no plan in force"). So the
    // other nodes (and the recorder) get their first /clock before the
    // planner starts.
    let clocks = support::Listener::start(topics::CLOCK, domain, NAMESPACE);
    let clock_pub = support::TestPublisher::start(topics::CLOCK, domain, NAMESPACE);
    let start = recorded.plans.first().unwrap_or_else(|| panic!("{name}: the bag has no plan")).header.stamp;
    let subscribers = nodes.len() + 2;
    assert!(
        support::wait_until(Duration::from_secs(60), || clock_pub.subscription_count() >= subscribers),
        "{name}: /clock has {} of {subscribers} subscribers",
        clock_pub.subscription_count()
    );
    let ticking = |procs: &[&NodeProcess], what: &str| {
        let ok = support::wait_until(Duration::from_secs(30), || {
            clock_pub.publish(Clock { clock: start });
            std::thread::sleep(Duration::from_millis(100));
            procs.iter().all(|p| p.log_plain().contains(what))
        });
        let missing: Vec<&str> =
            procs.iter().filter(|p| !p.log_plain().contains(what)).map(|p| p.name.as_str()).collect();
        assert!(ok, "{name}: no \"{what}\" from {missing:?}; logs in {}", dir.display());
    };
    let mut everyone: Vec<&NodeProcess> = nodes.iter().collect();
    everyone.push(&recorder);
    ticking(&everyone, "first /clock");
    nodes.push(start_node("planner"));
    ticking(&[nodes.last().expect("planner")], "plan published");
    matched(&recorder, "plan/trajectory");
    // The plan (reliable, transient local) on its way to the controller and
    // the alarm, which matched the planner about when the recorder did.
    std::thread::sleep(Duration::from_secs(1));

    let bag_s = path(&bag);
    let rate_s = rate().to_string();
    let mut args = vec!["play", &bag_s, "--clock", "--rate", &rate_s, "--wait-for-subscribers", "30", "--delay", "0.5"];
    for t in INPUTS {
        args.extend(["--topic", t]);
    }
    let (first_ns, last_ns) = recorded.input_span_ns.expect("inputs in the bag");
    let sim_s = (last_ns - first_ns) as f64 * 1e-9;
    let domain_s = domain.to_string();
    let log_level = std::env::var("RUST_LOG").unwrap_or_else(|_| "info,rustdds=warn".into());
    let env = [("ROS_DOMAIN_ID", domain_s.as_str()), ("RUST_LOG", log_level.as_str())];
    let limit = Duration::from_secs_f64(2.0 * sim_s / rate() + 60.0);
    let started = Instant::now();
    let (status, stdout, stderr) = support::run_to_exit(&bin("vessel-bag"), &args, &env, limit);
    let total_wall = started.elapsed().as_secs_f64();
    let log = support::strip_ansi(&format!("{stdout}{stderr}"));
    let _ = std::fs::write(dir.join("vessel-bag-play.log"), &log);
    assert!(
        status.is_some(),
        "{name}: the player did not finish within {limit:?} ({sim_s:.0} s at {}x):\n{log}",
        rate()
    );
    assert!(status.is_some_and(|s| s.success()), "{name}: vessel-bag play failed ({status:?}):\n{log}");
    let inputs: u64 = INPUTS.iter().map(|t| recorded.count(t)).sum();
    assert!(log.contains(&format!("played {inputs} messages")), "{name}: not every input played:\n{log}");

    // The last outputs, then the recorder.
    std::thread::sleep(Duration::from_secs(2));
    let cpu_s: Vec<(String, f64)> =
        nodes.iter().map(|n| (n.name.clone(), cpu_seconds(n.pid()).unwrap_or(f64::NAN))).collect();
    let status = recorder.stop(Duration::from_secs(20));
    assert!(
        status.is_some_and(|s| s.success()),
        "{name}: the recorder did not stop cleanly:\n{}",
        recorder.log_plain()
    );
    for n in nodes.iter_mut() {
        assert!(n.alive(), "{name}: {} exited during the replay:\n{}", n.name, n.log_plain());
        n.stop(Duration::from_secs(5));
    }

    // Wall time of the playing itself: from the /clock of the first played
    // message to that of the last, as the listener received them.
    let ticks = clocks.snapshot_timed();
    let at =
        |ns_min: u64| ticks.iter().find(|(_, c)| u64::try_from(ns(c.clock)).unwrap_or(0) >= ns_min).map(|(i, _)| *i);
    let wall_s = match (at(first_ns), at(last_ns)) {
        (Some(a), Some(b)) if b > a => (b - a).as_secs_f64(),
        _ => total_wall,
    };
    drop((clocks, clock_pub));
    Replay { recorded, replayed: read_bag(&out), sim_s, wall_s, cpu_s, log_dir: dir }
}

// ---------------------------------------------------------------------------
// Comparing.

/// Differences of a series replayed against the recorded one interpolated at
/// the replayed times (only between recorded samples at most `max_gap_s` apart).
#[derive(Debug, Default, Clone, Copy)]
struct Diff {
    n: usize,
    rms: f64,
    max: f64,
    at_s: f64,
}

impl std::fmt::Display for Diff {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "RMS {:.4}  max {:.4} (at {:.1} s)  over {} samples", self.rms, self.max, self.at_s, self.n)
    }
}

/// Differences message for message of two series with the same times.
fn diff_pairwise(recorded: &[(f64, f64)], replayed: &[(f64, f64)]) -> Option<Diff> {
    let same_times = recorded.len() == replayed.len() && recorded.iter().zip(replayed).all(|(a, b)| a.0 == b.0);
    if !same_times {
        return None;
    }
    let mut d = Diff { n: recorded.len(), ..Diff::default() };
    let mut sum2 = 0.0;
    for (a, b) in recorded.iter().zip(replayed) {
        let e = b.1 - a.1;
        sum2 += e * e;
        if e.abs() > d.max {
            d.max = e.abs();
            d.at_s = b.0;
        }
    }
    d.rms = if d.n > 0 { (sum2 / d.n as f64).sqrt() } else { f64::NAN };
    Some(d)
}

fn diff_by_time(recorded: &[(f64, f64)], replayed: &[(f64, f64)], max_gap_s: f64, angles: bool) -> Diff {
    let mut sum2 = 0.0;
    let mut d = Diff::default();
    for &(t, y) in replayed {
        let i = recorded.partition_point(|s| s.0 < t);
        let value = match (i.checked_sub(1).map(|j| recorded[j]), recorded.get(i)) {
            (_, Some(&(ta, ya))) if ta == t => ya,
            (Some((tb, yb)), Some(&(ta, ya))) if ta - tb <= max_gap_s => {
                let f = (t - tb) / (ta - tb);
                if angles { interpolate_angle(yb, ya, f) } else { yb + f * (ya - yb) }
            }
            _ => continue,
        };
        let e = if angles { wrap_pi(y - value) } else { y - value };
        sum2 += e * e;
        d.n += 1;
        if e.abs() > d.max {
            d.max = e.abs();
            d.at_s = t;
        }
    }
    d.rms = if d.n > 0 { (sum2 / d.n as f64).sqrt() } else { f64::NAN };
    d
}

/// Horizontal distance between two nearby positions [m].
fn distance_m(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> f64 {
    let ell = Ellipsoid::WGS84;
    let lat = 0.5 * (lat1 + lat2);
    let north = (lat2 - lat1) * ell.meridian_radius(lat);
    let east = wrap_pi(lon2 - lon1) * ell.prime_vertical_radius(lat) * lat.cos();
    north.hypot(east)
}

/// Every heading the reducer can pair a fix stamped `t_ns` with, from the
/// heading samples it may have had: one sample within the age limit as it
/// is or extrapolated by its rate of turn, or two on either side interpolated.
fn heading_candidates(headings: &[Heading], t_ns: i64) -> Vec<f64> {
    let max_ns = (MAX_HEADING_AGE_S * 1e9) as i64;
    let lo = headings.partition_point(|h| ns(h.header.stamp) < t_ns - max_ns);
    let hi = headings.partition_point(|h| ns(h.header.stamp) <= t_ns + max_ns);
    let near = &headings[lo..hi];
    let mut out = Vec::new();
    for h in near {
        let dt = (t_ns - ns(h.header.stamp)) as f64 * 1e-9;
        out.push(wrap_2pi(h.heading_rad));
        out.push(wrap_2pi(wrap_2pi(h.heading_rad) + h.rate_of_turn_radps * dt));
    }
    for b in near.iter().filter(|h| ns(h.header.stamp) <= t_ns) {
        for a in near.iter().filter(|h| ns(h.header.stamp) > t_ns) {
            let (tb, ta) = (ns(b.header.stamp), ns(a.header.stamp));
            let frac = (t_ns - tb) as f64 / (ta - tb) as f64;
            out.push(interpolate_angle(wrap_2pi(b.heading_rad), wrap_2pi(a.heading_rad), frac));
        }
    }
    out
}

/// Changes of (mode, position source) with their times, without the
/// start-up moment before the first CG fix reached the controller (a
/// status of stop/none that the next one follows within a second: whether
/// the controller's first tick came before or after the first fix is a race).
fn mode_changes(r: &Recording) -> Vec<(f64, u8, u8)> {
    let mut out: Vec<(f64, u8, u8)> = Vec::new();
    for s in &r.voyage.statuses {
        if out.last().is_none_or(|l| (l.1, l.2) != (s.mode, s.position_source)) {
            out.push((s.t_s, s.mode, s.position_source));
        }
    }
    while out.len() > 1
        && out[0].1 == ControlStatus::MODE_STOP
        && out[0].2 == ControlStatus::POSITION_NONE
        && out[1].0 - out[0].0 < 1.0
    {
        out.remove(0);
    }
    out
}

/// Every alert occurrence: (kind, raised, rectified — first list in which
/// it is rectified, normal or gone — if ever) [s].
fn alerts(r: &Recording) -> Vec<(String, f64, Option<f64>)> {
    let lists: &[(f64, AlertList)] = &r.voyage.alert_lists;
    voyage::alert_occurrences(lists)
        .into_iter()
        .map(|o| {
            let rectified = lists.iter().filter(|(t, _)| *t > o.raised_s).find_map(|(t, list)| {
                let a = list.alerts.iter().find(|a| a.id == o.id);
                let gone = a
                    .is_none_or(|a| a.state == Alert::STATE_RECTIFIED_UNACKNOWLEDGED || a.state == Alert::STATE_NORMAL);
                gone.then_some(*t)
            });
            (o.kind, o.raised_s, rectified)
        })
        .collect()
}

fn replay_and_compare(name: &str) {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let run = replay(name);
    let (rec, rep) = (&run.recorded, &run.replayed);
    let see = format!("logs and the replayed bag in {}", run.log_dir.display());
    println!(
        "== {name}: {:.1} simulated s replayed in {:.1} s of wall time: speed-up {:.2} (asked {}); CPU s: {}",
        run.sim_s,
        run.wall_s,
        run.sim_s / run.wall_s,
        rate(),
        run.cpu_s.iter().map(|(n, c)| format!("{n} {c:.1}")).collect::<Vec<_>>().join(", ")
    );

    // 1. Did the graph keep up? Counts of every output.
    let mut behind = Vec::new();
    for t in OUTPUTS {
        let (a, b) = (rec.count(t), rep.count(t));
        println!("  {t:<24} recorded {a:>6}  replayed {b:>6}");
        let ok = match t {
            // One per fix (and per log sample): nothing may be lost.
            "nav/cg" | "alarms/deviation" | "nav/drift" => a == b,
            // The controller's 5 Hz ticks on /clock: at most a few lost.
            // (2.3 % lost seen while a compiler ran beside the replay, with
            // the comparisons still within their bounds.)
            "control/rudder_order" | "control/heading_order" => b * 100 >= a * 96 && b <= a + 5,
            // Periodic and on events (a plan received, a re-announced plan, a
            // mode change): the events of a replay are not all the live run's
            // (274 of 281 seen once, with every tick there) — a count, not lag.
            "control/status" => b * 100 >= a * 95 && b <= a + a / 20 + 2,
            "plan/trajectory" => b + 2 >= a && b <= a + 2,
            _ => true,
        };
        if !ok {
            behind.push(format!("{t}: {b} replayed of {a} recorded"));
        }
    }
    let ticks: Vec<f64> = rep.voyage.rudder_orders.iter().map(|r| r.0).filter(|t| *t > rep.engaged_s()).collect();
    let max_gap = ticks.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    println!("  controller ticks: largest gap {max_gap:.2} s in track control (period {CONTROL_PERIOD_S} s)");
    // Gaps of 0.55–0.78 s were seen with a compiler running beside the
    // replay; a graph that stalls for a second is not worth comparing.
    if max_gap > 5.0 * CONTROL_PERIOD_S {
        behind.push(format!("control/rudder_order: a gap of {max_gap:.2} s between ticks"));
    }
    assert!(
        behind.is_empty(),
        "{name}: the graph did not keep up with the replay at {}x (speed-up measured {:.2}): {behind:?}; {see}",
        rate(),
        run.sim_s / run.wall_s
    );

    let mut failures: Vec<String> = Vec::new();
    let mut check = |ok: bool, what: String| {
        if !ok {
            failures.push(what);
        }
    };

    // 2. nav/cg message for message.
    let horizontal = ANTENNA_M[0].hypot(ANTENNA_M[1]);
    let (mut equal, mut swung, mut max_dpsi, mut max_d, mut worst_swing) = (0, 0, 0.0f64, 0.0f64, 0.0f64);
    let mut unexplained = Vec::new();
    for (i, (a, b)) in rec.cg.iter().zip(&rep.cg).enumerate() {
        assert_eq!(
            ns(a.header.stamp),
            ns(b.header.stamp),
            "{name}: nav/cg #{i}: stamp {:.6} s recorded, {:.6} s replayed; {see}",
            rec.t(a.header.stamp),
            rec.t(b.header.stamp)
        );
        let d = distance_m(a.latitude_rad, a.longitude_rad, b.latitude_rad, b.longitude_rad);
        if d <= 1e-6 {
            equal += 1;
            continue;
        }
        let dpsi = wrap_pi(b.heading_rad - a.heading_rad).abs();
        // The same antenna position reduced with another heading: the CG
        // swings about the antenna on a circle of the lever arm's radius.
        let swing = 2.0 * horizontal * (0.5 * dpsi).sin();
        let t = ns(a.header.stamp);
        let candidates = heading_candidates(&rec.headings, t);
        let formed = |h: f64| candidates.iter().any(|c| wrap_pi(c - h).abs() < 1e-9);
        if (d - swing).abs() > 1e-3 || !formed(a.heading_rad) || !formed(b.heading_rad) {
            unexplained.push(format!(
                "#{i} at {:.2} s: {d:.4} m apart, heading {:.6} vs {:.6} rad (swing {swing:.4} m, headings formed \
                 from the inputs: {} {})",
                rec.t(a.header.stamp),
                a.heading_rad,
                b.heading_rad,
                formed(a.heading_rad),
                formed(b.heading_rad)
            ));
        }
        swung += 1;
        max_dpsi = max_dpsi.max(dpsi);
        max_d = max_d.max(d);
        worst_swing = worst_swing.max((d - swing).abs());
    }
    println!(
        "  nav/cg: {} messages, stamps equal one for one; {equal} positions equal (≤ 1e-6 m), {swung} reduced with \
         another heading (up to {:.3}° and {max_d:.3} m apart; lever-arm swing matches to {worst_swing:.1e} m)",
        rec.cg.len(),
        max_dpsi.to_degrees()
    );
    check(rec.cg.len() == rep.cg.len(), format!("nav/cg: {} recorded, {} replayed", rec.cg.len(), rep.cg.len()));
    check(
        unexplained.is_empty(),
        format!(
            "nav/cg: differences not explained by the heading pairing: {:?}",
            &unexplained[..unexplained.len().min(10)]
        ),
    );
    assert_eq!(rec.voyage.start_stamp_ns, rep.voyage.start_stamp_ns, "{name}: voyages start at another nav/cg");

    // Without the recorded track command taken, nothing below compares.
    if rec.engaged_s().is_finite() && !rep.engaged_s().is_finite() {
        let log = std::fs::read_to_string(run.log_dir.join("track-controller.log")).unwrap_or_default();
        let why: Vec<&str> = log.lines().filter(|l| l.contains("refused")).collect();
        panic!(
            "{name}: track control (recorded from {:.1} s) never engaged in the replay: {why:?}; {see}",
            rec.engaged_s()
        );
    }

    // 3. The plan, planned again from the parameters.
    let (p, q) = (&rec.plans[0], rep.plans.first().unwrap_or_else(|| panic!("{name}: no plan replayed; {see}")));
    let points = |t: &Trajectory| t.segments.iter().flat_map(|s| s.points.iter()).cloned().collect::<Vec<_>>();
    let (pp, qp) = (points(p), points(q));
    let same_points = pp.len() == qp.len()
        && pp.iter().zip(&qp).all(|(a, b)| {
            a.latitude_rad == b.latitude_rad && a.longitude_rad == b.longitude_rad && a.time_s == b.time_s
        });
    println!(
        "  plan: {} rev {} ({} points) recorded, {} rev {} ({} points) replayed; points equal: {same_points}; \
         stamp {:.6} / {:.6} s",
        p.plan_id,
        p.revision,
        pp.len(),
        q.plan_id,
        q.revision,
        qp.len(),
        rec.t(p.header.stamp),
        rec.t(q.header.stamp)
    );
    check(
        (&p.plan_id, p.revision, ns(p.header.stamp), ns(p.start_time))
            == (&q.plan_id, q.revision, ns(q.header.stamp), ns(q.start_time)),
        format!(
            "plan: {} rev {} stamped {:?} / start {:?} recorded, {} rev {} stamped {:?} / start {:?} replayed",
            p.plan_id, p.revision, p.header.stamp, p.start_time, q.plan_id, q.revision, q.header.stamp, q.start_time
        ),
    );
    check(same_points, format!("plan: the trajectory points differ ({} vs {})", pp.len(), qp.len()));

    // 4. The series. alarms/deviation is one per nav/cg: message for message;
    // the rest by interpolated time (the controller ticks on /clock).
    let xte = |r: &Recording| r.voyage.deviations.iter().map(|d| (d.t_s, d.xte_m)).collect::<Vec<_>>();
    let distance = |r: &Recording| {
        r.voyage.deviations.iter().filter_map(|d| d.deviation_m.map(|m| (d.t_s, m))).collect::<Vec<_>>()
    };
    let one_for_one = |what: &str, a: &[(f64, f64)], b: &[(f64, f64)]| {
        diff_pairwise(a, b).unwrap_or_else(|| {
            panic!("{name}: {what}: {} recorded, {} replayed, not with the same stamps; {see}", a.len(), b.len())
        })
    };
    let status_xte = |r: &Recording| {
        r.voyage.statuses.iter().filter_map(|s| s.track.as_ref().map(|p| (s.t_s, p.xte_m))).collect::<Vec<_>>()
    };
    // Orders while both were in track control (before it, the orders of a
    // stopped controller depend on when its first tick came).
    let engaged = rec.engaged_s().max(rep.engaged_s()) + 0.5;
    let rudder = |r: &Recording| r.voyage.rudder_orders.iter().copied().filter(|o| o.0 > engaged).collect::<Vec<_>>();
    let heading_order = |r: &Recording| {
        r.heading_orders
            .iter()
            .filter(|o| o.valid)
            .map(|o| (r.t(o.header.stamp), o.heading_rad))
            .filter(|o| o.0 > engaged)
            .collect::<Vec<_>>()
    };
    // After the first seconds: the first estimates, from a handful of
    // samples, differ by up to 0.13 m/s with the CG's first differences.
    let current = |r: &Recording, east: bool| {
        r.drift
            .iter()
            .filter(|d| d.initialised)
            .map(|d| (r.t(d.header.stamp), if east { d.current_east_mps } else { d.current_north_mps }))
            .filter(|d| d.0 >= CURRENT_FROM_S)
            .collect::<Vec<_>>()
    };
    // Largest gaps interpolated over: status at 1 Hz, orders at 5 Hz, the estimate at 5 Hz and more.
    let series = [
        ("alarms/deviation XTE [m]", one_for_one("alarms/deviation", &xte(rec), &xte(rep)), BOUNDS.deviation_xte),
        (
            "seed 001 deviation [m]",
            one_for_one("alarms/deviation", &distance(rec), &distance(rep)),
            BOUNDS.deviation_distance,
        ),
        ("control/status XTE [m]", diff_by_time(&status_xte(rec), &status_xte(rep), 2.5, false), BOUNDS.status_xte),
        ("rudder order [rad]", diff_by_time(&rudder(rec), &rudder(rep), 1.0, false), BOUNDS.rudder),
        (
            "heading order [rad]",
            diff_by_time(&heading_order(rec), &heading_order(rep), 1.0, true),
            BOUNDS.heading_order,
        ),
        ("current north [m/s]", diff_by_time(&current(rec, false), &current(rep, false), 1.0, false), BOUNDS.current),
        ("current east [m/s]", diff_by_time(&current(rec, true), &current(rep, true), 1.0, false), BOUNDS.current),
    ];
    for (what, d, (rms, max)) in series {
        println!("  {what:<26} {d}   (bounds RMS {rms}, max {max})");
        check(d.n > 0, format!("{what}: nothing to compare"));
        check(d.rms <= rms && d.max <= max, format!("{what}: {d}; bounds RMS {rms}, max {max}"));
    }

    // 5. Modes and position sources.
    let (ma, mb) = (mode_changes(rec), mode_changes(rep));
    let show = |m: &[(f64, u8, u8)]| m.iter().map(|c| format!("{:.1} s {}/{}", c.0, c.1, c.2)).collect::<Vec<_>>();
    println!("  modes (mode/position source) recorded {:?}\n        replayed {:?}", show(&ma), show(&mb));
    let same_modes =
        ma.len() == mb.len() && ma.iter().zip(&mb).all(|(a, b)| (a.1, a.2) == (b.1, b.2) && (a.0 - b.0).abs() <= 1.0);
    check(same_modes, format!("modes: recorded {:?}, replayed {:?}", show(&ma), show(&mb)));

    // 6. Alerts.
    let (aa, ab) = (alerts(rec), alerts(rep));
    let show = |a: &[(String, f64, Option<f64>)]| {
        a.iter()
            .map(|(k, r, c)| format!("{k} {r:.1}–{}", c.map_or("…".to_owned(), |c| format!("{c:.1}"))))
            .collect::<Vec<_>>()
    };
    println!("  alerts (raised–rectified) recorded {:?}\n         replayed {:?}", show(&aa), show(&ab));
    let near = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() <= 2.0,
        (None, None) => true,
        _ => false,
    };
    let same_alerts = aa.len() == ab.len()
        && aa.iter().zip(&ab).all(|(a, b)| a.0 == b.0 && (a.1 - b.1).abs() <= 2.0 && near(a.2, b.2));
    check(same_alerts, format!("alerts: recorded {:?}, replayed {:?}", show(&aa), show(&ab)));

    assert!(failures.is_empty(), "{name}: the replay differs from the recording:\n  {}\n{see}", failures.join("\n  "));
}
