//! What RustDDS does across a shore link that is cut and restored: a vessel
//! and a shore post in two network namespaces joined by a veth pair
//! ([`VethPair`]), real node processes on both sides.
//!
//! Vessel (10.213.0.1): the sensor bridge, fed one GGA sentence every 100 ms
//! through a FIFO, publishes every line on `sensors/nmea` (reliable,
//! volatile, depth 200) and the fix on `sensors/gnss/fix` (best effort); the
//! planner publishes its plan once (its periodic re-announcement is turned
//! off, so that only DDS re-sends it) on `plan/trajectory` (reliable,
//! transient local, depth 1); a recorder on the vessel records the sensor
//! topics: does traffic inside the vessel go on while the shore link is down?
//! Shore (10.213.0.2): a recorder (`vessel-bag record`) records all three.
//! The feeder writes a sequence number into each sentence (as the altitude),
//! so every sample of either topic is known; the bags give receive times.
//!
//! Measured and printed (`--nocapture`): time to the first samples on shore;
//! for each cut (`ip link set ... down` on both ends for T s): time until
//! samples flow again after the restore, how many of the reliable samples
//! published during the cut still arrive, whether the latched plan is
//! delivered again, whether either side dropped participants (lease) and
//! rediscovered them, and, when the flow did not resume, whether a new shore
//! participant gets the data. Asserted only what must hold: delivery at all;
//! delivery again within 60 s of a restore when no participant was dropped;
//! a new participant is served.
//!
//! RustDDS 0.15.1 announces a participant lease of 5 × its SPDP period of
//! 10 s = 50 s (`Discovery::spdp_publish`; 60 s is only assumed for peers
//! that announce none) and checks leases every 2 s: a cut of more than 40 to
//! 52 s (depending on when the last announcement got through) drops the
//! participants. Hence a 60 s cut besides 5 s and 30 s.
//!
//! Measured here (2-core VM, RustDDS 0.15.1), the same with every interface
//! setting unless said: first samples on shore 0.15–0.25 s after its
//! recorder started; after a 5 s or 30 s cut, flow again 0.03–0.1 s after
//! the restore, every reliable sample of the cut delivered (301 of 301 after
//! 30 s, beyond the writer's depth of 200), no best-effort one, the latched
//! plan not sent again (the reader has it); after a 60 s cut the lease
//! expires (43–46 s into the cut), the participants are found again at the
//! restore, but the old matches never carry data again (none in 60 s, nor
//! in 180 s by hand), while a new participant gets everything, the plan
//! included, in ~0.2 s. Restricted to the veth address only, traffic inside
//! the vessel stops for the whole cut; with 127.0.0.1 as well, or all
//! interfaces, it goes on.
//!
//! The test command runs only the deployment setting (lo and the veth
//! address) with a 5 s cut, about 40 s; the other settings and the cuts
//! across the lease are measurements, `#[ignore]`d: run them with
//! `-- --ignored --nocapture` (2.5 to 5.5 minutes each).
//! `USV_VETH_CUTS=5,30,60` overrides the cuts of every scenario.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, SystemTime, UNIX_EPOCH};
use usv_msgs::sensor_msgs::NavSatFix;
use usv_msgs::usv::NmeaSentence;
use usv_nav_tests::*;

const FEED_PERIOD: Duration = Duration::from_millis(100);
/// Delivery must start again within this of a restore.
const RESUME_BOUND: Duration = Duration::from_secs(60);
/// After the flow resumed: time for late retransmissions and re-sent
/// samples (seen up to ~8 s after a restore) before a cut is evaluated.
const SETTLE: Duration = Duration::from_secs(12);
/// RustDDS's discovery database says at info level when it finds a remote
/// participant and when it drops one whose lease ran out.
const RUST_LOG: &str = "info,rustdds=warn,rustdds::discovery::discovery_db=info";
const LEASE_EXPIRED: &str = "deleting participant proxy";
const NEW_PARTICIPANT: &str = "New remote participant";

fn now_ns() -> u64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map(|d| d.as_nanos() as u64).unwrap_or(0)
}

