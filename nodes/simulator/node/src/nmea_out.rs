//! NMEA 0183 sentences as ship sensors send them: `$<talker><type>,…*hh`,
//! checksum the XOR of every byte between `$` and `*`, no CR/LF (the sender
//! adds it). Pure formatting, SI in.
//!
//! Field precision (what real equipment of each kind sends, and what keeps
//! the decoded value within the stated resolution):
//!
//! | field | format | resolution |
//! |---|---|---|
//! | latitude / longitude (GGA, RMC) | `ddmm.mmmmmmm` / `dddmm.mmmmmmm` (7 decimals of a minute, as survey receivers send) | 0.19 mm |
//! | UTC time | `hhmmss.ss` | 10 ms |
//! | altitude, geoid separation (GGA) | metres, 2 decimals | 1 cm |
//! | σ (GST) | metres, 3 decimals | 1 mm |
//! | speeds (RMC, VTG, VHW, VBW) | knots (and km/h), 3 decimals | 0.26 mm/s |
//! | course, heading (RMC, VTG, HDT, VHW) | degrees, 2 decimals | 0.01° |
//! | rate of turn (ROT) | degrees per minute, 2 decimals | 0.01°/min |
//! | apparent wind (MWV) | angle 1 decimal, knots 2 decimals | 0.1°, 0.005 m/s |
//! | rudder (RSA) | degrees, 2 decimals | 0.01° |
//! | depth (DPT) | metres, 2 decimals | 1 cm |
//!
//! Every sentence is at most 82 characters with CR/LF (the standard's limit;
//! the bridge accepts up to 102).

use std::fmt::Write as _;
use usv_navmath::GeoPoint;
use usv_navmath::angle::wrap_2pi;
use usv_navmath::units::KNOT_MPS;

/// `$body*hh`.
pub fn with_checksum(body: &str) -> String {
    let sum = body.bytes().fold(0u8, |a, b| a ^ b);
    format!("${body}*{sum:02X}")
}

/// Decimals of a minute of arc in GGA and RMC positions.
pub const POSITION_MINUTE_DECIMALS: usize = 7;

/// A UTC instant for NMEA time fields, whole centiseconds since the Unix
/// epoch (so time of day and date are rounded together: 23:59:59.996 is
/// 00:00:00.00 of the next day, never 24:00:00.00).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Utc {
    centis: i64,
}

const CENTIS_PER_DAY: i64 = 8_640_000;

impl Utc {
    /// From seconds since the Unix epoch; `None` when not finite or before
    /// 1970 or after 9999 (no such date can be written in ZDA).
    pub fn from_unix_s(unix_s: f64) -> Option<Utc> {
        if !(unix_s.is_finite() && (0.0..253_402_300_800.0).contains(&unix_s)) {
            return None;
        }
        Some(Utc { centis: (unix_s * 100.0).round() as i64 })
    }

    pub fn unix_s(self) -> f64 {
        self.centis as f64 / 100.0
    }

    /// `hhmmss.ss`.
    pub fn time_field(self) -> String {
        let tod = self.centis.rem_euclid(CENTIS_PER_DAY);
        let (h, rem) = (tod / 360_000, tod % 360_000);
        let (m, rem) = (rem / 6000, rem % 6000);
        format!("{h:02}{m:02}{:02}.{:02}", rem / 100, rem % 100)
    }

    /// The second of the minute, 0–59 (AIS time stamps).
    pub fn second(self) -> u8 {
        ((self.centis.rem_euclid(6000)) / 100) as u8
    }

    /// (year, month, day) of the proleptic Gregorian calendar.
    pub fn date(self) -> (i64, u32, u32) {
        civil_from_days(self.centis.div_euclid(CENTIS_PER_DAY))
    }

    /// `ddmmyy` (RMC).
    pub fn ddmmyy(self) -> String {
        let (y, m, d) = self.date();
        format!("{d:02}{m:02}{:02}", y.rem_euclid(100))
    }
}

/// Days since 1970-01-01 to (year, month, day) — H. Hinnant's `civil_from_days`.
pub fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

