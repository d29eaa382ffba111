//! The traffic monitor on real DDS, with the deviation alarm keeping its
//! alerts and a shore post showing the traffic: the own ship on nav/cg and
//! two AIS targets on sensors/ais; the target list on traffic/targets, the
//! alerts on alarms/state, the counters on /diagnostics, the target and its
//! proposals in the post's plain view (binaries: traffic-monitor,
//! deviation-alarm, shore-post).
//!
//! The scene, laid out in the tangent plane at the own ship's first position
//! (46°N 31°E; x north, y east; every ship reports its course against its
//! own meridian, as AIS does), D_min = 1 nm, T_min = 12 min (the defaults):
//!
//! - own ship from the origin, 000° at 12 kn;
//! - CROSSER (272000001), from 2.0 nm N 2.5 nm E, 270° at 12 kn, crossing
//!   from starboard. Relative position r = (2.0, 2.5) nm, relative velocity
//!   w = (0, −12) − (12, 0) = (−12, −12) kn: r·w = −24 − 30 = −54 nm·kn,
//!   |w|² = 288 kn², TCPA = 54/288 h = 0.1875 h = 675 s from the start;
//!   r + w·TCPA = (2.0 − 2.25, 2.5 − 2.25) = (−0.25, 0.25) nm, CPA =
//!   0.25·√2 nm = 0.35355 nm = 654.78 m — she crosses the own ship's track
//!   0.5 nm astern (at 12.5 min the own ship is at 2.5 nm N, she at 2.0 nm N).
//!   654.78 m < D_min and 675 s < T_min: dangerous from the first tick; at a
//!   picture t s after the start the TCPA is 675 − t, the CPA unchanged.
//!   Range at the start √(2.0² + 2.5²) = 3.2016 nm, bearing
//!   atan(2.5/2.0) = 051.3°.
//! - SILENT (272000002), from 4 nm N 1 nm W, 090° at 6 kn: r = (4, −1),
//!   w = (−12, 6): TCPA = 54/180 h = 18 min, beyond T_min, not dangerous.
//!   She reports for the first 2 s and falls silent: with `lost_after_s`
//!   10 s she is lost ~10 s later, and, 4.1 nm off at 6 kn, inside the
//!   lost-target filter (6 nm, 1 kn): the warning `lost_target/272000002`.
//!
//! The engine's figures against these: CPA and range within 3 m, TCPA within
//! 1 s, bearing within 0.05° (the engine's flat approximations are below
//! 0.2 m at this range; the stamps of the picture and of the reports are the
//! publisher's clock, so no delay enters). The proposals are recomputed here
//! by brute force (see `least_distance`) and must open the CPA. Garbage
//! (AIS with a NaN latitude, a CgState with a NaN latitude) must be counted
//! on /diagnostics with the node still running and publishing.

use nalgebra::{Vector2, Vector3};
use std::time::{Duration, Instant};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::diagnostic_msgs::DiagnosticArray;
use usv_msgs::std_msgs::Header;
use usv_msgs::topics;
use usv_msgs::usv::{AisTarget, Alert, AlertList, CgState, TrafficPicture, TrafficTarget};
use usv_nav_tests::*;
use usv_navmath::frames::{course_speed_from_ne, ne_from_course_speed};
use usv_navmath::geodetic::{ned_to_ecef_rotation, offset_ned};
use usv_navmath::units::{KNOT_MPS, NMI_M};
use usv_navmath::{Ellipsoid, GeoPoint};

const CROSSER: u32 = 272_000_001;
const SILENT: u32 = 272_000_002;
const D_MIN_M: f64 = NMI_M;
/// SILENT's last report, seconds after the start.
const SILENT_UNTIL_S: f64 = 2.0;
const LOST_AFTER_S: f64 = 10.0;

/// A ship moving straight in the plane: position at the start [m] and velocity [m/s].
#[derive(Debug, Clone, Copy)]
struct Mover {
    p0: Vector2<f64>,
    v: Vector2<f64>,
}

impl Mover {
    /// From (north, east) [nm], on a course [deg] at a speed [kn].
    fn nm(n_nm: f64, e_nm: f64, course_deg: f64, speed_kn: f64) -> Mover {
        let (n, e) = ne_from_course_speed(course_deg.to_radians(), speed_kn * KNOT_MPS);
        Mover { p0: Vector2::new(n_nm * NMI_M, e_nm * NMI_M), v: Vector2::new(n, e) }
    }

