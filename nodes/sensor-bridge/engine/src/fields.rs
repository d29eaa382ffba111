//! Strict readers for NMEA field text: numbers, `ddmm.mmmm` coordinates,
//! `hhmmss.ss` times and `ddmmyy` dates.
//!
//! nmea-0183-rs parses fields leniently (Rust's `str::parse`, so `1e3`, `inf`
//! and `+NaN` are numbers to it, and a malformed field becomes `None`, the same
//! as an empty one). For a bridge that must never publish a silently wrong
//! value, "empty" and "garbage" are different things: an HDG whose deviation
//! field reads `1e400` must be rejected, not treated as "no deviation given".
//! So every number we use is re-read here from the raw field text with the
//! NMEA grammar `[+-]digits[.digits]` (also `.5` and `46.`), which is what the
//! standard allows and what every real instrument sends.

use crate::reason::Reason;

/// The raw comma-separated fields of a sentence (after the address).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fields<'a> {
    pub raw: &'a [&'a str],
}

impl<'a> Fields<'a> {
    pub fn new(raw: &'a [&'a str]) -> Self {
        Fields { raw }
    }

    /// Field text, "" when the field is absent.
    pub fn text(&self, i: usize) -> &'a str {
        self.raw.get(i).copied().unwrap_or("")
    }

    /// Whether field `i` exists at all (the sentence is long enough).
    pub fn exists(&self, i: usize) -> bool {
        i < self.raw.len()
    }

    /// Optional number: `Ok(None)` when empty or absent, `Err(BadField)` when
    /// the text is not a plain decimal number.
    pub fn num(&self, i: usize) -> Result<Option<f64>, Reason> {
        let t = self.text(i);
        if t.is_empty() {
            return Ok(None);
        }
        parse_decimal(t).map(Some).ok_or(Reason::BadField)
    }

    /// Required number.
    pub fn req_num(&self, i: usize) -> Result<f64, Reason> {
        self.num(i)?.ok_or(Reason::EmptyFields)
    }

    /// Optional single letter: `Ok(None)` when empty, `Err(BadField)` for
    /// more than one character.
    pub fn letter(&self, i: usize) -> Result<Option<char>, Reason> {
        let t = self.text(i);
        let mut chars = t.chars();
        match (chars.next(), chars.next()) {
            (None, _) => Ok(None),
            (Some(c), None) => Ok(Some(c)),
            _ => Err(Reason::BadField),
        }
    }
}

/// Parses `[+-]?(digits[.digits*] | .digits)`; no exponent, no inf/NaN,
/// no spaces. Always returns a finite value.
pub(crate) fn parse_decimal(t: &str) -> Option<f64> {
    let b = t.as_bytes();
    let body = match b.first()? {
        b'+' | b'-' => &b[1..],
        _ => b,
    };
    if body.is_empty() || body.len() > 32 {
        return None;
    }
    let mut digits = 0usize;
    let mut dots = 0usize;
    for &c in body {
        match c {
            b'0'..=b'9' => digits += 1,
            b'.' => dots += 1,
            _ => return None,
        }
    }
    if digits == 0 || dots > 1 {
        return None;
    }
    let v: f64 = t.parse().ok()?;
    v.is_finite().then_some(v)
}

/// Parses an unsigned integer of at most 9 digits.
pub(crate) fn parse_uint(t: &str) -> Option<u32> {
    if t.is_empty() || t.len() > 9 || !t.bytes().all(|c| c.is_ascii_digit()) {
        return None;
    }
    t.parse().ok()
}