/// (year, month, day) to days since 1970-01-01 — H. Hinnant's `days_from_civil`.
pub fn days_from_civil(y: i64, m: u32, d: u32) -> i64 {
    let y = y - i64::from(m <= 2);
    let era = y.div_euclid(400);
    let yoe = y.rem_euclid(400);
    let m = i64::from(m);
    let doy = (153 * (if m > 2 { m - 3 } else { m + 9 }) + 2) / 5 + i64::from(d) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// `value` with `decimals`, never printed as `-0.00`.
fn signed(value: f64, decimals: usize) -> String {
    let s = format!("{value:.decimals$}");
    if s.starts_with('-') && s[1..].bytes().all(|b| b == b'0' || b == b'.') { s[1..].to_owned() } else { s }
}

/// A direction \[rad\] as degrees in `[0, 360)` with `decimals` (rounding
/// 359.999 up gives 0.00, not 360.00).
pub fn direction_deg(rad: f64, decimals: usize) -> String {
    let scale = 10f64.powi(decimals as i32);
    let mut d = (wrap_2pi(rad).to_degrees() * scale).round() / scale;
    if d >= 360.0 {
        d -= 360.0;
    }
    format!("{d:.decimals$}")
}

/// `ddmm.mmmmmmm,N` or `dddmm.mmmmmmm,E`, rounded once in integer units of
/// the last decimal so that minutes never print as 60.
fn coordinate(rad: f64, degree_digits: usize, positive: char, negative: char) -> String {
    let units_per_minute = 10u64.pow(POSITION_MINUTE_DECIMALS as u32);
    let total = (rad.abs().to_degrees() * 60.0 * units_per_minute as f64).round() as u64;
    let per_degree = 60 * units_per_minute;
    let (deg, rem) = (total / per_degree, total % per_degree);
    let (min, frac) = (rem / units_per_minute, rem % units_per_minute);
    let hemisphere = if rad < 0.0 && total != 0 { negative } else { positive };
    format!("{deg:0degree_digits$}{min:02}.{frac:0w$},{hemisphere}", w = POSITION_MINUTE_DECIMALS)
}

/// Latitude and longitude fields `lat,N,lon,E` (longitude wrapped into (−180°, 180°]).
pub fn position_fields(p: &GeoPoint) -> String {
    let lon = usv_navmath::angle::wrap_pi(p.lon_rad);
    format!("{},{}", coordinate(p.lat_rad, 2, 'N', 'S'), coordinate(lon, 3, 'E', 'W'))
}

fn knots(mps: f64) -> f64 {
    mps / KNOT_MPS
}

/// GNSS fix quality and geometry for GGA.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixQuality {
    /// GGA quality indicator (1 = autonomous GNSS fix).
    pub quality: u8,
    pub satellites: u8,
    pub hdop: f64,
}

/// GGA: `time,lat,N,lon,E,quality,sats,hdop,alt,M,sep,M,,`. `alt_msl_m` is
/// the antenna above mean sea level, `geoid_sep_m` the geoid above the
/// ellipsoid (the bridge adds them for the ellipsoidal height).
pub fn gga(talker: &str, t: Utc, p: &GeoPoint, q: FixQuality, alt_msl_m: f64, geoid_sep_m: f64) -> String {
    with_checksum(&format!(
        "{talker}GGA,{},{},{},{:02},{:.1},{},M,{},M,,",
        t.time_field(),
        position_fields(p),
        q.quality,
        q.satellites,
        q.hdop,
        signed(alt_msl_m, 2),
        signed(geoid_sep_m, 2)
    ))
}

/// RMC (NMEA 2.3, mode A): `time,A,lat,N,lon,E,sog,cog,ddmmyy,,,A`.
pub fn rmc(talker: &str, t: Utc, p: &GeoPoint, sog_mps: f64, cog_rad: f64) -> String {
    with_checksum(&format!(
        "{talker}RMC,{},A,{},{:.3},{},{},,,A",
        t.time_field(),
        position_fields(p),
        knots(sog_mps.max(0.0)),
        direction_deg(cog_rad, 2),
        t.ddmmyy()
    ))
}

