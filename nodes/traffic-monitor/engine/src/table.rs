//! The AIS target table: what is accepted from `sensors/ais`, what is
//! refused and why, and how long a target is kept.
//!
//! | message (ITU-R M.1371) | class | gives |
//! |---|---|---|
//! | 1, 2, 3 | A | position report: position, SOG, COG, heading, ROT, navigation status |
//! | 18 | B | position report (no navigation status) |
//! | 19 | B | position report and static data (name, type, dimensions) |
//! | 5 | A | static and voyage data (name, call sign, IMO, type, dimensions, draught, destination) |
//! | 24 (parts A and B merged by the bridge) | B | static data (name, call sign, type, dimensions) |
//!
//! Static data is kept per MMSI apart from the positions and joined to the
//! target by MMSI, whichever comes first. Everything else is refused
//! ([`Rejection`]) and counted; a refused message never touches the table.

use usv_msgs::builtin_interfaces::Time;
use usv_msgs::usv::AisTarget;
use usv_navmath::GeoPoint;
use usv_navmath::units::KNOT_MPS;

/// Why an AIS message did not enter the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Rejection {
    /// MMSI 0 or more than 9 digits.
    BadMmsi,
    /// A message type the table does not use (not 1–3, 5, 18, 19, 24).
    UnsupportedType,
    /// A position report without a position (`position_valid` false: the
    /// 91°/181° "not available").
    NoPosition,
    /// Latitude/longitude not finite or beyond ±90°/±180°.
    BadPosition,
    /// No speed over ground (`speed_over_ground_valid` false: 102.3 kn "not
    /// available"): the target cannot be dead-reckoned.
    NoSpeed,
    /// Speed not finite, negative, or at/above the 102.3 kn "not available"
    /// code although flagged valid.
    BadSpeed,
    /// Moving (more than 0.5 kn) with neither COG nor heading.
    NoCourse,
    /// COG or heading not finite or outside [0°, 360°) (360° is COG "not
    /// available", 511 heading "not available") although flagged valid.
    BadCourse,
    /// A static message (5, 24) without `static_valid`.
    NoStatic,
    /// Older than the target's last report, or older than any target is
    /// kept (a late or replayed message).
    Stale,
}

impl Rejection {
    pub const ALL: [Rejection; 10] = [
        Rejection::BadMmsi,
        Rejection::UnsupportedType,
        Rejection::NoPosition,
        Rejection::BadPosition,
        Rejection::NoSpeed,
        Rejection::BadSpeed,
        Rejection::NoCourse,
        Rejection::BadCourse,
        Rejection::NoStatic,
        Rejection::Stale,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Rejection::BadMmsi => "bad_mmsi",
            Rejection::UnsupportedType => "unsupported_type",
            Rejection::NoPosition => "no_position",
            Rejection::BadPosition => "bad_position",
            Rejection::NoSpeed => "no_speed",
            Rejection::BadSpeed => "bad_speed",
            Rejection::NoCourse => "no_course",
            Rejection::BadCourse => "bad_course",
            Rejection::NoStatic => "no_static",
            Rejection::Stale => "stale",
        }
    }
}

/// AIS equipment class, from the position report's message type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AisClass {
    /// Types 1–3 (and 5).
    A,
    /// Types 18, 19 (and 24).
    B,
}

/// Where a target's course for dead reckoning and CPA comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CourseSource {
    /// Its course over ground.
    OverGround,
    /// COG not available, heading used instead (ignores its drift).
    Heading,
    /// COG not available at ≤ 0.5 kn: taken as not moving.
    Stationary,
}

