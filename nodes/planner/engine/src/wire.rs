//! Between the wire (`usv_msgs` Route / Trajectory) and the engine's types.
//! A route from the network is checked here as strictly as one from a file:
//! a NaN latitude from a faulty shore post must become a refused route, not a
//! plan through nowhere.

use crate::geometry::LegGeometry;
use crate::plan::{Plan, SegmentKind};
use crate::route::{LegSpec, Route, Waypoint};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{self as m, RouteWaypoint};
use usv_navmath::GeoPoint;

/// "0 means not given" on the wire, `None` in the engine.
fn given(v: f64) -> Option<f64> {
    (v != 0.0).then_some(v)
}

pub fn route_from_msg(msg: &m::Route) -> Result<Route, String> {
    let label = if msg.route_name.is_empty() { "<unnamed route>" } else { msg.route_name.as_str() };
    let mut waypoints = Vec::with_capacity(msg.waypoints.len());
    for (i, w) in msg.waypoints.iter().enumerate() {
        let wp = if w.id.is_empty() { format!("#{i}") } else { w.id.clone() };
        let bad = |what: String| Err(format!("route {label}: WP {wp}: {what}"));
        if !(w.latitude_rad.is_finite() && w.latitude_rad.abs() <= std::f64::consts::FRAC_PI_2) {
            return bad(format!("latitude {} rad is not a latitude", w.latitude_rad));
        }
        if !(w.longitude_rad.is_finite() && w.longitude_rad.abs() <= std::f64::consts::PI) {
            return bad(format!("longitude {} rad is not a longitude", w.longitude_rad));
        }
        for (name, v) in [
            ("speed_mps", w.speed_mps),
            ("turn_radius_m", w.turn_radius_m),
            ("port_xtd_m", w.port_xtd_m),
            ("starboard_xtd_m", w.starboard_xtd_m),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(format!("{name} = {v} must be a finite number >= 0"));
            }
        }
        let geometry = match w.leg_geometry {
            RouteWaypoint::GEOMETRY_LOXODROME => LegGeometry::Loxodrome,
            RouteWaypoint::GEOMETRY_ORTHODROME => LegGeometry::Orthodrome,
            other => return bad(format!("leg_geometry {other} is neither loxodrome (0) nor orthodrome (1)")),
        };
        waypoints.push(Waypoint {
            id: wp.clone(),
            name: (!w.name.is_empty()).then(|| w.name.clone()),
            position: GeoPoint::new(w.latitude_rad, w.longitude_rad, 0.0),
            turn_radius_m: given(w.turn_radius_m),
            leg: LegSpec {
                geometry,
                planned_speed_mps: given(w.speed_mps),
                xtd_port_m: given(w.port_xtd_m),
                xtd_starboard_m: given(w.starboard_xtd_m),
                ..LegSpec::default()
            },
            line: None,
        });
    }
    Ok(Route { name: label.to_owned(), source: msg.source.clone(), waypoints, warnings: Vec::new() })
}

pub fn route_to_waypoints(route: &Route) -> Vec<RouteWaypoint> {
    route
        .waypoints
        .iter()
        .map(|w| RouteWaypoint {
            id: w.id.clone(),
            name: w.name.clone().unwrap_or_default(),
            latitude_rad: w.position.lat_rad,
            longitude_rad: w.position.lon_rad,
            speed_mps: w.leg.planned_speed_mps.unwrap_or(0.0),
            turn_radius_m: w.turn_radius_m.unwrap_or(0.0),
            port_xtd_m: w.leg.xtd_port_m.unwrap_or(0.0),
            starboard_xtd_m: w.leg.xtd_starboard_m.unwrap_or(0.0),
            leg_geometry: match w.leg.geometry {
                LegGeometry::Loxodrome => RouteWaypoint::GEOMETRY_LOXODROME,
                LegGeometry::Orthodrome => RouteWaypoint::GEOMETRY_ORTHODROME,
            },
        })
        .collect()
}

/// The plan as published: one `TrajectorySegment` per engine segment (the
/// "sum of matrices"), rows with named fields.
pub fn trajectory_msg(plan: &Plan, route: &Route, plan_id: &str, revision: u32, now: Time) -> m::Trajectory {
    let segments = plan
        .segments
        .iter()
        .map(|s| m::TrajectorySegment {
            kind: match s.kind {
                SegmentKind::Leg { .. } => m::TrajectorySegment::KIND_LEG,
                SegmentKind::Arc { .. } => m::TrajectorySegment::KIND_ARC,
            },
            waypoint_index: u32::try_from(s.waypoint_index).unwrap_or(u32::MAX),
            points: s
                .points()
                .map(|p| m::TrajectoryPoint {
                    latitude_rad: p.lat_rad,
                    longitude_rad: p.lon_rad,
                    course_rad: p.course_rad,
                    speed_mps: p.speed_mps,
                    time_s: p.t_s,
                    rudder_rad: p.rudder_rad,
                    kind: p.kind.code(),
                })
                .collect(),
        })
        .collect();
    let turns = plan
        .turns
        .iter()
        .map(|t| m::TurnPlan {
            waypoint_index: u32::try_from(t.wp_index).unwrap_or(u32::MAX),
            turn_rad: t.turn_rad,
            rudder_rad: t.rudder_rad,
            wheel_over_latitude_rad: t.wheel_over.lat_rad,
            wheel_over_longitude_rad: t.wheel_over.lon_rad,
            end_of_turn_latitude_rad: t.end_of_turn.lat_rad,
            end_of_turn_longitude_rad: t.end_of_turn.lon_rad,
            dt1_s: t.dt1_s,
            dt2_s: t.dt2_s,
            tau_s: t.tau_s,
            dk1_rad: t.dk1_rad,
            dk2_rad: t.dk2_rad,
            advance_m: t.advance_m,
            transfer_m: t.transfer_m,
            wheel_over_distance_m: t.wheel_over_distance_m,
        })
        .collect();
    m::Trajectory {
        header: Header::new(now, ""),
        plan_id: plan_id.to_owned(),
        revision,
        start_time: now,
        route_name: plan.route_name.clone(),
        waypoints: route_to_waypoints(route),
        segments,
        turns,
        draught_m: plan.draught_m,
        passage_time_s: plan.passage_time_s,
        cost_m: plan.cost_m,
    }
}

