//! The closed-loop scenario suite: each scenario of `tests/scenarios/` sailed
//! end to end by `launch-scripts/run-scenario.sh` — vessel-sim → NMEA over
//! UDP → sensor bridge → CG reducer → drift estimator → planner → track
//! controller → deviation alarm → rudder orders back to the ship, every node
//! its own process on loopback DDS, all on the simulator's `/clock` at
//! [`DEFAULT_RATE`] times real time (a shared 2-core machine keeps up with 15; a
//! quiet one with 40), recorded by `vessel-bag record --use-sim-time` —
//! and judged from what the bag holds: the voyage summary (`vessel-bag
//! summary`) and the XTE series.
//!
//! The binaries are the release build (`USV_RELEASE_BIN_DIR`, which
//! `launch-scripts/test-all.sh` builds): at 10 times real time a debug build
//! falls so far behind that the controller's input timeouts (a few simulated
//! seconds, a few hundred milliseconds of real time) fire — the test then says so
//! instead of judging a ship that was not really steered.

use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;
use usv_msgs::usv::{AisTarget, CgState, CurrentEstimate, TrafficPicture};
use usv_nav_tests as support;
use usv_navmath::geodetic::ned_between;
use usv_navmath::{Ellipsoid, GeoPoint};
use vessel_bag::BagReader;
use vessel_bag::voyage::{self, Voyage};

/// Simulated seconds per real second; `USV_SCENARIO_RATE` overrides it (a
/// loaded machine may need less).
const DEFAULT_RATE: f64 = 15.0;

fn rate() -> f64 {
    std::env::var("USV_SCENARIO_RATE").ok().and_then(|s| s.parse().ok()).unwrap_or(DEFAULT_RATE)
}

/// Alerts a voyage in good order never raises (the safety monitor's: over
/// a flat 60 m sea bed, in open water, on good GNSS).
const TROUBLE: [&str; 12] = [
    "cross_track",
    "course_difference",
    "position_lost",
    "heading_lost",
    "log_lost",
    "track_control",
    "dead_reckoning",
    "stale_plan",
    "shallow_water",
    "depth_trend",
    "position_integrity",
    "position_disagreement",
];

fn release_bin_dir() -> PathBuf {
    let dir = std::env::var_os("USV_RELEASE_BIN_DIR").map(PathBuf::from).unwrap_or_else(|| {
        std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| support::repo_root().join("target"))
            .join("release")
    });
    for bin in ["vessel-sim", "vessel-bag", "shore-post", "vessel-link", "sensor-bridge", "track-controller", "planner"]
    {
        assert!(
            dir.join(bin).exists(),
            "{} not built: the scenario suite runs the release binaries \
             (`cargo build --release --workspace --bins`; launch-scripts/test-all.sh does it)",
            dir.join(bin).display()
        );
    }
    dir
}

struct Run {
    name: String,
    dir: PathBuf,
    summary: Value,
    voyage: Voyage,
}

/// Sails `tests/scenarios/<name>.yaml` with the vessel graph's parameters of
/// `tests/scenarios/params/<params>/`; `outage_s`: simulated seconds in which
/// the scenario's faults leave the ship without a CG fix.
fn sail(name: &str, params: &str, outage_s: f64) -> Run {
    sail_with(name, params, outage_s, &[])
}

/// [`sail`] with more arguments for run-scenario.sh (e.g. `--shore-exec`).
fn sail_with(name: &str, params: &str, outage_s: f64, extra: &[&str]) -> Run {
    let params_dir = support::repo_root().join(format!("tests/scenarios/params/{params}"));
    sail_labelled(name, name, &params_dir, outage_s, extra)
}