/// VTG: `cog,T,,M,sog,N,sog,K,A` (no magnetic course: the receiver has no variation model).
pub fn vtg(talker: &str, sog_mps: f64, cog_rad: f64) -> String {
    let sog = sog_mps.max(0.0);
    with_checksum(&format!("{talker}VTG,{},T,,M,{:.3},N,{:.3},K,A", direction_deg(cog_rad, 2), knots(sog), sog * 3.6))
}

/// GST: `time,rms,major,minor,orient,σlat,σlon,σalt` — a circular error
/// (major = minor = σlat = σlon, orientation 0), metres.
pub fn gst(talker: &str, t: Utc, sigma_horizontal_m: f64, sigma_vertical_m: f64) -> String {
    let h = format!("{:.3}", sigma_horizontal_m.max(0.0));
    let v = format!("{:.3}", sigma_vertical_m.max(0.0));
    with_checksum(&format!("{talker}GST,{},{h},{h},{h},0.0,{h},{h},{v}", t.time_field()))
}

/// ZDA: `time,dd,mm,yyyy,00,00` (UTC, zone 0).
pub fn zda(talker: &str, t: Utc) -> String {
    let (y, m, d) = t.date();
    with_checksum(&format!("{talker}ZDA,{},{d:02},{m:02},{y:04},00,00", t.time_field()))
}

/// HDT: `heading,T`.
pub fn hdt(talker: &str, heading_rad: f64) -> String {
    with_checksum(&format!("{talker}HDT,{},T", direction_deg(heading_rad, 2)))
}

/// ROT: `rate,A`, degrees per minute, negative = bow to port.
pub fn rot(talker: &str, rate_radps: f64) -> String {
    with_checksum(&format!("{talker}ROT,{},A", signed(rate_radps.to_degrees() * 60.0, 2)))
}

/// VHW: `heading,T,,M,speed,N,speed,K` (the true heading from the gyro the
/// log is connected to, when there is one; no magnetic heading).
pub fn vhw(talker: &str, heading_rad: Option<f64>, speed_mps: f64) -> String {
    let h = heading_rad.map(|h| direction_deg(h, 2)).unwrap_or_default();
    with_checksum(&format!("{talker}VHW,{h},T,,M,{},N,{},K", signed(knots(speed_mps), 3), signed(speed_mps * 3.6, 3)))
}

/// VBW of a two-axis water log: `long,trans,A,,,V` (knots; longitudinal +
/// ahead, transverse + starboard; no ground-referenced speeds, status V).
pub fn vbw(talker: &str, longitudinal_mps: f64, transverse_mps: f64) -> String {
    with_checksum(&format!(
        "{talker}VBW,{},{},A,,,V",
        signed(knots(longitudinal_mps), 3),
        signed(knots(transverse_mps), 3)
    ))
}

/// MWV, relative (apparent) wind: `angle,R,speed,N,A` (angle the wind comes
/// FROM, clockwise from the bow; knots).
pub fn mwv(talker: &str, angle_rad: f64, speed_mps: f64) -> String {
    with_checksum(&format!("{talker}MWV,{},R,{:.2},N,A", direction_deg(angle_rad, 1), knots(speed_mps.max(0.0))))
}

/// RSA of a single rudder: `angle,A,,V` (degrees, negative = bow to port).
pub fn rsa(talker: &str, rudder_rad: f64) -> String {
    with_checksum(&format!("{talker}RSA,{},A,,V", signed(rudder_rad.to_degrees(), 2)))
}