/// The node that raises the plan check's alert condition.
pub const PLAN_CHECK_SOURCE: &str = "planner";
/// The condition's id on `alarms/conditions`.
pub const PLAN_CHECK_ID: &str = "plan_check";
/// The alert kind of a route refused by the plan check.
pub const PLAN_CHECK_KIND: u8 = m::Alert::KIND_PLAN_REFUSED;

/// The alert condition of a route refused by the plan check (a warning: the
/// plan in force stays in force), naming the first violation and the count;
/// value and limit are the first violation's ([`crate::plan_check::Violation::value_and_limit`]).
pub fn plan_check_refused(
    route_name: &str,
    violations: &[crate::plan_check::Violation],
    now: Time,
) -> m::AlertCondition {
    let (value, limit) = violations.first().map_or((0.0, 0.0), |v| v.value_and_limit());
    m::AlertCondition {
        header: Header::new(now, ""),
        source: PLAN_CHECK_SOURCE.into(),
        id: PLAN_CHECK_ID.into(),
        kind: PLAN_CHECK_KIND,
        priority: m::Alert::PRIORITY_WARNING,
        active: true,
        text: format!(
            "route {route_name} refused by the plan check, plan in force kept: {}",
            crate::plan_check::summary(violations)
        ),
        value,
        limit,
    }
}

/// The same condition cleared: a plan passed the check and is in force.
pub fn plan_check_cleared(route_name: &str, revision: u32, now: Time) -> m::AlertCondition {
    m::AlertCondition {
        header: Header::new(now, ""),
        source: PLAN_CHECK_SOURCE.into(),
        id: PLAN_CHECK_ID.into(),
        kind: PLAN_CHECK_KIND,
        priority: m::Alert::PRIORITY_WARNING,
        active: false,
        text: format!("route {route_name} passed the plan check: plan revision {revision} in force"),
        value: 0.0,
        limit: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wp(id: &str, lat_deg: f64, lon_deg: f64) -> RouteWaypoint {
        RouteWaypoint {
            id: id.into(),
            latitude_rad: lat_deg.to_radians(),
            longitude_rad: lon_deg.to_radians(),
            ..RouteWaypoint::default()
        }
    }

    #[test]
    fn wire_route_round_trips_through_the_engine_route() {
        let mut w1 = wp("1", 46.3, 30.7);
        w1.speed_mps = 5.0;
        w1.port_xtd_m = 20.0;
        w1.leg_geometry = RouteWaypoint::GEOMETRY_ORTHODROME;
        let msg = m::Route { route_name: "r".into(), waypoints: vec![wp("0", 46.2, 30.6), w1], ..m::Route::default() };
        let route = route_from_msg(&msg).unwrap();
        assert_eq!(route.waypoints[1].leg.planned_speed_mps, Some(5.0));
        assert_eq!(route.waypoints[1].leg.xtd_starboard_m, None);
        assert_eq!(route_to_waypoints(&route), msg.waypoints);
    }

    #[test]
    fn garbage_from_the_wire_is_refused_naming_the_waypoint() {
        for (field, mutate) in [
            (
                "latitude",
                Box::new(|w: &mut RouteWaypoint| w.latitude_rad = f64::NAN) as Box<dyn Fn(&mut RouteWaypoint)>,
            ),
            ("longitude", Box::new(|w: &mut RouteWaypoint| w.longitude_rad = 4.0)),
            ("speed_mps", Box::new(|w: &mut RouteWaypoint| w.speed_mps = -1.0)),
            ("port_xtd_m", Box::new(|w: &mut RouteWaypoint| w.port_xtd_m = f64::INFINITY)),
            ("leg_geometry", Box::new(|w: &mut RouteWaypoint| w.leg_geometry = 7)),
        ] {
            let mut bad = wp("WP7", 46.3, 30.7);
            mutate(&mut bad);
            let msg =
                m::Route { route_name: "r".into(), waypoints: vec![wp("0", 46.2, 30.6), bad], ..m::Route::default() };
            let err = route_from_msg(&msg).unwrap_err();
            assert!(err.contains("WP WP7") && err.contains(field), "{field}: {err}");
        }
    }
}
