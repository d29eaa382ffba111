//! The target table: garbage kept out and counted, own-ship messages, the
//! join of static data, lost and aged-out targets by class, eviction.

mod common;

use common::*;
use traffic_monitor_engine::{AisClass, CourseSource, Engine, Input, Params, Rejection};
use usv_msgs::usv::{AisTarget, CgState};

fn engine() -> Engine {
    Engine::new(Params::default()).expect("defaults are valid")
}

fn good(plane: &Plane, mmsi: u32) -> AisTarget {
    ais(plane, mmsi, &Mover::nm(1.0, 1.0, 200.0, 8.0), 0.0)
}

#[test]
fn garbage_never_enters_the_table_and_is_counted() {
    let plane = Plane::at_deg(53.18, 5.43);
    let g = || good(&plane, 244_000_001);
    let kn = KN;
    let cases: Vec<(&str, AisTarget, Rejection)> = vec![
        ("MMSI 0", AisTarget { mmsi: 0, ..g() }, Rejection::BadMmsi),
        ("MMSI of 10 digits", AisTarget { mmsi: 1_000_000_000, ..g() }, Rejection::BadMmsi),
        ("type 4 (base station)", AisTarget { message_type: 4, ..g() }, Rejection::UnsupportedType),
        ("type 99", AisTarget { message_type: 99, ..g() }, Rejection::UnsupportedType),
        ("position not available", AisTarget { position_valid: false, ..g() }, Rejection::NoPosition),
        ("NaN latitude", AisTarget { latitude_rad: f64::NAN, ..g() }, Rejection::BadPosition),
        ("infinite longitude", AisTarget { longitude_rad: f64::INFINITY, ..g() }, Rejection::BadPosition),
        ("latitude 91° flagged valid", AisTarget { latitude_rad: 91f64.to_radians(), ..g() }, Rejection::BadPosition),
        (
            "longitude 181° flagged valid",
            AisTarget { longitude_rad: 181f64.to_radians(), ..g() },
            Rejection::BadPosition,
        ),
        ("SOG not available", AisTarget { speed_over_ground_valid: false, ..g() }, Rejection::NoSpeed),
        ("SOG 102.3 kn flagged valid", AisTarget { speed_over_ground_mps: 102.3 * kn, ..g() }, Rejection::BadSpeed),
        ("SOG NaN", AisTarget { speed_over_ground_mps: f64::NAN, ..g() }, Rejection::BadSpeed),
        ("SOG negative", AisTarget { speed_over_ground_mps: -1.0, ..g() }, Rejection::BadSpeed),
        ("COG NaN", AisTarget { course_over_ground_rad: f64::NAN, ..g() }, Rejection::BadCourse),
        (
            "COG 360° flagged valid",
            AisTarget { course_over_ground_rad: 360f64.to_radians(), ..g() },
            Rejection::BadCourse,
        ),
        ("heading 511 flagged valid", AisTarget { heading_rad: 511f64.to_radians(), ..g() }, Rejection::BadCourse),
        (
            "moving, no COG, no heading",
            AisTarget { course_over_ground_valid: false, heading_valid: false, ..g() },
            Rejection::NoCourse,
        ),
        ("type 5 without static data", AisTarget { message_type: 5, static_valid: false, ..g() }, Rejection::NoStatic),
    ];
    let mut e = engine();
    e.step(Input::OwnShip(Box::new(cg(&plane, &Mover::nm(0.0, 0.0, 0.0, 5.0), 0.0))), t(0.0));
    for (i, (what, m, why)) in cases.iter().enumerate() {
        let before = e.counters().rejected.get(why).copied().unwrap_or(0);
        e.step(Input::Ais(Box::new(m.clone())), t(0.0));
        assert_eq!(e.counters().rejected.get(why).copied().unwrap_or(0), before + 1, "{what}: counted as {why:?}");
        assert_eq!(e.counters().rejected_total(), i as u64 + 1, "{what}: counted once");
        assert_eq!(e.target_count(), 0, "{what}: not in the table");
    }
    let out = e.step(Input::Tick, t(1.0));
    assert!(picture(&out).targets.is_empty());
    assert_eq!(e.counters().position_reports, 0);
    // The same message, valid, is a target.
    e.step(Input::Ais(Box::new(g())), t(1.0));
    assert_eq!(e.target_count(), 1);
}

