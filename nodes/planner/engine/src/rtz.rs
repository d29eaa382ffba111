//! RTZ route files, versions 1.0, 1.1 and 1.2 (IEC 61174 Annex S).
//!
//! Two passes over the XML tree (roxmltree):
//!
//! 1. **Schema.** The three XSDs are small and flat, so they are written out
//!    here as tables ([`children_of`], [`attributes_of`]) instead of pulling in
//!    an XSD engine: allowed child elements in sequence order with their
//!    counts, declared attributes with their simple types (decimal ranges,
//!    non-negative integers, `dateTime` with real calendar checks, `duration`,
//!    the `GeometryType` enumeration), required attributes. Version
//!    differences: `leg` may hold `extensions` only from 1.2; `revision` is
//!    required only in 1.2; 1.0's `extensions` takes any element, later ones
//!    only `extension` (with `manufacturer` and `name`); 1.0's schema spells
//!    the schedule element `sheduleElement` (both spellings are taken there).
//!    The inside of an `extension` is not checked (the schema says `lax`);
//!    foreign extension schemas (STM) are not loaded.
//! 2. **Meaning**, the checks of the reference checker (AndyNibbs/RTZ) that go
//!    beyond the XSD: `routeName` equals the file name, file below 400 kB,
//!    unique waypoint ids, validity period in order, vessel speeds in order,
//!    schedules naming only real waypoints with times that do not go
//!    backwards; warnings for a leg on the first waypoint, an MMSI or IMO
//!    number that cannot be one, schedules out of waypoint order or
//!    incomplete.
//!
//! Every finding is collected (not just the first), each naming the line and
//! the element. Units of RTZ: positions in degrees (WGS 84), XTD and radius in
//! nautical miles, speeds in knots, draughts in metres; converted to SI here.

use crate::csv::parse_number;
use crate::geometry::LegGeometry;
use crate::route::{IssueCode, Issues, LegSpec, Route, RouteError, RouteIssue, Waypoint};
use roxmltree::Node;
use std::collections::{HashMap, HashSet};
use usv_navmath::GeoPoint;
use usv_navmath::units::{NMI_M, knots_to_mps};

/// Reader options.
#[derive(Debug, Clone, PartialEq)]
pub struct RtzOptions {
    /// Reject a file whose `routeName` is not its file name (IEC 61174 S.5;
    /// the reference checker's error). Off for routes that arrive without a
    /// file (e.g. sent from shore).
    pub require_name_matches_file: bool,
    /// Reject files larger than this many bytes (the RTZ limit is 400 kB);
    /// `None`: no limit.
    pub max_file_bytes: Option<usize>,
    /// Which schedule (by its `id`) gives the planned speeds; `None`: the
    /// first schedule in the file. Manual speeds win over calculated ones.
    pub schedule_id: Option<String>,
}

impl Default for RtzOptions {
    fn default() -> Self {
        RtzOptions { require_name_matches_file: true, max_file_bytes: Some(400 * 1024), schedule_id: None }
    }
}

/// RTZ schema version, from the namespace of the root element.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RtzVersion {
    V1_0,
    V1_1,
    V1_2,
}

impl RtzVersion {
    fn from_namespace(ns: &str) -> Option<RtzVersion> {
        match ns {
            "http://www.cirm.org/RTZ/1/0" => Some(RtzVersion::V1_0),
            "http://www.cirm.org/RTZ/1/1" => Some(RtzVersion::V1_1),
            "http://www.cirm.org/RTZ/1/2" => Some(RtzVersion::V1_2),
            _ => None,
        }
    }

    /// The fixed value of the root's `version` attribute.
    pub fn as_str(self) -> &'static str {
        match self {
            RtzVersion::V1_0 => "1.0",
            RtzVersion::V1_1 => "1.1",
            RtzVersion::V1_2 => "1.2",
        }
    }
}

/// Parses and validates an RTZ file; `file` is its name as given (used in
/// messages and for the `routeName` check).
pub fn parse_rtz(bytes: &[u8], file: &str, opts: &RtzOptions) -> Result<Route, RouteError> {
    let mut issues = Issues::default();
    if let Some(max) = opts.max_file_bytes
        && bytes.len() > max
    {
        issues.error(
            IssueCode::FileTooLarge,
            None,
            "file",
            format!("{} bytes, above the RTZ limit of {max} bytes", bytes.len()),
        );
    }
    let reject = |issues: Issues| Err(RouteError::Invalid { file: file.to_owned(), issues: issues.list });
    // Far beyond the limit: do not even build the tree (untrusted input).
    if opts.max_file_bytes.is_some_and(|max| bytes.len() > max.saturating_mul(4)) {
        return reject(issues);
    }
    let text = match std::str::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            issues.error(IssueCode::Xml, None, "file", format!("not UTF-8 (RTZ files are UTF-8): {e}"));
            return reject(issues);
        }
    };
    let doc = match roxmltree::Document::parse(text) {
        Ok(d) => d,
        Err(e) => {
            issues.error(IssueCode::Xml, Some(e.pos().row), "file", format!("not well-formed XML: {e}"));
            return reject(issues);
        }
    };
    let root = doc.root_element();
    let line = |n: Node| doc.text_pos_at(n.range().start).row;
    let ns = root.tag_name().namespace().unwrap_or("");
    let Some(version) = RtzVersion::from_namespace(ns) else {
        issues.error(
            IssueCode::Version,
            Some(line(root)),
            root.tag_name().name(),
            format!("not an RTZ 1.0, 1.1 or 1.2 file (namespace {ns:?})"),
        );
        return reject(issues);
    };
    if root.tag_name().name() != "route" {
        issues.error(
            IssueCode::UnexpectedElement,
            Some(line(root)),
            root.tag_name().name(),
            "the root element must be route",
        );
        return reject(issues);
    }
    let mut v = Validator { doc: &doc, version, ns, issues: &mut issues };
    v.element(root, "route");
    match root.attribute("version") {
        Some(found) if found.trim() != version.as_str() => issues.error(
            IssueCode::Version,
            Some(line(root)),
            "route",
            format!("version {found:?} but the namespace is RTZ {}", version.as_str()),
        ),
        _ => {}
    }
    let model = extract(&doc, root, ns, version);
    meaning(&model, file, opts, &mut issues);
    let waypoints = build_waypoints(&model, opts);
    let name = model.route_name.clone().unwrap_or_default();
    issues.finish(file, |warnings| Route { name, source: file.to_owned(), waypoints, warnings })
}

