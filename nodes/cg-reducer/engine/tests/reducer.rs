//! The reducer against hand values and kinematics.

use cg_reducer_engine::{CgReducer, CgReducerConfig, FixRejection, Input, NamedPoint, Output};
use nalgebra::Vector3;
use std::f64::consts::{FRAC_PI_2, PI};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::diagnostic_msgs::DiagnosticStatus;
use usv_msgs::sensor_msgs::{NavSatFix, NavSatStatus};
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{CgState, GnssVelocity, Heading};
use usv_navmath::angle::angle_diff;
use usv_navmath::frames::lever_arm_ned;
use usv_navmath::geodetic::{ned_between, offset_ned};
use usv_navmath::{Ellipsoid, GeoPoint};

const T0_NS: i64 = 1_765_000_000_000_000_000;
const W: Ellipsoid = Ellipsoid::WGS84;

/// Stamps in whole nanoseconds after T0 (T0 + s in f64 would round to 0.2 µs).
fn t(s: f64) -> Time {
    Time::from_nanos(T0_NS + (s * 1e9).round() as i64)
}

fn fix_at(s: f64, p: &GeoPoint) -> NavSatFix {
    NavSatFix {
        header: Header::new(t(s), "gnss"),
        status: NavSatStatus { status: NavSatStatus::STATUS_GBAS_FIX, service: NavSatStatus::SERVICE_GPS },
        latitude: p.lat_rad.to_degrees(),
        longitude: p.lon_rad.to_degrees(),
        altitude: p.alt_m,
        position_covariance: [0.01, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.04],
        position_covariance_type: NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN,
    }
}

fn heading_at(s: f64, heading_deg: f64, rot_degps: Option<f64>) -> Heading {
    Heading {
        header: Header::new(t(s), "base_link"),
        heading_rad: heading_deg.to_radians(),
        raw_heading_rad: heading_deg.to_radians(),
        rate_of_turn_radps: rot_degps.unwrap_or(0.0).to_radians(),
        rate_of_turn_valid: rot_degps.is_some(),
        ..Heading::default()
    }
}

fn velocity_at(s: f64, north: f64, east: f64) -> GnssVelocity {
    let (cog, sog) = usv_navmath::frames::course_speed_from_ne(north, east);
    GnssVelocity {
        header: Header::new(t(s), "gnss"),
        course_over_ground_rad: cog,
        speed_over_ground_mps: sog,
        velocity_north_mps: north,
        velocity_east_mps: east,
        ..GnssVelocity::default()
    }
}

/// Antenna 60 m aft, 4 m to starboard and 30 m above the CG.
fn config() -> CgReducerConfig {
    CgReducerConfig {
        antenna_position_m: [-60.0, 4.0, -30.0],
        hull_points: vec![
            NamedPoint { name: "bow".into(), position_m: [100.0, 0.0, 0.0] },
            NamedPoint { name: "stern".into(), position_m: [-90.0, 0.0, 0.0] },
        ],
        ..CgReducerConfig::default()
    }
}