fn secs(from_ns: u64, to_ns: u64) -> f64 {
    (to_ns as f64 - from_ns as f64) / 1e9
}

/// The GGA sentence of sequence number `seq`: epoch 10:00:00 + seq/10 s
/// (a new epoch every time, or the bridge drops it as a repeat), altitude
/// `seq` m with zero geoid separation, so the fix's altitude is `seq`.
fn gga(seq: u32) -> String {
    let cs = 3_600_000 + u64::from(seq) * 10;
    let t = format!("{:02}{:02}{:02}.{:02}", cs / 360_000 % 24, cs / 6000 % 60, cs / 100 % 60, cs % 100);
    nmea(&format!("GPGGA,{t},4807.038,N,01131.000,E,1,08,0.9,{seq}.0,M,0.0,M,,"))
}

/// The sequence number of a sentence of [`gga`].
fn gga_seq(sentence: &str) -> Option<u32> {
    sentence.split(',').nth(9)?.parse::<f64>().ok().map(|a| a as u32)
}

/// Writes [`gga`] sentences into the bridge's FIFO every 100 ms on a thread,
/// keeping the time each was written. The FIFO is opened read-write so that
/// opening never blocks; dropping the feeder closes it and the bridge's input
/// ends.
struct Feeder {
    sent: Arc<Mutex<Vec<u64>>>,
    stop: Arc<AtomicBool>,
}

impl Feeder {
    fn start(fifo: &Path) -> Feeder {
        let mut file = std::fs::OpenOptions::new().read(true).write(true).open(fifo).expect("open the FIFO");
        let sent = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(AtomicBool::new(false));
        let (s, st) = (sent.clone(), stop.clone());
        std::thread::spawn(move || {
            let start = std::time::Instant::now();
            let mut seq = 0u32;
            while !st.load(Ordering::Relaxed) {
                if file.write_all(format!("{}\r\n", gga(seq)).as_bytes()).is_err() {
                    return;
                }
                s.lock().unwrap_or_else(|e| e.into_inner()).push(now_ns());
                seq += 1;
                let due = start + FEED_PERIOD * seq;
                std::thread::sleep(due.saturating_duration_since(std::time::Instant::now()));
            }
        });
        Feeder { sent, stop }
    }

    /// When each sequence number was written, by sequence number.
    fn sent(&self) -> Vec<u64> {
        self.sent.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

impl Drop for Feeder {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Nmea,
    Fix,
    Plan,
}

/// One sample a recorder received.
#[derive(Debug, Clone)]
struct Rx {
    kind: Kind,
    log_ns: u64,
    publish_ns: u64,
    seq: Option<u32>,
    /// FNV-1a of the serialized sample: the same plan again, or another.
    digest: u64,
}

fn fnv1a(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3))
}

/// Every sample in a recorder's bag so far, by receive time (the recorder
/// writes a chunk a second; a bag still being written reads up to its last
/// whole chunk).
fn read_bag(dir: &Path) -> Vec<Rx> {
    let Ok(bag) = vessel_bag::BagReader::open(dir) else { return Vec::new() };
    let mut out: Vec<Rx> = bag
        .messages()
        .flatten()
        .filter_map(|m| {
            let topic = m.channel.topic.as_str();
            let (kind, seq) = if topic.ends_with("/sensors/nmea") {
                let s: NmeaSentence = vessel_bag::voyage::decode_cdr(&m.data).ok()?;
                (Kind::Nmea, gga_seq(&s.sentence))
            } else if topic.ends_with("/sensors/gnss/fix") {
                let f: NavSatFix = vessel_bag::voyage::decode_cdr(&m.data).ok()?;
                (Kind::Fix, Some(f.altitude.round() as u32))
            } else if topic.ends_with("/plan/trajectory") {
                (Kind::Plan, None)
            } else {
                return None;
            };
            Some(Rx { kind, log_ns: m.log_time_ns, publish_ns: m.publish_time_ns, seq, digest: fnv1a(&m.data) })
        })
        .collect();
    out.sort_by_key(|r| r.log_ns);
    out
}

fn of(rx: &[Rx], kind: Kind) -> impl Iterator<Item = &Rx> {
    rx.iter().filter(move |r| r.kind == kind)
}