// ---------------------------------------------------------------------------
// Pass 1: the schema as tables.

#[derive(Debug, Clone, Copy, PartialEq)]
enum Ty {
    Str,
    NonEmpty,
    NonNegInt,
    Int,
    Decimal,
    NonNegDecimal,
    Radius,
    Xtd,
    Lat,
    Lon,
    Course,
    Geometry,
    DateTime,
    Duration,
    Time,
}

/// What an element may contain.
enum Content {
    /// Elements in this sequence: (name, min, max).
    Seq(Vec<(&'static [&'static str], u32, u32)>),
    /// Anything (1.0 `extensions`, every `extension`): not checked.
    Any,
}

const MANY: u32 = u32::MAX;

fn children_of(name: &str, v: RtzVersion) -> Option<Content> {
    use Content::*;
    let se: &'static [&'static str] =
        if v == RtzVersion::V1_0 { &["sheduleElement", "scheduleElement"] } else { &["scheduleElement"] };
    Some(match name {
        "route" => {
            Seq(vec![(&["routeInfo"], 1, 1), (&["waypoints"], 1, 1), (&["schedules"], 0, 1), (&["extensions"], 0, 1)])
        }
        "routeInfo" => Seq(vec![(&["extensions"], 0, 1)]),
        "waypoints" => Seq(vec![(&["defaultWaypoint"], 0, 1), (&["waypoint"], 2, MANY), (&["extensions"], 0, 1)]),
        "defaultWaypoint" => Seq(vec![(&["leg"], 0, 1), (&["extensions"], 0, 1)]),
        "waypoint" => Seq(vec![(&["position"], 1, 1), (&["leg"], 0, 1), (&["extensions"], 0, 1)]),
        "position" => Seq(vec![]),
        // The 1.0 and 1.1 schemas give leg an empty content model.
        "leg" if v == RtzVersion::V1_2 => Seq(vec![(&["extensions"], 0, 1)]),
        "leg" => Seq(vec![]),
        "schedules" => Seq(vec![(&["schedule"], 0, MANY), (&["extensions"], 0, 1)]),
        "schedule" => Seq(vec![(&["manual"], 0, 1), (&["calculated"], 0, 1), (&["extensions"], 0, 1)]),
        "manual" => Seq(vec![(se, 1, MANY), (&["extensions"], 0, 1)]),
        "calculated" => Seq(vec![(se, 0, MANY), (&["extensions"], 0, 1)]),
        "scheduleElement" | "sheduleElement" => Seq(vec![(&["extensions"], 0, 1)]),
        "extensions" if v == RtzVersion::V1_0 => Any,
        "extensions" => Seq(vec![(&["extension"], 0, MANY)]),
        "extension" => Any,
        _ => return None,
    })
}

