//! Angles: wrapping, smallest signed difference, heading ↔ ROS yaw,
//! shortest-way interpolation, and the degrees-and-minutes human edge
//! (formatting for people, parsing of NMEA `ddmm.mmmm` fields).
//!
//! Non-finite inputs propagate as NaN through the arithmetic helpers: callers
//! check finiteness where the data enters (a NaN heading is a rejected
//! sample, not a heading of zero).

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::fmt;

/// Wraps into `[0, 2π)`.
pub fn wrap_2pi(a: f64) -> f64 {
    let r = a.rem_euclid(TAU);
    // rem_euclid of a tiny negative number rounds up to exactly 2π, which is
    // outside the promised half-open range.
    if r >= TAU { 0.0 } else { r }
}

/// Wraps into `(−π, π]`.
pub fn wrap_pi(a: f64) -> f64 {
    let r = wrap_2pi(a);
    if r > PI { r - TAU } else { r }
}

/// Smallest signed angle equivalent to `a`, in `(−π, π]` (Fossen's `ssa`).
pub fn ssa(a: f64) -> f64 {
    wrap_pi(a)
}

/// Signed difference `a − b` the short way round, in `(−π, π]`: positive when
/// `a` is clockwise of `b` for compass angles (`angle_diff(1°, 359°) = +2°`).
pub fn angle_diff(a: f64, b: f64) -> f64 {
    ssa(a - b)
}

/// Compass heading (clockwise from north, `[0, 2π)`) to ROS REP-103 yaw
/// (counter-clockwise from east, `(−π, π]`).
pub fn heading_to_enu_yaw(heading_rad: f64) -> f64 {
    wrap_pi(FRAC_PI_2 - heading_rad)
}

/// ROS REP-103 yaw (counter-clockwise from east) to compass heading
/// (clockwise from north, `[0, 2π)`). The map is its own inverse up to wrapping.
pub fn enu_yaw_to_heading(yaw_enu_rad: f64) -> f64 {
    wrap_2pi(FRAC_PI_2 - yaw_enu_rad)
}

/// Interpolates from `a` towards `b` along the shorter arc; `frac` = 0 gives
/// `a`, 1 gives `b`, values outside `[0, 1]` extrapolate. Result in `[0, 2π)`.
/// Exactly opposite angles are ambiguous; the arc then runs clockwise from `a`
/// because `ssa(π) = +π`.
pub fn interpolate_angle(a: f64, b: f64, frac: f64) -> f64 {
    wrap_2pi(a + frac * angle_diff(b, a))
}

/// Thousandths of a minute in `|angle|`, rounded, or `None` when not finite.
fn thousandths_of_minute(rad: f64) -> Option<u64> {
    if !rad.is_finite() {
        return None;
    }
    // A finite f64 angle in radians is at most ~1e308; the cast saturates,
    // which only matters for absurd inputs that are printed absurdly anyway.
    Some((rad.abs().to_degrees() * 60_000.0).round() as u64)
}

fn format_dm(rad: f64, positive: char, negative: char) -> String {
    let Some(t) = thousandths_of_minute(rad) else {
        return "invalid".to_owned();
    };
    let deg = t / 60_000;
    let rem = t % 60_000;
    // Decide the hemisphere after rounding so that a value that prints as zero
    // never prints as "S" or "W".
    let hemi = if t == 0 || rad > 0.0 { positive } else { negative };
    format!("{deg}°{:02}.{:03}′{hemi}", rem / 1000, rem % 1000)
}

/// Latitude for people: `"46°18.930′N"` (degrees, minutes to 0.001′ ≈ 1.9 m).
/// Non-finite input gives `"invalid"`.
pub fn format_lat_dm(lat_rad: f64) -> String {
    format_dm(lat_rad, 'N', 'S')
}

/// Longitude for people: `"30°41.580′E"`, wrapped into `(−180°, 180°]` first.
/// Non-finite input gives `"invalid"`.
pub fn format_lon_dm(lon_rad: f64) -> String {
    format_dm(wrap_pi(lon_rad), 'E', 'W')
}

