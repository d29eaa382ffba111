//! Helpers shared by the tests: time, a flat scene in the tangent plane of
//! an origin (positions in metres north/east converted to the geodetic
//! positions the messages carry), message builders and two channels of
//! simple geometry (a straight one and a bend).
#![allow(dead_code)]

use nalgebra::Vector3;
use safety_monitor_engine::{Channel, CrossSection, Output, Status};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::sensor_msgs::{NavSatFix, NavSatStatus};
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{
    AlertCondition, CgState, CurrentEstimate, Depth, Heading, HullPoint, RouteWaypoint, Trajectory, TrajectoryPoint,
    TrajectorySegment, TurnPlan, WaterSpeed,
};
use usv_navmath::angle::angle_diff;
use usv_navmath::geodetic::{ned_between, offset_ned};
use usv_navmath::{Ellipsoid, GeoPoint};

pub const WGS84: Ellipsoid = Ellipsoid::WGS84;

/// Test time `s` seconds after an epoch, exact to the nanosecond.
pub fn t(s: f64) -> Time {
    Time::from_nanos(1_700_000_000_000_000_000 + (s * 1e9).round() as i64)
}

pub fn header(s: f64) -> Header {
    Header::new(t(s), "")
}

/// The tangent plane at `origin`: x north, y east [m].
#[derive(Debug, Clone, Copy)]
pub struct Plane {
    pub origin: GeoPoint,
}

impl Plane {
    pub fn at_deg(lat_deg: f64, lon_deg: f64) -> Plane {
        Plane { origin: GeoPoint::from_degrees(lat_deg, lon_deg, 0.0) }
    }

    pub fn geo(&self, north_m: f64, east_m: f64) -> GeoPoint {
        let g = offset_ned(&WGS84, &self.origin, &Vector3::new(north_m, east_m, 0.0));
        GeoPoint::new(g.lat_rad, g.lon_rad, 0.0)
    }

    /// (north, east) of `p` in the plane [m].
    pub fn ne(&self, p: &GeoPoint) -> (f64, f64) {
        let d = ned_between(&WGS84, &self.origin, &GeoPoint::new(p.lat_rad, p.lon_rad, 0.0));
        (d.x, d.y)
    }
}

pub fn depth_below_keel(s: f64, below_keel_m: f64) -> Depth {
    Depth {
        header: header(s),
        below_transducer_m: below_keel_m + 8.0,
        below_keel_m,
        below_keel_valid: true,
        ..Depth::default()
    }
}

/// A fix at `p` with a diagonal covariance σ_east, σ_north [m].
pub fn fix(s: f64, p: &GeoPoint, sigma_east_m: f64, sigma_north_m: f64) -> NavSatFix {
    let mut c = [0.0; 9];
    c[0] = sigma_east_m * sigma_east_m;
    c[4] = sigma_north_m * sigma_north_m;
    c[8] = 4.0 * c[0];
    NavSatFix {
        header: header(s),
        status: NavSatStatus { status: NavSatStatus::STATUS_FIX, service: NavSatStatus::SERVICE_GPS },
        latitude: p.lat_rad.to_degrees(),
        longitude: p.lon_rad.to_degrees(),
        altitude: 0.0,
        position_covariance: c,
        position_covariance_type: NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN,
    }
}

pub fn gyro(s: f64, heading_rad: f64) -> Heading {
    Heading { header: header(s), heading_rad, raw_heading_rad: heading_rad, ..Heading::default() }
}

pub fn log(s: f64, longitudinal_mps: f64) -> WaterSpeed {
    WaterSpeed { header: header(s), longitudinal_mps, ..WaterSpeed::default() }
}

/// A current estimate towards `set_rad` at `drift_mps`, σ per axis.
pub fn current(s: f64, set_rad: f64, drift_mps: f64, sigma_mps: f64) -> CurrentEstimate {
    CurrentEstimate {
        header: header(s),
        initialised: true,
        observable: true,
        current_north_mps: drift_mps * set_rad.cos(),
        current_east_mps: drift_mps * set_rad.sin(),
        set_rad,
        drift_mps,
        current_covariance: [sigma_mps * sigma_mps, 0.0, 0.0, sigma_mps * sigma_mps],
        drift_sigma_mps: sigma_mps,
        ..CurrentEstimate::default()
    }
}