/// Declared attributes: (name, type, required), and whether others are allowed.
fn attributes_of(name: &str, v: RtzVersion) -> (Vec<(&'static str, Ty, bool)>, bool) {
    use Ty::*;
    let v10 = v == RtzVersion::V1_0;
    let window = if v10 { Time } else { Duration };
    let list = match name {
        "route" => vec![("version", Str, true)],
        "routeInfo" => vec![
            ("routeName", Str, true),
            ("routeAuthor", Str, false),
            ("routeStatus", Str, false),
            ("validityPeriodStart", DateTime, false),
            ("validityPeriodStop", DateTime, false),
            ("vesselName", Str, false),
            ("vesselMMSI", NonNegInt, false),
            ("vesselIMO", NonNegInt, false),
            ("vesselVoyage", Str, false),
            ("vesselDisplacement", NonNegInt, false),
            ("vesselCargo", NonNegInt, false),
            ("vesselGM", NonNegDecimal, false),
            ("optimizationMethod", Str, false),
            ("vesselMaxRoll", NonNegInt, false),
            ("vesselMaxWave", NonNegDecimal, false),
            ("vesselMaxWind", if v10 { Decimal } else { NonNegDecimal }, false),
            ("vesselSpeedMax", NonNegDecimal, false),
            ("vesselServiceMin", NonNegDecimal, false),
            ("vesselServiceMax", NonNegDecimal, false),
            // 1.0's XSD types this as SpeedType, an obvious slip for a text
            // field ("cause of route change, originator and reason"): text.
            ("routeChangesHistory", Str, false),
        ],
        "defaultWaypoint" => vec![("radius", Radius, false)],
        "waypoint" => vec![
            ("id", NonNegInt, true),
            ("revision", NonNegInt, v == RtzVersion::V1_2),
            ("name", Str, false),
            ("radius", Radius, false),
        ],
        "position" => vec![("lat", Lat, true), ("lon", Lon, true)],
        "leg" => vec![
            ("starboardXTD", Xtd, false),
            ("portsideXTD", Xtd, false),
            ("safetyContour", NonNegDecimal, false),
            ("safetyDepth", NonNegDecimal, false),
            ("geometryType", Geometry, false),
            ("speedMin", NonNegDecimal, false),
            ("speedMax", NonNegDecimal, false),
            ("draughtForward", NonNegDecimal, false),
            ("draughtAft", NonNegDecimal, false),
            ("staticUKC", NonNegDecimal, false),
            ("dynamicUKC", NonNegDecimal, false),
            ("masthead", NonNegDecimal, false),
            ("legReport", Str, false),
            ("legInfo", Str, false),
            ("legNote1", Str, false),
            ("legNote2", Str, false),
        ],
        "schedule" => vec![("id", NonNegInt, true), ("name", Str, false)],
        "scheduleElement" | "sheduleElement" => {
            let mut l = vec![
                ("waypointId", NonNegInt, true),
                ("etd", DateTime, false),
                ("etdWindowBefore", window, false),
                ("etdWindowAfter", window, false),
                ("eta", DateTime, false),
                ("etaWindowBefore", window, false),
                ("etaWindowAfter", window, false),
                ("stay", window, false),
                ("speed", NonNegDecimal, false),
                ("speedWindow", if v10 { Decimal } else { NonNegDecimal }, false),
                ("windSpeed", NonNegDecimal, false),
                ("windDirection", Course, false),
                ("currentSpeed", NonNegDecimal, false),
                ("currentDirection", Course, false),
                ("windLoss", NonNegDecimal, false),
                ("waveLoss", NonNegDecimal, false),
                ("totalLoss", NonNegDecimal, false),
                ("rpm", NonNegInt, false),
                ("pitch", Int, false),
                ("fuel", Decimal, false),
                ("relFuelSave", Decimal, false),
                ("absFuelSave", Decimal, false),
                ("Note", Str, false),
            ];
            if v10 {
                // 1.0's XSD misspells it; files written to it use the typo.
                l.push(("absFuelSace", Decimal, false));
            }
            l
        }
        "extension" => {
            return (
                vec![("manufacturer", NonEmpty, true), ("name", NonEmpty, true), ("version", NonEmpty, false)],
                true,
            );
        }
        _ => vec![],
    };
    (list, false)
}

struct Validator<'a, 'd, 'i> {
    doc: &'a roxmltree::Document<'d>,
    version: RtzVersion,
    ns: &'a str,
    issues: &'i mut Issues,
}

impl Validator<'_, '_, '_> {
    fn line(&self, n: Node) -> Option<u32> {
        Some(self.doc.text_pos_at(n.range().start).row)
    }

    fn element(&mut self, node: Node, path: &str) {
        let name = node.tag_name().name();
        let (attrs, any_attr) = attributes_of(name, self.version);
        for a in node.attributes() {
            // xsi:type, xml:lang and the like are always allowed.
            if a.namespace().is_some() {
                continue;
            }
            match attrs.iter().find(|(n, _, _)| *n == a.name()) {
                Some((n, ty, _)) => {
                    if let Err(why) = check_type(*ty, a.value()) {
                        self.issues.error(
                            IssueCode::BadAttribute((*n).to_owned()),
                            self.line(node),
                            path,
                            format!("{n}={:?}: {why}", a.value()),
                        );
                    }
                }
                None if any_attr => {}
                None => self.issues.error(
                    IssueCode::UnexpectedAttribute,
                    self.line(node),
                    path,
                    format!("attribute {:?} is not declared for {name} in RTZ {}", a.name(), self.version.as_str()),
                ),
            }
        }
        for (n, _, required) in &attrs {
            if *required && node.attribute(*n).is_none() {
                self.issues.error(
                    IssueCode::MissingAttribute((*n).to_owned()),
                    self.line(node),
                    path,
                    format!("required attribute {n:?} is missing"),
                );
            }
        }
        let Some(Content::Seq(seq)) = children_of(name, self.version) else {
            return;
        };
        let mut pos = 0usize;
        let mut counts = vec![0u32; seq.len()];
        for child in node.children() {
            if child.is_text() {
                if child.text().is_some_and(|t| !t.trim().is_empty()) {
                    self.issues.error(
                        IssueCode::UnexpectedElement,
                        self.line(child),
                        path,
                        format!("text content is not allowed in {name}"),
                    );
                }
                continue;
            }
            if !child.is_element() {
                continue;
            }
            let cname = child.tag_name().name();
            let cns = child.tag_name().namespace().unwrap_or("");
            let child_path = format!("{path}/{}", describe(child));
            let found = if cns == self.ns { seq.iter().position(|(names, _, _)| names.contains(&cname)) } else { None };
            let Some(i) = found else {
                let expected: Vec<&str> = seq.iter().flat_map(|(n, _, _)| n.iter().copied()).collect();
                let qualified = if cns == self.ns { String::new() } else { format!(" in namespace {cns:?}") };
                self.issues.error(
                    IssueCode::UnexpectedElement,
                    self.line(child),
                    path,
                    if expected.is_empty() {
                        format!("{name} cannot contain element {cname:?}{qualified} (its content model is empty)")
                    } else {
                        format!("{name} has invalid child element {cname:?}{qualified}; expected one of {expected:?}")
                    },
                );
                if cname == "extension" {
                    self.issues.warning(
                        IssueCode::NonStandardExtension,
                        self.line(child),
                        path,
                        format!("non-standard element (extension) found in {name}: extensions belong in an extensions element"),
                    );
                }
                continue;
            };
            if i < pos {
                self.issues.error(
                    IssueCode::UnexpectedElement,
                    self.line(child),
                    path,
                    format!(
                        "{cname} is out of order: the sequence is {:?}",
                        seq.iter().map(|s| s.0[0]).collect::<Vec<_>>()
                    ),
                );
            }
            pos = pos.max(i);
            counts[i] += 1;
            if counts[i] == seq[i].2.saturating_add(1) {
                self.issues.error(
                    IssueCode::UnexpectedElement,
                    self.line(child),
                    path,
                    format!("more than {} {cname} element(s) in {name}", seq[i].2),
                );
            }
            self.element(child, &child_path);
        }
        for (i, (names, min, _)) in seq.iter().enumerate() {
            if counts[i] < *min {
                self.issues.error(
                    IssueCode::MissingElement,
                    self.line(node),
                    path,
                    format!("{name} needs at least {min} {} element(s), has {}", names[0], counts[i]),
                );
            }
        }
    }
}

