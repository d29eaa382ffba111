//! The engine's picture and proposals as the `traffic/targets` message
//! (`usv_msgs/TrafficPicture`, `TrafficTarget`): a conversion only, field
//! for field, in the units of the wire (SI, radians).

use std::collections::BTreeMap;
use traffic_monitor_engine::{
    Advice, AisClass, CourseAlteration, CourseSource, Params, Picture, SpeedReduction, TargetReport, VelocitySource,
};
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{TrafficPicture, TrafficTarget};

/// The wire carries no NaN: a value the engine could not give is 0 with its
/// `*_valid` flag false, and a non-finite one (never expected: the engine
/// refuses non-finite input) is sent as 0 rather than passed on to the posts.
fn finite(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

fn class_code(c: AisClass) -> u8 {
    match c {
        AisClass::A => TrafficTarget::CLASS_A,
        AisClass::B => TrafficTarget::CLASS_B,
    }
}

fn course_source_code(c: CourseSource) -> u8 {
    match c {
        CourseSource::OverGround => TrafficTarget::COURSE_OVER_GROUND,
        CourseSource::Heading => TrafficTarget::COURSE_HEADING,
        CourseSource::Stationary => TrafficTarget::COURSE_STATIONARY,
    }
}

pub fn velocity_source_code(v: Option<VelocitySource>) -> u8 {
    match v {
        None => TrafficPicture::VELOCITY_NONE,
        Some(VelocitySource::OverGround) => TrafficPicture::VELOCITY_OVER_GROUND,
        Some(VelocitySource::ThroughWater) => TrafficPicture::VELOCITY_THROUGH_WATER,
    }
}

/// The targets that go out when the picture is capped at `max`: every
/// dangerous and lost-warning target, then the others in the picture's
/// order (by range) until `max`; the picture's order is kept.
pub fn selected(targets: &[TargetReport], max: usize) -> Vec<&TargetReport> {
    let must = |t: &TargetReport| t.dangerous || t.lost_warning;
    let room = max.saturating_sub(targets.iter().filter(|t| must(t)).count());
    let mut others = 0;
    targets
        .iter()
        .filter(|t| {
            if must(t) {
                return true;
            }
            others += 1;
            others <= room
        })
        .collect()
}

fn course_option(c: &CourseAlteration) -> (f64, f64, f64, f64, f64, Vec<u32>) {
    (
        finite(c.alteration_rad),
        finite(c.new_course_rad),
        finite(c.turn_time_s),
        finite(c.cpa.distance_m),
        finite(c.cpa.time_s.unwrap_or(0.0)),
        c.conflicts.clone(),
    )
}

fn speed_option(s: &SpeedReduction) -> (f64, f64, f64, f64, Vec<u32>) {
    (
        finite(s.new_speed_mps),
        finite(s.time_constant_s),
        finite(s.cpa.distance_m),
        finite(s.cpa.time_s.unwrap_or(0.0)),
        s.conflicts.clone(),
    )
}

/// One target, with its proposals when it is dangerous and has them.
pub fn target_msg(t: &TargetReport, advice: Option<&Advice>, params: &Params) -> TrafficTarget {
    let stat = t.static_data.as_ref();
    let rel = t.relative.as_ref();
    let cpa_time = rel.and_then(|r| r.cpa.time_s);
    let mut m = TrafficTarget {
        mmsi: t.mmsi,
        name: stat.map(|s| s.name.clone()).unwrap_or_default(),
        call_sign: stat.map(|s| s.call_sign.clone()).unwrap_or_default(),
        ship_type: stat.map_or(0, |s| s.ship_type),
        length_m: stat.and_then(|s| s.length_m()).unwrap_or(0.0),
        beam_m: stat.and_then(|s| s.beam_m()).unwrap_or(0.0),
        ais_class: class_code(t.class),
        navigation_status: t.navigation_status,
        latitude_rad: finite(t.position.lat_rad),
        longitude_rad: finite(t.position.lon_rad),
        course_rad: finite(t.course_rad),
        speed_mps: finite(t.speed_mps),
        course_source: course_source_code(t.course_source),
        heading_valid: t.heading_rad.is_some_and(f64::is_finite),
        heading_rad: finite(t.heading_rad.unwrap_or(0.0)),
        age_s: finite(t.age_s),
        lost: t.lost,
        lost_warning: t.lost_warning,
        relative_valid: rel.is_some(),
        range_m: finite(rel.map_or(0.0, |r| r.range_m)),
        bearing_rad: finite(rel.map_or(0.0, |r| r.bearing_rad)),
        relative_course_rad: finite(rel.map_or(0.0, |r| r.relative_course_rad)),
        relative_speed_mps: finite(rel.map_or(0.0, |r| r.relative_speed_mps)),
        cpa_valid: cpa_time.is_some(),
        cpa_m: finite(rel.map_or(0.0, |r| r.cpa.distance_m)),
        tcpa_s: finite(cpa_time.unwrap_or(0.0)),
        dangerous: t.dangerous,
        ..TrafficTarget::default()
    };
    let Some(a) = advice.filter(|a| t.dangerous && a.mmsi == t.mmsi) else { return m };
    m.advice_valid = true;
    m.manoeuvre_needed = a.manoeuvre_needed;
    m.goal_m = finite(a.goal_m);
    m.turn_rudder_rad = finite(params.advice.turning.rudder_rad);
    if let Some(c) = &a.starboard {
        m.starboard_valid = true;
        (
            m.starboard_alteration_rad,
            m.starboard_course_rad,
            m.starboard_turn_time_s,
            m.starboard_cpa_m,
            m.starboard_tcpa_s,
            m.starboard_conflicts,
        ) = course_option(c);
    }
    if let Some(c) = &a.port {
        m.port_valid = true;
        (m.port_alteration_rad, m.port_course_rad, m.port_turn_time_s, m.port_cpa_m, m.port_tcpa_s, m.port_conflicts) =
            course_option(c);
    }
    if let Some(s) = &a.speed {
        m.reduced_speed_valid = true;
        (
            m.reduced_speed_mps,
            m.reduced_speed_time_constant_s,
            m.reduced_speed_cpa_m,
            m.reduced_speed_tcpa_s,
            m.reduced_speed_conflicts,
        ) = speed_option(s);
    }
    m
}

/// The whole picture: the engine's picture of one tick, the proposals of
/// the same tick by MMSI, the limits in force, at most `max_targets`
/// targets (see [`selected`]).
pub fn picture_msg(
    p: &Picture,
    advice: &BTreeMap<u32, Advice>,
    params: &Params,
    seq: u32,
    max_targets: usize,
) -> TrafficPicture {
    let own = p.own.as_ref();
    TrafficPicture {
        header: Header::new(p.stamp, ""),
        seq,
        own_valid: own.is_some(),
        own_latitude_rad: finite(own.map_or(0.0, |o| o.position.lat_rad)),
        own_longitude_rad: finite(own.map_or(0.0, |o| o.position.lon_rad)),
        own_course_rad: finite(own.map_or(0.0, |o| o.course_rad)),
        own_speed_mps: finite(own.map_or(0.0, |o| o.speed_mps)),
        velocity_source: velocity_source_code(own.map(|o| o.velocity_source)),
        cpa_limit_m: params.cpa_limit_m,
        tcpa_limit_s: params.tcpa_limit_s,
        cpa_hysteresis_m: params.cpa_hysteresis_m,
        tcpa_hysteresis_s: params.tcpa_hysteresis_s,
        tracked_count: u32::try_from(p.targets.len()).unwrap_or(u32::MAX),
        targets: selected(&p.targets, max_targets)
            .into_iter()
            .map(|t| target_msg(t, advice.get(&t.mmsi), params))
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use traffic_monitor_engine::{Cpa, OwnShip, Relative, StaticData};
    use usv_msgs::builtin_interfaces::Time;
    use usv_navmath::GeoPoint;

    fn report(mmsi: u32, range_m: f64, dangerous: bool, lost_warning: bool) -> TargetReport {
        TargetReport {
            mmsi,
            class: AisClass::A,
            static_data: None,
            position: GeoPoint::from_degrees(46.0, 31.0, 0.0),
            course_rad: 1.0,
            speed_mps: 5.0,
            course_source: CourseSource::OverGround,
            heading_rad: None,
            navigation_status: 0,
            age_s: 2.0,
            lost: lost_warning,
            relative: Some(Relative {
                range_m,
                bearing_rad: 0.5,
                cpa: Cpa { distance_m: 100.0, time_s: Some(300.0) },
                relative_course_rad: 3.0,
                relative_speed_mps: 7.0,
            }),
            dangerous,
            lost_warning,
        }
    }

    #[test]
    fn a_capped_picture_keeps_the_dangerous_and_lost_ones_and_then_the_nearest() {
        // By range: 1 (near), 2 lost-warning, 3, 4 dangerous, 5.
        let t = [
            report(1, 100.0, false, false),
            report(2, 200.0, false, true),
            report(3, 300.0, false, false),
            report(4, 400.0, true, false),
            report(5, 500.0, false, false),
        ];
        let mmsis = |max| selected(&t, max).iter().map(|r| r.mmsi).collect::<Vec<_>>();
        assert_eq!(mmsis(100), vec![1, 2, 3, 4, 5]);
        assert_eq!(mmsis(3), vec![1, 2, 4]);
        assert_eq!(mmsis(4), vec![1, 2, 3, 4]);
        // Fewer places than targets that must go: they go all the same.
        assert_eq!(mmsis(1), vec![2, 4]);
    }

    #[test]
    fn a_dangerous_target_carries_its_proposals_and_a_missing_option_is_invalid() {
        let params = Params::default();
        let mut r = report(244_123_456, 5930.0, true, false);
        r.heading_rad = Some(4.7);
        r.static_data = Some(StaticData {
            name: "NORDIC STAR".into(),
            to_bow_m: 150,
            to_stern_m: 32,
            to_port_m: 14,
            to_starboard_m: 14,
            ..StaticData::default()
        });
        let course = CourseAlteration {
            alteration_rad: 0.4,
            new_course_rad: 0.4,
            rudder_rad: params.advice.turning.rudder_rad,
            turn_time_s: 60.0,
            advance_m: 500.0,
            transfer_m: 100.0,
            cpa: Cpa { distance_m: 1860.0, time_s: Some(500.0) },
            conflicts: vec![211_000_001],
        };
        let advice = Advice {
            stamp: Time::from_secs_f64(100.0),
            mmsi: r.mmsi,
            name: "NORDIC STAR".into(),
            own_course_rad: 0.0,
            own_speed_mps: 6.0,
            present: Cpa { distance_m: 100.0, time_s: Some(300.0) },
            goal_m: 1852.0,
            manoeuvre_needed: true,
            starboard: Some(course),
            port: None,
            speed: Some(SpeedReduction {
                new_speed_mps: 2.0,
                time_constant_s: 180.0,
                cpa: Cpa { distance_m: 1855.0, time_s: None },
                conflicts: vec![],
            }),
            text: String::new(),
        };
        let m = target_msg(&r, Some(&advice), &params);
        assert_eq!((m.name.as_str(), m.length_m, m.beam_m), ("NORDIC STAR", 182.0, 28.0));
        assert!(m.heading_valid && m.heading_rad == 4.7);
        assert!(m.relative_valid && m.cpa_valid && m.dangerous && m.advice_valid && m.manoeuvre_needed);
        assert_eq!((m.cpa_m, m.tcpa_s, m.range_m), (100.0, 300.0, 5930.0));
        assert!(m.starboard_valid && !m.port_valid && m.reduced_speed_valid);
        assert_eq!((m.starboard_alteration_rad, m.starboard_cpa_m, m.starboard_tcpa_s), (0.4, 1860.0, 500.0));
        assert_eq!(m.starboard_conflicts, vec![211_000_001]);
        assert_eq!((m.port_alteration_rad, m.port_cpa_m), (0.0, 0.0));
        // No time of the CPA: 0, not NaN.
        assert_eq!((m.reduced_speed_mps, m.reduced_speed_cpa_m, m.reduced_speed_tcpa_s), (2.0, 1855.0, 0.0));
        assert_eq!(m.turn_rudder_rad, params.advice.turning.rudder_rad);

        // Proposals of a target that is no longer dangerous, or of another, are not attached.
        r.dangerous = false;
        assert!(!target_msg(&r, Some(&advice), &params).advice_valid);
        r.dangerous = true;
        r.mmsi = 1;
        assert!(!target_msg(&r, Some(&advice), &params).advice_valid);
    }

    #[test]
    fn without_the_own_ship_there_is_no_relative_part() {
        let params = Params::default();
        let mut r = report(3, 0.0, false, false);
        r.relative = None;
        let pic = Picture { stamp: Time::from_secs_f64(5.0), own: None, targets: vec![r] };
        let m = picture_msg(&pic, &BTreeMap::new(), &params, 7, 10);
        assert!(!m.own_valid);
        assert_eq!(m.velocity_source, TrafficPicture::VELOCITY_NONE);
        assert_eq!((m.seq, m.tracked_count, m.targets.len()), (7, 1, 1));
        assert!(!m.targets[0].relative_valid && !m.targets[0].cpa_valid);
        assert_eq!((m.targets[0].range_m, m.targets[0].cpa_m), (0.0, 0.0));
        let own = OwnShip {
            position: GeoPoint::from_degrees(46.0, 31.0, 0.0),
            course_rad: 0.1,
            speed_mps: 6.0,
            heading_rad: 0.1,
            velocity_source: VelocitySource::ThroughWater,
            age_s: 0.2,
        };
        let pic = Picture { own: Some(own), ..pic };
        let m = picture_msg(&pic, &BTreeMap::new(), &params, 8, 10);
        assert!(m.own_valid);
        assert_eq!(m.velocity_source, TrafficPicture::VELOCITY_THROUGH_WATER);
        assert_eq!((m.cpa_limit_m, m.tcpa_limit_s), (params.cpa_limit_m, params.tcpa_limit_s));
    }
}