#[test]
fn garbage_own_ship_is_refused() {
    let plane = Plane::at_deg(53.18, 5.43);
    let own = Mover::nm(0.0, 0.0, 0.0, 5.0);
    let mut e = engine();
    let bad = [
        CgState { latitude_rad: f64::NAN, ..cg(&plane, &own, 0.0) },
        CgState { heading_rad: f64::INFINITY, ..cg(&plane, &own, 0.0) },
        CgState { fix_status: -1, ..cg(&plane, &own, 0.0) },
    ];
    for b in bad {
        e.step(Input::OwnShip(Box::new(b)), t(0.0));
    }
    assert_eq!(e.counters().own_rejected, 3);
    let out = e.step(Input::Tick, t(0.0));
    assert!(picture(&out).own.is_none());
}

#[test]
fn own_ship_messages_are_not_targets() {
    let plane = Plane::at_deg(53.18, 5.43);
    let mut e = engine();
    // A VDM of the own MMSI heard before the VDO told us who we are: a target,
    // dropped as soon as the VDO comes; later VDMs of it are ignored.
    e.step(Input::Ais(Box::new(good(&plane, 244_000_009))), t(0.0));
    assert_eq!(e.target_count(), 1);
    e.step(Input::Ais(Box::new(AisTarget { own_ship: true, ..good(&plane, 244_000_009) })), t(1.0));
    assert_eq!(e.target_count(), 0);
    e.step(Input::Ais(Box::new(good(&plane, 244_000_009))), t(2.0));
    assert_eq!(e.target_count(), 0);
    assert_eq!(e.counters().own_ship, 2);
    // Configured own MMSI.
    let mut e = Engine::new(Params { own_mmsi: 244_000_010, ..Params::default() }).expect("valid");
    e.step(Input::Ais(Box::new(good(&plane, 244_000_010))), t(0.0));
    assert_eq!(e.target_count(), 0);
}

#[test]
fn static_data_is_joined_by_mmsi_whichever_comes_first() {
    let plane = Plane::at_deg(53.18, 5.43);
    let mut e = engine();
    let type5 = AisTarget {
        message_type: 5,
        mmsi: 244_000_002,
        static_valid: true,
        name: "ZEEHOND".into(),
        call_sign: "PD1234".into(),
        imo_number: 9_123_456,
        ship_type: 70,
        to_bow_m: 100,
        to_stern_m: 20,
        to_port_m: 8,
        to_starboard_m: 10,
        draught_m: 6.4,
        destination: "HARLINGEN".into(),
        header: usv_msgs::std_msgs::Header::new(t(0.0), ""),
        ..AisTarget::default()
    };
    e.step(Input::Ais(Box::new(type5)), t(0.0));
    assert_eq!(e.target_count(), 0, "static data alone is no target");
    e.step(Input::Ais(Box::new(good(&plane, 244_000_002))), t(1.0));
    // Class B: position (type 18), then static (type 24) later.
    e.step(Input::Ais(Box::new(AisTarget { message_type: 18, ..good(&plane, 244_000_003) })), t(1.0));
    let type24 = AisTarget {
        message_type: 24,
        mmsi: 244_000_003,
        static_valid: true,
        name: "SAILOR".into(),
        to_bow_m: 8,
        to_stern_m: 2,
        to_port_m: 2,
        to_starboard_m: 1,
        ..AisTarget::default()
    };
    e.step(Input::Ais(Box::new(type24)), t(2.0));
    // Type 19: both at once.
    let type19 = AisTarget { message_type: 19, static_valid: true, name: "KOTTER".into(), ..good(&plane, 244_000_004) };
    e.step(Input::Ais(Box::new(type19)), t(2.0));
    let out = e.step(Input::Tick, t(3.0));
    let a = target(&out, 244_000_002).expect("class A");
    let s = a.static_data.as_ref().expect("joined");
    assert_eq!((s.name.as_str(), s.call_sign.as_str(), s.imo_number), ("ZEEHOND", "PD1234", 9_123_456));
    assert_eq!((s.length_m(), s.beam_m(), s.draught_m), (Some(120.0), Some(18.0), 6.4));
    assert_eq!(a.class, AisClass::A);
    let b = target(&out, 244_000_003).expect("class B");
    assert_eq!(b.class, AisClass::B);
    assert_eq!(b.static_data.as_ref().map(|s| s.name.as_str()), Some("SAILOR"));
    let c = target(&out, 244_000_004).expect("type 19");
    assert_eq!(c.static_data.as_ref().map(|s| s.name.as_str()), Some("KOTTER"));
    assert_eq!(e.counters().static_reports, 3);
    assert_eq!(e.counters().position_reports, 3);
}