/// DPT: `depth,offset,` (metres below the transducer; offset + to the
/// waterline, − to the keel; 0 = none). No depth (the bottom is lost): the
/// depth field empty, as sounders send it.
pub fn dpt(talker: &str, depth_m: Option<f64>, offset_m: f64) -> String {
    let depth = depth_m.map(|d| format!("{:.2}", d.max(0.0))).unwrap_or_default();
    let mut body = format!("{talker}DPT,{depth},");
    let _ = write!(body, "{},", signed(offset_m, 2));
    with_checksum(&body)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checksum_of_a_known_sentence() {
        // The example of the sensor bridge's crate documentation.
        assert_eq!(with_checksum("HEHDT,274.07,T"), "$HEHDT,274.07,T*19");
    }

    #[test]
    fn coordinates_round_without_sixty_minutes_and_keep_hemispheres() {
        let p = GeoPoint::from_degrees(46.0 + 59.999_999_99 / 60.0, -(30.0 + 0.5 / 60.0), 0.0);
        assert_eq!(position_fields(&p), "4700.0000000,N,03000.5000000,W");
        let p = GeoPoint::from_degrees(-1e-12, 179.999_999_999_9, 0.0);
        assert_eq!(position_fields(&p), "0000.0000000,N,18000.0000000,E");
    }

    #[test]
    fn times_and_dates_round_together() {
        // 2024-02-29 23:59:59.996 UTC rounds to 2024-03-01 00:00:00.00.
        let day = days_from_civil(2024, 2, 29);
        assert_eq!(civil_from_days(day), (2024, 2, 29));
        let t = Utc::from_unix_s(day as f64 * 86_400.0 + 86_399.996).unwrap_or(Utc { centis: 0 });
        assert_eq!(t.time_field(), "000000.00");
        assert_eq!(t.ddmmyy(), "010324");
        assert_eq!(zda("GP", t), with_checksum("GPZDA,000000.00,01,03,2024,00,00"));
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert!(Utc::from_unix_s(f64::NAN).is_none());
        assert!(Utc::from_unix_s(-1.0).is_none());
    }

    #[test]
    fn a_lost_bottom_is_an_empty_depth_field() {
        assert_eq!(dpt("SD", Some(12.345), 0.5), with_checksum("SDDPT,12.35,0.50,"));
        assert_eq!(dpt("SD", None, 0.5), with_checksum("SDDPT,,0.50,"));
        assert_eq!(dpt("SD", Some(-0.2), -1.0), with_checksum("SDDPT,0.00,-1.00,"));
    }

    #[test]
    fn the_second_of_the_minute_for_ais_time_stamps() {
        let at = |s: f64| Utc::from_unix_s(s).map(Utc::second);
        assert_eq!(at(1_748_757_600.0), Some(0));
        assert_eq!(at(1_748_757_659.99), Some(59));
        assert_eq!(at(1_748_757_659.996), Some(0), "rounds to the next minute with the time fields");
        assert_eq!(at(1_748_757_633.4), Some(33));
    }

    #[test]
    fn directions_never_print_360_and_zero_has_no_sign() {
        assert_eq!(direction_deg(-1e-9, 2), "0.00");
        assert_eq!(direction_deg(359.999f64.to_radians(), 2), "0.00");
        assert_eq!(signed(-0.0004, 3), "0.000");
        assert_eq!(signed(-0.0006, 3), "-0.001");
        assert_eq!(rot("TI", -1e-9), with_checksum("TIROT,0.00,A"));
    }

    #[test]
    fn sentences_fit_the_standard_length() {
        let t = Utc::from_unix_s(1_750_000_000.123).unwrap_or(Utc { centis: 0 });
        let p = GeoPoint::from_degrees(-46.123456789, -179.987654321, 0.0);
        let q = FixQuality { quality: 1, satellites: 12, hdop: 0.8 };
        let all = [
            gga("GP", t, &p, q, 999.99, -99.99),
            rmc("GP", t, &p, 51.4, 6.2),
            vtg("GP", 51.4, 6.2),
            gst("GP", t, 999.999, 999.999),
            zda("GP", t),
            hdt("HE", 6.2),
            rot("TI", -0.5),
            vhw("VW", Some(6.2), -25.7),
            vbw("VW", -25.7, -25.7),
            mwv("WI", 6.2, 99.0),
            rsa("RC", -0.61),
            dpt("SD", Some(9999.99), -99.99),
        ];
        for s in all {
            assert!(s.len() + 2 <= 82, "{} characters: {s}", s.len() + 2);
        }
    }
}
