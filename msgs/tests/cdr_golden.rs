//! The CDR bytes of every message type, checked against an independent
//! implementation: rosbags (Python), with the types taken from rosbags' own
//! ROS 2 Jazzy typestore (standard types) and from the `.msg` files in
//! `msgs/msg` (usv_msgs), never from the Rust structs.
//!
//! For each type this test builds sample values (nested types, empty and
//! non-ASCII strings, empty and multi-element sequences, fixed arrays, negative
//! numbers, bools and bytes between doubles so that alignment matters),
//! serializes them exactly as ros2-client puts them on the wire, and hands
//! values and bytes to `tests/py/cdr_check.py`, which decodes the bytes and
//! compares every field, encodes its own message from the values and compares
//! the bytes, parses `full_definition()` and compares our copies of the
//! standard `.msg` files (msgs/std) with Jazzy's. This test then asserts the
//! checker's verdict for every type.
//!
//! Needs the checker venv: `bash launch-scripts/setup-python.sh` (or set
//! `USV_PYTHON` to an interpreter that has the packages of
//! tests/py/requirements.txt). Without it the test fails; it never skips.

use byteorder::LittleEndian;
use serde::Serialize;
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use usv_msgs::RosMessage;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use usv_msgs::sensor_msgs::{NavSatFix, NavSatStatus};
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::*;

/// Differences between our copies in msgs/std and rosbags' ROS2_JAZZY
/// definitions that are known and reported to the lead, as the checker words
/// them: (type, difference). The test fails on any other difference, and also
/// when a listed one is gone (then delete its line here).
const KNOWN_STD_DIFFERENCES: &[(&str, &str)] = &[];

