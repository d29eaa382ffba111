//! How flat the flat approximation is: ranges at 20 nm against the
//! ellipsoid, and a CPA against ships that hold their course over ground on
//! the ellipsoid (rhumb lines, as a gyro-steered ship does), at 60° N.

mod common;

use common::*;
use traffic_monitor_engine::{Engine, Input, Params};
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{AisTarget, CgState};
use usv_navmath::geodetic::geodetic_to_ecef;
use usv_navmath::rhumb::rhumb_direct;
use usv_navmath::{Ellipsoid, GeoPoint};

const W: Ellipsoid = Ellipsoid::WGS84;

fn own_at(p: GeoPoint, course_deg: f64, kn: f64, s: f64) -> CgState {
    CgState {
        header: Header::new(t(s), "cg"),
        latitude_rad: p.lat_rad,
        longitude_rad: p.lon_rad,
        heading_rad: course_deg.to_radians(),
        course_over_ground_rad: course_deg.to_radians(),
        speed_over_ground_mps: kn * KN,
        velocity_valid: true,
        ..CgState::default()
    }
}

fn target_at(mmsi: u32, p: GeoPoint, course_deg: f64, kn: f64, s: f64) -> AisTarget {
    AisTarget {
        header: Header::new(t(s), ""),
        message_type: 1,
        mmsi,
        position_valid: true,
        latitude_rad: p.lat_rad,
        longitude_rad: p.lon_rad,
        speed_over_ground_valid: true,
        speed_over_ground_mps: kn * KN,
        course_over_ground_valid: true,
        course_over_ground_rad: course_deg.to_radians(),
        ..AisTarget::default()
    }
}

#[test]
fn range_at_20_nm_within_a_hundredth_of_a_percent() {
    // The tangent-plane range is the horizontal part of the chord: short of
    // the distance on the ellipsoid by ≈ (d/R)²/8 + d²/(24R²)·…, 4e-6 at
    // 20 nm; the rhumb distance differs from the geodesic by < 1e-5 there.
    let own = GeoPoint::from_degrees(60.0, 5.0, 0.0);
    let mut e = Engine::new(Params::default()).expect("valid");
    e.step(Input::OwnShip(Box::new(own_at(own, 0.0, 10.0, 0.0))), t(0.0));
    for k in 0..16u32 {
        let course = f64::from(k) * 22.5;
        let p = rhumb_direct(&W, &own, course.to_radians(), 20.0 * NM).expect("direct");
        e.step(Input::Ais(Box::new(target_at(100 + k, p, 0.0, 0.0, 0.0))), t(0.0));
    }
    let out = e.step(Input::Tick, t(0.0));
    for k in 0..16u32 {
        let r = target(&out, 100 + k).and_then(|x| x.relative).expect("relative");
        let rel = (r.range_m - 20.0 * NM).abs() / (20.0 * NM);
        assert!(rel < 1e-4, "course {}°: range {} m, relative error {rel:e}", f64::from(k) * 22.5, r.range_m);
    }
}

#[test]
fn cpa_against_rhumb_line_motion_on_the_ellipsoid() {
    // 60° N. Own ship north at 20 kn (a meridian: also a great circle);
    // target west at 20 kn along a parallel (a rhumb line, not a great
    // circle), placed so that at 12 min it is 0.5 nm south of the own ship:
    // r(720 s) = (−926, 0) m, w = (−20, −20) kn, so the CPA is
    // 926·sin 45° = 654.8 m, 926·cos 45°/|w| = 45 s earlier (675 s). The engine extrapolates the
    // target's COG as a straight line in the own ship's plane; the parallel
    // curves away from it by s²·tan φ/(2R) = 7408²·1.73/(2·6.38e6) = 7.5 m
    // over the 4 nm run. The reference: both ships stepped along their
    // rhumb lines on the ellipsoid, distance by the ECEF chord (within 5 cm
    // of the arc at these ranges), minimum over 0.5 s steps.
    let own0 = GeoPoint::from_degrees(60.0, 5.0, 0.0);
    let meet = rhumb_direct(&W, &own0, 0.0, 20.0 * KN * 720.0).expect("direct");
    let cross = rhumb_direct(&W, &meet, std::f64::consts::PI, 0.5 * NM).expect("direct");
    let tg0 = rhumb_direct(&W, &cross, std::f64::consts::FRAC_PI_2, 20.0 * KN * 720.0).expect("direct");
    let mut e = Engine::new(Params::default()).expect("valid");
    e.step(Input::OwnShip(Box::new(own_at(own0, 0.0, 20.0, 0.0))), t(0.0));
    e.step(Input::Ais(Box::new(target_at(9, tg0, 270.0, 20.0, 0.0))), t(0.0));
    let out = e.step(Input::Tick, t(0.0));
    let cpa = target(&out, 9).and_then(|x| x.relative).expect("relative").cpa;
    let (mut best, mut when) = (f64::INFINITY, 0.0);
    for i in 0..=4000 {
        let s = f64::from(i) * 0.5;
        let o = rhumb_direct(&W, &own0, 0.0, 20.0 * KN * s).expect("own");
        let p = rhumb_direct(&W, &tg0, 1.5 * std::f64::consts::PI, 20.0 * KN * s).expect("target");
        let d = (geodetic_to_ecef(&W, &p) - geodetic_to_ecef(&W, &o)).norm();
        if d < best {
            (best, when) = (d, s);
        }
    }
    println!(
        "engine CPA {:.1} m at {:.1} s; on the ellipsoid {best:.1} m at {when:.1} s",
        cpa.distance_m,
        cpa.time_s.unwrap()
    );
    assert!((cpa.distance_m - best).abs() < 15.0, "engine {} m, ellipsoid {best} m", cpa.distance_m);
    assert!((cpa.time_s.unwrap() - when).abs() < 5.0);
}
