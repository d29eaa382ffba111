//! The simple waypoint table: a CSV file with a header line.
//!
//! ```text
//! # Chornomorsk approach (seed 001, Table 3)        <- '#' lines are comments
//! id,lat,lon,speed_kn,deviation_m
//! 0,46 18.93 N,30 41.58 E,,
//! 1,46 19.30 N,30 39.95 E,8,20
//! 2,46.3285,30.6633,6,15
//! ```
//!
//! Columns by name, in any order: `id`, `lat`, `lon` are required;
//! `speed_kn` (planned speed of the leg arriving at the waypoint, knots),
//! `deviation_m` (allowed cross-track deviation of that leg, both sides,
//! metres), `name`, `safety` (the leg's safety coefficient P in (0, 1],
//! methods.md §8) and `geometry` (`loxodrome`, the default, or `orthodrome`)
//! are optional. An unknown column is an error, not ignored: a misspelt
//! `sped_kn` must not silently plan at the default speed.
//!
//! Positions are decimal degrees (`46.3155`, `-5.37838`) or degrees and
//! minutes with a hemisphere letter (`46 18.93 N`, `46°18.93′N`, `30°41.58'E`).
//! Fields are plain: no quoting, so no commas inside a name. As in RTZ, the
//! values of the first row other than its position mean nothing.

use crate::geometry::LegGeometry;
use crate::route::{IssueCode, Issues, LegSpec, Route, RouteError, Waypoint};
use std::collections::HashSet;
use usv_navmath::GeoPoint;
use usv_navmath::units::knots_to_mps;

const KNOWN: [&str; 8] = ["id", "lat", "lon", "speed_kn", "deviation_m", "name", "safety", "geometry"];

/// Parses a CSV waypoint table; `file` names it in messages.
pub fn parse_csv(bytes: &[u8], file: &str) -> Result<Route, RouteError> {
    let mut issues = Issues::default();
    let text = match std::str::from_utf8(bytes) {
        Ok(t) => t.strip_prefix('\u{feff}').unwrap_or(t),
        Err(e) => {
            issues.error(IssueCode::CsvFormat, None, "file", format!("not UTF-8 text: {e}"));
            return Err(RouteError::Invalid { file: file.to_owned(), issues: issues.list });
        }
    };
    let mut header: Option<(u32, Vec<String>)> = None;
    let mut waypoints = Vec::new();
    let mut ids = HashSet::new();
    for (idx, raw) in text.lines().enumerate() {
        let line_no = u32::try_from(idx + 1).unwrap_or(u32::MAX);
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let Some((_, cols)) = &header else {
            let cols: Vec<String> = fields.iter().map(|f| f.to_ascii_lowercase()).collect();
            let mut seen = HashSet::new();
            for c in &cols {
                if !KNOWN.contains(&c.as_str()) {
                    issues.error(
                        IssueCode::CsvFormat,
                        Some(line_no),
                        "header",
                        format!("unknown column {c:?} (known: {})", KNOWN.join(", ")),
                    );
                }
                if !seen.insert(c.clone()) {
                    issues.error(IssueCode::CsvFormat, Some(line_no), "header", format!("column {c:?} twice"));
                }
            }
            for need in ["id", "lat", "lon"] {
                if !cols.iter().any(|c| c == need) {
                    issues.error(
                        IssueCode::CsvFormat,
                        Some(line_no),
                        "header",
                        format!("required column {need:?} missing (the first non-comment line is the header)"),
                    );
                }
            }
            if issues.has_errors() {
                return Err(RouteError::Invalid { file: file.to_owned(), issues: issues.list });
            }
            header = Some((line_no, cols));
            continue;
        };
        if fields.len() != cols.len() {
            issues.error(
                IssueCode::CsvFormat,
                Some(line_no),
                format!("line {line_no}"),
                format!("{} fields, the header has {}", fields.len(), cols.len()),
            );
            continue;
        }
        let get = |name: &str| cols.iter().position(|c| c == name).map(|i| fields[i]).filter(|f| !f.is_empty());
        let id = get("id").unwrap_or("").to_owned();
        let element = if id.is_empty() { format!("line {line_no}") } else { format!("waypoint {id}") };
        if id.is_empty() {
            issues.error(IssueCode::MissingAttribute("id".into()), Some(line_no), &element, "empty id");
        } else if !ids.insert(id.clone()) {
            issues.error(IssueCode::DuplicateWaypointId, Some(line_no), &element, format!("id {id} appears twice"));
        }
        if fields.iter().any(|f| f.starts_with('"')) {
            issues.error(IssueCode::CsvFormat, Some(line_no), &element, "quoted fields are not supported");
            continue;
        }
        let mut bad = |col: &str, msg: String| {
            issues.error(IssueCode::BadValue(col.to_owned()), Some(line_no), &element, format!("{col}: {msg}"));
        };
        let lat = match get("lat").map(|t| parse_angle_deg(t, true)) {
            Some(Ok(v)) => Some(v),
            Some(Err(e)) => {
                bad("lat", e);
                None
            }
            None => {
                bad("lat", "missing".into());
                None
            }
        };
        let lon = match get("lon").map(|t| parse_angle_deg(t, false)) {
            Some(Ok(v)) => Some(v),
            Some(Err(e)) => {
                bad("lon", e);
                None
            }
            None => {
                bad("lon", "missing".into());
                None
            }
        };
        let mut leg = LegSpec::default();
        if let Some(t) = get("speed_kn") {
            match parse_number(t) {
                Some(v) if v > 0.0 => leg.planned_speed_mps = Some(knots_to_mps(v)),
                _ => bad("speed_kn", format!("{t:?} is not a positive number of knots")),
            }
        }
        if let Some(t) = get("deviation_m") {
            match parse_number(t) {
                Some(v) if v > 0.0 => {
                    leg.xtd_port_m = Some(v);
                    leg.xtd_starboard_m = Some(v);
                }
                _ => bad("deviation_m", format!("{t:?} is not a positive number of metres")),
            }
        }
        if let Some(t) = get("safety") {
            match parse_number(t) {
                Some(v) if v > 0.0 && v <= 1.0 => leg.safety_coefficient = Some(v),
                _ => bad("safety", format!("{t:?} is not in (0, 1]")),
            }
        }
        if let Some(t) = get("geometry") {
            match t.to_ascii_lowercase().as_str() {
                "loxodrome" | "rhumb" => leg.geometry = LegGeometry::Loxodrome,
                "orthodrome" | "great_circle" | "geodesic" => leg.geometry = LegGeometry::Orthodrome,
                _ => bad("geometry", format!("{t:?} is neither loxodrome nor orthodrome")),
            }
        }
        if let (Some(lat), Some(lon)) = (lat, lon) {
            waypoints.push(Waypoint {
                id,
                name: get("name").map(str::to_owned),
                position: GeoPoint::from_degrees(lat, lon, 0.0),
                turn_radius_m: None,
                leg,
                line: Some(line_no),
            });
        }
    }
    if header.is_none() {
        issues.error(IssueCode::CsvFormat, None, "file", "no header line (id,lat,lon,...)");
    } else if waypoints.len() < 2 && !issues.has_errors() {
        issues.error(
            IssueCode::MissingElement,
            None,
            "file",
            format!("{} waypoint(s): a route needs at least two", waypoints.len()),
        );
    }
    if let Some(first) = waypoints.first()
        && first.leg != LegSpec::default()
    {
        issues.warning(
            IssueCode::FirstWaypointLeg,
            first.line,
            format!("waypoint {}", first.id),
            "leg values on the first waypoint mean nothing (a leg belongs to the waypoint it arrives at)",
        );
    }
    let name = std::path::Path::new(file).file_stem().and_then(|s| s.to_str()).unwrap_or(file).to_owned();
    issues.finish(file, |warnings| Route { name, source: file.to_owned(), waypoints, warnings })
}