/// [`sail_with`] on parameter files of any directory; `label` names the run's
/// directory, so one scenario can be sailed twice by one test.
fn sail_labelled(name: &str, label: &str, params_dir: &std::path::Path, outage_s: f64, extra: &[&str]) -> Run {
    support::require_isolated_dds();
    let bins = release_bin_dir();
    let root = support::repo_root();
    let dir = support::test_dir(&format!("scenario-{label}"));
    let out = dir.join("out");
    let domain = support::unique_domain();
    let status = Command::new("bash")
        .arg(root.join("launch-scripts/run-scenario.sh"))
        .arg(root.join(format!("tests/scenarios/{name}.yaml")))
        .arg(&out)
        .arg("--params-dir")
        .arg(params_dir)
        .args(["--rate", &rate().to_string(), "--domain", &domain.to_string()])
        .arg("--bin-dir")
        .arg(&bins)
        .args(extra)
        .stdout(std::fs::File::create(dir.join("run-scenario.out")).expect("log"))
        .stderr(std::fs::File::create(dir.join("run-scenario.err")).expect("log"))
        .status()
        .expect("run-scenario.sh");
    assert!(status.success(), "{name}: run-scenario.sh failed ({status}); see {}", dir.display());
    let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    let summary: Value = serde_json::from_str(&text).expect("summary JSON");
    let bag = BagReader::open(&out.join("bag")).unwrap_or_else(|e| panic!("{name}: {e}"));
    let voyage = voyage::load(&bag, "/usv").unwrap_or_else(|e| panic!("{name}: {e}"));
    let run = Run { name: label.to_owned(), dir: out, summary, voyage };
    run.check_the_loop_kept_up(outage_s);
    println!("{}", run.line());
    run
}

impl Run {
    fn f(&self, key: &str) -> f64 {
        self.summary[key].as_f64().unwrap_or_else(|| panic!("{}: summary has no number {key}", self.name))
    }

    /// Every node got its inputs at the simulator's rates: GNSS at 5 Hz gives
    /// five CG fixes per simulated second (a few lost to best effort allowed).
    fn check_the_loop_kept_up(&self, outage_s: f64) {
        let duration = self.f("duration_s");
        let fixes = self.voyage.cg.len() as f64;
        assert!(
            fixes >= 0.9 * 5.0 * (duration - outage_s),
            "{}: {fixes} CG fixes in {duration:.0} s of simulated time (5 Hz expected): the graph did not keep up \
             with {}x; see {}",
            self.name,
            rate(),
            self.dir.display()
        );
    }

    fn line(&self) -> String {
        format!(
            "{:<13} {:>6.0} s  XTE rms {:>5.1} m  max {:>5.1} m  legs {:>5.1} m  arcs {:>5} m  deviation {:>6.1} m  \
             alerts [{}]",
            self.name,
            self.f("duration_s"),
            self.f("xte_rms_m"),
            self.f("xte_max_m"),
            self.summary["xte_legs_max_m"].as_f64().unwrap_or(f64::NAN),
            self.summary["xte_arcs_max_m"].as_f64().map_or("-".to_owned(), |v| format!("{v:.1}")),
            self.summary["max_deviation_m"].as_f64().unwrap_or(f64::NAN),
            self.alerts().iter().map(|a| a["kind"].as_str().unwrap_or("?")).collect::<Vec<_>>().join(", ")
        )
    }

    fn alerts(&self) -> Vec<&Value> {
        self.summary["alerts"].as_array().map(|a| a.iter().collect()).unwrap_or_default()
    }

    fn alerts_of(&self, kind: &str) -> Vec<&Value> {
        self.alerts().into_iter().filter(|a| a["kind"] == kind).collect()
    }

    fn assert_no_alert(&self, kinds: &[&str]) {
        let raised: Vec<String> = self
            .alerts()
            .iter()
            .filter(|a| kinds.iter().any(|k| a["kind"] == *k))
            .map(|a| format!("{} at {:.0} s: {}", a["kind"], a["raised_s"].as_f64().unwrap_or(f64::NAN), a["text"]))
            .collect();
        assert!(raised.is_empty(), "{}: alerts that must not appear: {raised:?}", self.name);
    }

    /// (raised, rectified) of the first occurrence of `kind`: rectified is
    /// when its condition went away (it stays open, unacknowledged, in BAM).
    fn first_alert(&self, kind: &str) -> (f64, Option<f64>) {
        let a = self.alerts_of(kind);
        let a = a.first().unwrap_or_else(|| panic!("{}: no {kind} alert; alerts: {}", self.name, self.line()));
        (a["raised_s"].as_f64().unwrap_or(f64::NAN), a["rectified_s"].as_f64())
    }

    /// (raised, rectified) of every raising of the alert `id`, in order.
    fn raisings(&self, id: &str) -> Vec<(f64, Option<f64>)> {
        self.alerts()
            .into_iter()
            .filter(|a| a["id"] == id)
            .map(|a| (a["raised_s"].as_f64().unwrap_or(f64::NAN), a["rectified_s"].as_f64()))
            .collect()
    }