pub fn hull_point(name: &str, x: f64, y: f64) -> HullPoint {
    HullPoint { name: name.into(), offset_body_m: [x, y, 0.0], ..HullPoint::default() }
}

/// A CG state at `p` with course over ground `cog_rad`, speed, drift angle
/// (heading = COG − drift) and rate of turn (`None`: not measured).
pub fn cg(s: f64, p: &GeoPoint, cog_rad: f64, sog_mps: f64, drift_rad: f64, rot: Option<f64>) -> CgState {
    CgState {
        header: header(s),
        latitude_rad: p.lat_rad,
        longitude_rad: p.lon_rad,
        fix_status: 0,
        heading_rad: usv_navmath::angle::wrap_2pi(cog_rad - drift_rad),
        course_over_ground_rad: cog_rad,
        speed_over_ground_mps: sog_mps,
        velocity_valid: true,
        drift_angle_rad: drift_rad,
        rate_of_turn_radps: rot.unwrap_or(0.0),
        rate_of_turn_valid: rot.is_some(),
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

pub fn of<'a>(out: &'a [Output], id: &str) -> Vec<&'a AlertCondition> {
    conditions(out).into_iter().filter(|c| c.id == id).collect()
}

pub fn status(out: &[Output]) -> &Status {
    out.iter()
        .find_map(|o| match o {
            Output::Status(s) => Some(&**s),
            _ => None,
        })
        .expect("a tick gives a status")
}

/// A straight channel in the plane: its axis through `axis_ne` along
/// `axis_course_rad`, `width_m` wide, from `along_m.0` to `along_m.1`
/// along the axis from that point.
pub struct StraightChannel {
    pub plane: Plane,
    pub axis_ne: (f64, f64),
    pub axis_course_rad: f64,
    pub width_m: f64,
    pub along_m: (f64, f64),
}

impl Channel for StraightChannel {
    fn edges_across(&self, position: &GeoPoint, course_rad: f64) -> Option<CrossSection> {
        let (n, e) = self.plane.ne(position);
        let (dn, de) = (n - self.axis_ne.0, e - self.axis_ne.1);
        let (s, c) = self.axis_course_rad.sin_cos();
        // + to starboard of the axis direction.
        let y = -dn * s + de * c;
        let x = dn * c + de * s;
        let half = 0.5 * self.width_m;
        if y.abs() > half || x < self.along_m.0 || x > self.along_m.1 {
            return None;
        }
        // The ship's starboard normal makes the angle θ with the axis's.
        let cos_theta = angle_diff(course_rad, self.axis_course_rad).cos();
        if cos_theta.abs() < 0.05 {
            return None;
        }
        let (to_axis_stbd_edge, to_axis_port_edge) = ((half - y) / cos_theta.abs(), (half + y) / cos_theta.abs());
        Some(if cos_theta > 0.0 {
            CrossSection { port_m: to_axis_port_edge, starboard_m: to_axis_stbd_edge }
        } else {
            CrossSection { port_m: to_axis_stbd_edge, starboard_m: to_axis_port_edge }
        })
    }
}

/// A bend: the channel between two circles about `centre_ne`, of radii
/// `inner_m` < `outer_m`. The normal of a course tangent to a circle about
/// the centre passes through it, so the edges are at `outer − r` and
/// `r − inner` along it.
pub struct BendChannel {
    pub plane: Plane,
    pub centre_ne: (f64, f64),
    pub inner_m: f64,
    pub outer_m: f64,
}

impl Channel for BendChannel {
    fn edges_across(&self, position: &GeoPoint, course_rad: f64) -> Option<CrossSection> {
        let (n, e) = self.plane.ne(position);
        let (dn, de) = (n - self.centre_ne.0, e - self.centre_ne.1);
        let r = dn.hypot(de);
        if r < self.inner_m || r > self.outer_m {
            return None;
        }
        // The centre to starboard of the course: clockwise about it.
        let (s, c) = course_rad.sin_cos();
        let centre_to_starboard = (-dn) * (-s) + (-de) * c > 0.0;
        let (outer, inner) = (self.outer_m - r, r - self.inner_m);
        Some(if centre_to_starboard {
            CrossSection { port_m: outer, starboard_m: inner }
        } else {
            CrossSection { port_m: inner, starboard_m: outer }
        })
    }
}