/// A plain decimal number: digits, one point, an optional sign; no exponent,
/// no `NaN`/`inf` (which `f64::from_str` would take).
pub(crate) fn parse_number(t: &str) -> Option<f64> {
    let body = t.strip_prefix(['+', '-']).unwrap_or(t);
    let ok = !body.is_empty()
        && body.bytes().all(|b| b.is_ascii_digit() || b == b'.')
        && body.bytes().filter(|&b| b == b'.').count() <= 1
        && body.bytes().any(|b| b.is_ascii_digit());
    if !ok {
        return None;
    }
    t.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Latitude or longitude in degrees from decimal degrees or degrees, minutes
/// and a hemisphere letter; range-checked.
pub(crate) fn parse_angle_deg(t: &str, is_lat: bool) -> Result<f64, String> {
    let limit = if is_lat { 90.0 } else { 180.0 };
    let (pos, neg) = if is_lat { ('N', 'S') } else { ('E', 'W') };
    let value = if let Some(v) = parse_number(t) {
        v
    } else {
        let t = t.trim();
        let last = t.chars().last().map(|c| c.to_ascii_uppercase());
        let sign = match last {
            Some(c) if c == pos => 1.0,
            Some(c) if c == neg => -1.0,
            _ => {
                return Err(format!(
                    "{t:?} is neither decimal degrees nor degrees and minutes with {pos}/{neg} (e.g. \"46 18.93 {pos}\")"
                ));
            }
        };
        let body = &t[..t.len() - last.map(char::len_utf8).unwrap_or(0)];
        let parts: Vec<&str> = body
            .split(|c: char| c.is_whitespace() || matches!(c, '°' | '\'' | '′'))
            .filter(|p| !p.is_empty())
            .collect();
        let (deg, min) = match parts.as_slice() {
            [d, m] => (*d, *m),
            [d] => (*d, "0"),
            _ => return Err(format!("{t:?}: expected degrees and minutes")),
        };
        let d = match parse_number(deg) {
            Some(d) if d >= 0.0 && d.fract() == 0.0 => d,
            _ => return Err(format!("{t:?}: degrees {deg:?} not a whole non-negative number")),
        };
        let m = match parse_number(min) {
            Some(m) if (0.0..60.0).contains(&m) => m,
            _ => return Err(format!("{t:?}: minutes {min:?} not in [0, 60)")),
        };
        sign * (d + m / 60.0)
    };
    if value.abs() > limit {
        return Err(format!("{value}° beyond ±{limit}°"));
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angle_formats() {
        let close = |a: Result<f64, String>, b: f64| matches!(a, Ok(v) if (v - b).abs() < 1e-12);
        assert!(close(parse_angle_deg("46.3155", true), 46.3155));
        assert!(close(parse_angle_deg("46 18.93 N", true), 46.0 + 18.93 / 60.0));
        assert!(close(parse_angle_deg("46°18.93′N", true), 46.0 + 18.93 / 60.0));
        assert!(close(parse_angle_deg("20°14.6'S", true), -(20.0 + 14.6 / 60.0)));
        assert!(close(parse_angle_deg("5 22.7 W", false), -(5.0 + 22.7 / 60.0)));
        assert!(close(parse_angle_deg("-179.5", false), -179.5));
        for bad in ["95", "46 61 N", "46 18.9 E", "NaN", "1e3", "", "46.5.5", "inf", "46 18.9 N N"] {
            assert!(parse_angle_deg(bad, true).is_err(), "{bad}");
        }
        assert!(parse_angle_deg("181", false).is_err());
    }
}
