//! Sentence content: from a checked frame to validated observations in SI
//! units. Stateless; merging (GST, ROT, VLW), de-duplication and message
//! building are in `bridge.rs`.
//!
//! nmea-0183-rs dispatches the frame to its typed struct (`NmeaSentence::parse`)
//! and supplies the letter and text fields. Numbers are re-read from the raw
//! field text with the strict grammar of `fields.rs` (see there why). Each
//! function's doc comment draws the wire format; field indices follow it.

use crate::config::BridgeConfig;
use crate::fields::{Date, Fields, parse_coordinate, parse_ddmmyy, parse_time_of_day};
use crate::reason::Reason;
use crate::units::{
    FATHOM_M, FOOT_M, KMH_MPS, KNOT_MPS, MPH_MPS, NAUTICAL_MILE_M, deg_per_min_to_radps, deg_to_rad, wrap_2pi,
};
use nmea_0183_rs::{NmeaFrame, NmeaSentence};
use usv_msgs::sensor_msgs::NavSatStatus;
use usv_msgs::usv::{Depth, GnssVelocity, Heading, WaterSpeed, Wind};

/// Position sentences, best first (the `gnss` de-duplication rank).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum FixKind {
    Gga = 0,
    Gns = 1,
    Rmc = 2,
    Gll = 3,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PositionObs {
    pub kind: FixKind,
    /// UTC time-of-day text of the fix, the de-duplication key.
    pub epoch: Option<String>,
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub status: i8,
    pub service: u16,
    pub hdop: Option<f64>,
    pub alt_msl_m: Option<f64>,
    pub geoid_sep_m: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct VelocityObs {
    /// 0 = RMC, 1 = VTG (rank, best first).
    pub rank: u8,
    pub cog_rad: f64,
    pub sog_mps: f64,
    pub mode: u8,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GstObs {
    pub std_major_m: Option<f64>,
    pub std_minor_m: Option<f64>,
    pub orient_rad: Option<f64>,
    pub std_lat_m: Option<f64>,
    pub std_lon_m: Option<f64>,
    pub std_alt_m: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct HeadingObs {
    pub heading_rad: f64,
    pub raw_rad: f64,
    pub reference: u8,
    pub source: u8,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct WaterSpeedObs {
    pub longitudinal_mps: f64,
    pub transverse_mps: Option<f64>,
    pub source: u8,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DepthObs {
    pub below_transducer_m: f64,
    /// DPT offset \[m\]: positive transducer→waterline, negative transducer→keel.
    pub offset_m: Option<f64>,
    pub source: u8,
}

/// What one sentence contributes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Observation {
    Position(PositionObs),
    Velocity(VelocityObs),
    Gst(GstObs),
    /// ZDA: validated; nothing to publish.
    Time,
    Heading(HeadingObs),
    RateOfTurn(f64),
    WaterSpeed(WaterSpeedObs),
    /// VLW: total and trip distance through water \[m\].
    Distance(f64, f64),
    Wind {
        direction_rad: f64,
        speed_mps: f64,
        reference: u8,
    },
    Depth(DepthObs),
    Rudder {
        starboard: Option<f64>,
        port: Option<f64>,
    },
    Current {
        set_rad: f64,
        drift_mps: f64,
    },
}

pub(crate) type Decoded = Result<Vec<Observation>, Reason>;

fn check_range(v: f64, lo: f64, hi: f64) -> Result<f64, Reason> {
    if (lo..=hi).contains(&v) { Ok(v) } else { Err(Reason::OutOfRange) }
}

/// A direction in degrees [0, 360] to radians in [0, 2π) (360 → 0).
fn direction(deg: f64) -> Result<f64, Reason> {
    check_range(deg, 0.0, 360.0).map(|d| wrap_2pi(deg_to_rad(d)))
}

/// Optional number that must be followed by a unit letter `unit` when present.
fn with_unit(f: &Fields, i: usize, unit: char) -> Result<Option<f64>, Reason> {
    let v = f.num(i)?;
    if v.is_some() {
        match f.letter(i + 1)? {
            Some(c) if c == unit => {}
            None => {}
            Some(_) => return Err(Reason::BadField),
        }
    }
    Ok(v)
}

/// Reads a single-letter field that the crate also parsed; a non-empty field
/// the crate could not read as one letter is malformed.
fn letter(parsed: Option<char>, raw: &str) -> Result<Option<char>, Reason> {
    match parsed {
        Some(c) => Ok(Some(c)),
        None if raw.is_empty() => Ok(None),
        None => Err(Reason::BadField),
    }
}

fn service_of(talker: &str) -> u16 {
    match talker {
        "GP" => NavSatStatus::SERVICE_GPS,
        "GL" => NavSatStatus::SERVICE_GLONASS,
        "GA" => NavSatStatus::SERVICE_GALILEO,
        "GB" | "BD" => NavSatStatus::SERVICE_COMPASS,
        // GN (combined), GQ (QZSS), GI (NavIC), ...: which systems were used is unknown.
        _ => 0,
    }
}

/// NMEA 2.3+ mode indicator → fix status; `Err` when it marks no usable GNSS fix.
fn mode_status(mode: char) -> Result<i8, Reason> {
    match mode {
        'A' | 'P' => Ok(NavSatStatus::STATUS_FIX),
        'D' => Ok(NavSatStatus::STATUS_SBAS_FIX),
        'R' | 'F' => Ok(NavSatStatus::STATUS_GBAS_FIX),
        'N' | 'V' => Err(Reason::StatusInvalid),
        'E' | 'M' | 'S' => Err(Reason::NotGnssFix),
        _ => Err(Reason::BadField),
    }
}

fn velocity_mode(mode: Option<char>) -> Result<u8, Reason> {
    Ok(match mode {
        None => GnssVelocity::MODE_UNKNOWN,
        Some('A') => GnssVelocity::MODE_AUTONOMOUS,
        Some('D') => GnssVelocity::MODE_DIFFERENTIAL,
        Some('E') => GnssVelocity::MODE_ESTIMATED,
        Some('R') => GnssVelocity::MODE_RTK_FIXED,
        Some('F') => GnssVelocity::MODE_RTK_FLOAT,
        Some('P') => GnssVelocity::MODE_PRECISE,
        Some('M') => GnssVelocity::MODE_MANUAL,
        Some('S') => GnssVelocity::MODE_SIMULATOR,
        Some('N') | Some('V') => return Err(Reason::StatusInvalid),
        Some(_) => return Err(Reason::BadField),
    })
}

/// NMEA 4.1 navigational status (RMC, GNS): S safe, C caution, U unsafe,
/// V "not valid" — which means the equipment gives no integrity indication,
/// not that the position is invalid. Checked for form only.
fn nav_status(c: Option<char>) -> Result<(), Reason> {
    match c {
        None | Some('S' | 'C' | 'U' | 'V') => Ok(()),
        Some(_) => Err(Reason::BadField),
    }
}

fn epoch(t: &str) -> Result<Option<String>, Reason> {
    if t.is_empty() {
        return Ok(None);
    }
    parse_time_of_day(t)?;
    Ok(Some(t.to_owned()))
}

fn position(f: &Fields, lat: usize) -> Result<(f64, f64), Reason> {
    let la = parse_coordinate(f.text(lat), f.text(lat + 1), true)?;
    let lo = parse_coordinate(f.text(lat + 2), f.text(lat + 3), false)?;
    Ok((la, lo))
}

fn altitude(v: Option<f64>, cfg: &BridgeConfig) -> Result<Option<f64>, Reason> {
    v.map(|a| check_range(a, cfg.limits.min_altitude_m, cfg.limits.max_altitude_m)).transpose()
}

fn hdop(v: Option<f64>) -> Result<Option<f64>, Reason> {
    v.map(|h| check_range(h, 0.0, 1000.0)).transpose()
}

fn speed(v: f64, cfg: &BridgeConfig) -> Result<f64, Reason> {
    check_range(v, 0.0, cfg.limits.max_speed_mps)
}

/// Decodes one `$` frame that passed framing and checksum.
pub(crate) fn decode(frame: &NmeaFrame<'_>, cfg: &BridgeConfig) -> Decoded {
    let f = Fields::new(&frame.fields);
    match NmeaSentence::parse(frame) {
        NmeaSentence::Gga(s) => gga(&s, &f, frame.talker, cfg),
        NmeaSentence::Gns(s) => gns(&s, &f, frame.talker, cfg),
        NmeaSentence::Rmc(s) => rmc(&s, &f, frame.talker, cfg),
        NmeaSentence::Gll(s) => gll(&s, &f, frame.talker),
        NmeaSentence::Vtg(s) => vtg(&s, &f, cfg),
        NmeaSentence::Gst(_) => gst(&f),
        NmeaSentence::Zda(s) => zda(&s, &f),
        NmeaSentence::Hdt(_) => hdt(&f, cfg),
        NmeaSentence::Ths(s) => ths(&s, &f, cfg),
        NmeaSentence::Hdg(s) => hdg(&s, &f, cfg),
        NmeaSentence::Hdm(_) => hdm(&f, cfg),
        NmeaSentence::Rot(s) => rot(&s, &f, cfg),
        NmeaSentence::Vhw(_) => vhw(&f, cfg),
        NmeaSentence::Vbw(s) => vbw(&s, &f, cfg),
        NmeaSentence::Vlw(_) => vlw(&f),
        NmeaSentence::Mwv(s) => mwv(&s, &f, cfg),
        NmeaSentence::Mwd(_) => mwd(&f, cfg),
        NmeaSentence::Dpt(_) => dpt(&f, cfg),
        NmeaSentence::Dbt(_) => dbt(&f, cfg),
        NmeaSentence::Rsa(s) => rsa(&s, &f, cfg),
        NmeaSentence::Vdr(_) => vdr(&f, cfg),
        _ => Err(Reason::UnknownSentence),
    }
}

/// GGA: `time,lat,N,lon,E,quality,numSats,hdop,alt,M,geoidSep,M,dgpsAge,station`
///        0    1  2  3  4    5       6      7   8  9    10    11    12      13
fn gga(s: &nmea_0183_rs::nmea::Gga, f: &Fields, talker: &str, cfg: &BridgeConfig) -> Decoded {
    let quality = match s.quality {
        Some(q) => q,
        None if f.text(5).is_empty() => return Err(Reason::EmptyFields),
        None => return Err(Reason::BadField),
    };
    let status = match quality {
        0 => return Err(Reason::StatusInvalid),
        1 | 3 => NavSatStatus::STATUS_FIX,
        2 | 9 => NavSatStatus::STATUS_SBAS_FIX,
        4 | 5 => NavSatStatus::STATUS_GBAS_FIX,
        6..=8 => return Err(Reason::NotGnssFix),
        _ => return Err(Reason::OutOfRange),
    };
    let epoch = epoch(f.text(0))?;
    let (lat, lon) = position(f, 1)?;
    let hdop = hdop(f.num(7)?)?;
    let alt = altitude(with_unit(f, 8, 'M')?, cfg)?;
    let sep = with_unit(f, 10, 'M')?.map(|v| check_range(v, -200.0, 200.0)).transpose()?;
    Ok(vec![Observation::Position(PositionObs {
        kind: FixKind::Gga,
        epoch,
        lat_deg: lat,
        lon_deg: lon,
        status,
        service: service_of(talker),
        hdop,
        alt_msl_m: alt,
        geoid_sep_m: sep,
    })])
}

/// GNS: `time,lat,N,lon,E,mode,numSats,hdop,altMSL,geoidSep,dgpsAge,station[,navStatus]`
///        0    1  2  3  4   5     6     7     8      9        10     11       12
/// `mode` has one letter per constellation (GPS, GLONASS, Galileo, BeiDou, ...).
fn gns(s: &nmea_0183_rs::nmea::Gns, f: &Fields, talker: &str, cfg: &BridgeConfig) -> Decoded {
    let mode = s.mode.as_deref().unwrap_or("");
    if mode.is_empty() {
        return Err(Reason::EmptyFields);
    }
    let mut best: Option<i8> = None;
    let mut worst_reason = Reason::StatusInvalid;
    for c in mode.chars() {
        match mode_status(c) {
            Ok(st) => best = Some(best.map_or(st, |b| b.max(st))),
            Err(Reason::BadField) => return Err(Reason::BadField),
            Err(Reason::NotGnssFix) => worst_reason = Reason::NotGnssFix,
            Err(_) => {}
        }
    }
    let Some(status) = best else { return Err(worst_reason) };
    nav_status(letter(s.nav_status, f.text(12))?)?;
    let epoch = epoch(f.text(0))?;
    let (lat, lon) = position(f, 1)?;
    let hdop = hdop(f.num(7)?)?;
    let alt = altitude(f.num(8)?, cfg)?;
    let sep = f.num(9)?.map(|v| check_range(v, -200.0, 200.0)).transpose()?;
    Ok(vec![Observation::Position(PositionObs {
        kind: FixKind::Gns,
        epoch,
        lat_deg: lat,
        lon_deg: lon,
        status,
        service: service_of(talker),
        hdop,
        alt_msl_m: alt,
        geoid_sep_m: sep,
    })])
}

/// Course and speed, shared by RMC and VTG. An empty course is accepted only
/// with a zero speed (course 0, a zero vector); otherwise there is no vector
/// to publish (u-blox blanks the course when it is not valid).
fn course_speed(cog_deg: Option<f64>, sog_mps: f64) -> Result<f64, Reason> {
    match cog_deg {
        Some(c) => direction(c),
        None if sog_mps == 0.0 => Ok(0.0),
        None => Err(Reason::StatusInvalid),
    }
}

/// RMC: `time,status,lat,N,lon,E,sog,cog,date,magVar,E/W[,mode[,navStatus]]`
///        0     1    2  3  4  5  6   7   8     9     10    11     12
/// sog in knots, cog in degrees true.
fn rmc(s: &nmea_0183_rs::nmea::Rmc, f: &Fields, talker: &str, cfg: &BridgeConfig) -> Decoded {
    match letter(s.status, f.text(1))? {
        Some('A') => {}
        Some('V') => return Err(Reason::StatusInvalid),
        Some(_) => return Err(Reason::BadField),
        None => return Err(Reason::EmptyFields),
    }
    let mode = letter(s.pos_mode, f.text(11))?;
    nav_status(letter(s.nav_status, f.text(12))?)?;
    let epoch = epoch(f.text(0))?;
    if !f.text(8).is_empty() {
        parse_ddmmyy(f.text(8))?;
    }
    let (lat, lon) = position(f, 2)?;
    let sog = f.num(6)?.map(|k| speed(k * KNOT_MPS, cfg)).transpose()?;
    let cog = f.num(7)?;
    if cog.is_some() {
        direction(cog.unwrap_or(0.0))?;
    }
    if !f.text(9).is_empty() {
        check_range(f.req_num(9)?, 0.0, 180.0)?;
    }
    let mut out = Vec::new();
    match mode.map(mode_status) {
        None => out.push(NavSatStatus::STATUS_FIX),
        Some(Ok(st)) => out.push(st),
        Some(Err(Reason::NotGnssFix)) => {}
        Some(Err(e)) => return Err(e),
    }
    let mut obs: Vec<Observation> = out
        .into_iter()
        .map(|status| {
            Observation::Position(PositionObs {
                kind: FixKind::Rmc,
                epoch: epoch.clone(),
                lat_deg: lat,
                lon_deg: lon,
                status,
                service: service_of(talker),
                hdop: None,
                alt_msl_m: None,
                geoid_sep_m: None,
            })
        })
        .collect();
    if let Some(sog) = sog
        && let Ok(cog) = course_speed(cog, sog)
    {
        obs.push(Observation::Velocity(VelocityObs {
            rank: 0,
            cog_rad: cog,
            sog_mps: sog,
            mode: velocity_mode(mode)?,
        }));
    }
    if obs.is_empty() {
        return Err(Reason::NotGnssFix);
    }
    Ok(obs)
}

/// GLL: `lat,N,lon,E[,time,status[,mode]]` (NMEA 1.5 sends only the first four).
///        0  1  2  3   4     5      6
fn gll(s: &nmea_0183_rs::nmea::Gll, f: &Fields, talker: &str) -> Decoded {
    if f.exists(5) {
        match letter(s.status, f.text(5))? {
            Some('A') => {}
            Some('V') => return Err(Reason::StatusInvalid),
            Some(_) => return Err(Reason::BadField),
            None => return Err(Reason::EmptyFields),
        }
    }
    let status = match letter(s.mode, f.text(6))? {
        None => NavSatStatus::STATUS_FIX,
        Some(m) => mode_status(m)?,
    };
    let epoch = epoch(f.text(4))?;
    let (lat, lon) = position(f, 0)?;
    Ok(vec![Observation::Position(PositionObs {
        kind: FixKind::Gll,
        epoch,
        lat_deg: lat,
        lon_deg: lon,
        status,
        service: service_of(talker),
        hdop: None,
        alt_msl_m: None,
        geoid_sep_m: None,
    })])
}

/// VTG: `cogT,T,cogM,M,sogKn,N,sogKmh,K[,mode]`
///        0   1  2   3   4   5   6    7   8
fn vtg(s: &nmea_0183_rs::nmea::Vtg, f: &Fields, cfg: &BridgeConfig) -> Decoded {
    let mode = velocity_mode(letter(s.mode, f.text(8))?)?;
    let cog = with_unit(f, 0, 'T')?;
    with_unit(f, 2, 'M')?;
    let sog = match (with_unit(f, 4, 'N')?, with_unit(f, 6, 'K')?) {
        (Some(kn), _) => kn * KNOT_MPS,
        (None, Some(kmh)) => kmh * KMH_MPS,
        (None, None) => return Err(Reason::EmptyFields),
    };
    let sog = speed(sog, cfg)?;
    let cog = course_speed(cog, sog)?;
    Ok(vec![Observation::Velocity(VelocityObs { rank: 1, cog_rad: cog, sog_mps: sog, mode })])
}

/// GST: `time,rangeRms,stdMajor,stdMinor,orient,stdLat,stdLon,stdAlt` (σ in m,
///        0     1        2        3       4      5      6      7
/// orient in degrees true of the semi-major axis).
fn gst(f: &Fields) -> Decoded {
    epoch(f.text(0))?;
    let sigma = |i: usize| f.num(i)?.map(|v| check_range(v, 0.0, 1e7)).transpose();
    let orient = f.num(4)?.map(direction).transpose()?;
    let obs = GstObs {
        std_major_m: sigma(2)?,
        std_minor_m: sigma(3)?,
        orient_rad: orient,
        std_lat_m: sigma(5)?,
        std_lon_m: sigma(6)?,
        std_alt_m: sigma(7)?,
    };
    if obs.std_lat_m.is_none() && obs.std_lon_m.is_none() && obs.std_major_m.is_none() {
        return Err(Reason::EmptyFields);
    }
    Ok(vec![Observation::Gst(obs)])
}

/// ZDA: `time,day,month,year,zoneHours,zoneMinutes`
pub(crate) fn zda_date(f: &Fields) -> Result<(f64, Date), Reason> {
    let tod = parse_time_of_day(f.text(0))?;
    let (d, m, y) = (f.text(1), f.text(2), f.text(3));
    if d.is_empty() || m.is_empty() || y.is_empty() {
        return Err(Reason::EmptyFields);
    }
    let num = |t: &str| crate::fields::parse_uint(t).ok_or(Reason::BadField);
    let (d, m, y) = (num(d)?, num(m)?, num(y)?);
    if !(1980..=2200).contains(&y) {
        return Err(Reason::OutOfRange);
    }
    let date = Date::new(y as i32, m, d).ok_or(Reason::OutOfRange)?;
    Ok((tod, date))
}

fn zda(_s: &nmea_0183_rs::nmea::Zda, f: &Fields) -> Decoded {
    zda_date(f)?;
    if let Some(h) = f.num(4)? {
        check_range(h, -13.0, 13.0)?;
    }
    if let Some(m) = f.num(5)? {
        check_range(m, 0.0, 59.0)?;
    }
    Ok(vec![Observation::Time])
}

fn true_heading(raw_deg: f64, correction_rad: f64, reference: u8, source: u8) -> Result<Vec<Observation>, Reason> {
    let raw = direction(raw_deg)?;
    Ok(vec![Observation::Heading(HeadingObs {
        heading_rad: wrap_2pi(raw + correction_rad),
        raw_rad: raw,
        reference,
        source,
    })])
}

/// HDT: `heading,T` (degrees true, from a gyro or GNSS compass).
fn hdt(f: &Fields, cfg: &BridgeConfig) -> Decoded {
    let h = with_unit(f, 0, 'T')?.ok_or(Reason::EmptyFields)?;
    true_heading(h, cfg.heading.gyro_error_rad, Heading::REFERENCE_TRUE, Heading::SOURCE_HDT)
}

/// THS: `heading,mode` (degrees true; mode A autonomous, E estimated,
/// M manual, S simulator, V not valid; only A and E are published).
fn ths(s: &nmea_0183_rs::nmea::Ths, f: &Fields, cfg: &BridgeConfig) -> Decoded {
    match letter(s.mode, f.text(1))? {
        Some('A') | Some('E') => {}
        Some('V') | Some('M') | Some('S') => return Err(Reason::StatusInvalid),
        Some(_) => return Err(Reason::BadField),
        None => return Err(Reason::EmptyFields),
    }
    let h = f.req_num(0)?;
    true_heading(h, cfg.heading.gyro_error_rad, Heading::REFERENCE_TRUE, Heading::SOURCE_THS)
}

/// A signed magnetic angle from `value,E/W` (east positive) \[rad\].
fn east_west(f: &Fields, i: usize, parsed_ew: Option<char>, limit_deg: f64) -> Result<Option<f64>, Reason> {
    let v = f.num(i)?;
    let ew = letter(parsed_ew, f.text(i + 1))?;
    match (v, ew) {
        (None, None) => Ok(None),
        (Some(v), Some('E')) => Ok(Some(deg_to_rad(check_range(v, 0.0, limit_deg)?))),
        (Some(v), Some('W')) => Ok(Some(-deg_to_rad(check_range(v, 0.0, limit_deg)?))),
        // A hemisphere letter without a value ("70.6,,,,W") gives nothing.
        (None, Some(_)) => Ok(None),
        (Some(_), None) => Err(Reason::EmptyFields),
        (Some(_), Some(_)) => Err(Reason::BadField),
    }
}

/// HDG: `sensorHeading,deviation,E/W,variation,E/W` (degrees; magnetic sensor
/// heading; true = sensor + deviation + variation, east positive). Missing
/// deviation / variation fields fall back to the configured values.
fn hdg(s: &nmea_0183_rs::nmea::Hdg, f: &Fields, cfg: &BridgeConfig) -> Decoded {
    let h = f.req_num(0)?;
    let dev = east_west(f, 1, s.deviation_ew, 180.0)?.unwrap_or(cfg.heading.magnetic_deviation_rad);
    let var = east_west(f, 3, s.variation_ew, 180.0)?.unwrap_or(cfg.heading.magnetic_variation_rad);
    true_heading(h, dev + var, Heading::REFERENCE_MAGNETIC, Heading::SOURCE_HDG)
}

/// HDM: `heading,M` (degrees magnetic; true = magnetic + variation, plus the
/// configured deviation when `heading.hdm_includes_deviation` is false).
fn hdm(f: &Fields, cfg: &BridgeConfig) -> Decoded {
    let h = with_unit(f, 0, 'M')?.ok_or(Reason::EmptyFields)?;
    let mut corr = cfg.heading.magnetic_variation_rad;
    if !cfg.heading.hdm_includes_deviation {
        corr += cfg.heading.magnetic_deviation_rad;
    }
    true_heading(h, corr, Heading::REFERENCE_MAGNETIC, Heading::SOURCE_HDM)
}

/// ROT: `rate,status` (degrees per minute, negative: bow turns to port; A valid).
fn rot(s: &nmea_0183_rs::nmea::Rot, f: &Fields, cfg: &BridgeConfig) -> Decoded {
    match letter(s.valid, f.text(1))? {
        Some('A') => {}
        Some('V') => return Err(Reason::StatusInvalid),
        Some(_) => return Err(Reason::BadField),
        None => return Err(Reason::EmptyFields),
    }
    let r = deg_per_min_to_radps(f.req_num(0)?);
    let m = cfg.limits.max_rate_of_turn_radps;
    Ok(vec![Observation::RateOfTurn(check_range(r, -m, m)?)])
}

/// VHW: `hdgT,T,hdgM,M,speedKn,N,speedKmh,K` (the headings are not used).
///        0   1  2   3   4     5    6     7
fn vhw(f: &Fields, cfg: &BridgeConfig) -> Decoded {
    with_unit(f, 0, 'T')?.map(direction).transpose()?;
    with_unit(f, 2, 'M')?.map(direction).transpose()?;
    let v = match (with_unit(f, 4, 'N')?, with_unit(f, 6, 'K')?) {
        (Some(kn), _) => kn * KNOT_MPS,
        (None, Some(kmh)) => kmh * KMH_MPS,
        (None, None) => return Err(Reason::EmptyFields),
    };
    let m = cfg.limits.max_speed_mps;
    Ok(vec![Observation::WaterSpeed(WaterSpeedObs {
        longitudinal_mps: check_range(v, -m, m)?,
        transverse_mps: None,
        source: WaterSpeed::SOURCE_VHW,
    })])
}

/// VBW: `longWater,transWater,A/V,longGround,transGround,A/V[,sternTransWater,A/V,sternTransGround,A/V]`
///         0          1       2      3           4        5
/// knots; longitudinal positive ahead, transverse positive to starboard
/// (IEC 61162-1: "-" = astern / port). Only the water-referenced part is
/// published (WaterSpeed has no ground-referenced fields).
fn vbw(s: &nmea_0183_rs::nmea::Vbw, f: &Fields, cfg: &BridgeConfig) -> Decoded {
    match letter(s.water_spd_status, f.text(2))? {
        Some('A') => {}
        Some('V') => return Err(Reason::StatusInvalid),
        Some(_) => return Err(Reason::BadField),
        None => return Err(Reason::EmptyFields),
    }
    let m = cfg.limits.max_speed_mps;
    let lon = check_range(f.req_num(0)? * KNOT_MPS, -m, m)?;
    let tr = f.num(1)?.map(|t| check_range(t * KNOT_MPS, -m, m)).transpose()?;
    // Ground speeds are checked for sanity even though they are not published.
    for i in [3, 4] {
        f.num(i)?;
    }
    Ok(vec![Observation::WaterSpeed(WaterSpeedObs {
        longitudinal_mps: lon,
        transverse_mps: tr,
        source: WaterSpeed::SOURCE_VBW,
    })])
}

/// VLW: `totalWater,N,tripWater,N[,totalGround,N,tripGround,N]` (nautical miles).
fn vlw(f: &Fields) -> Decoded {
    let total = with_unit(f, 0, 'N')?.ok_or(Reason::EmptyFields)?;
    let trip = with_unit(f, 2, 'N')?.ok_or(Reason::EmptyFields)?;
    let total = check_range(total, 0.0, 1e7)? * NAUTICAL_MILE_M;
    let trip = check_range(trip, 0.0, 1e7)? * NAUTICAL_MILE_M;
    Ok(vec![Observation::Distance(total, trip)])
}

/// MWV: `angle,R/T,speed,unit[,status]` (degrees from the bow, clockwise;
/// unit K km/h, M m/s, N knots, S statute mph; status A valid — old
/// instruments omit it, which is accepted).
fn mwv(s: &nmea_0183_rs::nmea::Mwv, f: &Fields, cfg: &BridgeConfig) -> Decoded {
    if f.exists(4) {
        match letter(s.status, f.text(4))? {
            Some('A') | None => {}
            Some('V') => return Err(Reason::StatusInvalid),
            Some(_) => return Err(Reason::BadField),
        }
    }
    let reference = match letter(s.reference, f.text(1))? {
        Some('R') => Wind::REFERENCE_APPARENT,
        Some('T') => Wind::REFERENCE_THEORETICAL,
        Some(_) => return Err(Reason::BadField),
        None => return Err(Reason::EmptyFields),
    };
    let angle = direction(f.req_num(0)?)?;
    let v = f.req_num(2)?;
    let scale = match letter(s.speed_units, f.text(3))? {
        Some('K') => KMH_MPS,
        Some('M') => 1.0,
        Some('N') => KNOT_MPS,
        Some('S') => MPH_MPS,
        Some(_) => return Err(Reason::BadField),
        None => return Err(Reason::EmptyFields),
    };
    let speed = check_range(v * scale, 0.0, cfg.limits.max_wind_speed_mps)?;
    Ok(vec![Observation::Wind { direction_rad: angle, speed_mps: speed, reference }])
}

/// MWD: `dirTrue,T,dirMag,M,speedKn,N,speedMps,M` (direction the wind blows
/// FROM; a magnetic-only direction is corrected with the configured variation).
fn mwd(f: &Fields, cfg: &BridgeConfig) -> Decoded {
    let dir = match (with_unit(f, 0, 'T')?, with_unit(f, 2, 'M')?) {
        (Some(t), _) => direction(t)?,
        (None, Some(m)) => wrap_2pi(direction(m)? + cfg.heading.magnetic_variation_rad),
        (None, None) => return Err(Reason::EmptyFields),
    };
    let speed = match (with_unit(f, 6, 'M')?, with_unit(f, 4, 'N')?) {
        (Some(ms), _) => ms,
        (None, Some(kn)) => kn * KNOT_MPS,
        (None, None) => return Err(Reason::EmptyFields),
    };
    let speed = check_range(speed, 0.0, cfg.limits.max_wind_speed_mps)?;
    Ok(vec![Observation::Wind { direction_rad: dir, speed_mps: speed, reference: Wind::REFERENCE_TRUE_NORTH }])
}

/// DPT: `depth,offset[,maxRange]` (metres; depth below the transducer; offset
/// positive = transducer to waterline, negative = transducer to keel).
fn dpt(f: &Fields, cfg: &BridgeConfig) -> Decoded {
    let d = check_range(f.req_num(0)?, 0.0, cfg.limits.max_depth_m)?;
    let off = f.num(1)?.map(|o| check_range(o, -100.0, 100.0)).transpose()?;
    if let Some(r) = f.num(2)? {
        check_range(r, 0.0, 1e5)?;
    }
    Ok(vec![Observation::Depth(DepthObs { below_transducer_m: d, offset_m: off, source: Depth::SOURCE_DPT })])
}

/// DBT: `feet,f,metres,M,fathoms,F` (depth below the transducer; the metres
/// field is used, else feet, else fathoms).
fn dbt(f: &Fields, cfg: &BridgeConfig) -> Decoded {
    let d = match (with_unit(f, 2, 'M')?, with_unit(f, 0, 'f')?, with_unit(f, 4, 'F')?) {
        (Some(m), _, _) => m,
        (None, Some(ft), _) => ft * FOOT_M,
        (None, None, Some(fa)) => fa * FATHOM_M,
        (None, None, None) => return Err(Reason::EmptyFields),
    };
    let d = check_range(d, 0.0, cfg.limits.max_depth_m)?;
    Ok(vec![Observation::Depth(DepthObs { below_transducer_m: d, offset_m: None, source: Depth::SOURCE_DBT })])
}

/// RSA: `starboard,A/V,port,A/V` (degrees; negative: bow turns to port).
fn rsa(s: &nmea_0183_rs::nmea::Rsa, f: &Fields, cfg: &BridgeConfig) -> Decoded {
    let m = cfg.limits.max_rudder_angle_rad;
    let side = |i: usize, st: Option<char>| -> Result<Option<f64>, Reason> {
        let v = f.num(i)?;
        match letter(st, f.text(i + 1))? {
            Some('A') => Ok(Some(check_range(deg_to_rad(v.ok_or(Reason::EmptyFields)?), -m, m)?)),
            Some('V') | None => Ok(None),
            Some(_) => Err(Reason::BadField),
        }
    };
    let starboard = side(0, s.starboard_status)?;
    let port = side(2, s.port_status)?;
    if starboard.is_none() && port.is_none() {
        return Err(Reason::StatusInvalid);
    }
    Ok(vec![Observation::Rudder { starboard, port }])
}

/// VDR: `setTrue,T,setMag,M,drift,N` (set = direction the current flows
/// TOWARDS, degrees; drift in knots).
fn vdr(f: &Fields, cfg: &BridgeConfig) -> Decoded {
    let set = match (with_unit(f, 0, 'T')?, with_unit(f, 2, 'M')?) {
        (Some(t), _) => direction(t)?,
        (None, Some(m)) => wrap_2pi(direction(m)? + cfg.heading.magnetic_variation_rad),
        (None, None) => return Err(Reason::EmptyFields),
    };
    let drift = with_unit(f, 4, 'N')?.ok_or(Reason::EmptyFields)? * KNOT_MPS;
    Ok(vec![Observation::Current { set_rad: set, drift_mps: speed(drift, cfg)? }])
}