/// Seconds from `since_ns` to the first fix, reliable sentence and plan
/// received after it.
fn firsts(rx: &[Rx], since_ns: u64) -> [Option<f64>; 3] {
    [Kind::Fix, Kind::Nmea, Kind::Plan]
        .map(|k| of(rx, k).find(|r| r.log_ns > since_ns).map(|r| secs(since_ns, r.log_ns)))
}

fn fmt_s(v: Option<f64>) -> String {
    v.map_or("never".to_owned(), |v| format!("{v:.2} s"))
}

/// `--dds-interface` for each of the comma-separated addresses (none: every
/// interface of the namespace, i.e. lo and the veth end).
fn dds_args(interfaces: Option<&str>) -> Vec<String> {
    interfaces
        .map(|a| a.split(',').flat_map(|a| ["--dds-interface".to_owned(), a.trim().to_owned()]).collect())
        .unwrap_or_default()
}

/// The planner's parameters: the demo route, the example ship, and no
/// periodic re-announcement of the plan (`republish_period_s: 0`), so that
/// every later delivery of the plan is DDS's doing.
fn planner_params(dir: &Path) -> PathBuf {
    let params = dir.join("planner.yaml");
    std::fs::write(
        &params,
        format!(
            "planner:\n  ros__parameters:\n    ship_file: {}\n    route_file: {}\n    draught_m: 10.0\n    \
             plan_id: veth\n    republish_period_s: 0.0\n",
            example_ship_file().display(),
            repo_root().join("launch-scripts/params/default/routes/odesa-gulf.csv").display()
        ),
    )
    .expect("planner params");
    params
}

fn count_in_log(node: &NodeProcess, needle: &str) -> usize {
    node.log_plain().matches(needle).count()
}

/// `vessel-bag record -o OUT --topic T...`
fn record_args(out: &Path, topics: &[&str]) -> Vec<String> {
    let mut a = vec!["record".to_owned(), "-o".to_owned(), out.display().to_string()];
    for t in topics {
        a.extend(["--topic".to_owned(), (*t).to_owned()]);
    }
    a
}

const SHORE_TOPICS: [&str; 3] = ["sensors/nmea", "sensors/gnss/fix", "plan/trajectory"];

/// What one cut did.
#[derive(Debug)]
struct CutResult {
    cut_s: u64,
    resumed: bool,
    /// First best-effort fix received after the restore.
    fix_resume_s: Option<f64>,
    /// First reliable sample received after the restore (old or new).
    nmea_first_s: Option<f64>,
    /// First reliable sample published after the restore.
    nmea_fresh_s: Option<f64>,
    /// Reliable samples published during the cut: how many; how many arrived
    /// after the restore, the lowest and highest of those, by when.
    nmea_in_cut: usize,
    nmea_in_cut_delivered: usize,
    nmea_in_cut_range: Option<(u32, u32)>,
    nmea_in_cut_last_s: Option<f64>,
    /// Best-effort samples of the cut that arrived after the restore.
    fix_in_cut_delivered: usize,
    /// The plan received after the restore: seconds after it, whether it is
    /// the plan first received (same bytes), and its source timestamp
    /// relative to that of the plan first received.
    plans_after: Vec<(f64, bool, f64)>,
    /// The shore dropped the vessel's participants (lease), how long into the cut.
    shore_lease_expired_s: Option<f64>,
    /// Lease expiries the bridge logged (the vessel dropping the shore's
    /// participant, or, restricted to the veth address, its own).
    vessel_lease_expiries: usize,
    /// Participants the shore found anew after the restore.
    shore_rediscovered: usize,
    /// Traffic inside the vessel: longest gap of fixes on the vessel's own
    /// recorder from the cut to 2 s after the restore, and the first fix
    /// after the restore.
    vessel_local_max_gap_s: f64,
    vessel_local_resume_s: Option<f64>,
    /// When the flow did not resume: a new shore participant's first fix,
    /// sentence and plan (s after it started).
    fresh_participant: Option<[Option<f64>; 3]>,
}