    fn at(&self, s: f64) -> Vector2<f64> {
        self.p0 + self.v * s
    }
}

struct Scene {
    origin: GeoPoint,
    t0: Time,
}

impl Scene {
    fn s(&self, t: Time) -> f64 {
        t.seconds_since(self.t0)
    }

    fn geo(&self, p: Vector2<f64>) -> GeoPoint {
        let g = offset_ned(&Ellipsoid::WGS84, &self.origin, &Vector3::new(p.x, p.y, 0.0));
        GeoPoint::new(g.lat_rad, g.lon_rad, 0.0)
    }

    /// Course and speed a ship at `at` moving with the plane velocity `v` reports (against her own meridian).
    fn local_course_speed(&self, at: &GeoPoint, v: Vector2<f64>) -> (f64, f64) {
        let ecef = ned_to_ecef_rotation(&self.origin) * Vector3::new(v.x, v.y, 0.0);
        let local = ned_to_ecef_rotation(at).inverse() * ecef;
        course_speed_from_ne(local.x, local.y)
    }

    fn ais(&self, mmsi: u32, m: &Mover, now: Time) -> AisTarget {
        let pos = self.geo(m.at(self.s(now)));
        let (cog, sog) = self.local_course_speed(&pos, m.v);
        AisTarget {
            header: Header::new(now, ""),
            message_type: 1,
            mmsi,
            channel: "A".into(),
            position_valid: true,
            latitude_rad: pos.lat_rad,
            longitude_rad: pos.lon_rad,
            position_accuracy_high: true,
            speed_over_ground_valid: true,
            speed_over_ground_mps: sog,
            course_over_ground_valid: true,
            course_over_ground_rad: cog,
            heading_valid: true,
            heading_rad: cog,
            navigation_status: 0,
            ..AisTarget::default()
        }
    }

    fn cg(&self, m: &Mover, now: Time) -> CgState {
        let pos = self.geo(m.at(self.s(now)));
        let (cog, sog) = self.local_course_speed(&pos, m.v);
        CgState {
            header: Header::new(now, "cg"),
            latitude_rad: pos.lat_rad,
            longitude_rad: pos.lon_rad,
            fix_status: 0,
            heading_rad: cog,
            course_over_ground_rad: cog,
            speed_over_ground_mps: sog,
            velocity_valid: true,
            ..CgState::default()
        }
    }
}

/// Least distance over the next hour (and its time) of a target from `r0`
/// (relative to the own ship now, plane metres) moving with `vt`, the own
/// ship moving with `own_velocity(t)`; Euler steps of 0.1 s, the own ship on
/// its mid-step velocity. An independent check of the engine's proposals:
/// the course is taken to change at a constant rate over the turn time the
/// proposal states (the engine uses seed 003's two-phase turn, whose heading
/// runs slower at both ends and faster in between over the same time).
fn least_distance(r0: Vector2<f64>, vt: Vector2<f64>, own_velocity: impl Fn(f64) -> Vector2<f64>) -> (f64, f64) {
    let dt = 0.1;
    let mut own = Vector2::zeros();
    let mut best = (r0.norm(), 0.0);
    for i in 0..36_000 {
        let t = f64::from(i) * dt;
        own += own_velocity(t + 0.5 * dt) * dt;
        let d = (r0 + vt * (t + dt) - own).norm();
        if d < best.0 {
            best = (d, t + dt);
        }
    }
    best
}

fn velocity(course_rad: f64, speed_mps: f64) -> Vector2<f64> {
    let (n, e) = ne_from_course_speed(course_rad, speed_mps);
    Vector2::new(n, e)
}

/// The own ship's velocity for a course alteration starting now: the
/// course changes at a constant rate for `turn_s`, then holds.
fn turning(course_rad: f64, alteration_rad: f64, turn_s: f64, speed_mps: f64) -> impl Fn(f64) -> Vector2<f64> {
    move |t| velocity(course_rad + alteration_rad * (t / turn_s).min(1.0), speed_mps)
}

fn target(p: &TrafficPicture, mmsi: u32) -> Option<&TrafficTarget> {
    p.targets.iter().find(|t| t.mmsi == mmsi)
}