fn reducer() -> CgReducer {
    match CgReducer::new(config()) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

/// The CgState and CgFix of one step's output.
fn outputs(out: &[Output]) -> (CgState, NavSatFix) {
    match out {
        [Output::Cg(s), Output::CgFix(f)] => (s.clone(), f.clone()),
        other => panic!("expected Cg and CgFix, got {other:?}"),
    }
}

fn cg_point(s: &CgState) -> GeoPoint {
    GeoPoint::new(s.latitude_rad, s.longitude_rad, s.altitude_m)
}

/// (heading °, CG north of the antenna m, CG east of the antenna m), by hand.
const HAND: [(f64, f64, f64); 4] = [(0.0, 60.0, -4.0), (90.0, 4.0, 60.0), (180.0, -60.0, 4.0), (270.0, -4.0, -60.0)];

#[test]
fn lever_arm_reduction_at_cardinal_headings_both_hemispheres() {
    let antennas = [
        GeoPoint::new(46.3155f64.to_radians(), 30.693f64.to_radians(), 35.0),
        GeoPoint::new(f64::to_radians(-33.9), 18.43f64.to_radians(), 35.0),
        GeoPoint::new(f64::to_radians(-71.5), f64::to_radians(-179.9999), 35.0),
    ];
    for antenna in &antennas {
        for (heading_deg, north, east) in HAND {
            let mut r = reducer();
            assert!(r.step(Input::Heading(heading_at(0.0, heading_deg, None)), t(0.0)).is_empty());
            let (s, f) = outputs(&r.step(Input::Fix(fix_at(0.0, antenna)), t(0.05)));
            let cg = cg_point(&s);
            let d = ned_between(&W, antenna, &cg);
            // Horizontal to 1 mm; the CG is 30 m below the antenna.
            assert!((d.x - north).abs() < 1e-3 && (d.y - east).abs() < 1e-3, "{heading_deg} {antenna:?}: {d:?}");
            assert!((d.z - 30.0).abs() < 1e-3, "{d:?}");
            assert!((s.altitude_m - 5.0).abs() < 1e-3, "{}", s.altitude_m);
            // methods.md §1 done right: φ += dN/M, λ += dE/(N cos φ), to 1 mm.
            let m = W.meridian_radius(antenna.lat_rad);
            let n = W.prime_vertical_radius(antenna.lat_rad);
            let lat = antenna.lat_rad + north / m;
            let lon = antenna.lon_rad + east / (n * antenna.lat_rad.cos());
            assert!((s.latitude_rad - lat).abs() * m < 1e-3);
            assert!(angle_diff(s.longitude_rad, lon).abs() * n * lat.cos() < 1e-3);
            // The same point as NavSatFix in degrees, frame "cg".
            assert_eq!(f.header.frame_id, "cg");
            assert_eq!(s.header.frame_id, "cg");
            assert_eq!(f.header.stamp, t(0.0));
            assert!((f.latitude - s.latitude_rad.to_degrees()).abs() < 1e-12);
            assert!((f.longitude - s.longitude_rad.to_degrees()).abs() < 1e-12);
            assert_eq!(f.status, fix_at(0.0, antenna).status);
            assert_eq!(s.fix_status, NavSatStatus::STATUS_GBAS_FIX);
            assert!((s.heading_rad - heading_deg.to_radians()).abs() < 1e-15);
            assert_eq!(s.heading_age_s, 0.0);
            // Hull points from the CG: bow 100 m ahead, stern 90 m astern.
            let bow = &s.hull_points[0];
            assert_eq!(bow.name, "bow");
            let bow_ned = ned_between(&W, &cg, &GeoPoint::new(bow.latitude_rad, bow.longitude_rad, bow.altitude_m));
            let ahead = lever_arm_ned(heading_deg.to_radians(), &Vector3::new(100.0, 0.0, 0.0));
            assert!((bow_ned - ahead).norm() < 1e-6, "{bow_ned:?} vs {ahead:?}");
            let stern = &s.hull_points[1];
            let stern_ned =
                ned_between(&W, &cg, &GeoPoint::new(stern.latitude_rad, stern.longitude_rad, stern.altitude_m));
            assert!((stern_ned + ahead * 0.9).norm() < 1e-6);
            assert_eq!(stern.offset_body_m, [-90.0, 0.0, 0.0]);
        }
    }
}

#[test]
fn interpolates_across_north_the_short_way() {
    let mut r = reducer();
    let antenna = GeoPoint::from_degrees(60.0, 5.0, 30.0);
    r.step(Input::Heading(heading_at(0.0, 359.0, None)), t(0.0));
    r.step(Input::Heading(heading_at(0.2, 1.0, None)), t(0.2));
    let (s, _) = outputs(&r.step(Input::Fix(fix_at(0.1, &antenna)), t(0.25)));
    // Half way from 359° to 1° is 0°, not 180°.
    assert!(angle_diff(s.heading_rad, 0.0).abs() < 1e-12, "{}", s.heading_rad.to_degrees());
    assert!((s.heading_age_s - 0.1).abs() < 1e-9);
    let d = ned_between(&W, &antenna, &cg_point(&s));
    assert!((d.x - 60.0).abs() < 1e-3 && (d.y + 4.0).abs() < 1e-3, "{d:?}");
    // A quarter of the way: 359.5°.
    let (s, _) = outputs(&r.step(Input::Fix(fix_at(0.05, &antenna)), t(0.25)));
    assert!(angle_diff(s.heading_rad, 359.5f64.to_radians()).abs() < 1e-12);
    assert!(s.heading_rad >= 0.0 && s.heading_rad < 2.0 * PI);
}

#[test]
fn out_of_order_and_duplicate_headings() {
    let mut r = reducer();
    let antenna = GeoPoint::from_degrees(10.0, 10.0, 0.0);
    r.step(Input::Heading(heading_at(0.2, 30.0, None)), t(0.3));
    r.step(Input::Heading(heading_at(0.0, 10.0, None)), t(0.3));
    // Same stamp again: the newer message wins.
    r.step(Input::Heading(heading_at(0.2, 20.0, None)), t(0.3));
    let (s, _) = outputs(&r.step(Input::Fix(fix_at(0.1, &antenna)), t(0.3)));
    assert!((s.heading_rad.to_degrees() - 15.0).abs() < 1e-9, "{}", s.heading_rad.to_degrees());
    let h = r.health(t(0.3));
    assert_eq!(h.counters.headings_in, 3);
    assert_eq!(h.counters.headings_duplicate, 1);
    assert!(h.last_heading_age_s.is_some_and(|a| (a - 0.1).abs() < 1e-9));
}

#[test]
fn stale_heading_gives_no_output_and_is_counted() {
    let mut r = reducer();
    let antenna = GeoPoint::from_degrees(10.0, 10.0, 0.0);
    r.step(Input::Heading(heading_at(0.0, 45.0, Some(1.0))), t(0.0));
    // 1.5 s after the only heading: beyond max_heading_age_s = 1 s.
    assert!(r.step(Input::Fix(fix_at(1.5, &antenna)), t(1.5)).is_empty());
    // Bracketed by headings 1.5 s away on both sides: still too old.
    r.step(Input::Heading(heading_at(3.0, 47.0, Some(1.0))), t(3.0));
    assert!(r.step(Input::Fix(fix_at(1.5, &antenna)), t(3.0)).is_empty());
    // Before the first heading by more than the limit.
    assert!(r.step(Input::Fix(fix_at(-1.2, &antenna)), t(3.0)).is_empty());
    let h = r.health(t(3.0));
    assert_eq!(h.counters.fixes_in, 3);
    assert_eq!(h.counters.dropped_no_fresh_heading, 3);
    assert_eq!(h.counters.published, 0);
    assert_eq!(h.last_rejection, Some(FixRejection::NoFreshHeading));
    assert_eq!(h.level(), DiagnosticStatus::ERROR);
    assert!(h.message().contains("no_fresh_heading"), "{}", h.message());
    // Exactly at the limit is accepted, extrapolated by the rate of turn.
    let (s, _) = outputs(&r.step(Input::Fix(fix_at(4.0, &antenna)), t(4.0)));
    assert!((s.heading_rad.to_degrees() - 48.0).abs() < 1e-9, "{}", s.heading_rad.to_degrees());
    assert!((s.heading_age_s - 1.0).abs() < 1e-9);
}

#[test]
fn nearest_heading_is_extrapolated_by_its_rate_of_turn_only_when_valid() {
    let antenna = GeoPoint::from_degrees(-10.0, -10.0, 0.0);
    let mut r = reducer();
    r.step(Input::Heading(heading_at(0.0, 359.0, Some(4.0))), t(0.0));
    let (s, _) = outputs(&r.step(Input::Fix(fix_at(0.5, &antenna)), t(0.5)));
    assert!(angle_diff(s.heading_rad, 1f64.to_radians()).abs() < 1e-12);
    assert!(s.rate_of_turn_valid && (s.rate_of_turn_radps - 4f64.to_radians()).abs() < 1e-15);
    // Before the sample: extrapolated backwards.
    let (s, _) = outputs(&r.step(Input::Fix(fix_at(-0.25, &antenna)), t(0.5)));
    assert!(angle_diff(s.heading_rad, 358f64.to_radians()).abs() < 1e-12);
    let mut r = reducer();
    r.step(Input::Heading(heading_at(0.0, 359.0, None)), t(0.0));
    let (s, _) = outputs(&r.step(Input::Fix(fix_at(0.5, &antenna)), t(0.5)));
    assert!(angle_diff(s.heading_rad, 359f64.to_radians()).abs() < 1e-12);
    assert!(!s.rate_of_turn_valid && s.rate_of_turn_radps == 0.0);
}

/// A steady starboard turn: the CG runs on a circle of radius R at speed V
/// with heading tangent to it. The antenna's track and velocity are built
/// from that by rigid-body kinematics; the reducer must recover the circle
/// and the CG's speed, although the antenna (60 m aft, 4 m to starboard)
/// moves faster and on a different course.
#[test]
fn steady_turn_gives_the_cg_speed_and_circle() {
    let centre = GeoPoint::from_degrees(-35.0, 150.0, 0.0);
    let radius_m = 400.0;
    let speed_mps = 6.0;
    let omega = speed_mps / radius_m; // rad/s, to starboard
    let mut r = reducer();
    let arm_body = Vector3::new(-60.0, 4.0, -30.0);
    let mut max_radius_err = 0.0f64;
    let (mut antenna_sog, mut antenna_drift) = (0.0, 0.0);
    for k in 0..200 {
        let s = f64::from(k) * 0.1;
        let bearing = 0.3 + omega * s; // from the centre, clockwise
        let heading = bearing + FRAC_PI_2;
        let cg_ned = Vector3::new(radius_m * bearing.cos(), radius_m * bearing.sin(), 0.0);
        let v_cg = Vector3::new(-speed_mps * bearing.sin(), speed_mps * bearing.cos(), 0.0);
        let arm_ned = lever_arm_ned(heading, &arm_body);
        // The lever arm is level at the ship, not at the centre 400 m away
        // (whose vertical is 6e-5 rad off: 2 mm on a 30 m mast).
        let antenna = offset_ned(&W, &offset_ned(&W, &centre, &cg_ned), &arm_ned);
        // v_ant = v_cg + ω × r, ω = (0, 0, omega) in NED.
        let v_ant = v_cg + Vector3::new(0.0, 0.0, omega).cross(&arm_ned);
        antenna_sog = v_ant.xy().norm();
        antenna_drift = angle_diff(v_ant.y.atan2(v_ant.x), heading);
        r.step(Input::Heading(heading_at(s, heading.to_degrees().rem_euclid(360.0), Some(omega.to_degrees()))), t(s));
        r.step(Input::Velocity(velocity_at(s, v_ant.x, v_ant.y)), t(s));
        let (state, _) = outputs(&r.step(Input::Fix(fix_at(s, &antenna)), t(s)));
        let d = ned_between(&W, &centre, &cg_point(&state));
        max_radius_err = max_radius_err.max((d.xy().norm() - radius_m).abs());
        assert!((state.speed_over_ground_mps - speed_mps).abs() < 1e-6, "{}: {}", s, state.speed_over_ground_mps);
        assert!(angle_diff(state.course_over_ground_rad, heading).abs() < 1e-6);
        assert!(state.drift_angle_rad.abs() < 1e-6);
        assert!(state.velocity_valid);
    }
    assert!(max_radius_err < 1e-3, "{max_radius_err}");
    // The antenna is 60 m aft: in the turn its stern swings out at ω·60 m =
    // 0.9 m/s, so its course is 8.6° off the heading (speed 6.008 m/s) where
    // the CG's is on it.
    assert!((antenna_drift.to_degrees() + 8.6).abs() < 0.05, "{}", antenna_drift.to_degrees());
    assert!((antenna_sog - 6.008).abs() < 1e-3, "{antenna_sog}");
    assert_eq!(r.health(t(20.0)).counters.published_without_rate_of_turn, 0);

    // Without a valid rate of turn the antenna's velocity is all there is.
    let mut r = reducer();
    let heading = 0.3 + FRAC_PI_2;
    let v_cg = Vector3::new(-speed_mps * 0.3f64.sin(), speed_mps * 0.3f64.cos(), 0.0);
    let v_ant = v_cg + Vector3::new(0.0, 0.0, omega).cross(&lever_arm_ned(heading, &arm_body));
    r.step(Input::Heading(heading_at(0.0, heading.to_degrees(), None)), t(0.0));
    r.step(Input::Velocity(velocity_at(0.0, v_ant.x, v_ant.y)), t(0.0));
    let (state, _) = outputs(&r.step(Input::Fix(fix_at(0.0, &centre)), t(0.0)));
    assert!((state.speed_over_ground_mps - v_ant.xy().norm()).abs() < 1e-9);
    assert_eq!(r.health(t(0.0)).counters.published_without_rate_of_turn, 1);
    assert_eq!(r.health(t(0.0)).level(), DiagnosticStatus::WARN);
}

#[test]
fn velocity_too_old_is_not_used() {
    let mut r = reducer();
    let antenna = GeoPoint::from_degrees(0.0, 0.0, 0.0);
    r.step(Input::Velocity(velocity_at(0.0, 3.0, 0.0)), t(0.0));
    r.step(Input::Heading(heading_at(2.0, 0.0, Some(0.0))), t(2.0));
    let (s, _) = outputs(&r.step(Input::Fix(fix_at(2.0, &antenna)), t(2.0)));
    assert!(!s.velocity_valid);
    assert_eq!((s.speed_over_ground_mps, s.course_over_ground_rad, s.drift_angle_rad), (0.0, 0.0, 0.0));
    let h = r.health(t(2.0));
    assert_eq!(h.counters.published_without_velocity, 1);
    assert_eq!(h.level(), DiagnosticStatus::WARN);
    // A fresh one with a set to starboard: drift angle positive.
    r.step(Input::Velocity(velocity_at(2.5, 3.0, 0.3)), t(2.5));
    let (s, _) = outputs(&r.step(Input::Fix(fix_at(2.5, &antenna)), t(2.5)));
    assert!(s.velocity_valid && s.drift_angle_rad > 0.0);
    assert!((s.drift_angle_rad - 0.1f64.atan()).abs() < 1e-12);
    assert_eq!(r.health(t(2.5)).level(), DiagnosticStatus::OK);
}

#[test]
fn covariance_includes_the_heading_term() {
    let mut r = reducer();
    let antenna = GeoPoint::from_degrees(50.0, 0.0, 0.0);
    r.step(Input::Heading(heading_at(0.0, 0.0, Some(0.0))), t(0.0));
    let (s, f) = outputs(&r.step(Input::Fix(fix_at(0.0, &antenna)), t(0.0)));
    // CG 60 m north and 4 m west of the antenna: j = (l_n, −l_e) = (60, 4) in ENU.
    let s2 = 0.5f64.to_radians().powi(2);
    let expect = [0.01 + s2 * 3600.0, s2 * 240.0, 0.0, s2 * 240.0, 0.01 + s2 * 16.0, 0.0, 0.0, 0.0, 0.04];
    for (got, want) in s.position_covariance.iter().zip(expect) {
        assert!((got - want).abs() < 1e-12, "{:?}", s.position_covariance);
    }
    assert_eq!(s.position_covariance_type, NavSatFix::COVARIANCE_TYPE_KNOWN);
    assert_eq!(f.position_covariance, s.position_covariance);
}

#[test]
fn bad_fixes_are_rejected_and_counted() {
    let mut r = reducer();
    let good = GeoPoint::from_degrees(10.0, 10.0, 0.0);
    r.step(Input::Heading(heading_at(0.0, 0.0, None)), t(0.0));
    let mut no_fix = fix_at(0.0, &good);
    no_fix.status.status = NavSatStatus::STATUS_NO_FIX;
    let mut unknown = fix_at(0.0, &good);
    unknown.status.status = NavSatStatus::STATUS_UNKNOWN;
    let mut nan_lat = fix_at(0.0, &good);
    nan_lat.latitude = f64::NAN;
    let mut inf_alt = fix_at(0.0, &good);
    inf_alt.altitude = f64::INFINITY;
    let mut nan_cov = fix_at(0.0, &good);
    nan_cov.position_covariance[4] = f64::NAN;
    let mut lat_95 = fix_at(0.0, &good);
    lat_95.latitude = 95.0;
    let mut lon_200 = fix_at(0.0, &good);
    lon_200.longitude = -200.0;
    for f in [no_fix, unknown, nan_lat, inf_alt, nan_cov, lat_95, lon_200] {
        assert!(r.step(Input::Fix(f.clone()), t(0.1)).is_empty(), "{f:?}");
    }
    // Headings and velocities with non-finite values are ignored.
    r.step(Input::Heading(heading_at(0.05, f64::NAN, None)), t(0.1));
    let mut v = velocity_at(0.05, 1.0, 0.0);
    v.velocity_north_mps = f64::NAN;
    r.step(Input::Velocity(v), t(0.1));
    let mut v = velocity_at(0.05, f64::NAN, 1.0);
    v.course_over_ground_rad = f64::NAN;
    r.step(Input::Velocity(v), t(0.1));
    r.step(Input::Velocity(velocity_at(0.05, 300.0, 0.0)), t(0.1));
    let c = r.health(t(0.1)).counters;
    assert_eq!(
        (c.fixes_in, c.rejected_no_fix, c.rejected_non_finite, c.rejected_out_of_range, c.published),
        (7, 2, 3, 2, 0)
    );
    assert_eq!((c.headings_rejected, c.velocities_in, c.velocities_rejected), (1, 3, 2));
    // A NaN north/east with a good COG/SOG falls back to COG/SOG.
    let (s, _) = outputs(&r.step(Input::Fix(fix_at(0.05, &good)), t(0.1)));
    assert!(s.velocity_valid && (s.speed_over_ground_mps - 1.0).abs() < 1e-12, "{s:?}");
}

#[test]
fn seq_counts_publications_and_health_reports() {
    let mut r = reducer();
    let antenna = GeoPoint::from_degrees(10.0, 10.0, 0.0);
    assert_eq!(r.health(t(0.0)).level(), DiagnosticStatus::STALE);
    r.step(Input::Heading(heading_at(0.0, 0.0, Some(0.0))), t(0.0));
    r.step(Input::Velocity(velocity_at(0.0, 1.0, 0.0)), t(0.0));
    for k in 0..3 {
        let (s, _) = outputs(&r.step(Input::Fix(fix_at(0.1, &antenna)), t(0.1)));
        assert_eq!(s.seq, k);
    }
    let h = r.health(t(0.5));
    assert_eq!(h.counters.published, 3);
    assert!(h.heading_fresh);
    let status = h.to_diagnostic_status("cg_reducer", "gnss0");
    assert_eq!(status.level, DiagnosticStatus::OK);
    assert!(status.values.iter().any(|kv| kv.key == "published" && kv.value == "3"));
    assert!(status.values.iter().any(|kv| kv.key == "last_heading_age_s" && kv.value == "0.500"));
    // Ten seconds of silence: stale.
    let h = r.health(t(10.0));
    assert!(!h.heading_fresh);
    assert_eq!(h.level(), DiagnosticStatus::STALE);
}

#[test]
fn invalid_config_is_refused() {
    let mut c = config();
    c.max_heading_age_s = -1.0;
    assert!(CgReducer::new(c).is_err_and(|e| e.0.iter().any(|e| e.field == "max_heading_age_s")));
}