/// `waypoint id=11`, `schedule id=42`, `scheduleElement waypointId=5`, `leg`.
fn describe(n: Node) -> String {
    let name = n.tag_name().name();
    for key in ["id", "waypointId"] {
        if let Some(v) = n.attribute(key) {
            return format!("{name} {key}={v}");
        }
    }
    name.to_owned()
}

/// Checks a value against an XSD simple type of RTZ (after whitespace collapse).
fn check_type(ty: Ty, raw: &str) -> Result<(), String> {
    let v = raw.trim();
    let dec = || xsd_decimal(v).ok_or_else(|| "not a decimal number".to_owned());
    let range = |lo: f64, lo_incl: bool, hi: f64, hi_incl: bool| -> Result<(), String> {
        let x = dec()?;
        let lo_ok = if lo_incl { x >= lo } else { x > lo };
        let hi_ok = if hi_incl { x <= hi } else { x < hi };
        if lo_ok && hi_ok {
            Ok(())
        } else if hi.is_infinite() {
            Err(format!("below the minimum {lo}"))
        } else {
            Err(format!("outside {}{lo}, {hi}{}", if lo_incl { "[" } else { "(" }, if hi_incl { "]" } else { ")" }))
        }
    };
    match ty {
        Ty::Str => Ok(()),
        Ty::NonEmpty => {
            if v.chars().any(|c| c.is_ascii_alphanumeric()) {
                Ok(())
            } else {
                Err("must contain a letter or digit".into())
            }
        }
        Ty::NonNegInt => {
            let body = v.strip_prefix('+').unwrap_or(v);
            if !body.is_empty() && body.bytes().all(|b| b.is_ascii_digit()) {
                Ok(())
            } else if v.starts_with('-') && v[1..].bytes().all(|b| b.is_ascii_digit()) && v.len() > 1 {
                if v[1..].bytes().all(|b| b == b'0') {
                    Ok(())
                } else {
                    Err("negative, must be a non-negative integer".into())
                }
            } else {
                Err("not a non-negative integer".into())
            }
        }
        Ty::Int => {
            let body = v.strip_prefix(['+', '-']).unwrap_or(v);
            if !body.is_empty() && body.bytes().all(|b| b.is_ascii_digit()) {
                Ok(())
            } else {
                Err("not an integer".into())
            }
        }
        Ty::Decimal => dec().map(|_| ()),
        Ty::NonNegDecimal => range(0.0, true, f64::INFINITY, true),
        Ty::Radius => range(0.0, true, 5.0, true),
        Ty::Xtd => range(0.0, true, 10.0, false),
        Ty::Lat => range(-90.0, true, 90.0, true),
        Ty::Lon => range(-180.0, true, 180.0, false),
        Ty::Course => range(0.0, true, 360.0, false),
        Ty::Geometry => match v {
            "Loxodrome" | "Orthodrome" => Ok(()),
            _ => Err("not one of the GeometryType values Loxodrome, Orthodrome".into()),
        },
        Ty::DateTime => xsd_datetime(v).map(|_| ()),
        Ty::Duration => xsd_duration(v),
        Ty::Time => xsd_time(v),
    }
}

/// XSD decimal: optional sign, digits with at most one point; no exponent.
fn xsd_decimal(v: &str) -> Option<f64> {
    let body = v.strip_prefix(['+', '-']).unwrap_or(v);
    if body.is_empty() || body == "." {
        return None;
    }
    parse_number(v)
}

fn digits(s: &str, n: usize) -> Option<u32> {
    if s.len() == n && s.bytes().all(|b| b.is_ascii_digit()) { s.parse().ok() } else { None }
}

/// Days from 1970-01-01 to a proleptic Gregorian date (H. Hinnant's algorithm).
fn days_from_civil(y: i64, m: u32, d: u32) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (i64::from(m) + 9) % 12;
    let doy = (153 * mp + 2) / 5 + i64::from(d) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

fn days_in_month(y: i64, m: u32) -> u32 {
    match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        _ if (y % 4 == 0 && y % 100 != 0) || y % 400 == 0 => 29,
        _ => 28,
    }
}