impl CutResult {
    fn lease_lost(&self) -> bool {
        self.shore_lease_expired_s.is_some() || self.vessel_lease_expiries > 0
    }
}

struct Scenario {
    name: &'static str,
    /// Addresses the vessel's and the shore's participants are restricted
    /// to (comma-separated), None for all interfaces.
    vessel_dds: Option<String>,
    shore_dds: Option<String>,
    cuts: Vec<u64>,
}

/// Runs a scenario (returns at once, saying so, when the machine forbids
/// namespaces).
fn run(sc: &Scenario) {
    let test = format!("veth_link[{}]", sc.name);
    let Some(pair) = VethPair::create_or_skip(&test) else { return };
    // Nothing of the pair in the namespace the test runs in; only its own
    // veth end in each of the pair's.
    let here = Command::new("ip").args(["-o", "link", "show"]).output().expect("ip link");
    let here = String::from_utf8_lossy(&here.stdout).into_owned();
    assert!(!here.contains("veth-vessel") && !here.contains("veth-shore"), "veth end in the test's namespace: {here}");
    assert_eq!(VethPair::links(pair.vessel()), [VethPair::VESSEL_VETH]);
    assert_eq!(VethPair::links(pair.shore()), [VethPair::SHORE_VETH]);
    assert!(pair.link_is_up(), "{test}: link not up after creation");

    let dir = test_dir(&format!("veth_link-{}", sc.name));
    let domain = unique_domain();
    let fifo = dir.join("gnss.fifo");
    let st = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
    assert!(st.success(), "mkfifo {}", fifo.display());
    let params = planner_params(&dir);
    let (vessel_bag, shore_bag) = (dir.join("vessel-bag"), dir.join("shore-bag"));
    let (vdds, sdds) = (dds_args(sc.vessel_dds.as_deref()), dds_args(sc.shore_dds.as_deref()));
    // The test run's USV_DDS_INTERFACES (127.0.0.1) must not reach the nodes:
    // each side is restricted by its arguments only.
    let start = |ns: &str, bin: &str, args: &[String], dds: &[String], tag: &'static str| {
        let a: Vec<&str> = args.iter().chain(dds).map(String::as_str).collect();
        let env = [("USV_DDS_INTERFACES", "<unset>"), ("NO_COLOR", "1"), ("RUST_LOG", RUST_LOG), ("USV_TEST_TAG", tag)];
        NodeProcess::start_in(Some(ns), bin, &a, domain, &dir, &env)
    };

    let input = format!("file:{}?pace=fast", fifo.display());
    let mut bridge = start(pair.vessel(), "sensor-bridge", &["--input".into(), input], &vdds, "vessel");
    let feeder = Feeder::start(&fifo);
    let planner =
        start(pair.vessel(), "planner", &["--params-file".into(), params.display().to_string()], &vdds, "vessel");
    let vessel_rec = start(pair.vessel(), "vessel-bag", &record_args(&vessel_bag, &SHORE_TOPICS[..2]), &vdds, "vessel");
    let vessel_up = wait_until(Duration::from_secs(30), || of(&read_bag(&vessel_bag), Kind::Fix).count() >= 5);
    assert!(vessel_up, "{test}: no fixes inside the vessel: the bridge or the vessel's recorder is not working");
    // The plan is out before the shore post joins: transient local must bring it.
    std::thread::sleep(Duration::from_secs(2));

    // (a) A shore post joins across the link.
    let t_shore = now_ns();
    let shore_rec = start(pair.shore(), "vessel-bag", &record_args(&shore_bag, &SHORE_TOPICS), &sdds, "shore");
    let joined =
        wait_until(Duration::from_secs(30), || firsts(&read_bag(&shore_bag), t_shore).iter().all(Option::is_some));
    let discovery = firsts(&read_bag(&shore_bag), t_shore);
    println!(
        "{test}: vessel DDS on {}, shore DDS on {}: from the start of the shore's recorder, first best-effort fix {}, \
         first reliable sentence {}, latched plan {}",
        sc.vessel_dds.as_deref().unwrap_or("all interfaces"),
        sc.shore_dds.as_deref().unwrap_or("all interfaces"),
        fmt_s(discovery[0]),
        fmt_s(discovery[1]),
        fmt_s(discovery[2])
    );
    assert!(joined, "{test}: the shore did not receive fix, sentence and plan within 30 s: {discovery:?}");
    let rx = read_bag(&shore_bag);
    let plans_before = of(&rx, Kind::Plan).count();
    let first_plan = of(&rx, Kind::Plan).next().map(|r| (r.digest, r.publish_ns)).unwrap_or_default();
    std::thread::sleep(Duration::from_secs(3));

    // (b) Cuts, shortest first.
    let mut cuts = sc.cuts.clone();
    cuts.sort_unstable();
    let mut results = Vec::new();
    let mut fresh_recorders = Vec::new();
    for cut_s in cuts {
        let shore_expired_before = count_in_log(&shore_rec, LEASE_EXPIRED);
        let vessel_expired_before = count_in_log(&bridge, LEASE_EXPIRED);
        pair.cut();
        let cut_ns = now_ns();
        let mut shore_lease_expired_s = None;
        while now_ns() < cut_ns + cut_s * 1_000_000_000 {
            std::thread::sleep(Duration::from_millis(500));
            if shore_lease_expired_s.is_none() && count_in_log(&shore_rec, LEASE_EXPIRED) > shore_expired_before {
                shore_lease_expired_s = Some(secs(cut_ns, now_ns()));
            }
        }
        let discovered_before = count_in_log(&shore_rec, NEW_PARTICIPANT);
        let restore_ns = now_ns();
        pair.restore();
        assert!(pair.link_is_up(), "{test}: link not up after restore");
        let sent_before_restore = feeder.sent().len() as u32;
        let fresh_sentence = |r: &Rx| r.log_ns > restore_ns && r.seq.is_some_and(|s| s >= sent_before_restore);
        let resumed = wait_until(RESUME_BOUND, || {
            let rx = read_bag(&shore_bag);
            of(&rx, Kind::Fix).any(|r| r.log_ns > restore_ns) && of(&rx, Kind::Nmea).any(fresh_sentence)
        });
        if resumed {
            std::thread::sleep(SETTLE);
        }

        let rx = read_bag(&shore_bag);
        let sent = feeder.sent();
        let in_cut: Vec<u32> =
            (0..sent.len() as u32).filter(|&s| (cut_ns..restore_ns).contains(&sent[s as usize])).collect();
        let of_cut = |r: &&Rx| r.log_ns > restore_ns && r.seq.is_some_and(|s| in_cut.contains(&s));
        let after = |k: Kind| of(&rx, k).filter(|r| r.log_ns > restore_ns);
        let nmea_of_cut: Vec<&Rx> = of(&rx, Kind::Nmea).filter(of_cut).collect();
        let vessel_fixes: Vec<u64> = of(&read_bag(&vessel_bag), Kind::Fix).map(|r| r.log_ns).collect();
        let window: Vec<u64> = std::iter::once(cut_ns)
            .chain(vessel_fixes.iter().copied().filter(|&t| t > cut_ns && t < restore_ns + 2_000_000_000))
            .chain(std::iter::once(restore_ns + 2_000_000_000))
            .collect();
        let mut r = CutResult {
            cut_s,
            resumed,
            fix_resume_s: after(Kind::Fix).next().map(|r| secs(restore_ns, r.log_ns)),
            nmea_first_s: after(Kind::Nmea).next().map(|r| secs(restore_ns, r.log_ns)),
            nmea_fresh_s: of(&rx, Kind::Nmea).find(|r| fresh_sentence(r)).map(|r| secs(restore_ns, r.log_ns)),
            nmea_in_cut: in_cut.len(),
            nmea_in_cut_delivered: nmea_of_cut.len(),
            nmea_in_cut_range: nmea_of_cut
                .iter()
                .filter_map(|r| r.seq)
                .fold(None, |a: Option<(u32, u32)>, s| Some(a.map_or((s, s), |(lo, hi)| (lo.min(s), hi.max(s))))),
            nmea_in_cut_last_s: nmea_of_cut.iter().map(|r| secs(restore_ns, r.log_ns)).reduce(f64::max),
            fix_in_cut_delivered: of(&rx, Kind::Fix).filter(of_cut).count(),
            plans_after: after(Kind::Plan)
                .map(|r| (secs(restore_ns, r.log_ns), r.digest == first_plan.0, secs(first_plan.1, r.publish_ns)))
                .collect(),
            shore_lease_expired_s,
            vessel_lease_expiries: count_in_log(&bridge, LEASE_EXPIRED).saturating_sub(vessel_expired_before),
            shore_rediscovered: count_in_log(&shore_rec, NEW_PARTICIPANT).saturating_sub(discovered_before),
            vessel_local_max_gap_s: window.windows(2).map(|w| secs(w[0], w[1])).fold(0.0, f64::max),
            vessel_local_resume_s: vessel_fixes.iter().find(|&&t| t > restore_ns).map(|&t| secs(restore_ns, t)),
            fresh_participant: None,
        };
        if !resumed {
            // Is a participant that joins now served? (A shore post that
            // restarts, or a link node that re-creates its participant.)
            let n = fresh_recorders.len() + 1;
            let bag = dir.join(format!("shore-bag-fresh-{n}"));
            let t0 = now_ns();
            let tag = if n == 1 { "shore-fresh-1" } else { "shore-fresh-n" };
            fresh_recorders.push(start(pair.shore(), "vessel-bag", &record_args(&bag, &SHORE_TOPICS), &sdds, tag));
            wait_until(Duration::from_secs(30), || firsts(&read_bag(&bag), t0).iter().all(Option::is_some));
            r.fresh_participant = Some(firsts(&read_bag(&bag), t0));
        }
        println!(
            "{test}: cut {cut_s} s: best-effort fixes again {} after the restore; reliable sentences again {} \
             (first published after the restore: {}); of the {} reliable samples published during the cut {} arrived \
             after the restore (seq {:?}, the last {}), of the best-effort ones {}; latched plan delivered again: {:?} \
             (s after the restore, same plan, source time relative to the first's); shore dropped the vessel's \
             participants {} into the cut, found {} participants after the restore; lease expiries on the vessel {}; \
             inside the vessel: longest gap {:.2} s, fixes again {} after the restore; a new shore participant: {}",
            fmt_s(r.fix_resume_s),
            fmt_s(r.nmea_first_s),
            fmt_s(r.nmea_fresh_s),
            r.nmea_in_cut,
            r.nmea_in_cut_delivered,
            r.nmea_in_cut_range,
            fmt_s(r.nmea_in_cut_last_s),
            r.fix_in_cut_delivered,
            r.plans_after,
            fmt_s(r.shore_lease_expired_s),
            r.shore_rediscovered,
            r.vessel_lease_expiries,
            r.vessel_local_max_gap_s,
            fmt_s(r.vessel_local_resume_s),
            r.fresh_participant.map_or("not needed".to_owned(), |f| format!(
                "fix {}, sentence {}, plan {} after it started",
                fmt_s(f[0]),
                fmt_s(f[1]),
                fmt_s(f[2])
            )),
        );
        // What must hold: the flow resumes when no participant was dropped;
        // when one was, RustDDS 0.15.1 does not resume the old matches (the
        // figure above says whether it did), but a new participant is served.
        if !r.lease_lost() {
            assert!(resumed, "{test}: after a {cut_s} s cut without lease expiry, no delivery within {RESUME_BOUND:?}");
        }
        if let Some(f) = r.fresh_participant {
            assert!(
                f.iter().all(Option::is_some),
                "{test}: after a {cut_s} s cut, a new shore participant got no fix, sentence or plan within 30 s: {f:?}"
            );
        }
        results.push(r);
    }

    assert!(bridge.alive(), "{test}: the bridge stopped");
    let mut summary = format!(
        "{test} summary (vessel DDS on {}, shore DDS on {}): first on shore after its recorder started: fix {}, \
         sentence {}, plan {} (plan received {plans_before}× before the cuts)",
        sc.vessel_dds.as_deref().unwrap_or("all"),
        sc.shore_dds.as_deref().unwrap_or("all"),
        fmt_s(discovery[0]),
        fmt_s(discovery[1]),
        fmt_s(discovery[2])
    );
    for r in &results {
        summary.push_str(&format!(
            "\n  cut {:>3} s: resumed {}: best-effort {}, reliable {} (fresh {}); reliable of the cut {}/{}; plan again \
             {}×; lease expired {}; vessel-internal gap {:.1} s{}",
            r.cut_s,
            if r.resumed { "yes" } else { "NO" },
            fmt_s(r.fix_resume_s),
            fmt_s(r.nmea_first_s),
            fmt_s(r.nmea_fresh_s),
            r.nmea_in_cut_delivered,
            r.nmea_in_cut,
            r.plans_after.len(),
            match (r.shore_lease_expired_s, r.vessel_lease_expiries) {
                (None, 0) => "no".to_owned(),
                (s, v) => format!("shore after {}, vessel {v}×", fmt_s(s)),
            },
            r.vessel_local_max_gap_s,
            r.fresh_participant.map_or(String::new(), |f| format!(
                "; new shore participant served: fix {}, plan {}",
                fmt_s(f[0]),
                fmt_s(f[2])
            ))
        ));
    }
    println!("{summary}");

    drop(fresh_recorders);
    drop(shore_rec);
    drop(vessel_rec);
    drop(planner);
    drop(feeder);
    drop(bridge);
    let names = (pair.vessel().to_owned(), pair.shore().to_owned());
    drop(pair);
    let left = netns_list();
    assert!(!left.contains(&names.0) && !left.contains(&names.1), "{test}: namespaces left behind: {left:?}");
}