    /// Every message of `topic` (relative to /usv), decoded, with its bag receive time.
    fn messages<M: serde::de::DeserializeOwned>(&self, topic: &str) -> Vec<M> {
        let bag = BagReader::open(&self.dir.join("bag")).unwrap_or_else(|e| panic!("{}: {e}", self.name));
        let (all, _) = bag.messages_by_time();
        let name = format!("/usv/{topic}");
        all.iter()
            .filter(|m| m.channel.topic == name)
            .map(|m| voyage::decode_cdr::<M>(&m.data).unwrap_or_else(|e| panic!("{}: {name}: {e}", self.name)))
            .collect()
    }

    fn modes(&self) -> Vec<(f64, String, String, String)> {
        self.summary["modes"]
            .as_array()
            .map(|m| {
                m.iter()
                    .map(|m| {
                        (
                            m["t_s"].as_f64().unwrap_or(f64::NAN),
                            m["mode"].as_str().unwrap_or("").to_owned(),
                            m["position_source"].as_str().unwrap_or("").to_owned(),
                            m["reason"].as_str().unwrap_or("").to_owned(),
                        )
                    })
                    .collect()
            })
            .unwrap_or_default()
    }

    /// When track control took over, within the first seconds.
    fn engaged_at(&self) -> f64 {
        let t = self.modes().iter().find(|m| m.1 == "track").map(|m| m.0);
        let t = t.unwrap_or_else(|| panic!("{}: track control never engaged; modes {:?}", self.name, self.modes()));
        assert!(t < 30.0, "{}: track control engaged only at {t:.0} s", self.name);
        t
    }

    /// Track control engaged and never left to the end.
    fn assert_track_throughout(&self) {
        self.engaged_at();
        let left: Vec<_> = self.modes().into_iter().skip_while(|m| m.1 != "track").filter(|m| m.1 != "track").collect();
        assert!(left.is_empty(), "{}: left track control: {left:?}", self.name);
    }