/// `hh:mm:ss(.s+)?` → seconds of the day, and the rest (the zone).
fn time_of_day(s: &str) -> Result<(f64, &str), String> {
    let bad = || format!("time {s:?} is not hh:mm:ss");
    // Byte slicing below: only on ASCII (a multi-byte character would panic).
    if s.len() < 8 || !s.is_ascii() {
        return Err(bad());
    }
    let (h, m, sec) = (digits(&s[0..2], 2), digits(&s[3..5], 2), digits(&s[6..8], 2));
    if &s[2..3] != ":" || &s[5..6] != ":" {
        return Err(bad());
    }
    let (Some(h), Some(m), Some(sec)) = (h, m, sec) else { return Err(bad()) };
    let mut rest = &s[8..];
    let mut frac = 0.0;
    if let Some(r) = rest.strip_prefix('.') {
        let n = r.bytes().take_while(u8::is_ascii_digit).count();
        if n == 0 {
            return Err(bad());
        }
        frac = format!("0.{}", &r[..n]).parse().map_err(|_| bad())?;
        rest = &r[n..];
    }
    let t = f64::from(h * 3600 + m * 60 + sec) + frac;
    if m > 59 || sec > 59 || h > 24 || (h == 24 && (m > 0 || sec > 0 || frac > 0.0)) {
        return Err(format!("time {s:?} out of range"));
    }
    Ok((t, rest))
}

/// Zone designator → offset from UTC \[s\]; empty means none given (UTC here).
fn zone(z: &str) -> Result<f64, String> {
    if z.is_empty() || z == "Z" {
        return Ok(0.0);
    }
    let bad = || format!("time zone {z:?} is not Z or ±hh:mm");
    let sign = match z.as_bytes().first() {
        Some(b'+') => 1.0,
        Some(b'-') => -1.0,
        _ => return Err(bad()),
    };
    if z.len() != 6 || !z.is_ascii() || &z[3..4] != ":" {
        return Err(bad());
    }
    let (Some(h), Some(m)) = (digits(&z[1..3], 2), digits(&z[4..6], 2)) else { return Err(bad()) };
    if h > 14 || m > 59 {
        return Err(bad());
    }
    Ok(sign * f64::from(h * 3600 + m * 60))
}

/// XSD dateTime → seconds since 1970-01-01T00:00:00Z, with calendar checks
/// (2020-02-30 is not a date).
fn xsd_datetime(v: &str) -> Result<f64, String> {
    let bad = || format!("{v:?} is not a dateTime (YYYY-MM-DDThh:mm:ss[Z|±hh:mm])");
    let (neg, body) = match v.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, v),
    };
    let Some((date, time)) = body.split_once('T') else { return Err(bad()) };
    let mut parts = date.splitn(3, '-');
    let (Some(ys), Some(ms), Some(ds)) = (parts.next(), parts.next(), parts.next()) else { return Err(bad()) };
    if ys.len() < 4 || !ys.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad());
    }
    let y: i64 = ys.parse().map_err(|_| bad())?;
    let y = if neg { -y } else { y };
    let (Some(m), Some(d)) = (digits(ms, 2), digits(ds, 2)) else { return Err(bad()) };
    if !(1..=12).contains(&m) {
        return Err(format!("{v:?}: month {m} does not exist"));
    }
    if d < 1 || d > days_in_month(y, m) {
        return Err(format!("{v:?}: day {d} does not exist in month {m} of {y}"));
    }
    let (t, rest) = time_of_day(time)?;
    let off = zone(rest)?;
    Ok(days_from_civil(y, m, d) as f64 * 86_400.0 + t - off)
}

/// XSD duration `-?PnYnMnDTnHnMnS` (at least one part; T needs a time part).
fn xsd_duration(v: &str) -> Result<(), String> {
    let bad = || Err(format!("{v:?} is not a duration (e.g. PT2H30M)"));
    let body = v.strip_prefix('-').unwrap_or(v);
    let Some(body) = body.strip_prefix('P') else { return bad() };
    let (date, time) = match body.split_once('T') {
        Some((d, t)) => (d, Some(t)),
        None => (body, None),
    };
    // Number of `<digits><unit>` parts in order of `units`, or None.
    let scan = |s: &str, units: &[u8], allow_frac: bool| -> Option<usize> {
        let mut rest = s;
        let mut last = 0usize;
        let mut parts = 0;
        while !rest.is_empty() {
            let n = rest.bytes().take_while(|b| b.is_ascii_digit() || (allow_frac && *b == b'.')).count();
            if n == 0 || n == rest.len() {
                return None;
            }
            let num = &rest[..n];
            let unit = rest.as_bytes()[n];
            let k = units.iter().position(|u| *u == unit)?;
            if k < last || (num.contains('.') && unit != b'S') || num.bytes().filter(|b| *b == b'.').count() > 1 {
                return None;
            }
            last = k + 1;
            parts += 1;
            rest = &rest[n + 1..];
        }
        Some(parts)
    };
    let Some(date_parts) = scan(date, b"YMD", false) else { return bad() };
    let time_parts = match time {
        Some(t) => match scan(t, b"HMS", true) {
            Some(n) if n > 0 => n,
            _ => return bad(),
        },
        None => 0,
    };
    if date_parts + time_parts == 0 { bad() } else { Ok(()) }
}

/// XSD time `hh:mm:ss(.s)?(zone)?` (RTZ 1.0's type for windows and stay).
fn xsd_time(v: &str) -> Result<(), String> {
    let (_, rest) = time_of_day(v)?;
    zone(rest).map(|_| ())
}

// ---------------------------------------------------------------------------
// Pass 2: what the file says, read leniently (bad values were reported above).