/// A ship at or below this speed without COG is taken as stationary \[m/s\]
/// (0.5 kn: moored ships often send SOG 0.0–0.3 kn and COG "not available").
pub const STATIONARY_SPEED_MPS: f64 = 0.5 * KNOT_MPS;
/// AIS SOG is 0.1 kn × 0…1022; 1023 (102.3 kn) is "not available", 1022
/// means "102.2 kn or more". Values from 102.25 kn up are the code, not a speed.
pub const MAX_SOG_MPS: f64 = 102.25 * KNOT_MPS;
/// Navigation status (ITU-R M.1371 message 1–3): at anchor, moored.
pub const NAV_STATUS_AT_ANCHOR: u8 = 1;
pub const NAV_STATUS_MOORED: u8 = 5;
/// Text fields are cut to this many characters (AIS names have 20).
const MAX_TEXT_CHARS: usize = 32;

/// One accepted position report.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Receive time (the message's stamp, or `now` when it has none).
    pub time: Time,
    pub message_type: u8,
    pub class: AisClass,
    pub position: GeoPoint,
    pub position_accuracy_high: bool,
    /// Course and speed the target is dead-reckoned with \[rad, m/s\].
    pub course_rad: f64,
    pub speed_mps: f64,
    pub course_source: CourseSource,
    pub heading_rad: Option<f64>,
    pub rate_of_turn_radps: Option<f64>,
    /// 15 (not defined) for class B.
    pub navigation_status: u8,
}

impl Report {
    /// At anchor or moored by its navigation status (class A only).
    pub fn anchored_or_moored(&self) -> bool {
        self.class == AisClass::A && matches!(self.navigation_status, NAV_STATUS_AT_ANCHOR | NAV_STATUS_MOORED)
    }

    /// Reports every 3 min (ITU-R M.1371-5 Annex 1 Table 1): class A at
    /// anchor or moored and not faster than 3 kn; class B not faster than 2 kn.
    pub fn slow_reporter(&self) -> bool {
        match self.class {
            AisClass::A => self.anchored_or_moored() && self.speed_mps <= 3.0 * KNOT_MPS,
            AisClass::B => self.speed_mps <= 2.0 * KNOT_MPS,
        }
    }
}

/// Static and voyage data of one MMSI (types 5, 19, 24), merged: a later
/// message overwrites the fields it carries (non-empty text, non-zero number).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StaticData {
    pub name: String,
    pub call_sign: String,
    pub imo_number: u32,
    pub ship_type: u8,
    /// Distances of the AIS reference point to bow, stern, port, starboard \[m\].
    pub to_bow_m: u16,
    pub to_stern_m: u16,
    pub to_port_m: u16,
    pub to_starboard_m: u16,
    pub draught_m: f64,
    pub destination: String,
    pub received: Time,
}

impl StaticData {
    /// Length overall \[m\], if given.
    pub fn length_m(&self) -> Option<f64> {
        let l = f64::from(self.to_bow_m) + f64::from(self.to_stern_m);
        (l > 0.0).then_some(l)
    }

    /// Beam \[m\], if given.
    pub fn beam_m(&self) -> Option<f64> {
        let b = f64::from(self.to_port_m) + f64::from(self.to_starboard_m);
        (b > 0.0).then_some(b)
    }

    fn merge(&mut self, new: StaticData) {
        let text = |old: &mut String, new: String| {
            if !new.is_empty() {
                *old = new;
            }
        };
        text(&mut self.name, new.name);
        text(&mut self.call_sign, new.call_sign);
        text(&mut self.destination, new.destination);
        if new.imo_number != 0 {
            self.imo_number = new.imo_number;
        }
        if new.ship_type != 0 {
            self.ship_type = new.ship_type;
        }
        let dims = [new.to_bow_m, new.to_stern_m, new.to_port_m, new.to_starboard_m];
        if dims.iter().any(|&d| d != 0) {
            [self.to_bow_m, self.to_stern_m, self.to_port_m, self.to_starboard_m] = dims;
        }
        if new.draught_m > 0.0 {
            self.draught_m = new.draught_m;
        }
        self.received = new.received;
    }
}

/// What one AIS message is, once checked.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Accepted {
    Position(Report, Option<StaticData>),
    Static(StaticData),
}