/// The bytes ros2-client 0.12.1 sends for `value`.
///
/// ros2-client's `Publisher<M>` writes through `no_key::DataWriterCdr<M>` =
/// `DataWriter<M, CDRSerializerAdapter<M, LittleEndian>>` (RustDDS 0.15.1).
/// `CDRSerializerAdapter::to_bytes` runs `cdr_encoding::to_writer::<M,
/// LittleEndian, _>` into a fresh `Vec` (so alignment counts from the first
/// body byte), and `output_encoding()` is `RepresentationIdentifier::CDR_LE`
/// (`00 01`); the `SerializedPayload` on the wire is that identifier, the two
/// option bytes `00 00`, then the body, with no trailing padding.
fn wire_bytes<M: Serialize>(value: &M) -> Vec<u8> {
    let mut out = vec![0x00, 0x01, 0x00, 0x00];
    out.extend(cdr_encoding::to_vec::<M, LittleEndian>(value).expect("CDR serialization"));
    out
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[derive(Default)]
struct Cases {
    cases: Vec<Value>,
}

impl Cases {
    fn add<M: RosMessage + PartialEq>(&mut self, label: &str, value: M) {
        let info = M::type_info();
        let bytes = wire_bytes(&value);
        // Our own decoder must give the value back (cheap; the real check is in Python).
        let (back, used) = cdr_encoding::from_bytes::<M, LittleEndian>(&bytes[4..]).expect("CDR round trip");
        assert_eq!(back, value, "{} [{label}]: round trip through cdr-encoding", info.ros_name());
        assert_eq!(used, bytes.len() - 4, "{} [{label}]: bytes left over", info.ros_name());
        self.cases.push(json!({
            "type": info.ros_name(),
            "label": label,
            // A string, not a `Value`: serde_json's map would sort the keys,
            // and the checker compares the struct's field order with the .msg.
            "value_json": serde_json::to_string(&value).expect("JSON of the value"),
            "cdr_hex": hex(&bytes),
            "full_definition": info.full_definition(),
        }));
    }
}

fn t(sec: i32, nanosec: u32) -> Time {
    Time { sec, nanosec }
}

fn header(sec: i32, nanosec: u32, frame_id: &str) -> Header {
    Header { stamp: t(sec, nanosec), frame_id: frame_id.into() }
}

fn hull_point(name: &str, offset: [f64; 3], lat: f64, lon: f64, alt: f64) -> HullPoint {
    HullPoint { name: name.into(), offset_body_m: offset, latitude_rad: lat, longitude_rad: lon, altitude_m: alt }
}

fn stream(name: &str, last: Time, age_s: f64, stale: bool, rx: u64, rej: u64) -> SensorStream {
    SensorStream { name: name.into(), last_received: last, age_s, stale, received_count: rx, rejected_count: rej }
}

fn samples() -> Cases {
    let mut c = Cases::default();

    // --- builtin_interfaces / std_msgs -----------------------------------------
    c.add("negative time", t(-2, 300_000_000));
    c.add("extremes max", t(i32::MAX, 999_999_999));
    c.add("extremes min", t(i32::MIN, 0));
    c.add("frame id", header(1_765_432_100, 123_456_789, "gnss_antenna"));
    c.add("empty frame id", header(0, 0, ""));
    c.add("non-ASCII frame id", header(-1, 999_999_999, "Ærøskøbing ⚓ 北斗"));
    // 1-byte string body (+NUL): the next field is misaligned unless padded.
    c.add("one-char frame id", header(7, 8, "x"));

    // --- rosgraph_msgs -------------------------------------------------------------
    c.add("sim clock", usv_msgs::rosgraph_msgs::Clock { clock: t(1_765_432_100, 200_000_000) });
    c.add("clock at zero", usv_msgs::rosgraph_msgs::Clock::default());

    // --- sensor_msgs --------------------------------------------------------------
    c.add(
        "unknown, all services",
        NavSatStatus {
            status: NavSatStatus::STATUS_UNKNOWN,
            service: NavSatStatus::SERVICE_GPS
                | NavSatStatus::SERVICE_GLONASS
                | NavSatStatus::SERVICE_COMPASS
                | NavSatStatus::SERVICE_GALILEO,
        },
    );
    c.add("no fix, max service", NavSatStatus { status: NavSatStatus::STATUS_NO_FIX, service: u16::MAX });
    c.add(
        "fix south-west with covariance",
        NavSatFix {
            header: header(1_765_432_100, 5, "gnss"),
            status: NavSatStatus { status: NavSatStatus::STATUS_GBAS_FIX, service: NavSatStatus::SERVICE_GALILEO },
            latitude: -33.856_784_123_456_7,
            longitude: -151.215_297_987_654_3,
            altitude: -12.25,
            position_covariance: [0.25, -0.01, 0.0, -0.01, 0.36, 1e-9, 0.0, 1e-9, 2.5e3],
            position_covariance_type: NavSatFix::COVARIANCE_TYPE_KNOWN,
        },
    );
    c.add(
        "fix with odd frame id",
        NavSatFix {
            header: header(3, 4, "cg_øst"),
            status: NavSatStatus { status: NavSatStatus::STATUS_SBAS_FIX, service: NavSatStatus::SERVICE_GPS },
            latitude: 54.321,
            longitude: 10.123_456_789,
            altitude: 47.5,
            position_covariance: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 4.0],
            position_covariance_type: NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN,
        },
    );
    c.add("default", NavSatFix::default());

    // --- diagnostic_msgs ----------------------------------------------------------
    c.add("key and value", KeyValue::new("rejected: bad checksum", 17));
    c.add("empty", KeyValue::default());
    c.add("non-ASCII", KeyValue::new("Fahrt über Grund", "3,2 kn — ok"));
    let bridge = DiagnosticStatus {
        level: DiagnosticStatus::ERROR,
        name: "sensor_bridge: gnss".into(),
        message: "no fix for 3.2 s".into(),
        hardware_id: "".into(),
        values: vec![KeyValue::new("lines", 123_456), KeyValue::new("empty value", ""), KeyValue::new("Ω", "ü")],
    };
    let reducer = DiagnosticStatus {
        level: DiagnosticStatus::STALE,
        name: "c".into(),
        message: "".into(),
        hardware_id: "gyro#2".into(),
        values: vec![],
    };
    c.add("three values", bridge.clone());
    c.add("no values", reducer.clone());
    c.add(
        "two statuses",
        DiagnosticArray {
            header: header(1_765_432_100, 999, ""),
            status: vec![
                bridge.clone(),
                reducer.clone(),
                DiagnosticStatus { level: DiagnosticStatus::OK, name: "ok".into(), ..Default::default() },
            ],
        },
    );
    c.add("no statuses", DiagnosticArray { header: header(5, 6, "x"), status: vec![] });

    // --- usv_msgs -----------------------------------------------------------------
    c.add(
        "TAG block, rejected",
        NmeaSentence {
            header: header(1_765_432_100, 42, ""),
            source: "udp://0.0.0.0:10110".into(),
            seq: u32::MAX,
            sentence: "\\s:GP01*5B\\$GPHDT,123.4,T*3A".into(),
            disposition: NmeaSentence::DISPOSITION_REJECTED,
            reason: "bad checksum".into(),
        },
    );
    c.add(
        "decoded, empty reason",
        NmeaSentence {
            header: header(1, 2, "a"),
            source: "file:/data/Überfahrt.nmea".into(),
            seq: 7,
            sentence: "$GPGGA,".into(),
            disposition: NmeaSentence::DISPOSITION_DECODED,
            reason: "".into(),
        },
    );
    c.add("default", NmeaSentence::default());

    c.add(
        "RTK fixed",
        GnssVelocity {
            header: header(10, 20, "gnss"),
            seq: 3,
            course_over_ground_rad: 6.2,
            speed_over_ground_mps: 5.144_444,
            velocity_north_mps: 5.1,
            velocity_east_mps: -0.42,
            mode: GnssVelocity::MODE_RTK_FIXED,
        },
    );
    c.add("default", GnssVelocity::default());

    c.add(
        "magnetic HDG with ROT",
        Heading {
            header: header(11, 21, "base_link"),
            seq: 1,
            heading_rad: 0.1,
            raw_heading_rad: 6.2,
            correction_rad: -0.183_185_307,
            reference: Heading::REFERENCE_MAGNETIC,
            source_sentence: Heading::SOURCE_HDG,
            rate_of_turn_radps: -0.0125,
            rate_of_turn_valid: true,
        },
    );
    c.add("default", Heading::default());

    c.add(
        "astern, VBW",
        WaterSpeed {
            header: header(12, 22, "base_link"),
            seq: 99,
            longitudinal_mps: -1.5,
            transverse_mps: 0.25,
            transverse_valid: true,
            source_sentence: WaterSpeed::SOURCE_VBW,
            total_distance_m: 1.852e7,
            trip_distance_m: 1852.0,
            distance_valid: true,
        },
    );
    c.add("default", WaterSpeed::default());

    c.add(
        "true north",
        Wind {
            header: header(13, 23, "base_link"),
            seq: 5,
            direction_rad: 4.71,
            speed_mps: 12.5,
            reference: Wind::REFERENCE_TRUE_NORTH,
        },
    );
    c.add("default", Wind::default());

    c.add(
        "DPT with offset",
        Depth {
            header: header(14, 24, "echo"),
            seq: 6,
            below_transducer_m: 12.3,
            below_surface_m: 14.1,
            below_surface_valid: true,
            below_keel_m: 10.9,
            below_keel_valid: false,
            source_sentence: Depth::SOURCE_DPT,
        },
    );
    c.add("default", Depth::default());

    c.add(
        "port negative",
        Rudder {
            header: header(15, 25, "base_link"),
            seq: 8,
            starboard_rad: 0.35,
            starboard_valid: true,
            port_rad: -0.61,
            port_valid: true,
        },
    );
    c.add("default", Rudder::default());

    c.add("set and drift", WaterCurrent { header: header(16, 26, ""), seq: 9, set_rad: 3.5, drift_mps: 0.75 });
    c.add("default", WaterCurrent::default());

    c.add(
        "class A static and position",
        AisTarget {
            header: header(17, 27, ""),
            seq: 10,
            message_type: 5,
            mmsi: 211_234_560,
            own_ship: false,
            channel: "B".into(),
            position_valid: true,
            latitude_rad: 0.948_6,
            longitude_rad: -0.175_3,
            position_accuracy_high: true,
            speed_over_ground_valid: true,
            speed_over_ground_mps: 6.2,
            course_over_ground_valid: false,
            course_over_ground_rad: 0.0,
            heading_valid: true,
            heading_rad: 3.25,
            rate_of_turn_valid: true,
            rate_of_turn_radps: -0.05,
            navigation_status: 15,
            static_valid: true,
            name: "NORDLÆNDER".into(),
            call_sign: "DK1234".into(),
            imo_number: 9_876_543,
            ship_type: 70,
            to_bow_m: 100,
            to_stern_m: 20,
            to_port_m: 6,
            to_starboard_m: 65_535,
            draught_m: 7.3,
            destination: "".into(),
        },
    );
    c.add(
        "own ship, empty channel",
        AisTarget {
            own_ship: true,
            mmsi: 999_999_999,
            channel: "".into(),
            name: "@@@".into(),
            destination: "KIEL→OSLO".into(),
            ..Default::default()
        },
    );
    c.add("default", AisTarget::default());

    let gnss = stream("udp://0.0.0.0:10110", t(1_765_432_100, 1), 0.25, false, u64::MAX - 1, 3);
    let heading = stream("sensors/heading", t(0, 0), -1.0, true, 0, 0);
    c.add("good stream", gnss.clone());
    c.add("none yet", heading.clone());
    c.add(
        "inputs and streams",
        SensorHealth {
            header: header(18, 28, ""),
            inputs: vec![gnss.clone()],
            streams: vec![heading.clone(), stream("é", t(-5, 7), 1e-3, true, 1, 2), gnss.clone()],
        },
    );
    c.add("no inputs", SensorHealth { header: header(19, 29, "h"), inputs: vec![], streams: vec![heading] });
    c.add("default", SensorHealth::default());

    let bow = hull_point("bow", [32.5, -0.0, 1.25], 0.948_7, 0.175_1, 3.5);
    let stern = hull_point("", [-40.0, 0.0, -2.0], -0.5, -3.1, -1.0);
    c.add("bow", bow.clone());
    c.add("empty name", stern.clone());
    c.add(
        "two hull points",
        CgState {
            header: header(20, 30, "cg"),
            seq: 4_000_000_000, // above i32::MAX: an int32 reading of uint32 would show
            latitude_rad: 0.948_712_345,
            longitude_rad: -0.175_234_567,
            altitude_m: -2.5,
            position_covariance: [0.04, 0.001, 0.0, 0.001, 0.05, 0.0, 0.0, 0.0, 0.3],
            position_covariance_type: NavSatFix::COVARIANCE_TYPE_APPROXIMATED,
            fix_status: NavSatStatus::STATUS_NO_FIX,
            heading_rad: 1.5,
            heading_age_s: 0.02,
            rate_of_turn_radps: -0.001,
            rate_of_turn_valid: true,
            course_over_ground_rad: 1.6,
            speed_over_ground_mps: 4.5,
            velocity_valid: true,
            drift_angle_rad: -0.1,
            hull_points: vec![bow.clone(), stern.clone(), hull_point("pivot point", [10.0, 0.5, 0.0], 1.0, 2.0, 3.0)],
        },
    );
    c.add(
        "no hull points",
        CgState { header: header(21, 31, "cg"), fix_status: NavSatStatus::STATUS_UNKNOWN, ..Default::default() },
    );
    c.add("default", CgState::default());

    c.add(
        "observable, set to starboard",
        CurrentEstimate {
            header: header(22, 32, ""),
            seq: 7,
            initialised: true,
            observable: true,
            current_north_mps: -0.29,
            current_east_mps: 0.29,
            set_rad: 2.356,
            drift_mps: 0.41,
            current_covariance: [0.0004, -0.0001, -0.0001, 0.0005],
            drift_sigma_mps: 0.02,
            set_sigma_rad: 0.05,
            leeway_rad: -0.106,
            leeway_valid: true,
            drift_angle_rad: 0.03,
            drift_angle_valid: true,
            course_made_good_rad: 1.6,
            speed_made_good_mps: 5.1,
            made_good_valid: false,
            gnss_jumps_gated: u64::MAX - 3,
        },
    );
    c.add("default", CurrentEstimate::default());

    let alert = Alert {
        id: "wheel_over/WP3".into(),
        kind: Alert::KIND_WHEEL_OVER,
        priority: Alert::PRIORITY_ALARM,
        base_priority: Alert::PRIORITY_WARNING,
        state: Alert::STATE_ACTIVE_SILENCED,
        escalated: true,
        text: "Wheel-over WP3: put the rudder 10° to starboard".into(),
        value: 0.0,
        limit: 60.0,
        raised_at: t(1_765_432_100, 5),
        changed_at: t(1_765_432_130, 999_999_999),
        acknowledged_by: String::new(),
    };
    c.add("escalated, silenced", alert.clone());
    c.add("default", Alert::default());
    c.add(
        "two alerts",
        AlertList {
            header: header(23, 33, ""),
            plan_id: "odesa-gulf".into(),
            plan_revision: 2,
            alerts: vec![alert, Alert { id: "xte".into(), state: Alert::STATE_NORMAL, ..Alert::default() }],
        },
    );
    c.add("default", AlertList::default());
    c.add(
        "silence",
        AlarmAck {
            header: header(24, 34, ""),
            alert_id: "deviation".into(),
            by: "shore post Odesa-1".into(),
            seq: 7,
            action: AlarmAck::ACTION_SILENCE,
        },
    );
    c.add("default", AlarmAck::default());
    c.add(
        "link lost",
        AlertCondition {
            header: header(24, 35, ""),
            source: "vessel_link".into(),
            id: "link_lost".into(),
            kind: Alert::KIND_LINK_LOST,
            priority: Alert::PRIORITY_ALARM,
            active: true,
            text: "no heartbeat from Odesa-1 for 12 s".into(),
            value: 12.25,
            limit: 10.0,
        },
    );
    c.add("default", AlertCondition::default());

    // --- traffic ------------------------------------------------------------------
    let dangerous = TrafficTarget {
        mmsi: 272_123_456,
        name: "ВОЛНА-7".into(),
        call_sign: "UTAB".into(),
        ship_type: 70,
        length_m: 182.0,
        beam_m: 28.5,
        ais_class: TrafficTarget::CLASS_A,
        navigation_status: 0,
        latitude_rad: 0.80901,
        longitude_rad: 0.54321,
        course_rad: 4.712_388_98,
        speed_mps: 6.17,
        course_source: TrafficTarget::COURSE_OVER_GROUND,
        heading_valid: true,
        heading_rad: 4.70,
        age_s: 1.5,
        lost: false,
        lost_warning: false,
        relative_valid: true,
        range_m: 5930.5,
        bearing_rad: 0.8961,
        relative_course_rad: 3.9270,
        relative_speed_mps: 8.73,
        cpa_valid: true,
        cpa_m: 654.8,
        tcpa_s: 675.25,
        dangerous: true,
        advice_valid: true,
        manoeuvre_needed: true,
        goal_m: 1852.0,
        turn_rudder_rad: 0.1745,
        starboard_valid: true,
        starboard_alteration_rad: 0.4363,
        starboard_course_rad: 0.4363,
        starboard_turn_time_s: 61.5,
        starboard_cpa_m: 1852.5,
        starboard_tcpa_s: 512.0,
        starboard_conflicts: vec![],
        port_valid: false,
        port_alteration_rad: 0.0,
        port_course_rad: 0.0,
        port_turn_time_s: 0.0,
        port_cpa_m: 0.0,
        port_tcpa_s: 0.0,
        port_conflicts: vec![211_000_001, 999_999_999],
        reduced_speed_valid: true,
        reduced_speed_mps: 2.25,
        reduced_speed_time_constant_s: 180.0,
        reduced_speed_cpa_m: 1853.0,
        reduced_speed_tcpa_s: 840.0,
        reduced_speed_conflicts: vec![211_000_001],
    };
    c.add("dangerous, with proposals", dangerous.clone());
    c.add("default", TrafficTarget::default());
    c.add(
        "one dangerous, one lost",
        TrafficPicture {
            header: header(29, 5, ""),
            seq: 4_000_000_001,
            own_valid: true,
            own_latitude_rad: 0.80285,
            own_longitude_rad: 0.54105,
            own_course_rad: 0.0,
            own_speed_mps: 6.17,
            velocity_source: TrafficPicture::VELOCITY_OVER_GROUND,
            cpa_limit_m: 1852.0,
            tcpa_limit_s: 720.0,
            cpa_hysteresis_m: 185.2,
            tcpa_hysteresis_s: 30.0,
            tracked_count: 3,
            targets: vec![
                dangerous,
                TrafficTarget {
                    mmsi: 211_000_001,
                    ais_class: TrafficTarget::CLASS_B,
                    navigation_status: 15,
                    course_source: TrafficTarget::COURSE_STATIONARY,
                    age_s: 65.0,
                    lost: true,
                    lost_warning: true,
                    ..TrafficTarget::default()
                },
            ],
        },
    );
    c.add("default", TrafficPicture::default());

    // --- the shore link -----------------------------------------------------------
    c.add(
        "resynchronised",
        ShoreHeartbeat {
            header: header(26, 1, ""),
            post_id: "Одеса-1".into(),
            seq: 4_000_000_000,
            echo_seq: 17,
            echo_stamp: Time { sec: 25, nanosec: 999_000_000 },
            echo_hold_s: 0.25,
            synchronised: true,
            plan_id: "odesa-gulf".into(),
            plan_revision: 2,
            alerts_stamp: Time { sec: 20, nanosec: 5 },
            round_trip_s: 0.0625,
            loss_ratio: 0.125,
        },
    );
    c.add("default", ShoreHeartbeat::default());
    let peer = LinkPeer {
        post_id: "Odesa-1".into(),
        last_seq: 41,
        last_stamp: Time { sec: 26, nanosec: 1 },
        age_s: 0.5,
        echo_hold_s: 0.375,
        alive: true,
        synchronised: false,
        round_trip_s: 0.03125,
        loss_ratio: 0.0,
    };
    c.add("alive", peer.clone());
    c.add("default", LinkPeer::default());
    c.add(
        "two posts, link lost",
        VesselHeartbeat {
            header: header(27, 2, ""),
            seq: 99,
            command_holder: "Odesa-1".into(),
            handover_to: "".into(),
            link_state: VesselHeartbeat::LINK_LOST,
            minimal_risk_condition: VesselHeartbeat::MRC_HEADING_HOLD,
            minimal_risk_active: true,
            minimal_risk_text: "heading hold 270°".into(),
            plan_id: "odesa-gulf".into(),
            plan_revision: 3,
            alerts_stamp: Time { sec: 26, nanosec: 7 },
            mode: ControlStatus::MODE_HEADING,
            status_seq: 1234,
            peers: vec![peer, LinkPeer { post_id: "Izmail".into(), ..LinkPeer::default() }],
        },
    );
    c.add("default", VesselHeartbeat::default());
    c.add(
        "hand over",
        CommandAuthority {
            header: header(28, 3, ""),
            post_id: "Odesa-1".into(),
            seq: 3,
            action: CommandAuthority::ACTION_HAND_OVER,
            to_post_id: "Izmail".into(),
        },
    );
    c.add("default", CommandAuthority::default());
    c.add(
        "refused",
        CommandResult {
            header: header(28, 4, ""),
            post_id: "Izmail".into(),
            seq: 12,
            topic: CommandResult::TOPIC_COMMAND,
            accepted: false,
            reason: "Izmail does not hold command (Odesa-1 does)".into(),
        },
    );
    c.add("default", CommandResult::default());

    // --- control ----------------------------------------------------------------
    c.add(
        "track on a given plan",
        ControlCommand {
            header: header(25, 35, ""),
            post_id: "shore post Odesa-1".into(),
            seq: 12,
            mode: ControlCommand::MODE_TRACK,
            // NaN ("hold the present heading") is left out: JSON has no NaN.
            heading_rad: 1.5,
            rudder_rad: 0.0,
            plan_id: "odesa-gulf".into(),
            plan_revision: 3,
        },
    );
    c.add("default", ControlCommand::default());
    c.add(
        "on an arc",
        HeadingOrder {
            header: header(26, 36, ""),
            seq: 7,
            mode: ControlStatus::MODE_TRACK,
            valid: true,
            heading_rad: 5.934_119_456_780_721,
            rate_of_turn_radps: -0.004_363_323,
            rudder_limit_rad: 0.349_065_850_398_865_9,
        },
    );
    c.add("default", HeadingOrder::default());
    c.add(
        "port rudder",
        RudderOrder {
            header: header(27, 37, ""),
            seq: 4_000_000_000,
            mode: ControlStatus::MODE_MANUAL,
            rudder_rad: -0.174_532_925_199_432_95,
            rudder_limit_rad: 0.610_865_238_198_015_3,
            rudder_rate_limit_radps: 0.040_666_171_571_277_9,
        },
    );
    c.add("default", RudderOrder::default());
    c.add(
        "dead reckoning on a leg",
        ControlStatus {
            header: header(28, 38, ""),
            seq: 12,
            mode: ControlStatus::MODE_TRACK,
            mode_reason: "position lost: dead reckoning for 120 s".into(),
            commanded_by: "shore post Odesa-1".into(),
            position_source: ControlStatus::POSITION_DEAD_RECKONING,
            dead_reckoning_s: 42.5,
            heading_valid: true,
            plan_id: "odesa-gulf".into(),
            plan_revision: 3,
            track_valid: true,
            segment_index: 2,
            segment_kind: TrajectorySegment::KIND_LEG,
            point_index: 17,
            waypoint_index: 1,
            xte_m: -3.25,
            along_track_m: 4012.5,
            time_ahead_s: -12.0,
            distance_to_wheel_over_m: 830.0,
            time_to_wheel_over_s: 101.5,
            track_course_rad: 5.028_9,
            feed_forward_rad: -0.052,
            drift_correction_rad: 0.004,
            cross_track_correction_rad: 0.014,
            integral_rad: -0.001,
            drift_angle_rad: 0.047,
            heading_order_rad: 4.993_9,
            heading_order_valid: true,
            rudder_order_rad: 0.02,
        },
    );
    c.add("default", ControlStatus::default());
    c.add(
        "off track to port",
        TrackDeviation {
            header: header(29, 39, ""),
            plan_id: "odesa-gulf".into(),
            plan_revision: 3,
            plan_time_s: 1520.25,
            planned_latitude_rad: 0.808_131,
            planned_longitude_rad: 0.535_655,
            planned_course_rad: 5.028_9,
            planned_speed_mps: 5.144_444,
            observed_latitude_rad: 0.808_132_5,
            observed_longitude_rad: 0.535_653,
            distance_m: 10.6023,
            direction_rad: 3.656_9,
            allowed_m: 10.0,
            track_valid: true,
            xte_m: -9.8,
            port_limit_m: 50.0,
            starboard_limit_m: 40.0,
            along_track_m: 7803.0,
            planned_along_track_m: 7805.5,
            time_ahead_s: -0.5,
            course_difference_rad: -0.0123,
            course_valid: true,
            segment_index: 4,
            waypoint_index: 2,
        },
    );
    c.add("default", TrackDeviation::default());

    // --- plan -------------------------------------------------------------------
    let wp0 = RouteWaypoint {
        id: "WP0".into(),
        name: "Chornomorsk approach".into(),
        latitude_rad: 0.808_131,
        longitude_rad: 0.535_655,
        speed_mps: 0.0,
        turn_radius_m: 0.0,
        port_xtd_m: 0.0,
        starboard_xtd_m: 0.0,
        leg_geometry: RouteWaypoint::GEOMETRY_LOXODROME,
    };
    let wp1 = RouteWaypoint {
        id: "1".into(),
        name: String::new(),
        latitude_rad: 0.808_239,
        longitude_rad: 0.535_181,
        speed_mps: 4.63,
        turn_radius_m: 370.4,
        port_xtd_m: 18.5,
        starboard_xtd_m: 37.0,
        leg_geometry: RouteWaypoint::GEOMETRY_ORTHODROME,
    };
    c.add("first", wp0.clone());
    c.add("with leg", wp1.clone());
    c.add("default", RouteWaypoint::default());
    c.add(
        "two waypoints",
        Route {
            header: header(20, 30, ""),
            route_name: "Fishing Port 8".into(),
            source: "shore post Odesa-1".into(),
            seq: 2,
            waypoints: vec![wp0.clone(), wp1.clone()],
        },
    );
    c.add("default", Route::default());
    let leg_point = TrajectoryPoint {
        latitude_rad: 0.808_2,
        longitude_rad: 0.535_4,
        course_rad: 5.029,
        speed_mps: 4.63,
        time_s: 128.5,
        rudder_rad: 0.0,
        kind: TrajectoryPoint::KIND_LEG,
    };
    let wheel_over =
        TrajectoryPoint { rudder_rad: -0.1745, kind: TrajectoryPoint::KIND_WHEEL_OVER, ..leg_point.clone() };
    c.add("leg", leg_point.clone());
    c.add("wheel-over to port", wheel_over.clone());
    c.add("default", TrajectoryPoint::default());
    let leg =
        TrajectorySegment { kind: TrajectorySegment::KIND_LEG, waypoint_index: 1, points: vec![leg_point, wheel_over] };
    c.add("leg", leg.clone());
    c.add(
        "empty arc",
        TrajectorySegment { kind: TrajectorySegment::KIND_ARC, waypoint_index: u32::MAX, points: vec![] },
    );
    let turn = TurnPlan {
        waypoint_index: 1,
        turn_rad: -0.998,
        rudder_rad: -0.1745,
        wheel_over_latitude_rad: 0.808_2,
        wheel_over_longitude_rad: 0.535_3,
        end_of_turn_latitude_rad: 0.808_3,
        end_of_turn_longitude_rad: 0.535_1,
        dt1_s: 37.0,
        dt2_s: 8.0,
        tau_s: 45.0,
        dk1_rad: 0.419,
        dk2_rad: 0.07,
        advance_m: 512.5,
        transfer_m: 201.25,
        wheel_over_distance_m: 350.0,
    };
    c.add("to port", turn.clone());
    c.add("default", TurnPlan::default());
    c.add(
        "one leg, one turn",
        Trajectory {
            header: header(21, 31, ""),
            plan_id: "chornomorsk-fp8".into(),
            revision: 3,
            start_time: t(1_765_432_100, 0),
            route_name: "Fishing Port 8".into(),
            waypoints: vec![wp0, wp1],
            segments: vec![leg],
            turns: vec![turn],
            draught_m: 11.5,
            passage_time_s: 1234.5,
            cost_m: 3456.25,
        },
    );
    c.add("default", Trajectory::default());

    c
}

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("msgs/ has a parent").to_path_buf()
}