#[derive(Debug, Default)]
struct Model {
    route_name: Option<String>,
    route_info_line: Option<u32>,
    info: HashMap<String, String>,
    default_radius: Option<String>,
    default_leg: HashMap<String, String>,
    waypoints: Vec<RawWaypoint>,
    schedules: Vec<RawSchedule>,
}

#[derive(Debug, Default)]
struct RawWaypoint {
    line: Option<u32>,
    id: Option<String>,
    name: Option<String>,
    radius: Option<String>,
    lat: Option<String>,
    lon: Option<String>,
    has_leg: bool,
    leg: HashMap<String, String>,
}

#[derive(Debug, Default)]
struct RawSchedule {
    line: Option<u32>,
    id: String,
    manual: Vec<RawElement>,
    calculated: Vec<RawElement>,
}

#[derive(Debug, Default)]
struct RawElement {
    line: Option<u32>,
    waypoint_id: Option<String>,
    eta: Option<String>,
    etd: Option<String>,
    speed: Option<String>,
}

fn attr_map(n: Node) -> HashMap<String, String> {
    n.attributes().filter(|a| a.namespace().is_none()).map(|a| (a.name().to_owned(), a.value().to_owned())).collect()
}

fn children<'a, 'd>(n: Node<'a, 'd>, ns: &'a str, name: &'a str) -> impl Iterator<Item = Node<'a, 'd>> + 'a {
    n.children().filter(move |c| c.is_element() && c.tag_name().namespace() == Some(ns) && c.tag_name().name() == name)
}

fn extract(doc: &roxmltree::Document, root: Node, ns: &str, v: RtzVersion) -> Model {
    let line = |n: Node| Some(doc.text_pos_at(n.range().start).row);
    let mut m = Model::default();
    if let Some(info) = children(root, ns, "routeInfo").next() {
        m.route_name = info.attribute("routeName").map(str::to_owned);
        m.route_info_line = line(info);
        m.info = attr_map(info);
    }
    if let Some(wps) = children(root, ns, "waypoints").next() {
        if let Some(dw) = children(wps, ns, "defaultWaypoint").next() {
            m.default_radius = dw.attribute("radius").map(str::to_owned);
            if let Some(leg) = children(dw, ns, "leg").next() {
                m.default_leg = attr_map(leg);
            }
        }
        for w in children(wps, ns, "waypoint") {
            let pos = children(w, ns, "position").next();
            let leg = children(w, ns, "leg").next();
            m.waypoints.push(RawWaypoint {
                line: line(w),
                id: w.attribute("id").map(|s| s.trim().to_owned()),
                name: w.attribute("name").map(str::to_owned),
                radius: w.attribute("radius").map(str::to_owned),
                lat: pos.and_then(|p| p.attribute("lat")).map(str::to_owned),
                lon: pos.and_then(|p| p.attribute("lon")).map(str::to_owned),
                has_leg: leg.is_some(),
                leg: leg.map(attr_map).unwrap_or_default(),
            });
        }
    }
    let se_names: &[&str] =
        if v == RtzVersion::V1_0 { &["sheduleElement", "scheduleElement"] } else { &["scheduleElement"] };
    if let Some(scheds) = children(root, ns, "schedules").next() {
        for s in children(scheds, ns, "schedule") {
            let mut rs = RawSchedule {
                line: line(s),
                id: s.attribute("id").unwrap_or("?").trim().to_owned(),
                ..Default::default()
            };
            for (part, list) in [("manual", &mut rs.manual), ("calculated", &mut rs.calculated)] {
                if let Some(p) = children(s, ns, part).next() {
                    for e in p.children().filter(|c| {
                        c.is_element()
                            && c.tag_name().namespace() == Some(ns)
                            && se_names.contains(&c.tag_name().name())
                    }) {
                        list.push(RawElement {
                            line: line(e),
                            waypoint_id: e.attribute("waypointId").map(|s| s.trim().to_owned()),
                            eta: e.attribute("eta").map(str::to_owned),
                            etd: e.attribute("etd").map(str::to_owned),
                            speed: e.attribute("speed").map(str::to_owned),
                        });
                    }
                }
            }
            m.schedules.push(rs);
        }
    }
    m
}

/// Waypoint ids are `nonNegativeInteger`s: "011" and "+11" are 11.
fn norm_id(id: &str) -> String {
    let d = id.trim().trim_start_matches('+').trim_start_matches('0');
    if d.is_empty() { "0".to_owned() } else { d.to_owned() }
}

fn num(s: Option<&String>) -> Option<f64> {
    s.and_then(|s| xsd_decimal(s.trim()))
}