/// Several channels: the first that covers a point answers.
pub struct Channels(pub Vec<Box<dyn Channel + Send>>);

impl Channel for Channels {
    fn edges_across(&self, position: &GeoPoint, course_rad: f64) -> Option<CrossSection> {
        self.0.iter().find_map(|c| c.edges_across(position, course_rad))
    }
}

/// A plan by hand near the equator (where meridian convergence is nil):
/// north along E = 0 from N = −1500 m to the wheel-over point at the
/// origin, a starboard arc of R = 600 m about (0, 600) in 5° steps to
/// (600, 600), then east to (600, 2100); 5 m/s. WP1 is at (600, 0).
pub fn hand_plan(plane: &Plane) -> Trajectory {
    let point = |n: f64, e: f64, course_deg: f64, time_s: f64, kind: u8| {
        let g = plane.geo(n, e);
        TrajectoryPoint {
            latitude_rad: g.lat_rad,
            longitude_rad: g.lon_rad,
            course_rad: course_deg.to_radians(),
            speed_mps: 5.0,
            time_s,
            rudder_rad: 0.0,
            kind,
        }
    };
    let leg1: Vec<TrajectoryPoint> = (0..=15)
        .map(|k| {
            let n = -1500.0 + 100.0 * f64::from(k);
            point(n, 0.0, 0.0, 20.0 * f64::from(k), TrajectoryPoint::KIND_LEG)
        })
        .collect();
    let arc_time = |deg: f64| 300.0 + 600.0 * deg.to_radians() / 5.0;
    let arc: Vec<TrajectoryPoint> = (0..=18)
        .map(|k| {
            let deg = 5.0 * f64::from(k);
            let (s, c) = deg.to_radians().sin_cos();
            let kind = match k {
                0 => TrajectoryPoint::KIND_WHEEL_OVER,
                18 => TrajectoryPoint::KIND_END_OF_TURN,
                _ => TrajectoryPoint::KIND_ARC,
            };
            point(600.0 * s, 600.0 - 600.0 * c, deg, arc_time(deg), kind)
        })
        .collect();
    let leg2: Vec<TrajectoryPoint> = (0..=15)
        .map(|k| point(600.0, 600.0 + 100.0 * f64::from(k), 90.0, arc_time(90.0) + 20.0 * f64::from(k), 0))
        .collect();
    let wp = |id: &str, n: f64, e: f64| {
        let g = plane.geo(n, e);
        RouteWaypoint { id: id.into(), latitude_rad: g.lat_rad, longitude_rad: g.lon_rad, ..Default::default() }
    };
    Trajectory {
        plan_id: "hand".into(),
        revision: 1,
        start_time: t(0.0),
        waypoints: vec![wp("WP0", -1500.0, 0.0), wp("WP1", 600.0, 0.0), wp("WP2", 600.0, 2100.0)],
        segments: vec![
            TrajectorySegment { kind: TrajectorySegment::KIND_LEG, waypoint_index: 1, points: leg1 },
            TrajectorySegment { kind: TrajectorySegment::KIND_ARC, waypoint_index: 1, points: arc },
            TrajectorySegment { kind: TrajectorySegment::KIND_LEG, waypoint_index: 2, points: leg2 },
        ],
        turns: vec![TurnPlan { waypoint_index: 1, turn_rad: std::f64::consts::FRAC_PI_2, ..Default::default() }],
        draught_m: 10.0,
        ..Default::default()
    }
}

/// The hand plan's bend: inner edge 570 m, outer 640 m from the arc's
/// centre; the legs' channel 100 m wide about their lines.
pub fn hand_channel(plane: Plane) -> Channels {
    Channels(vec![
        Box::new(BendChannel { plane, centre_ne: (0.0, 600.0), inner_m: 570.0, outer_m: 640.0 }),
        Box::new(StraightChannel {
            plane,
            axis_ne: (0.0, 0.0),
            axis_course_rad: 0.0,
            width_m: 100.0,
            along_m: (-1600.0, 0.0),
        }),
    ])
}