/// The checker interpreter: `USV_PYTHON`, else the venv of setup-python.sh.
fn python() -> PathBuf {
    let hint = "run `bash launch-scripts/setup-python.sh` (creates .venv with tests/py/requirements.txt), \
                or set USV_PYTHON to a python that has those packages";
    let path = match std::env::var_os("USV_PYTHON") {
        Some(p) => PathBuf::from(p),
        None => repo_root().join(".venv/bin/python"),
    };
    assert!(path.exists(), "no checker interpreter at {}: {hint}", path.display());
    path
}

/// Writes the cases to a fresh directory of the test target; returns (dir, cases.json).
fn write_cases(tag: &str, expected: &[String], cases: &Cases) -> (PathBuf, PathBuf) {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("cases.json");
    std::fs::write(&input, serde_json::to_vec_pretty(&json!({ "types": expected, "cases": cases.cases })).unwrap())
        .unwrap();
    (dir, input)
}

/// Runs a checker script; returns its exit code and its report.
fn run_checker(script: &str, args: &[&std::ffi::OsStr], report_path: &Path) -> (Option<i32>, Value) {
    let _ = std::fs::remove_file(report_path);
    let out = Command::new(python()).arg(repo_root().join(script)).args(args).output().expect("start the checker");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{script} ({}):\n{stdout}{stderr}", out.status);
    let report: Value = serde_json::from_slice(
        &std::fs::read(report_path)
            .unwrap_or_else(|e| panic!("{script} wrote no report ({e}); its output:\n{stdout}{stderr}")),
    )
    .expect("report JSON");
    (out.status.code(), report)
}