/// A `ddmm.mmmm` / `dddmm.mmmm` coordinate with its hemisphere letter, to
/// signed degrees (NavSatFix wants degrees). The parsing and range checks
/// (digits only, minutes < 60, |latitude| ≤ 90°, |longitude| ≤ 180°,
/// hemisphere N/S resp. E/W) are `usv_navmath::angle::parse_nmea_lat/lon`.
///
/// Returns `Err(EmptyFields)` when either field is empty, `Err(BadField)` for
/// malformed text or hemisphere, `Err(OutOfRange)` for impossible values.
pub(crate) fn parse_coordinate(value: &str, hemisphere: &str, is_latitude: bool) -> Result<f64, Reason> {
    use usv_navmath::angle::{NmeaCoordError as E, parse_nmea_lat, parse_nmea_lon};
    if value.is_empty() || hemisphere.is_empty() {
        return Err(Reason::EmptyFields);
    }
    let parsed = if is_latitude { parse_nmea_lat(value, hemisphere) } else { parse_nmea_lon(value, hemisphere) };
    match parsed {
        Ok(rad) if rad.is_finite() => Ok(rad.to_degrees()),
        Ok(_) => Err(Reason::BadField),
        Err(E::EmptyField) => Err(Reason::EmptyFields),
        Err(E::Malformed { .. } | E::BadHemisphere { .. }) => Err(Reason::BadField),
        Err(E::MinutesOutOfRange { .. } | E::DegreesOutOfRange { .. }) => Err(Reason::OutOfRange),
    }
}

/// UTC time of day from `hhmmss[.sss]`: seconds since midnight, and the text
/// normalised for use as an epoch key. Seconds may be 60 (leap second).
pub(crate) fn parse_time_of_day(t: &str) -> Result<f64, Reason> {
    if t.is_empty() {
        return Err(Reason::EmptyFields);
    }
    let (int_part, frac) = match t.split_once('.') {
        Some((i, f)) => (i, f),
        None => (t, ""),
    };
    if int_part.len() != 6
        || !int_part.bytes().all(|c| c.is_ascii_digit())
        || !frac.bytes().all(|c| c.is_ascii_digit())
        || frac.len() > 9
    {
        return Err(Reason::BadField);
    }
    let n = |s: &str| s.parse::<u32>().unwrap_or(99);
    let (h, m, s) = (n(&int_part[0..2]), n(&int_part[2..4]), n(&int_part[4..6]));
    if h > 23 || m > 59 || s > 60 {
        return Err(Reason::OutOfRange);
    }
    let frac_s: f64 = if frac.is_empty() { 0.0 } else { format!("0.{frac}").parse().unwrap_or(0.0) };
    Ok(f64::from(h * 3600 + m * 60 + s) + frac_s)
}

/// A calendar date.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Date {
    pub year: i32,
    pub month: u32,
    pub day: u32,
}

impl Date {
    /// Days since 1970-01-01 (proleptic Gregorian; Howard Hinnant's algorithm).
    pub fn days_since_epoch(self) -> i64 {
        let y = i64::from(self.year) - i64::from(self.month <= 2);
        let era = y.div_euclid(400);
        let yoe = y - era * 400;
        let m = i64::from(self.month);
        let doy = (153 * (if m > 2 { m - 3 } else { m + 9 }) + 2) / 5 + i64::from(self.day) - 1;
        let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
        era * 146_097 + doe - 719_468
    }

    /// Checks month 1..=12 and day within the month.
    pub fn new(year: i32, month: u32, day: u32) -> Option<Date> {
        let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
        let dim = match month {
            1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
            4 | 6 | 9 | 11 => 30,
            2 if leap => 29,
            2 => 28,
            _ => return None,
        };
        (1..=dim).contains(&day).then_some(Date { year, month, day })
    }
}