#[test]
fn course_fallbacks_of_a_target() {
    let plane = Plane::at_deg(53.18, 5.43);
    let mut e = engine();
    // COG not available, moving: the heading is used.
    let m = AisTarget { course_over_ground_valid: false, heading_rad: 1.0, ..good(&plane, 1) };
    e.step(Input::Ais(Box::new(m)), t(0.0));
    // COG not available, 0.3 kn: stationary.
    let m = AisTarget {
        course_over_ground_valid: false,
        heading_valid: false,
        speed_over_ground_mps: 0.3 * KN,
        ..good(&plane, 2)
    };
    e.step(Input::Ais(Box::new(m)), t(0.0));
    let out = e.step(Input::Tick, t(0.0));
    let a = target(&out, 1).expect("tracked");
    assert_eq!((a.course_source, a.course_rad), (CourseSource::Heading, 1.0));
    let b = target(&out, 2).expect("tracked");
    assert_eq!((b.course_source, b.speed_mps), (CourseSource::Stationary, 0.0));
}

#[test]
fn late_and_out_of_order_reports_are_stale() {
    let plane = Plane::at_deg(53.18, 5.43);
    let mut e = engine();
    e.step(Input::Ais(Box::new(ais(&plane, 5, &Mover::nm(1.0, 0.0, 90.0, 10.0), 10.0))), t(10.0));
    // An older report of the same target, received later.
    e.step(Input::Ais(Box::new(ais(&plane, 5, &Mover::nm(1.0, 0.0, 90.0, 10.0), 5.0))), t(11.0));
    // A report 10 min old (replayed).
    e.step(Input::Ais(Box::new(ais(&plane, 6, &Mover::nm(1.0, 0.0, 90.0, 10.0), -600.0))), t(11.0));
    assert_eq!(e.counters().rejected.get(&Rejection::Stale), Some(&2));
    assert_eq!(e.mmsis().collect::<Vec<_>>(), vec![5]);
}

/// Lost and aged-out times by class (defaults): class A underway lost after
/// 60 s, dropped after 180 s; class B moving lost after 180 s, dropped after
/// 360 s; the 3-min reporters (class A at anchor or moored at ≤ 3 kn, class
/// B at ≤ 2 kn) lost after 240 s, dropped after 360 s; class A at anchor but
/// moving at 5 kn reports every 10 s: lost after 60 s, dropped after 360 s
/// (by its status).
#[test]
fn lost_and_aged_out_by_class() {
    let plane = Plane::at_deg(53.18, 5.43);
    // (what, message type, navigation status, speed kn, lost after, aged out after)
    let cases: [(&str, u8, u8, f64, f64, f64); 5] = [
        ("class A underway", 1, 0, 10.0, 60.0, 180.0),
        ("class B moving", 18, 15, 6.0, 180.0, 360.0),
        ("class A moored", 3, 5, 0.0, 240.0, 360.0),
        ("class B slow", 18, 15, 1.5, 240.0, 360.0),
        ("class A at anchor, dragging at 5 kn", 1, 1, 5.0, 60.0, 360.0),
    ];
    for (what, ty, status, kn, lost_s, out_s) in cases {
        let mut e = engine();
        let m = AisTarget {
            message_type: ty,
            navigation_status: status,
            ..ais(&plane, 42, &Mover::nm(0.5, 0.5, 90.0, kn), 0.0)
        };
        e.step(Input::Ais(Box::new(m)), t(0.0));
        let at = |e: &mut Engine, s: f64| {
            let out = e.step(Input::Tick, t(s));
            target(&out, 42).map(|t| t.lost)
        };
        assert_eq!(at(&mut e, lost_s - 1.0), Some(false), "{what}: not lost yet");
        assert_eq!(at(&mut e, lost_s + 1.0), Some(true), "{what}: lost");
        assert_eq!(at(&mut e, out_s - 1.0), Some(true), "{what}: still in the table");
        assert_eq!(at(&mut e, out_s + 1.0), None, "{what}: aged out");
        assert_eq!(e.counters().aged_out, 1, "{what}");
    }
}

#[test]
fn a_full_table_drops_the_target_heard_from_longest_ago() {
    let plane = Plane::at_deg(53.18, 5.43);
    let mut e = Engine::new(Params { max_targets: 3, ..Params::default() }).expect("valid");
    for (i, mmsi) in [11, 12, 13, 14].into_iter().enumerate() {
        let s = i as f64;
        e.step(Input::Ais(Box::new(ais(&plane, mmsi, &Mover::nm(1.0, s, 0.0, 5.0), s))), t(s));
    }
    assert_eq!(e.mmsis().collect::<Vec<_>>(), vec![12, 13, 14]);
    assert_eq!(e.counters().evicted, 1);
}
