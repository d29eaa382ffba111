//! Helpers shared by the tests: a flat scene in the tangent plane of an
//! origin (targets and own ship placed and moved in metres north/east),
//! converted to the geodetic positions and local courses that AIS and
//! `nav/cg` carry, and message builders.
#![allow(dead_code)]

use nalgebra::{Vector2, Vector3};
use traffic_monitor_engine::{Advice, Output, Picture, TargetReport};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{AisTarget, AlertCondition, CgState};
use usv_navmath::frames::{course_speed_from_ne, ne_from_course_speed};
use usv_navmath::geodetic::{ned_to_ecef_rotation, offset_ned};
use usv_navmath::units::{KNOT_MPS, NMI_M};
use usv_navmath::{Ellipsoid, GeoPoint};

pub const KN: f64 = KNOT_MPS;
pub const NM: f64 = NMI_M;

/// Test time `s` seconds after an epoch, exact to the nanosecond (whole
/// nanoseconds from an integer epoch, so that ages on the boundaries are exact).
pub fn t(s: f64) -> Time {
    Time::from_nanos(1_700_000_000_000_000_000 + (s * 1e9).round() as i64)
}

/// Straight motion in the tangent plane at `origin`: x north, y east [m].
#[derive(Debug, Clone, Copy)]
pub struct Plane {
    pub origin: GeoPoint,
}

impl Plane {
    pub fn at_deg(lat_deg: f64, lon_deg: f64) -> Plane {
        Plane { origin: GeoPoint::from_degrees(lat_deg, lon_deg, 0.0) }
    }

    pub fn geo(&self, p: Vector2<f64>) -> GeoPoint {
        let g = offset_ned(&Ellipsoid::WGS84, &self.origin, &Vector3::new(p.x, p.y, 0.0));
        GeoPoint::new(g.lat_rad, g.lon_rad, 0.0)
    }

    /// Course [rad] (clockwise from the local north at `at`) and speed of a
    /// plane velocity `v`: what the ship at `at` reports as COG/SOG.
    pub fn local_course_speed(&self, at: &GeoPoint, v: Vector2<f64>) -> (f64, f64) {
        let ecef = ned_to_ecef_rotation(&self.origin) * Vector3::new(v.x, v.y, 0.0);
        let local = ned_to_ecef_rotation(at).inverse() * ecef;
        course_speed_from_ne(local.x, local.y)
    }
}

/// A ship moving straight in the plane: position at t = 0 [m] and velocity [m/s].
#[derive(Debug, Clone, Copy)]
pub struct Mover {
    pub p0: Vector2<f64>,
    pub v: Vector2<f64>,
}

impl Mover {
    /// At (north, east) in nautical miles, course in degrees, speed in knots.
    pub fn nm(n_nm: f64, e_nm: f64, course_deg: f64, speed_kn: f64) -> Mover {
        let (n, e) = ne_from_course_speed(course_deg.to_radians(), speed_kn * KN);
        Mover { p0: Vector2::new(n_nm * NM, e_nm * NM), v: Vector2::new(n, e) }
    }

    pub fn at(&self, s: f64) -> Vector2<f64> {
        self.p0 + self.v * s
    }
}

pub fn ais(plane: &Plane, mmsi: u32, m: &Mover, s: f64) -> AisTarget {
    let pos = plane.geo(m.at(s));
    let (cog, sog) = plane.local_course_speed(&pos, m.v);
    AisTarget {
        header: Header::new(t(s), ""),
        message_type: 1,
        mmsi,
        position_valid: true,
        latitude_rad: pos.lat_rad,
        longitude_rad: pos.lon_rad,
        speed_over_ground_valid: true,
        speed_over_ground_mps: sog,
        course_over_ground_valid: sog > 0.0,
        course_over_ground_rad: cog,
        heading_valid: sog > 0.0,
        heading_rad: cog,
        navigation_status: 0,
        ..AisTarget::default()
    }
}

pub fn cg(plane: &Plane, m: &Mover, s: f64) -> CgState {
    let pos = plane.geo(m.at(s));
    let (cog, sog) = plane.local_course_speed(&pos, m.v);
    CgState {
        header: Header::new(t(s), "cg"),
        latitude_rad: pos.lat_rad,
        longitude_rad: pos.lon_rad,
        heading_rad: cog,
        course_over_ground_rad: cog,
        speed_over_ground_mps: sog,
        velocity_valid: true,
        ..CgState::default()
    }
}

pub fn conditions(out: &[Output]) -> Vec<&AlertCondition> {
    out.iter()
        .filter_map(|o| match o {
            Output::Condition(c) => Some(c),
            _ => None,
        })
        .collect()
}

pub fn picture(out: &[Output]) -> &Picture {
    out.iter()
        .find_map(|o| match o {
            Output::Picture(p) => Some(&**p),
            _ => None,
        })
        .expect("a tick gives a picture")
}

pub fn target(out: &[Output], mmsi: u32) -> Option<&TargetReport> {
    picture(out).targets.iter().find(|t| t.mmsi == mmsi)
}

pub fn advice(out: &[Output]) -> Vec<&Advice> {
    out.iter()
        .filter_map(|o| match o {
            Output::Advice(a) => Some(&**a),
            _ => None,
        })
        .collect()
}