/// RMC date `ddmmyy`; two-digit years 80..99 are 19xx, 00..79 are 20xx.
pub(crate) fn parse_ddmmyy(t: &str) -> Result<Date, Reason> {
    if t.is_empty() {
        return Err(Reason::EmptyFields);
    }
    if t.len() != 6 || !t.bytes().all(|c| c.is_ascii_digit()) {
        return Err(Reason::BadField);
    }
    let n = |s: &str| s.parse::<u32>().unwrap_or(0);
    let (d, m, y) = (n(&t[0..2]), n(&t[2..4]), n(&t[4..6]));
    let year = if y >= 80 { 1900 + y } else { 2000 + y };
    Date::new(year as i32, m, d).ok_or(Reason::OutOfRange)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals() {
        let ok = [("1", 1.0), ("-2.5", -2.5), ("+01", 1.0), ("046.", 46.0), (".5", 0.5), ("000.0", 0.0)];
        for (t, v) in ok {
            assert_eq!(parse_decimal(t), Some(v), "{t}");
        }
        for t in ["", "-", ".", "1e400", "1e3", "NaN", "nan", "inf", "-inf", "1.2.3", " 1", "1 ", "0x10", "1,2", "١"] {
            assert_eq!(parse_decimal(t), None, "{t:?}");
        }
    }

    #[test]
    fn coordinates() {
        let ok = [
            ("4807.038", "N", true, 48.0 + 7.038 / 60.0),
            ("4807.038", "S", true, -(48.0 + 7.038 / 60.0)),
            ("01131.000", "E", false, 11.0 + 31.0 / 60.0),
            ("12311.12", "W", false, -(123.0 + 11.12 / 60.0)),
            ("9000.000", "N", true, 90.0),
            ("0000.0000", "S", true, 0.0),
            ("5505.330990", "N", true, 55.0 + 5.330990 / 60.0),
            ("18000", "W", false, -180.0),
        ];
        for (v, h, lat, want) in ok {
            let got = parse_coordinate(v, h, lat).unwrap();
            assert!((got - want).abs() < 1e-12, "{v} {h}: {got} vs {want}");
        }
        let bad = [
            ("9500.000", "N", true, Reason::OutOfRange),
            ("9000.001", "N", true, Reason::OutOfRange),
            ("4860.000", "N", true, Reason::OutOfRange),
            ("4899.000", "N", true, Reason::OutOfRange),
            ("18100.00", "E", false, Reason::OutOfRange),
            ("4807.038", "E", true, Reason::BadField),
            ("4807.038", "X", true, Reason::BadField),
            ("48O7.038", "N", true, Reason::BadField),
            ("-4807.03", "N", true, Reason::BadField),
            ("1e400", "N", true, Reason::BadField),
            ("NaN", "N", true, Reason::BadField),
            ("", "N", true, Reason::EmptyFields),
            ("4807.038", "", true, Reason::EmptyFields),
            ("4", "N", true, Reason::BadField),
            ("12345.0", "N", true, Reason::BadField),
        ];
        for (v, h, lat, want) in bad {
            assert_eq!(parse_coordinate(v, h, lat), Err(want), "{v} {h}");
        }
    }

    #[test]
    fn times_and_dates() {
        assert_eq!(parse_time_of_day("123519"), Ok(12.0 * 3600.0 + 35.0 * 60.0 + 19.0));
        assert!((parse_time_of_day("000000.25").unwrap() - 0.25).abs() < 1e-12);
        assert_eq!(parse_time_of_day("235960"), Ok(86_400.0));
        assert_eq!(parse_time_of_day("246000"), Err(Reason::OutOfRange));
        assert_eq!(parse_time_of_day("12351"), Err(Reason::BadField));
        assert_eq!(parse_ddmmyy("230394"), Ok(Date { year: 1994, month: 3, day: 23 }));
        assert_eq!(parse_ddmmyy("310317"), Ok(Date { year: 2017, month: 3, day: 31 }));
        assert_eq!(parse_ddmmyy("310417"), Err(Reason::OutOfRange));
        assert_eq!(Date::new(1970, 1, 1).unwrap().days_since_epoch(), 0);
        assert_eq!(Date::new(2000, 3, 1).unwrap().days_since_epoch(), 11_017);
        assert_eq!(Date::new(2024, 2, 29).unwrap().days_since_epoch(), 19_782);
    }
}