    /// (kind, signed max XTE) of every segment sailed in track mode, in order.
    fn segments(&self) -> Vec<(String, f64)> {
        self.summary["segments"]
            .as_array()
            .map(|s| {
                s.iter()
                    .map(|s| (s["kind"].as_str().unwrap_or("").to_owned(), s["xte_max_m"].as_f64().unwrap_or(f64::NAN)))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// XTE samples (t, xte) with t in [from, to).
    fn xte_between(&self, from: f64, to: f64) -> Vec<(f64, f64)> {
        self.voyage.deviations.iter().filter(|d| d.t_s >= from && d.t_s < to).map(|d| (d.t_s, d.xte_m)).collect()
    }

    fn max_abs_xte(&self, from: f64, to: f64) -> f64 {
        self.xte_between(from, to).iter().map(|s| s.1.abs()).fold(0.0, f64::max)
    }

    fn rms_xte(&self, from: f64, to: f64) -> f64 {
        let s = self.xte_between(from, to);
        assert!(!s.is_empty(), "{}: no XTE between {from} and {to} s", self.name);
        (s.iter().map(|s| s.1 * s.1).sum::<f64>() / s.len() as f64).sqrt()
    }

    /// Seconds after `from` until |XTE| stays within `band` m for `hold` s.
    fn settle_time(&self, from: f64, band: f64, hold: f64) -> Option<f64> {
        let s = self.xte_between(from, f64::INFINITY);
        let mut inside_since: Option<f64> = None;
        for (t, x) in s {
            if x.abs() <= band {
                let since = *inside_since.get_or_insert(t);
                if t - since >= hold {
                    return Some(since - from);
                }
            } else {
                inside_since = None;
            }
        }
        None
    }

    /// Start of the first segment of `kind` in track mode [s].
    fn first_segment_start(&self, kind: &str) -> f64 {
        let s = self.summary["segments"].as_array().and_then(|s| s.iter().find(|s| s["kind"] == kind));
        s.and_then(|s| s["start_s"].as_f64()).unwrap_or_else(|| panic!("{}: no {kind} segment", self.name))
    }
}

// On the first leg (270°) the ship reaches the wheel-over of the 90° turn
// at about 440 s; the arc ends at about 650 s.
const FIRST_LEG_END_S: f64 = 430.0;

#[test]
fn calm_water_and_the_90_degree_turn() {
    let run = sail("calm", "sea-trial", 0.0);
    run.assert_track_throughout();
    run.assert_no_alert(&TROUBLE);
    assert!(run.max_abs_xte(0.0, FIRST_LEG_END_S) < 5.0, "{}", run.line());
    let segments = run.segments();
    assert!(
        matches!(segments.as_slice(), [(a, _), (b, _), (c, _)] if a == "leg" && b == "arc" && c == "leg"),
        "{segments:?}"
    );
    assert!(segments[1].1.abs() < 15.0, "on the arc: {segments:?}");
    // Overshoot of the turn: the largest XTE on the leg after it.
    assert!(segments[2].1.abs() < 20.0, "after the turn: {segments:?}");
    // The turn is announced before it comes (MSC.252(83) early course change, wheel-over).
    let (early, _) = run.first_alert("early_course_change");
    let (wheel_over, _) = run.first_alert("wheel_over");
    assert!(early < wheel_over && wheel_over - early > 45.0, "early {early:.0} s, wheel-over {wheel_over:.0} s");
    let arc = run.first_segment_start("arc");
    assert!((wheel_over - arc).abs() < 5.0, "wheel-over alert at {wheel_over:.0} s, arc from {arc:.0} s");
}

#[test]
fn a_steady_one_knot_cross_current() {
    let run = sail("cross-current", "sea-trial", 0.0);
    run.assert_track_throughout();
    run.assert_no_alert(&TROUBLE);
    let peak = run.max_abs_xte(0.0, FIRST_LEG_END_S);
    assert!(peak < 25.0, "peak {peak:.1} m: {}", run.line());
    // Settled long before the turn: the crab angle is held, not chased.
    let late = run.rms_xte(FIRST_LEG_END_S - 120.0, FIRST_LEG_END_S);
    assert!(late < 4.0, "XTE rms {late:.1} m over the last 2 min of the leg");
}

#[test]
fn a_current_step_mid_leg() {
    let run = sail("current-step", "sea-trial", 0.0);
    run.assert_track_throughout();
    run.assert_no_alert(&TROUBLE);
    let before = run.max_abs_xte(0.0, 150.0);
    // Calm water: GNSS noise (1 m, wandering over a minute) and the drift
    // estimator's first estimates fed forward; 8.5 m measured with this seed.
    assert!(before < 10.0, "before the step: {before:.1} m");
    let peak = run.max_abs_xte(150.0, FIRST_LEG_END_S);
    let settle = run.settle_time(150.0, 5.0, 60.0);
    println!("current step: peak {peak:.1} m, back within 5 m after {settle:?} s");
    assert!(peak < 30.0, "peak after the step {peak:.1} m");
    let settle = settle.unwrap_or_else(|| panic!("never back within 5 m: {}", run.line()));
    assert!(settle < 240.0, "back within 5 m only {settle:.0} s after the step");
}

#[test]
fn a_25_knot_beam_wind() {
    let run = sail("beam-wind", "sea-trial", 0.0);
    run.assert_track_throughout();
    run.assert_no_alert(&TROUBLE);
    let peak = run.max_abs_xte(0.0, FIRST_LEG_END_S);
    assert!(peak < 30.0, "peak {peak:.1} m: {}", run.line());
    let late = run.rms_xte(FIRST_LEG_END_S - 120.0, FIRST_LEG_END_S);
    assert!(late < 4.0, "XTE rms {late:.1} m over the last 2 min of the leg");
    // The estimator knew the leeway from the anemometer (14° to port by
    // Matusevich at the start heading; the scenario file works it out).
    let drift: Vec<CurrentEstimate> = run.messages("nav/drift");
    let leeway: Vec<f64> = drift.iter().filter(|d| d.leeway_valid).map(|d| d.leeway_rad.to_degrees()).collect();
    assert!(leeway.len() > 100, "{} leeway estimates", leeway.len());
    let mean = leeway.iter().take(300).sum::<f64>() / leeway.len().min(300) as f64;
    // From the measured apparent wind and log, with their noise: the rest of
    // the set shows as current in the velocity triangle and is steered against too.
    println!("leeway estimated {mean:.1}° (the simulator's 14.1°)");
    assert!((-15.5..-9.0).contains(&mean), "leeway on the first leg {mean:.1}° (to port is negative)");
}

#[test]
fn the_90_degree_turn_in_current_and_wind() {
    let run = sail("turn-90", "sea-trial", 0.0);
    run.assert_track_throughout();
    run.assert_no_alert(&TROUBLE);
    let segments = run.segments();
    let arc = segments.iter().find(|s| s.0 == "arc").unwrap_or_else(|| panic!("no arc: {segments:?}"));
    assert!(arc.1.abs() < 25.0, "on the arc: {segments:?}");
    let after = segments.iter().skip_while(|s| s.0 != "arc").find(|s| s.0 == "leg");
    let after = after.unwrap_or_else(|| panic!("no leg after the arc: {segments:?}"));
    assert!(after.1.abs() < 25.0, "overshoot after the turn: {segments:?}");
}

#[test]
fn sixty_seconds_without_gnss() {
    let run = sail("gnss-dropout", "sea-trial", 60.0);
    // Dead reckoning keeps track control (its limit is 120 s): no fallback.
    run.assert_no_alert(&["cross_track", "heading_lost", "log_lost", "track_control", "stale_plan"]);
    let modes = run.modes();
    assert!(modes.iter().all(|m| m.1 == "track" || m.0 < 10.0), "left track control: {modes:?}");
    let dr = modes.iter().find(|m| m.2 == "dead_reckoning").unwrap_or_else(|| panic!("no dead reckoning: {modes:?}"));
    assert!((200.0..210.0).contains(&dr.0), "dead reckoning from {:.0} s", dr.0);
    let back =
        modes.iter().find(|m| m.0 > dr.0 && m.2 == "gnss").unwrap_or_else(|| panic!("GNSS never back: {modes:?}"));
    assert!((255.0..270.0).contains(&back.0), "GNSS back at {:.0} s", back.0);
    let (lost, rectified) = run.first_alert("position_lost");
    assert!((200.0..210.0).contains(&lost), "position_lost raised at {lost:.0} s");
    let rectified = rectified.unwrap_or_else(|| panic!("position_lost never rectified"));
    assert!((255.0..275.0).contains(&rectified), "position_lost rectified at {rectified:.0} s");
    run.first_alert("dead_reckoning");
    // Dead reckoning's drift over the minute, and the recovery after it.
    let after = run.max_abs_xte(260.0, 420.0);
    assert!(after < 20.0, "XTE after the dropout up to {after:.1} m: {}", run.line());
}

#[test]
fn the_gyro_goes_silent() {
    let run = sail("heading-loss", "sea-trial", 30.0);
    run.engaged_at();
    let (lost, _) = run.first_alert("heading_lost");
    assert!((200.0..210.0).contains(&lost), "heading_lost raised at {lost:.0} s");
    // The controller leaves track control by itself and says why; the alarm follows.
    let modes = run.modes();
    let fallback = modes.iter().find(|m| m.0 > 150.0 && m.1 != "track");
    let fallback = fallback.unwrap_or_else(|| panic!("stayed in track control without a heading: {modes:?}"));
    assert!((200.0..210.0).contains(&fallback.0), "fallback at {:.0} s: {fallback:?}", fallback.0);
    assert!(fallback.3.contains("heading"), "fallback reason: {:?}", fallback.3);
    let (alarm, _) = run.first_alert("track_control");
    assert!((fallback.0 - 1.0..fallback.0 + 5.0).contains(&alarm), "track_control alarm at {alarm:.0} s");
    // Nothing was in trouble before the gyro went.
    let before: Vec<_> = run.alerts().into_iter().filter(|a| a["raised_s"].as_f64().unwrap_or(0.0) < 195.0).collect();
    assert!(before.iter().all(|a| !TROUBLE.iter().any(|k| a["kind"] == *k)), "{before:?}");
    assert!(run.max_abs_xte(0.0, 200.0) < 15.0, "{}", run.line());
}

#[test]
fn chornomorsk_approach_of_seed_001_table_3() {
    let run = sail("chornomorsk", "chornomorsk", 0.0);
    run.engaged_at();
    // The plan passed the plan check against the constructed channel.
    run.assert_no_alert(&[
        "cross_track",
        "position_lost",
        "heading_lost",
        "log_lost",
        "track_control",
        "plan_refused",
        "shallow_water",
        "depth_trend",
        "position_integrity",
        "position_disagreement",
    ]);
    let segments = run.segments();
    let legs: Vec<f64> = segments.iter().filter(|s| s.0 == "leg").map(|s| s.1.abs()).collect();
    let arcs: Vec<f64> = segments.iter().filter(|s| s.0 == "arc").map(|s| s.1.abs()).collect();
    assert!(arcs.len() >= 2, "both turns sailed: {segments:?}");
    assert!(legs.iter().all(|x| *x < 10.0), "legs: {segments:?}");
    assert!(arcs.iter().all(|x| *x < 10.0), "arcs: {segments:?}");
    // The end of the track is announced a minute ahead; past it the
    // controller holds the last course, which is no failure of track control.
    let (end_announced, _) = run.first_alert("end_of_track");
    let modes = run.modes();
    let after: Vec<_> = modes.iter().skip_while(|m| m.1 != "track").filter(|m| m.1 != "track").collect();
    assert!(
        after.iter().all(|m| m.1 == "heading" && m.3.starts_with("end of track") && m.0 > end_announced + 30.0),
        "left track control other than at the end: {after:?}"
    );
    // The hull kept d_min from the channel's edges and from the pier all
    // along the plan. Past the end of the track the ship holds her course at
    // speed (this stack gives no propulsion orders: the planned stop at the
    // berth is not sailed) and runs out of the constructed channel, which
    // ends 60 m past WP 3: the swept path may then rightly warn.
    let end_of_track = after.first().map_or(f64::INFINITY, |m| m.0);
    let early: Vec<_> = run
        .alerts_of("swept_path")
        .into_iter()
        .filter(|a| a["raised_s"].as_f64().unwrap_or(0.0) < end_of_track)
        .map(|a| a["text"].clone())
        .collect();
    assert!(early.is_empty(), "swept path warnings on the plan (end of track at {end_of_track:.0} s): {early:?}");
    // The plan ends (stale) only after its passage time of 861 s.
    for a in run.alerts_of("stale_plan") {
        assert!(a["raised_s"].as_f64().unwrap_or(0.0) > 850.0, "stale plan during the approach: {a}");
    }
}

/// The crossing target of `crossing-target.yaml`, and the traffic monitor's
/// limits for the suite (params/sea-trial/traffic_monitor.yaml).
const CROSSER: u32 = 273_110_001;
const D_MIN_M: f64 = 926.0;
const T_MIN_S: f64 = 360.0;

#[test]
fn a_crossing_target_is_alarmed_before_the_limit_and_the_proposal_opens_the_cpa() {
    // The alert list and the traffic picture come by different paths (the
    // alarm via the deviation alarm's list): the picture that shows the
    // target dangerous may come a moment after the alert, hence the retry.
    let script = format!("timeout 600; wait-alert cpa/{CROSSER} active; retry 30 proposal {CROSSER} starboard");
    let run = sail_with("crossing-target", "sea-trial", 0.0, &["--shore-exec", &script]);
    run.engaged_at();
    run.assert_no_alert(&["position_lost", "heading_lost", "log_lost", "track_control", "dead_reckoning"]);

    // Raised when the TCPA fell below T_min (standing on: 480 s − 360 s =
    // 120 s after the start), while the target was still well outside D_min.
    let (raised, rectified) = run.first_alert("dangerous_target");
    assert!((110.0..135.0).contains(&raised), "cpa alarm raised at {raised:.0} s");
    let pictures: Vec<TrafficPicture> = run.messages("traffic/targets");
    let target = |p: &TrafficPicture| p.targets.iter().find(|t| t.mmsi == CROSSER).cloned();
    let first = pictures.iter().filter_map(target).find(|t| t.dangerous).expect("the crosser never dangerous");
    println!(
        "crossing: alarm at {raised:.0} s, range {:.0} m, CPA {:.0} m in {:.0} s; proposal {:+.1}° → {:05.1}° opening to {:.0} m",
        first.range_m,
        first.cpa_m,
        first.tcpa_s,
        first.starboard_alteration_rad.to_degrees(),
        first.starboard_course_rad.to_degrees(),
        first.starboard_cpa_m
    );
    assert!(first.range_m > 3.0 * D_MIN_M, "raised at {:.0} m only", first.range_m);
    assert!(first.tcpa_s > 0.0 && first.tcpa_s <= T_MIN_S, "TCPA {:.0} s", first.tcpa_s);
    // Standing on, the two would pass as the scenario placed them (150 m; the
    // own ship's velocity at the start is the scenario's, not exactly hers at 2 min).
    assert!((first.cpa_m - 150.0).abs() < 100.0, "CPA standing on {:.0} m", first.cpa_m);
    assert!(first.starboard_valid && first.starboard_alteration_rad > 0.0, "{first:?}");
    assert!(first.starboard_cpa_m >= D_MIN_M - 1.0, "{first:?}");

    // The operator took the starboard proposal: heading hold on its course.
    let modes = run.modes();
    let heading = modes.iter().find(|m| m.1 == "heading").unwrap_or_else(|| panic!("never in heading hold: {modes:?}"));
    assert!(heading.0 > raised && heading.0 < raised + 15.0, "heading hold at {:.0} s: {modes:?}", heading.0);

    // What happened, from the recorded sensors alone: the own ship's nav/cg
    // against the target's own AIS reports (interpolated to each fix).
    let own: Vec<CgState> = run.messages("nav/cg");
    let ais: Vec<AisTarget> = run
        .messages::<AisTarget>("sensors/ais")
        .into_iter()
        .filter(|a| a.mmsi == CROSSER && a.position_valid)
        .collect();
    assert!(ais.len() > 40, "{} position reports of the crosser", ais.len());
    let mut closest = (f64::INFINITY, 0.0);
    for c in &own {
        let t = c.header.stamp;
        let Some(i) = ais.windows(2).position(|w| w[0].header.stamp <= t && t < w[1].header.stamp) else { continue };
        let (a, b) = (&ais[i], &ais[i + 1]);
        let f = t.seconds_since(a.header.stamp) / b.header.stamp.seconds_since(a.header.stamp);
        let lat = a.latitude_rad + f * (b.latitude_rad - a.latitude_rad);
        let lon = a.longitude_rad + f * (b.longitude_rad - a.longitude_rad);
        let d = ned_between(
            &Ellipsoid::WGS84,
            &GeoPoint::new(c.latitude_rad, c.longitude_rad, 0.0),
            &GeoPoint::new(lat, lon, 0.0),
        );
        let range = d.x.hypot(d.y);
        if range < closest.0 {
            closest = (range, t.seconds_since(own[0].header.stamp));
        }
    }
    println!(
        "crossing: closest approach {:.0} m, {:.0} s after the first fix (D_min {D_MIN_M} m)",
        closest.0, closest.1
    );
    // The proposal's turn is the planner's model of the ship at 10° rudder;
    // the heading controller turns her harder, so she opens at least as much.
    assert!(closest.0 >= 0.95 * D_MIN_M, "closest approach {:.0} m", closest.0);
    // And the alarm went: the CPA opened beyond D_min and its hysteresis, or
    // the target passed and is opening.
    let rectified = rectified.unwrap_or_else(|| panic!("cpa alarm never rectified: {}", run.line()));
    println!("crossing: alarm rectified at {rectified:.0} s");
    assert!(rectified > raised + 30.0, "rectified at {rectified:.0} s, raised at {raised:.0} s");
}

#[test]
fn a_shoal_ahead_is_warned_of_before_the_safety_depth_and_a_gnss_jump_is_caught_by_dead_reckoning() {
    let run = sail("shoal-ahead", "sea-trial", 0.0);
    run.engaged_at();
    // The sounder was heard throughout, and the GNSS quality was good.
    assert!(run.raisings("depth_lost").is_empty(), "{}", run.line());
    assert!(run.raisings("position_integrity").is_empty(), "{}", run.line());
    // The depth trend warns while there is still water: the slope begins at
    // 81 s; at 0.16 m/s the safety depth is 120 s away (the warning's
    // horizon) at about 137 s, the fit over a 60 s window lagging a little.
    let trend = run.raisings("depth_trend");
    let (warned, _) = *trend.first().unwrap_or_else(|| panic!("no depth_trend warning: {}", run.line()));
    let shallow = run.raisings("shallow_water");
    let (alarmed, _) = *shallow.first().unwrap_or_else(|| panic!("no shallow_water alarm: {}", run.line()));
    println!("shoal: depth trend warned at {warned:.0} s, shallow water alarm at {alarmed:.0} s (chart: 257 s)");
    assert!((81.0..200.0).contains(&warned), "depth_trend at {warned:.0} s");
    // At the safety depth on the chart, a few soundings late (the median of five).
    assert!((252.0..268.0).contains(&alarmed), "shallow_water at {alarmed:.0} s");
    assert!(alarmed - warned > 60.0, "warned only {:.0} s before", alarmed - warned);
    assert_eq!(shallow.len(), 1, "shallow_water raised again: {shallow:?}");
    // The 200 m jump at 270 s: caught by dead reckoning at once, and not before.
    let jumps = run.raisings("position_disagreement");
    let (caught, _) = *jumps.first().unwrap_or_else(|| panic!("no position_disagreement alarm: {}", run.line()));
    println!("jump: position disagreement alarm at {caught:.0} s (jump at 270 s)");
    // (The summary's times count from the first /clock, a fraction of a second off the simulator's.)
    assert!((269.0..274.0).contains(&caught), "position_disagreement at {caught:.1} s");
}

/// Σ|Δδ| of the rudder orders between `from` and `to`, in degrees per minute.
fn rudder_work_deg_per_min(run: &Run, from: f64, to: f64) -> f64 {
    let orders: Vec<f64> =
        run.voyage.rudder_orders.iter().filter(|o| o.0 >= from && o.0 < to).map(|o| o.1.to_degrees()).collect();
    assert!(orders.len() > 100, "{}: {} rudder orders between {from} and {to} s", run.name, orders.len());
    orders.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>() / ((to - from) / 60.0)
}

/// The sea-trial parameters with the track controller's wave filter off,
/// in a directory of their own (the planner's and traffic monitor's paths,
/// relative to the files, made absolute).
fn sea_trial_without_wave_filter() -> PathBuf {
    let root = support::repo_root();
    let src = root.join("tests/scenarios/params/sea-trial");
    let dst = support::test_dir("params-no-wave-filter");
    for entry in std::fs::read_dir(&src).expect("params dir") {
        let path = entry.expect("params entry").path();
        let text = std::fs::read_to_string(&path).expect("params file");
        let mut text = text
            .replace(": ../../../../", &format!(": {}/", root.display()))
            .replace(": ../../routes/", &format!(": {}/tests/scenarios/routes/", root.display()));
        if path.file_name().is_some_and(|n| n == "track_controller.yaml") {
            text.push_str("    wave_filter:\n      enabled: false\n");
        }
        std::fs::write(dst.join(path.file_name().expect("file name")), text).expect("params copy");
    }
    dst
}

#[test]
fn wave_yaw_the_filter_quiets_the_rudder_and_keeps_the_track() {
    // tests/scenarios/waves.yaml: calm water but for 1.5° RMS of wave yaw at
    // an 8 s encounter period on the gyro, the rate of turn and the antenna's
    // lever arm; the first leg, judged once the ship has settled on it.
    let (from, to) = (120.0, FIRST_LEG_END_S);
    let root = support::repo_root();
    let with = sail_labelled("waves", "waves-filtered", &root.join("tests/scenarios/params/sea-trial"), 0.0, &[]);
    let without = sail_labelled("waves", "waves-unfiltered", &sea_trial_without_wave_filter(), 0.0, &[]);
    with.assert_track_throughout();
    // Not course_difference: the start's swing (below) raises it.
    let trouble: Vec<&str> = TROUBLE.iter().copied().filter(|k| *k != "course_difference").collect();
    with.assert_no_alert(&trouble);
    without.engaged_at();
    let (work_with, work_without) =
        (rudder_work_deg_per_min(&with, from, to), rudder_work_deg_per_min(&without, from, to));
    let (xte_with, xte_without) = (with.rms_xte(from, to), without.rms_xte(from, to));
    println!(
        "waves, first leg {from:.0}-{to:.0} s: rudder Σ|Δδ| {work_with:.1} °/min with the wave filter, \
         {work_without:.1} °/min without; XTE rms {xte_with:.2} m with, {xte_without:.2} m without"
    );
    // Measured (15x, release): 52.7 against 103.6 °/min, XTE RMS 13.2 against
    // 75.1 m (a course_difference warning at 76 s with the filter). Without the filter the heading loop's derivative chases the
    // wave's rate into the rudder limits and the ship wanders; with it the
    // graph still swings 30-35 m off in the first two minutes, which the
    // controller engine's own closed loop (nodes/track-controller/engine/
    // tests/waves.rs: 2.4 m) does not: the filter's encounter period in
    // the graph settles at 11 s, not the 8.6 s the recorded heading has, for
    // the first minutes (the track controller's diagnostics show it).
    assert!(work_with < 0.6 * work_without, "the filter did not quiet the rudder: {work_with:.1} vs {work_without:.1}");
    assert!(xte_with < xte_without, "XTE grew with the filter: {xte_with:.2} vs {xte_without:.2} m");
}