fn cuts(default: &[u64]) -> Vec<u64> {
    std::env::var("USV_VETH_CUTS")
        .ok()
        .map(|v| v.split(',').filter_map(|c| c.trim().parse().ok()).collect::<Vec<u64>>())
        .filter(|c| !c.is_empty())
        .unwrap_or_else(|| default.to_vec())
}

/// Every participant restricted to its veth address (`--dds-interface`):
/// short, medium and longer-than-the-lease cuts.
#[test]
#[ignore = "a measurement of about 5 minutes: cargo test --test veth_link -- --ignored --nocapture"]
fn link_cuts_with_participants_on_the_veth_address() {
    run(&Scenario {
        name: "veth-address",
        vessel_dds: Some(VethPair::VESSEL_ADDR.to_string()),
        shore_dds: Some(VethPair::SHORE_ADDR.to_string()),
        cuts: cuts(&[5, 30, 60]),
    });
}

/// No restriction: RustDDS uses every interface of the namespace (lo and the veth end).
#[test]
#[ignore = "a measurement of about 3 minutes: cargo test --test veth_link -- --ignored --nocapture"]
fn link_cuts_with_participants_on_all_interfaces() {
    run(&Scenario { name: "all-interfaces", vessel_dds: None, shore_dds: None, cuts: cuts(&[5, 60]) });
}

/// Loopback and the veth address, as a vessel whose nodes talk among
/// themselves on lo and to shore on the link would be configured.
#[test]
fn link_cuts_with_participants_on_loopback_and_the_veth_address() {
    run(&Scenario {
        name: "lo-and-veth",
        vessel_dds: Some(format!("127.0.0.1,{}", VethPair::VESSEL_ADDR)),
        shore_dds: Some(format!("127.0.0.1,{}", VethPair::SHORE_ADDR)),
        cuts: cuts(&[5]),
    });
}

/// The same, across the lease: the measurement behind the shore post's
/// advice to restart after a long outage.
#[test]
#[ignore = "a measurement of about 3 minutes: cargo test --test veth_link -- --ignored --nocapture"]
fn link_cuts_longer_than_the_lease_with_participants_on_loopback_and_the_veth_address() {
    run(&Scenario {
        name: "lo-and-veth-long",
        vessel_dds: Some(format!("127.0.0.1,{}", VethPair::VESSEL_ADDR)),
        shore_dds: Some(format!("127.0.0.1,{}", VethPair::SHORE_ADDR)),
        cuts: cuts(&[5, 60]),
    });
}