fn alert<'a>(lists: &'a [AlertList], id: &str) -> Option<&'a Alert> {
    lists.last().and_then(|l| l.alerts.iter().find(|a| a.id == id))
}

fn diag(arrays: &[DiagnosticArray], key: &str) -> Option<String> {
    diag_statuses(arrays, "traffic_monitor: traffic").last().and_then(|s| diag_value(s, key).map(str::to_owned))
}

#[test]
fn a_crossing_target_is_dangerous_with_proposals_a_silent_one_lost_and_garbage_counted() {
    let dir = test_dir("traffic_monitor_node");
    let domain = unique_domain();
    let tm_params = dir.join("traffic_monitor.yaml");
    std::fs::write(&tm_params, format!("traffic_monitor:\n  ros__parameters:\n    lost_after_s: {LOST_AFTER_S}\n"))
        .expect("params");
    // Re-sends 1 s apart; no "no plan" alert of the alarm's own (no planner here) to change the list meanwhile.
    let alarm_params = dir.join("deviation_alarm.yaml");
    std::fs::write(
        &alarm_params,
        "deviation_alarm:\n  ros__parameters:\n    republish_period_s: 1.0\n    startup_grace_s: 600.0\n",
    )
    .expect("params");
    let _alarm = NodeProcess::start(
        "deviation-alarm",
        &["--params-file", alarm_params.to_str().unwrap_or_default()],
        domain,
        &dir,
    );
    let mut monitor =
        NodeProcess::start("traffic-monitor", &["--params-file", tm_params.to_str().unwrap_or_default()], domain, &dir);
    // The operator's plain view, every second.
    let shore = NodeProcess::start("shore-post", &["--post-id", "traffic test post", "--plain", "1"], domain, &dir);
    let pictures = Listener::start(topics::TRAFFIC_TARGETS, domain, "/usv");
    let lists = Listener::start(topics::ALARMS_STATE, domain, "/usv");
    let diagnostics = Listener::start(topics::DIAGNOSTICS, domain, "/usv");
    let cg_pub = TestPublisher::start(topics::NAV_CG, domain, "/usv");
    let ais_pub = TestPublisher::start(topics::SENSORS_AIS, domain, "/usv");
    assert!(
        wait_until(Duration::from_secs(10), || cg_pub.subscription_count() > 0 && ais_pub.subscription_count() > 0),
        "the traffic monitor did not subscribe nav/cg and sensors/ais"
    );

    let scene = Scene { origin: GeoPoint::from_degrees(46.0, 31.0, 0.0), t0: usv_node::clock::now() };
    let own = Mover::nm(0.0, 0.0, 0.0, 12.0);
    let crosser = Mover::nm(2.0, 2.5, 270.0, 12.0);
    let silent = Mover::nm(4.0, -1.0, 90.0, 6.0);
    // The hand-worked figures of the module comment, in the plane.
    let w = (crosser.v - own.v) / KNOT_MPS;
    assert!((w - Vector2::new(-12.0, -12.0)).norm() < 1e-9);
    let hand_tcpa_s = 675.0;
    let hand_cpa_m = 0.25 * 2f64.sqrt() * NMI_M;
    assert!((hand_cpa_m - 654.78).abs() < 0.01);

    let start = Instant::now();
    let mut last_ais = f64::NEG_INFINITY;
    let mut garbage_at: Option<Time> = None;
    let shore_shows_lost = || shore.log_plain().contains(&format!("LOST   {SILENT}"));
    let done = |pics: &[TrafficPicture], lists: &[AlertList], diags: &[DiagnosticArray]| {
        let p = pics.last();
        p.and_then(|p| target(p, CROSSER)).is_some_and(|t| t.dangerous && t.advice_valid)
            && p.and_then(|p| target(p, SILENT)).is_some_and(|t| t.lost && t.lost_warning)
            && alert(lists, &format!("cpa/{CROSSER}")).is_some()
            && alert(lists, &format!("lost_target/{SILENT}")).is_some()
            && diag(diags, "rejected_bad_position").is_some_and(|v| v == "3")
            && shore_shows_lost()
    };
    while start.elapsed() < Duration::from_secs(30) {
        let now = usv_node::clock::now();
        let s = scene.s(now);
        cg_pub.publish(scene.cg(&own, now));
        if s - last_ais >= 1.0 {
            last_ais = s;
            ais_pub.publish(scene.ais(CROSSER, &crosser, now));
            if s < SILENT_UNTIL_S {
                ais_pub.publish(scene.ais(SILENT, &silent, now));
                // Static and voyage data (type 5) joined to CROSSER by MMSI.
                ais_pub.publish(AisTarget {
                    header: Header::new(now, ""),
                    message_type: 5,
                    mmsi: CROSSER,
                    static_valid: true,
                    name: "CROSSER".into(),
                    call_sign: "UTXX".into(),
                    ship_type: 70,
                    to_bow_m: 150,
                    to_stern_m: 32,
                    to_port_m: 14,
                    to_starboard_m: 14,
                    ..AisTarget::default()
                });
            }
        }
        if garbage_at.is_none() && s >= 3.0 {
            garbage_at = Some(now);
            for mmsi in [273_000_001, 273_000_002, 273_000_003] {
                let mut bad = scene.ais(mmsi, &crosser, now);
                bad.latitude_rad = f64::NAN;
                ais_pub.publish(bad);
            }
            let mut bad = scene.cg(&own, now);
            bad.latitude_rad = f64::NAN;
            cg_pub.publish(bad);
        }
        if done(&pictures.snapshot(), &lists.snapshot(), &diagnostics.snapshot()) {
            break;
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    let took = start.elapsed().as_secs_f64();
    let pics = pictures.snapshot();
    let alert_lists = lists.snapshot();
    let diags = diagnostics.snapshot();
    eprintln!("{} pictures, {} alert lists, {} diagnostics in {took:.1} s", pics.len(), alert_lists.len(), diags.len());
    assert!(
        done(&pics, &alert_lists, &diags),
        "not all seen in 30 s: last picture {:?}\nlast alert list {:?}\nlast diagnostics {:?}",
        pics.last(),
        alert_lists.last(),
        diag_statuses(&diags, "traffic_monitor: traffic").last()
    );
    for p in &pics {
        assert!(non_finite_fields(p).is_empty(), "non-finite fields {:?} in picture {}", non_finite_fields(p), p.seq);
    }

    // --- CPA/TCPA of the crossing target against the hand-worked figures.
    let p = pics.iter().rev().find(|p| target(p, CROSSER).is_some_and(|t| t.advice_valid)).expect("a picture");
    let at = scene.s(p.header.stamp);
    let t = target(p, CROSSER).expect("CROSSER");
    assert!(p.own_valid && p.velocity_source == TrafficPicture::VELOCITY_OVER_GROUND);
    assert_eq!((p.cpa_limit_m, p.tcpa_limit_s, p.tracked_count), (D_MIN_M, 720.0, 2));
    let r = crosser.at(at) - own.at(at);
    let bearing_deg = r.y.atan2(r.x).to_degrees();
    eprintln!(
        "picture {} at {at:.2} s: CPA {:.2} m (hand {hand_cpa_m:.2}), TCPA {:.2} s (hand {:.2}), range {:.2} m \
         (hand {:.2}), bearing {:.3}° (hand {bearing_deg:.3}°)",
        p.seq,
        t.cpa_m,
        t.tcpa_s,
        hand_tcpa_s - at,
        t.range_m,
        r.norm(),
        t.bearing_rad.to_degrees()
    );
    assert!(t.relative_valid && t.cpa_valid && t.dangerous && !t.lost);
    assert!((t.cpa_m - hand_cpa_m).abs() < 3.0, "CPA {} m, hand-worked {hand_cpa_m} m", t.cpa_m);
    assert!((t.tcpa_s - (hand_tcpa_s - at)).abs() < 1.0, "TCPA {} s, hand-worked {} s", t.tcpa_s, hand_tcpa_s - at);
    assert!((t.range_m - r.norm()).abs() < 3.0, "range {} m, expected {} m", t.range_m, r.norm());
    assert!((t.bearing_rad.to_degrees() - bearing_deg).abs() < 0.05, "bearing {}°", t.bearing_rad.to_degrees());
    assert_eq!((t.name.as_str(), t.call_sign.as_str(), t.length_m, t.beam_m), ("CROSSER", "UTXX", 182.0, 28.0));
    assert_eq!((t.ais_class, t.course_source), (TrafficTarget::CLASS_A, TrafficTarget::COURSE_OVER_GROUND));

    // --- The proposals: each opens the CPA to D_min, by the engine's own
    // account and by an independent recomputation.
    assert!(t.manoeuvre_needed && t.goal_m == D_MIN_M, "{t:?}");
    let v_own = own.v.norm();
    let own_course = own.v.y.atan2(own.v.x);
    let mut options = Vec::new();
    if t.starboard_valid {
        assert!(t.starboard_alteration_rad > 0.0 && t.starboard_turn_time_s > 0.0);
        options.push((
            "starboard",
            t.starboard_alteration_rad,
            t.starboard_course_rad,
            t.starboard_turn_time_s,
            t.starboard_cpa_m,
        ));
    }
    if t.port_valid {
        assert!(t.port_alteration_rad < 0.0 && t.port_turn_time_s > 0.0);
        options.push(("port", t.port_alteration_rad, t.port_course_rad, t.port_turn_time_s, t.port_cpa_m));
    }
    assert!(!options.is_empty(), "no course alteration proposed: {t:?}");
    for (side, alteration, course, turn_s, cpa_m) in options {
        let want_course = (own_course + alteration).rem_euclid(std::f64::consts::TAU);
        assert!((course - want_course).abs() < 1e-6, "{side}: new course {course} rad, not own course + alteration");
        assert!(cpa_m >= D_MIN_M, "{side}: the engine's CPA {cpa_m} m does not reach D_min");
        let (instant, _) = least_distance(r, crosser.v, |_| velocity(own_course + alteration, v_own));
        let (turned, when) = least_distance(r, crosser.v, turning(own_course, alteration, turn_s, v_own));
        let (standing, _) = least_distance(r, crosser.v, |_| own.v);
        eprintln!(
            "{side}: alter {:.2}° to {:.2}° (turn {turn_s:.0} s): engine CPA {cpa_m:.1} m; recomputed {turned:.1} m \
             at {when:.0} s with a constant-rate turn, {instant:.1} m turning at once; standing on {standing:.1} m",
            alteration.to_degrees(),
            course.to_degrees()
        );
        assert!((standing - t.cpa_m).abs() < 3.0, "the brute force does not reproduce the CPA standing on");
        // Turning at once opens it at least as much as the real turn does.
        assert!(instant >= D_MIN_M, "{side}: even turning at once the CPA is {instant} m");
        // The constant-rate turn runs ahead of the two-phase one early in the
        // turn and opens a little more (measured: +28 m to starboard, +16 m to
        // port); 50 m is well below the 1200 m the proposal opens.
        assert!(
            turned >= D_MIN_M - 10.0 && (turned - cpa_m).abs() < 50.0,
            "{side}: recomputed CPA {turned} m with the proposed course, engine {cpa_m} m"
        );
    }
    if t.reduced_speed_valid {
        let (v1, tc) = (t.reduced_speed_mps, t.reduced_speed_time_constant_s);
        assert!(v1 < v_own && tc == 180.0, "{t:?}");
        let slowing = |s: f64| velocity(own_course, v1 + (v_own - v1) * (-s / tc).exp());
        let (slowed, when) = least_distance(r, crosser.v, slowing);
        eprintln!(
            "speed: reduce to {:.2} kn: engine CPA {:.1} m; recomputed {slowed:.1} m at {when:.0} s",
            v1 / KNOT_MPS,
            t.reduced_speed_cpa_m
        );
        assert!(t.reduced_speed_cpa_m >= D_MIN_M);
        assert!((slowed - t.reduced_speed_cpa_m).abs() < 3.0 && slowed >= D_MIN_M - 3.0, "recomputed {slowed} m");
    }

    // --- The silent target: reported, then lost, dead-reckoned.
    assert!(
        pics.iter().any(|p| target(p, SILENT).is_some_and(|t| !t.lost)),
        "SILENT was never in a picture before she was lost"
    );
    let last = pics.last().expect("a picture");
    let s = target(last, SILENT).expect("SILENT");
    assert!(s.lost && s.lost_warning && !s.dangerous, "{s:?}");
    assert!(s.age_s > LOST_AFTER_S && s.age_s < LOST_AFTER_S + 5.0, "age {} s", s.age_s);
    let lost_at = pics.iter().find(|p| target(p, SILENT).is_some_and(|t| t.lost)).map(|p| scene.s(p.header.stamp));
    eprintln!("SILENT lost at {lost_at:?} s (last report before {SILENT_UNTIL_S} s, lost after {LOST_AFTER_S} s)");
    let dr = silent.at(scene.s(last.header.stamp)) - own.at(scene.s(last.header.stamp));
    assert!((s.range_m - dr.norm()).abs() < 5.0, "dead-reckoned range {} m, expected {} m", s.range_m, dr.norm());

    // --- In the deviation alarm's alert list with their priorities.
    let cpa = alert(&alert_lists, &format!("cpa/{CROSSER}")).expect("cpa alert");
    assert_eq!(
        (cpa.kind, cpa.priority, cpa.base_priority),
        (Alert::KIND_DANGEROUS_TARGET, Alert::PRIORITY_ALARM, Alert::PRIORITY_ALARM)
    );
    assert_eq!(cpa.state, Alert::STATE_ACTIVE_UNACKNOWLEDGED);
    assert_eq!(cpa.limit, D_MIN_M);
    assert!((cpa.value - hand_cpa_m).abs() < 3.0, "alert value {} m", cpa.value);
    assert!(cpa.text.contains("CROSSER"), "{}", cpa.text);
    let lost = alert(&alert_lists, &format!("lost_target/{SILENT}")).expect("lost-target alert");
    assert_eq!((lost.kind, lost.priority), (Alert::KIND_LOST_TARGET, Alert::PRIORITY_WARNING));
    assert_eq!(lost.state, Alert::STATE_ACTIVE_UNACKNOWLEDGED);

    // --- On the operator's screen (shore-post --plain): the target, its
    // CPA in nm and cables, TCPA in min:s, and the proposals in words.
    let plain = shore.log_plain();
    let line = plain.lines().rev().find(|l| l.contains("DANGER CROSSER (272000001)")).expect("CROSSER on the post");
    eprintln!("shore post: {line}");
    assert!(line.contains("CPA 0.35 nm (3.5 cb) in 11:") || line.contains("CPA 0.35 nm (3.5 cb) in 10:"), "{line}");
    // The post rounds to the safe side: the alteration up to a whole degree,
    // the new course away from the old one, the speed down to 0.1 kn.
    let words = |side: &str, alteration_rad: f64, course_rad: f64| {
        let whole = alteration_rad.abs().to_degrees().ceil();
        let course = course_rad.to_degrees();
        let course = if alteration_rad >= 0.0 { course.ceil() } else { course.floor() }.rem_euclid(360.0);
        format!("alter {whole:.0}° to {side} → {course:03.0}° opens CPA to 1.00 nm")
    };
    if t.starboard_valid {
        let w = words("starboard", t.starboard_alteration_rad, t.starboard_course_rad);
        assert!(line.contains(&format!(" — proposal: {w}")), "{line}\nlacks {w}");
    }
    if t.port_valid {
        let w = words("port", t.port_alteration_rad, t.port_course_rad);
        assert!(line.contains(&w), "{line}\nlacks {w}");
    }
    if t.reduced_speed_valid {
        let w =
            format!("reduce to {:.1} kn opens CPA to 1.00 nm", (t.reduced_speed_mps / KNOT_MPS * 10.0).floor() / 10.0);
        assert!(line.contains(&w), "{line}\nlacks {w}");
    }
    assert!(plain.contains("proposals are advice, nothing is sent"));

    // --- Garbage counted, and the node still at work after it.
    assert_eq!(diag(&diags, "rejected_bad_position").as_deref(), Some("3"));
    assert!(diag(&diags, "own_ship_rejected").is_some_and(|v| v.parse::<u64>().is_ok_and(|n| n >= 1)));
    assert_eq!(diag(&diags, "own_ship_velocity").as_deref(), Some("over_ground"));
    assert_eq!(diag(&diags, "targets").as_deref(), Some("2"));
    let garbage_at = garbage_at.expect("garbage sent");
    assert!(last.header.stamp > garbage_at, "no picture after the garbage");
    assert!(monitor.alive(), "the traffic monitor died:\n{}", monitor.log_text());
}