fn meaning(m: &Model, file: &str, opts: &RtzOptions, issues: &mut Issues) {
    let info_line = m.route_info_line;
    if opts.require_name_matches_file
        && let Some(name) = &m.route_name
    {
        let stem = std::path::Path::new(file).file_stem().and_then(|s| s.to_str()).unwrap_or("");
        if name != stem {
            issues.error(
                IssueCode::RouteNameMismatch,
                info_line,
                "routeInfo",
                format!("routeName {name:?} should equal the file name {stem:?}"),
            );
        }
    }
    // Validity period.
    if let (Some(a), Some(b)) = (m.info.get("validityPeriodStart"), m.info.get("validityPeriodStop"))
        && let (Ok(ta), Ok(tb)) = (xsd_datetime(a.trim()), xsd_datetime(b.trim()))
        && ta >= tb
    {
        issues.error(
            IssueCode::ValidityPeriod,
            info_line,
            "routeInfo",
            format!("validityPeriodStart {a} is not before validityPeriodStop {b}"),
        );
    }
    // Vessel speeds.
    let (smax, svmax, svmin) =
        (num(m.info.get("vesselSpeedMax")), num(m.info.get("vesselServiceMax")), num(m.info.get("vesselServiceMin")));
    for (hi, lo, what) in [
        (smax, svmax, "vesselSpeedMax below vesselServiceMax"),
        (smax, svmin, "vesselSpeedMax below vesselServiceMin"),
        (svmax, svmin, "vesselServiceMax below vesselServiceMin"),
    ] {
        if let (Some(h), Some(l)) = (hi, lo)
            && h < l
        {
            issues.error(IssueCode::VesselSpeeds, info_line, "routeInfo", format!("{what} ({h} < {l} kn)"));
        }
    }
    if let Some(mmsi) = m.info.get("vesselMMSI") {
        let t = mmsi.trim();
        // A ship station MMSI is nine digits starting with an MID of 2..7.
        if t.len() != 9 || !t.bytes().all(|b| b.is_ascii_digit()) || !(b'2'..=b'7').contains(&t.as_bytes()[0]) {
            issues.warning(
                IssueCode::Mmsi,
                info_line,
                "routeInfo",
                format!("vesselMMSI ({t}) does not look like an MMSI"),
            );
        }
    }
    if let Some(imo) = m.info.get("vesselIMO") {
        let t = imo.trim();
        let ok = t.len() == 7 && t.bytes().all(|b| b.is_ascii_digit()) && {
            let d: Vec<u32> = t.bytes().map(|b| u32::from(b - b'0')).collect();
            let sum: u32 = (0..6).map(|i| d[i] * (7 - i as u32)).sum();
            sum % 10 == d[6]
        };
        if !ok {
            issues.warning(
                IssueCode::Imo,
                info_line,
                "routeInfo",
                format!("vesselIMO ({t}) fails the IMO check digit"),
            );
        }
    }
    if let Some(gm) = num(m.info.get("vesselGM"))
        && !(gm > 0.0 && gm <= 15.0)
    {
        issues.warning(IssueCode::VesselGm, info_line, "routeInfo", format!("vesselGM {gm} m is not a plausible GM"));
    }
    // Waypoint ids.
    let mut index_of: HashMap<String, usize> = HashMap::new();
    for (i, w) in m.waypoints.iter().enumerate() {
        if let Some(id) = &w.id {
            let key = norm_id(id);
            if let std::collections::hash_map::Entry::Vacant(slot) = index_of.entry(key) {
                slot.insert(i);
            } else {
                issues.error(
                    IssueCode::DuplicateWaypointId,
                    w.line,
                    format!("waypoint id={id}"),
                    format!("waypoint id {id} appears more than once in waypoints"),
                );
            }
        }
    }
    if let Some(first) = m.waypoints.first()
        && first.has_leg
    {
        issues.warning(
            IssueCode::FirstWaypointLeg,
            first.line,
            format!("waypoint id={}", first.id.as_deref().unwrap_or("?")),
            "first waypoint has a leg element, which means nothing (a leg belongs to the waypoint it arrives at)",
        );
    }
    // Schedules.
    for s in &m.schedules {
        for (part, list) in [("manual", &s.manual), ("calculated", &s.calculated)] {
            let element = format!("schedule id={} {part}", s.id);
            let mut last_index: Option<usize> = None;
            let mut order_warned = false;
            let mut seen = HashSet::new();
            for (k, e) in list.iter().enumerate() {
                let Some(id) = &e.waypoint_id else { continue };
                match index_of.get(&norm_id(id)) {
                    None => issues.error(
                        IssueCode::ScheduleUnknownWaypoint,
                        e.line,
                        &element,
                        format!("scheduleElement #{k} names waypoint id {id}, which is not a waypoint of the route"),
                    ),
                    Some(&wi) => {
                        seen.insert(wi);
                        if last_index.is_some_and(|l| wi < l) && !order_warned {
                            order_warned = true;
                            issues.warning(
                                IssueCode::ScheduleWaypointOrder,
                                e.line,
                                &element,
                                "the waypoint ids are not in the same order as in the waypoints element",
                            );
                        }
                        last_index = Some(last_index.map_or(wi, |l| l.max(wi)));
                    }
                }
            }
            if part == "calculated" && !list.is_empty() {
                let missing: Vec<&str> = m
                    .waypoints
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| !seen.contains(i))
                    .filter_map(|(_, w)| w.id.as_deref())
                    .collect();
                if !missing.is_empty() {
                    issues.warning(
                        IssueCode::ScheduleIncomplete,
                        s.line,
                        &element,
                        format!(
                            "a calculated schedule does not contain all waypoint ids (missing {})",
                            missing.join(", ")
                        ),
                    );
                }
            }
            // Times must not go backwards through the schedule.
            let mut latest: Option<(f64, usize, &str, &str)> = None;
            'times: for (k, e) in list.iter().enumerate() {
                for (what, val) in [("eta", &e.eta), ("etd", &e.etd)] {
                    let Some(Ok(t)) = val.as_deref().map(|v| xsd_datetime(v.trim())) else { continue };
                    if let Some((lt, lk, lwhat, lval)) = latest
                        && t < lt
                    {
                        issues.error(
                            IssueCode::ScheduleTimeOrder,
                            e.line,
                            &element,
                            format!(
                                "times out of order: {what} {} of element #{k} is before the {lwhat} {lval} of element #{lk}",
                                val.as_deref().unwrap_or("")
                            ),
                        );
                        break 'times;
                    }
                    latest = Some((t, k, what, val.as_deref().unwrap_or("")));
                }
            }
        }
    }
}