/// Why an NMEA latitude or longitude field was not accepted.
#[derive(Debug, Clone, PartialEq)]
pub enum NmeaCoordError {
    /// The number or the hemisphere field is empty (no position in the sentence).
    EmptyField,
    /// The number is not `d…dmm[.m…]` with the allowed count of degree digits.
    Malformed { field: String },
    /// The hemisphere letter is not one of the two expected.
    BadHemisphere { found: String, expected: &'static str },
    /// Minutes at or above 60.
    MinutesOutOfRange { minutes: f64 },
    /// Degrees beyond 90 (latitude) or 180 (longitude).
    DegreesOutOfRange { degrees: f64, limit_deg: f64 },
}

impl fmt::Display for NmeaCoordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NmeaCoordError::EmptyField => write!(f, "empty coordinate field"),
            NmeaCoordError::Malformed { field } => write!(f, "malformed coordinate {field:?}"),
            NmeaCoordError::BadHemisphere { found, expected } => {
                write!(f, "hemisphere {found:?}, expected one of {expected}")
            }
            NmeaCoordError::MinutesOutOfRange { minutes } => write!(f, "minutes {minutes} not below 60"),
            NmeaCoordError::DegreesOutOfRange { degrees, limit_deg } => {
                write!(f, "{degrees}° beyond ±{limit_deg}°")
            }
        }
    }
}

impl std::error::Error for NmeaCoordError {}

/// Parses `d…dmm[.mmmm]` with at most `max_deg_digits` degree digits into
/// unsigned degrees. Digits only: no sign, exponent, spaces or `NaN`.
fn parse_ddmm(field: &str, max_deg_digits: usize) -> Result<f64, NmeaCoordError> {
    if field.is_empty() {
        return Err(NmeaCoordError::EmptyField);
    }
    let malformed = || NmeaCoordError::Malformed { field: field.to_owned() };
    let (int_part, frac_part) = match field.split_once('.') {
        Some((i, f)) => (i, f),
        None => (field, ""),
    };
    let all_digits = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
    if !all_digits(int_part) || !all_digits(frac_part) {
        return Err(malformed());
    }
    // Two integer digits of minutes are required; receivers that drop leading
    // zeros of the degrees ("512.3" for 5°12.3′) are still read correctly.
    if int_part.len() < 2 || int_part.len() > 2 + max_deg_digits {
        return Err(malformed());
    }
    let (deg_text, min_int_text) = int_part.split_at(int_part.len() - 2);
    let degrees: f64 = if deg_text.is_empty() { 0.0 } else { deg_text.parse().map_err(|_| malformed())? };
    let minutes_text = format!("{min_int_text}.{}", if frac_part.is_empty() { "0" } else { frac_part });
    let minutes: f64 = minutes_text.parse().map_err(|_| malformed())?;
    if minutes >= 60.0 {
        return Err(NmeaCoordError::MinutesOutOfRange { minutes });
    }
    Ok(degrees + minutes / 60.0)
}

fn parse_coord(
    field: &str,
    hemisphere: &str,
    max_deg_digits: usize,
    limit_deg: f64,
    letters: (&str, &str),
    expected: &'static str,
) -> Result<f64, NmeaCoordError> {
    if hemisphere.is_empty() {
        return Err(NmeaCoordError::EmptyField);
    }
    let sign = if hemisphere == letters.0 {
        1.0
    } else if hemisphere == letters.1 {
        -1.0
    } else {
        return Err(NmeaCoordError::BadHemisphere { found: hemisphere.to_owned(), expected });
    };
    let degrees = parse_ddmm(field, max_deg_digits)?;
    if degrees > limit_deg {
        return Err(NmeaCoordError::DegreesOutOfRange { degrees, limit_deg });
    }
    Ok(sign * degrees.to_radians())
}

/// NMEA latitude `ddmm.mmmm` and hemisphere `N`/`S` to radians (north positive).
/// Range-checked: minutes < 60, |latitude| ≤ 90°.
pub fn parse_nmea_lat(field: &str, hemisphere: &str) -> Result<f64, NmeaCoordError> {
    parse_coord(field, hemisphere, 2, 90.0, ("N", "S"), "N, S")
}