#[test]
fn cdr_bytes_match_rosbags_for_every_type() {
    let cases = samples();

    // Every type: the standard ones the stack uses and every usv_msgs type.
    let mut expected: Vec<String> = vec![
        Time::type_info(),
        Header::type_info(),
        NavSatStatus::type_info(),
        NavSatFix::type_info(),
        KeyValue::type_info(),
        DiagnosticStatus::type_info(),
        DiagnosticArray::type_info(),
        usv_msgs::rosgraph_msgs::Clock::type_info(),
    ]
    .into_iter()
    .chain(usv_msgs::usv::all_types())
    .map(|t| t.ros_name())
    .collect();
    expected.sort();
    expected.dedup();
    let mut covered: Vec<String> = cases.cases.iter().map(|c| c["type"].as_str().unwrap().to_owned()).collect();
    covered.sort();
    covered.dedup();
    assert_eq!(covered, expected, "the samples must cover exactly the stack's types (add a sample for a new type)");

    let (dir, input) = write_cases("cdr_golden", &expected, &cases);
    let report_path = dir.join("report.json");
    let root = repo_root();
    let (code, report) = run_checker(
        "tests/py/cdr_check.py",
        &[
            "--input".as_ref(),
            input.as_os_str(),
            "--report".as_ref(),
            report_path.as_os_str(),
            "--msg-dir".as_ref(),
            root.join("msgs/msg").as_os_str(),
            "--std-dir".as_ref(),
            root.join("msgs/std").as_os_str(),
        ],
        &report_path,
    );
    assert!(report["fatal"].is_null(), "checker failed: {}", report["fatal"].as_str().unwrap_or_default());

    // Per type: checked, with at least one case, and no error.
    let types = report["types"].as_object().expect("types in report");
    let mut failures = Vec::new();
    for name in &expected {
        match types.get(name) {
            None => failures.push(format!("{name}: not checked")),
            Some(entry) => {
                if entry["cases"].as_u64().unwrap_or(0) == 0 {
                    failures.push(format!("{name}: no case checked"));
                }
                if entry["ok"] != json!(true) {
                    failures.push(format!("{name}: {}", entry["errors"]));
                }
            }
        }
    }
    assert!(types.len() == expected.len(), "checker reported other types: {:?}", types.keys());

    // Our copies of the standard definitions against Jazzy's, with only the
    // known differences.
    let std_copies = report["std_copies"].as_object().expect("std_copies in report");
    let std_used: Vec<String> = expected.iter().filter(|n| !n.starts_with("usv_msgs/")).cloned().collect();
    for name in &std_used {
        assert!(std_copies.contains_key(name), "no copy of {name} compared (msgs/std/... missing?)");
    }
    let mut got: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for (name, entry) in std_copies {
        let diffs: Vec<String> =
            entry["differences"].as_array().unwrap().iter().map(|d| d.as_str().unwrap().to_owned()).collect();
        got.insert(name.clone(), diffs);
    }
    for (name, diffs) in &got {
        let known: Vec<&str> = KNOWN_STD_DIFFERENCES.iter().filter(|(n, _)| n == name).map(|(_, d)| *d).collect();
        for d in diffs {
            if !known.contains(&d.as_str()) {
                failures.push(format!("msgs/std copy of {name} differs from rosbags ROS2_JAZZY: {d}"));
            }
        }
        for k in known {
            if !diffs.iter().any(|d| d == k) {
                failures.push(format!("{name}: known difference '{k}' is gone: delete it from KNOWN_STD_DIFFERENCES"));
            }
        }
    }
    for (name, _) in KNOWN_STD_DIFFERENCES {
        assert!(got.contains_key(*name), "KNOWN_STD_DIFFERENCES names {name}, which has no copy in msgs/std");
    }

    assert!(failures.is_empty(), "CDR check failed:\n  {}", failures.join("\n  "));
    let expected_exit = if got.values().any(|d| !d.is_empty()) { Some(1) } else { Some(0) };
    assert_eq!(code, expected_exit, "checker exit status");
}