fn build_waypoints(m: &Model, opts: &RtzOptions) -> Vec<Waypoint> {
    // Planned speed per waypoint id, from the chosen schedule.
    let schedule = match &opts.schedule_id {
        Some(id) => m.schedules.iter().find(|s| norm_id(&s.id) == norm_id(id)),
        None => m.schedules.first(),
    };
    let mut speeds: HashMap<String, f64> = HashMap::new();
    if let Some(s) = schedule {
        // Calculated first so that manual values overwrite them.
        for e in s.calculated.iter().chain(s.manual.iter()) {
            if let (Some(id), Some(sp)) = (&e.waypoint_id, num(e.speed.as_ref())) {
                speeds.insert(norm_id(id), knots_to_mps(sp));
            }
        }
    }
    let nm = |s: Option<&String>| num(s).map(|v| v * NMI_M);
    let mut out = Vec::with_capacity(m.waypoints.len());
    for (i, w) in m.waypoints.iter().enumerate() {
        let (Some(lat), Some(lon)) = (num(w.lat.as_ref()), num(w.lon.as_ref())) else { continue };
        let id = w.id.clone().unwrap_or_default();
        let get = |k: &str| w.leg.get(k).or_else(|| m.default_leg.get(k));
        let leg = if i == 0 {
            LegSpec::default()
        } else {
            LegSpec {
                geometry: match get("geometryType").map(|s| s.trim()) {
                    Some("Orthodrome") => LegGeometry::Orthodrome,
                    _ => LegGeometry::Loxodrome,
                },
                planned_speed_mps: speeds.get(&norm_id(&id)).copied(),
                speed_min_mps: num(get("speedMin")).map(knots_to_mps),
                speed_max_mps: num(get("speedMax")).map(knots_to_mps),
                xtd_port_m: nm(get("portsideXTD")),
                xtd_starboard_m: nm(get("starboardXTD")),
                draught_forward_m: num(get("draughtForward")),
                draught_aft_m: num(get("draughtAft")),
                safety_coefficient: None,
                safety_contour_m: num(get("safetyContour")),
                safety_depth_m: num(get("safetyDepth")),
                static_ukc_m: num(get("staticUKC")),
                dynamic_ukc_m: num(get("dynamicUKC")),
            }
        };
        out.push(Waypoint {
            id,
            name: w.name.clone(),
            position: GeoPoint::from_degrees(lat, lon, 0.0),
            turn_radius_m: nm(w.radius.as_ref().or(m.default_radius.as_ref())),
            leg,
            line: w.line,
        });
    }
    out
}

/// The findings of validating `bytes` as RTZ without building a route: every
/// error and warning (empty when the file is clean).
pub fn check_rtz(bytes: &[u8], file: &str, opts: &RtzOptions) -> Vec<RouteIssue> {
    match parse_rtz(bytes, file, opts) {
        Ok(route) => route.warnings,
        Err(e) => e.issues().to_vec(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simple_types() {
        assert!(check_type(Ty::NonNegInt, "11").is_ok());
        assert!(check_type(Ty::NonNegInt, "+11").is_ok());
        assert!(check_type(Ty::NonNegInt, "-1").is_err());
        assert!(check_type(Ty::NonNegInt, "1.0").is_err());
        assert!(check_type(Ty::Lat, "90").is_ok());
        assert!(check_type(Ty::Lat, "90.0001").is_err());
        assert!(check_type(Ty::Lon, "180").is_err());
        assert!(check_type(Ty::Lon, "-180").is_ok());
        assert!(check_type(Ty::Course, "370").is_err());
        assert!(check_type(Ty::NonNegDecimal, "-10").is_err());
        assert!(check_type(Ty::NonNegDecimal, "1e3").is_err());
        assert!(check_type(Ty::Xtd, "10").is_err());
        assert!(check_type(Ty::Geometry, "GreatCircle").is_err());
        assert!(check_type(Ty::Geometry, "loxodrome").is_err());
    }

    #[test]
    fn datetimes_are_real_dates() {
        assert!(xsd_datetime("2020-02-29T00:00:00Z").is_ok());
        assert!(xsd_datetime("2020-02-30T00:00:00Z").is_err());
        assert!(xsd_datetime("2019-02-29T00:00:00Z").is_err());
        assert!(xsd_datetime("2020-13-01T00:00:00Z").is_err());
        assert!(xsd_datetime("2020-01-01T25:00:00Z").is_err());
        assert!(xsd_datetime("2020-01-01 00:00:00Z").is_err());
        let a = xsd_datetime("2020-02-18T00:04:22Z");
        let b = xsd_datetime("2020-02-18T01:04:22+01:00");
        assert_eq!(a, b);
        assert_eq!(xsd_datetime("1970-01-01T00:00:00Z"), Ok(0.0));
        assert_eq!(xsd_datetime("2000-03-01T00:00:00.5Z"), Ok(951_868_800.5));
    }

    #[test]
    fn durations() {
        for ok in ["PT2H", "PT99M", "PT1M30S", "PT9H30M11S", "P1D", "P1Y2M3DT4H5M6.5S", "-PT5M"] {
            assert!(xsd_duration(ok).is_ok(), "{ok}");
        }
        for bad in ["P", "PT", "2H", "PT5", "PT5M2H", "P1.5D", "PT1.5.5S", ""] {
            assert!(xsd_duration(bad).is_err(), "{bad}");
        }
    }
}