/// NMEA longitude `dddmm.mmmm` and hemisphere `E`/`W` to radians (east positive).
/// Range-checked: minutes < 60, |longitude| ≤ 180°.
pub fn parse_nmea_lon(field: &str, hemisphere: &str) -> Result<f64, NmeaCoordError> {
    parse_coord(field, hemisphere, 3, 180.0, ("E", "W"), "E, W")
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    const D: f64 = PI / 180.0;

    #[test]
    fn wrap_table() {
        // (input °, wrap_2pi °, wrap_pi °)
        let table = [
            (0.0, 0.0, 0.0),
            (360.0, 0.0, 0.0),
            (-360.0, 0.0, 0.0),
            (180.0, 180.0, 180.0),
            (-180.0, 180.0, 180.0),
            (540.0, 180.0, 180.0),
            (181.0, 181.0, -179.0),
            (-1.0, 359.0, -1.0),
            (721.0, 1.0, 1.0),
            (-721.0, 359.0, -1.0),
            (359.999, 359.999, -0.001),
        ];
        for (a, w2, w1) in table {
            assert_abs_diff_eq!(wrap_2pi(a * D), w2 * D, epsilon = 1e-12);
            assert_abs_diff_eq!(wrap_pi(a * D), w1 * D, epsilon = 1e-12);
        }
    }

    #[test]
    fn wrap_stays_in_half_open_ranges() {
        for a in [-1e-20, -f64::EPSILON, -TAU, TAU, -PI, PI, 1e9, -1e9, -5e-324] {
            let w = wrap_2pi(a);
            assert!((0.0..TAU).contains(&w), "{a} -> {w}");
            let p = wrap_pi(a);
            assert!(p > -PI && p <= PI, "{a} -> {p}");
        }
        assert!(wrap_2pi(f64::NAN).is_nan());
        assert!(wrap_pi(f64::INFINITY).is_nan());
    }

    #[test]
    fn angle_diff_table_like_moos() {
        // (a °, b °, a − b the short way °)
        let table = [
            (359.0, 1.0, -2.0),
            (1.0, 359.0, 2.0),
            (10.0, 350.0, 20.0),
            (350.0, 10.0, -20.0),
            (90.0, 270.0, 180.0),
            (270.0, 90.0, 180.0),
            (0.0, 0.0, 0.0),
            (45.0, 44.0, 1.0),
            (180.0, 0.0, 180.0),
            (0.0, 180.0, 180.0),
            (-10.0, 10.0, -20.0),
            (725.0, -5.0, 10.0),
        ];
        for (a, b, d) in table {
            assert_abs_diff_eq!(angle_diff(a * D, b * D), d * D, epsilon = 1e-12);
            assert_abs_diff_eq!(angle_diff(a * D, b * D).abs(), d.abs() * D, epsilon = 1e-12);
        }
        assert_abs_diff_eq!(ssa(-3.0 * PI / 2.0), PI / 2.0, epsilon = 1e-15);
    }

    #[test]
    fn heading_yaw_table_rep103() {
        // (heading °, ENU yaw °): north is +90° yaw, east 0°, south −90°, west 180°.
        let table =
            [(0.0, 90.0), (90.0, 0.0), (180.0, -90.0), (270.0, 180.0), (45.0, 45.0), (315.0, 135.0), (135.0, -45.0)];
        for (h, y) in table {
            assert_abs_diff_eq!(heading_to_enu_yaw(h * D), y * D, epsilon = 1e-12);
            assert_abs_diff_eq!(enu_yaw_to_heading(y * D), wrap_2pi(h * D), epsilon = 1e-12);
        }
    }

    #[test]
    fn interpolation_goes_the_short_way() {
        // (a °, b °, frac, expected °)
        let table = [
            (359.0, 1.0, 0.5, 0.0),
            (359.0, 1.0, 0.25, 359.5),
            (359.0, 1.0, 0.75, 0.5),
            (1.0, 359.0, 0.5, 0.0),
            (350.0, 20.0, 0.5, 5.0),
            (10.0, 20.0, 0.5, 15.0),
            (10.0, 20.0, 0.0, 10.0),
            (10.0, 20.0, 1.0, 20.0),
            (10.0, 20.0, 1.5, 25.0),
            (359.0, 1.0, -0.5, 358.0),
        ];
        for (a, b, f, e) in table {
            assert_abs_diff_eq!(interpolate_angle(a * D, b * D, f), e * D, epsilon = 1e-12);
        }
    }

    #[test]
    fn formatting_table() {
        let lat = |deg: f64, min: f64| (deg + min / 60.0) * D;
        assert_eq!(format_lat_dm(lat(46.0, 18.93)), "46°18.930′N");
        assert_eq!(format_lon_dm(lat(30.0, 41.58)), "30°41.580′E");
        assert_eq!(format_lat_dm(-lat(20.0, 14.605)), "20°14.605′S");
        assert_eq!(format_lon_dm(-lat(5.0, 22.7)), "5°22.700′W");
        assert_eq!(format_lat_dm(lat(0.0, 6.5)), "0°06.500′N");
        // 59.9996′ rounds up into the next degree, not to "60.000′".
        assert_eq!(format_lat_dm(lat(10.0, 59.9996)), "11°00.000′N");
        // A value that rounds to zero is north, not "S".
        assert_eq!(format_lat_dm(-1e-12), "0°00.000′N");
        assert_eq!(format_lon_dm(190.0 * D), "170°00.000′W");
        assert_eq!(format_lon_dm(180.0 * D), "180°00.000′E");
        assert_eq!(format_lat_dm(f64::NAN), "invalid");
    }

    #[test]
    fn nmea_parse_accepts_good_fields() {
        let table = [
            ("4618.9300", "N", 46.0 + 18.93 / 60.0),
            ("2014.6050", "S", -(20.0 + 14.605 / 60.0)),
            ("0000.0000", "N", 0.0),
            ("9000.0000", "S", -90.0),
            ("512.3", "N", 5.0 + 12.3 / 60.0),
            ("4618", "N", 46.0 + 18.0 / 60.0),
        ];
        for (f, h, deg) in table {
            let got = parse_nmea_lat(f, h);
            assert!(got.is_ok(), "{f} {h}: {got:?}");
            assert_abs_diff_eq!(got.unwrap_or(f64::NAN), deg * D, epsilon = 1e-15);
        }
        let table = [
            ("03041.5800", "E", 30.0 + 41.58 / 60.0),
            ("00522.7030", "W", -(5.0 + 22.703 / 60.0)),
            ("18000.0000", "W", -180.0),
            ("17959.9999", "E", 179.0 + 59.9999 / 60.0),
        ];
        for (f, h, deg) in table {
            let got = parse_nmea_lon(f, h);
            assert!(got.is_ok(), "{f} {h}: {got:?}");
            assert_abs_diff_eq!(got.unwrap_or(f64::NAN), deg * D, epsilon = 1e-15);
        }
    }

    #[test]
    fn nmea_parse_rejects_bad_fields() {
        use NmeaCoordError::*;
        type Case = (&'static str, &'static str, fn(&NmeaCoordError) -> bool);
        let lat_cases: [Case; 14] = [
            ("", "N", |e| *e == EmptyField),
            ("4618.93", "", |e| *e == EmptyField),
            ("4618.93", "E", |e| matches!(e, BadHemisphere { .. })),
            ("4618.93", "n", |e| matches!(e, BadHemisphere { .. })),
            ("4660.00", "N", |e| matches!(e, MinutesOutOfRange { .. })),
            ("4675.00", "N", |e| matches!(e, MinutesOutOfRange { .. })),
            ("9500.00", "N", |e| matches!(e, DegreesOutOfRange { .. })),
            ("9000.01", "S", |e| matches!(e, DegreesOutOfRange { .. })),
            ("-4618.93", "N", |e| matches!(e, Malformed { .. })),
            ("NaN", "N", |e| matches!(e, Malformed { .. })),
            ("1e400", "N", |e| matches!(e, Malformed { .. })),
            ("46 18.93", "N", |e| matches!(e, Malformed { .. })),
            ("04618.93", "N", |e| matches!(e, Malformed { .. })),
            ("4618.9.3", "N", |e| matches!(e, Malformed { .. })),
        ];
        for (f, h, ok) in lat_cases {
            match parse_nmea_lat(f, h) {
                Err(e) => assert!(ok(&e), "{f:?} {h:?}: wrong error {e:?}"),
                Ok(v) => panic!("{f:?} {h:?} accepted as {v}"),
            }
        }
        assert!(matches!(parse_nmea_lon("18000.01", "E"), Err(DegreesOutOfRange { .. })));
        assert!(matches!(parse_nmea_lon("03041.58", "N"), Err(BadHemisphere { .. })));
        assert!(matches!(parse_nmea_lon("003041.58", "E"), Err(Malformed { .. })));
        assert!(matches!(parse_nmea_lon("1", "E"), Err(Malformed { .. })));
    }
}
