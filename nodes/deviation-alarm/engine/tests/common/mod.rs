//! A synthetic plan and a ship that sails it, for the scenario tests.
#![allow(dead_code)]

use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{
    CgState, RouteWaypoint, SensorHealth, SensorStream, Trajectory, TrajectoryPoint, TrajectorySegment,
};
use usv_navmath::rhumb::{rhumb_direct, rhumb_inverse};
use usv_navmath::{Ellipsoid, GeoPoint};

/// Engine time 0 [s since epoch]; the plan starts then.
pub const T0: f64 = 1_000_000.0;
pub const SPEED: f64 = 5.0;
/// Wheel-over at WP1, end of turn, end of plan [s of plan time].
pub const T_WO: f64 = 600.0;
pub const T_EOT: f64 = 660.0;
pub const T_END: f64 = 1260.0;

pub fn time(t: f64) -> Time {
    Time::from_secs_f64(T0 + t)
}

fn pt(p: GeoPoint, course: f64, t: f64, kind: u8) -> TrajectoryPoint {
    TrajectoryPoint {
        latitude_rad: p.lat_rad,
        longitude_rad: p.lon_rad,
        course_rad: course,
        speed_mps: SPEED,
        time_s: t,
        rudder_rad: 0.0,
        kind,
    }
}

/// North leg 10°N 20°E for 600 s at 5 m/s (a point every 20 s), a 90°
/// turn to starboard in 60 s at WP1, east leg for 600 s to the stop at WP2.
pub fn plan(revision: u32) -> Trajectory {
    let w = Ellipsoid::WGS84;
    let mut p = GeoPoint::from_degrees(10.0, 20.0, 0.0);
    let wp = |id: &str, p: GeoPoint| RouteWaypoint {
        id: id.into(),
        latitude_rad: p.lat_rad,
        longitude_rad: p.lon_rad,
        speed_mps: SPEED,
        ..Default::default()
    };
    let wp0 = wp("WP0", p);
    let mut leg1 = vec![pt(p, 0.0, 0.0, TrajectoryPoint::KIND_LEG)];
    for k in 1..=30 {
        p = rhumb_direct(&w, &p, 0.0, 20.0 * SPEED).unwrap();
        let kind = if k == 30 { TrajectoryPoint::KIND_WHEEL_OVER } else { TrajectoryPoint::KIND_LEG };
        leg1.push(pt(p, 0.0, 20.0 * k as f64, kind));
    }
    let mut arc = vec![leg1[30].clone()];
    for k in 1..=6 {
        let c0 = (15.0 * (k - 1) as f64).to_radians();
        let c1 = (15.0 * k as f64).to_radians();
        p = rhumb_direct(&w, &p, 0.5 * (c0 + c1), 10.0 * SPEED).unwrap();
        let kind = if k == 6 { TrajectoryPoint::KIND_END_OF_TURN } else { TrajectoryPoint::KIND_ARC };
        arc.push(pt(p, c1, T_WO + 10.0 * k as f64, kind));
    }
    let wp1 = wp("WP1", rhumb_direct(&w, &leg1[30].pos(), 0.0, 300.0).unwrap());
    let mut leg2 = vec![arc[6].clone()];
    let east = std::f64::consts::FRAC_PI_2;
    for k in 1..=30 {
        p = rhumb_direct(&w, &p, east, 20.0 * SPEED).unwrap();
        let kind = if k == 30 { TrajectoryPoint::KIND_STOP } else { TrajectoryPoint::KIND_LEG };
        leg2.push(pt(p, east, T_EOT + 20.0 * k as f64, kind));
    }
    let wp2 = wp("WP2", p);
    Trajectory {
        header: Header::new(time(0.0), ""),
        plan_id: "test".into(),
        revision,
        start_time: time(0.0),
        route_name: "synthetic".into(),
        waypoints: vec![wp0, wp1, wp2],
        segments: vec![
            TrajectorySegment { kind: TrajectorySegment::KIND_LEG, waypoint_index: 1, points: leg1 },
            TrajectorySegment { kind: TrajectorySegment::KIND_ARC, waypoint_index: 1, points: arc },
            TrajectorySegment { kind: TrajectorySegment::KIND_LEG, waypoint_index: 2, points: leg2 },
        ],
        turns: vec![],
        draught_m: 5.0,
        passage_time_s: T_END,
        cost_m: 0.0,
    }
}

trait Pos {
    fn pos(&self) -> GeoPoint;
}
impl Pos for TrajectoryPoint {
    fn pos(&self) -> GeoPoint {
        GeoPoint::new(self.latitude_rad, self.longitude_rad, 0.0)
    }
}

/// Plan position and course at plan time `t` (the same interpolation as the
/// engine: along the rhumb line between the two points around `t`).
pub fn plan_at(plan: &Trajectory, t: f64) -> (GeoPoint, f64) {
    let w = Ellipsoid::WGS84;
    let pts: Vec<&TrajectoryPoint> = plan.segments.iter().flat_map(|s| s.points.iter()).collect();
    let i = pts.iter().rposition(|p| p.time_s <= t).unwrap_or(0).min(pts.len() - 2);
    let (a, b) = (pts[i], pts[i + 1]);
    let frac = if b.time_s > a.time_s { ((t - a.time_s) / (b.time_s - a.time_s)).clamp(0.0, 1.0) } else { 0.0 };
    let leg = rhumb_inverse(&w, &a.pos(), &b.pos());
    let p = rhumb_direct(&w, &a.pos(), leg.course_rad, frac * leg.distance_m).unwrap();
    (p, if leg.distance_m > 0.0 { leg.course_rad } else { a.course_rad })
}

/// A CG at plan time `t − lag_s`, `xte_m` to starboard of the planned course,
/// COG = planned course + `cog_offset_rad`, fix time `now`.
pub fn cg(plan: &Trajectory, now: Time, t: f64, xte_m: f64, lag_s: f64, cog_offset_rad: f64) -> CgState {
    let w = Ellipsoid::WGS84;
    let (p, course) = plan_at(plan, t - lag_s);
    let p = if xte_m != 0.0 {
        rhumb_direct(&w, &p, course + xte_m.signum() * std::f64::consts::FRAC_PI_2, xte_m.abs()).unwrap()
    } else {
        p
    };
    CgState {
        header: Header::new(now, "cg"),
        latitude_rad: p.lat_rad,
        longitude_rad: p.lon_rad,
        heading_rad: course,
        heading_age_s: 0.05,
        course_over_ground_rad: (course + cog_offset_rad).rem_euclid(std::f64::consts::TAU),
        speed_over_ground_mps: SPEED,
        velocity_valid: true,
        ..Default::default()
    }
}

pub fn health(now: Time, heading_stale: bool, log_stale: bool) -> SensorHealth {
    let s = |name: &str, stale: bool| SensorStream {
        name: name.into(),
        last_received: now,
        age_s: if stale { 12.0 } else { 0.1 },
        stale,
        received_count: 1,
        rejected_count: 0,
    };
    SensorHealth {
        header: Header::new(now, ""),
        inputs: vec![],
        streams: vec![s("sensors/heading", heading_stale), s("sensors/water_speed", log_stale)],
    }
}