/// The IDL types of tests/py/cyclone_listen.py (the independent Cyclone DDS
/// subscriber) decode the Rust bytes to the Rust values and encode them back
/// to the same bytes, so the listener cannot drift from the .msg files.
#[test]
fn cyclone_listener_types_decode_the_rust_bytes() {
    let cases = samples();
    let (dir, input) = write_cases("cyclone_types", &[], &cases);
    let report_path = dir.join("report.json");
    let (code, report) = run_checker(
        "tests/py/cyclone_listen.py",
        &["--check-cdr".as_ref(), input.as_os_str(), "--report".as_ref(), report_path.as_os_str()],
        &report_path,
    );
    let types = report.as_object().expect("report object");
    for listened in ["sensor_msgs/msg/NavSatFix", "usv_msgs/msg/CgState", "diagnostic_msgs/msg/DiagnosticArray"] {
        assert!(types.contains_key(listened), "cyclone_listen.py does not define {listened}");
    }
    let failures: Vec<String> = types
        .iter()
        .filter(|(_, e)| e["ok"] != json!(true) || e["cases"].as_u64().unwrap_or(0) == 0)
        .map(|(n, e)| format!("{n}: {}", e["errors"]))
        .collect();
    assert!(failures.is_empty(), "cyclone_listen.py types:\n  {}", failures.join("\n  "));
    assert_eq!(code, Some(0), "cyclone_listen.py --check-cdr exit status");
}