pub(crate) fn valid_mmsi(mmsi: u32) -> bool {
    (1..=999_999_999).contains(&mmsi)
}

fn cut(s: &str) -> String {
    s.chars().take(MAX_TEXT_CHARS).collect()
}

fn angle_ok(a: f64) -> bool {
    a.is_finite() && (0.0..std::f64::consts::TAU).contains(&a)
}

fn static_of(m: &AisTarget, time: Time) -> StaticData {
    StaticData {
        name: cut(&m.name),
        call_sign: cut(&m.call_sign),
        imo_number: m.imo_number,
        ship_type: m.ship_type,
        to_bow_m: m.to_bow_m,
        to_stern_m: m.to_stern_m,
        to_port_m: m.to_port_m,
        to_starboard_m: m.to_starboard_m,
        draught_m: if m.draught_m.is_finite() && m.draught_m > 0.0 && m.draught_m < 30.0 { m.draught_m } else { 0.0 },
        destination: cut(&m.destination),
        received: time,
    }
}

/// Checks one message from another ship (own-ship messages are sorted out
/// before). `time` is its receive time.
pub(crate) fn check(m: &AisTarget, time: Time) -> Result<Accepted, Rejection> {
    if !valid_mmsi(m.mmsi) {
        return Err(Rejection::BadMmsi);
    }
    let class = match m.message_type {
        1..=3 => AisClass::A,
        18 | 19 => AisClass::B,
        5 | 24 => {
            return if m.static_valid { Ok(Accepted::Static(static_of(m, time))) } else { Err(Rejection::NoStatic) };
        }
        _ => return Err(Rejection::UnsupportedType),
    };
    if !m.position_valid {
        return Err(Rejection::NoPosition);
    }
    let position = GeoPoint::new(m.latitude_rad, m.longitude_rad, 0.0);
    if !position.is_valid() {
        return Err(Rejection::BadPosition);
    }
    if !m.speed_over_ground_valid {
        return Err(Rejection::NoSpeed);
    }
    let sog = m.speed_over_ground_mps;
    if !(sog.is_finite() && (0.0..MAX_SOG_MPS).contains(&sog)) {
        return Err(Rejection::BadSpeed);
    }
    if m.course_over_ground_valid && !angle_ok(m.course_over_ground_rad) {
        return Err(Rejection::BadCourse);
    }
    if m.heading_valid && !angle_ok(m.heading_rad) {
        return Err(Rejection::BadCourse);
    }
    let heading = m.heading_valid.then_some(m.heading_rad);
    let (course, speed, source) = if m.course_over_ground_valid {
        (m.course_over_ground_rad, sog, CourseSource::OverGround)
    } else if sog <= STATIONARY_SPEED_MPS {
        (0.0, 0.0, CourseSource::Stationary)
    } else if let Some(h) = heading {
        (h, sog, CourseSource::Heading)
    } else {
        return Err(Rejection::NoCourse);
    };
    let rot = (m.rate_of_turn_valid && m.rate_of_turn_radps.is_finite()).then_some(m.rate_of_turn_radps);
    let report = Report {
        time,
        message_type: m.message_type,
        class,
        position,
        position_accuracy_high: m.position_accuracy_high,
        course_rad: course,
        speed_mps: speed,
        course_source: source,
        heading_rad: heading,
        rate_of_turn_radps: rot,
        // Class B has no navigation status; the bridge sends 15.
        navigation_status: if class == AisClass::A { m.navigation_status } else { 15 },
    };
    let stat = (m.message_type == 19 && m.static_valid).then(|| static_of(m, time));
    Ok(Accepted::Position(report, stat))
}

pub(crate) fn merge_static(table: &mut std::collections::BTreeMap<u32, StaticData>, mmsi: u32, s: StaticData) {
    match table.get_mut(&mmsi) {
        Some(old) => old.merge(s),
        None => {
            table.insert(mmsi, s);
        }
    }
}
