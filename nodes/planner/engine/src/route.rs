//! The route as the planner sees it, whatever file it came from, and the
//! errors of reading one.
//!
//! RTZ semantics throughout: **a leg belongs to the waypoint it arrives at**.
//! `waypoints[i].leg` describes the leg from `waypoints[i − 1]` to
//! `waypoints[i]`; the first waypoint's leg means nothing (RTZ allows the
//! element there, the reference checker warns about it, so do we).

use crate::geometry::LegGeometry;
use std::fmt;
use usv_navmath::GeoPoint;

/// A route: waypoints in sailing order.
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    /// RTZ `routeName`, or the CSV file's stem.
    pub name: String,
    /// Where it came from (file name as given, or a caller's label).
    pub source: String,
    pub waypoints: Vec<Waypoint>,
    /// Warnings found while reading (the route was accepted).
    pub warnings: Vec<RouteIssue>,
}

/// One waypoint and the leg that arrives at it.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoint {
    /// The waypoint's identifier as written in the file (RTZ: a non-negative
    /// integer, not necessarily the index; CSV: any text without commas).
    pub id: String,
    pub name: Option<String>,
    /// Latitude, longitude \[rad\] on WGS 84; height 0.
    pub position: GeoPoint,
    /// The route designer's turn radius at this waypoint \[m\] (RTZ `radius`,
    /// nautical miles in the file). The planner turns with the ship's own
    /// model and warns where that turn is wider than this radius.
    pub turn_radius_m: Option<f64>,
    /// The leg arriving here (ignored for the first waypoint).
    pub leg: LegSpec,
    /// Line in the source file, for messages.
    pub line: Option<u32>,
}

/// What the route says about one leg.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LegSpec {
    pub geometry: LegGeometry,
    /// Planned speed \[m/s\] (RTZ schedule `speed`, CSV `speed_kn`).
    pub planned_speed_mps: Option<f64>,
    /// Lowest cruising speed on the leg \[m/s\] (RTZ `speedMin`).
    pub speed_min_mps: Option<f64>,
    /// Highest allowed speed on the leg \[m/s\] (RTZ `speedMax`).
    pub speed_max_mps: Option<f64>,
    /// Allowed cross-track deviation to port \[m\] (RTZ `portsideXTD`, CSV
    /// `deviation_m`).
    pub xtd_port_m: Option<f64>,
    /// Allowed cross-track deviation to starboard \[m\] (RTZ `starboardXTD`).
    pub xtd_starboard_m: Option<f64>,
    /// Static draught forward and aft \[m\] (RTZ `draughtForward`, `draughtAft`).
    pub draught_forward_m: Option<f64>,
    pub draught_aft_m: Option<f64>,
    /// Safety coefficient P of the leg in (0, 1] for the route cost
    /// (methods.md §8; CSV `safety`, RTZ has none: 1).
    pub safety_coefficient: Option<f64>,
    /// The route designer's safety contour and safety depth for the leg
    /// \[m\] (RTZ `safetyContour`, `safetyDepth`: the ECDIS settings the
    /// route was checked with). The plan check refuses a leg where either is
    /// less than the draught plus the under-keel clearance.
    pub safety_contour_m: Option<f64>,
    pub safety_depth_m: Option<f64>,
    /// Least static and dynamic under-keel clearance on the leg \[m\] (RTZ
    /// `staticUKC`, `dynamicUKC`).
    pub static_ukc_m: Option<f64>,
    pub dynamic_ukc_m: Option<f64>,
}

/// How bad a finding is: errors reject the file, warnings are reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Severity {
    Error,
    Warning,
}

/// What kind of finding, so tests and callers can match on it rather than on
/// the wording. The reference checker's report lines map onto these.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum IssueCode {
    /// Not well-formed XML, or not UTF-8.
    Xml,
    /// Root element, namespace or `version` attribute wrong or missing.
    Version,
    /// An element the schema does not allow where it is (or out of order, or
    /// too many, or text content where none is allowed).
    UnexpectedElement,
    /// An element the schema requires is missing.
    MissingElement,
    /// An attribute the schema does not declare.
    UnexpectedAttribute,
    /// A required attribute is missing; carries the attribute name.
    MissingAttribute(String),
    /// An attribute's value is not of its schema type; carries the name.
    BadAttribute(String),
    /// `routeName` differs from the file name.
    RouteNameMismatch,
    /// The file is larger than the RTZ limit.
    FileTooLarge,
    /// Two waypoints share an id.
    DuplicateWaypointId,
    /// `validityPeriodStart` is not before `validityPeriodStop`.
    ValidityPeriod,
    /// Vessel speeds out of order (max ≥ service max ≥ service min).
    VesselSpeeds,
    /// A schedule names a waypoint id the route does not have.
    ScheduleUnknownWaypoint,
    /// Times in a schedule go backwards (or etd before eta).
    ScheduleTimeOrder,
    /// Schedule elements not in the order of the waypoints (warning).
    ScheduleWaypointOrder,
    /// A calculated schedule lacks some waypoints (warning).
    ScheduleIncomplete,
    /// A leg element on the first waypoint (warning: it means nothing).
    FirstWaypointLeg,
    /// `vesselMMSI` does not look like an MMSI (warning).
    Mmsi,
    /// `vesselIMO` fails the IMO check digit (warning).
    Imo,
    /// `vesselGM` implausible (warning).
    VesselGm,
    /// An extension used outside the standard `extensions` elements.
    NonStandardExtension,
    /// A file format this reader does not take (e.g. RTZP containers).
    Unsupported,
    /// CSV: header missing, unknown column, wrong field count.
    CsvFormat,
    /// CSV or RTZ: a value out of range (latitude 95°, negative speed, ...).
    BadValue(String),
}

/// One finding, naming where it is.
#[derive(Debug, Clone, PartialEq)]
pub struct RouteIssue {
    pub severity: Severity,
    pub code: IssueCode,
    /// 1-based line in the file, where known.
    pub line: Option<u32>,
    /// The element it is about, e.g. `waypoint id=11` or `line 4 (id WP3)`.
    pub element: String,
    /// Why, in words.
    pub message: String,
}

impl fmt::Display for RouteIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sev = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        match self.line {
            Some(l) => write!(f, "line {l}: {sev}: {}: {}", self.element, self.message),
            None => write!(f, "{sev}: {}: {}", self.element, self.message),
        }
    }
}

/// Why a route file was not accepted.
#[derive(Debug, thiserror::Error)]
pub enum RouteError {
    #[error("{file}: cannot read: {source}")]
    Read {
        file: String,
        #[source]
        source: std::io::Error,
    },
    /// The file was read and rejected: every error found, plus the warnings.
    #[error("{file}: route rejected: {}", summary(issues))]
    Invalid { file: String, issues: Vec<RouteIssue> },
}

impl RouteError {
    /// The findings (empty for a read error).
    pub fn issues(&self) -> &[RouteIssue] {
        match self {
            RouteError::Read { .. } => &[],
            RouteError::Invalid { issues, .. } => issues,
        }
    }

    /// The error findings only.
    pub fn errors(&self) -> impl Iterator<Item = &RouteIssue> {
        self.issues().iter().filter(|i| i.severity == Severity::Error)
    }
}

fn summary(issues: &[RouteIssue]) -> String {
    let errors: Vec<String> = issues.iter().filter(|i| i.severity == Severity::Error).map(|i| i.to_string()).collect();
    match errors.len() {
        0 => "no errors (internal: rejected without a reason)".to_owned(),
        1 => errors[0].clone(),
        n => format!("{n} errors:\n  {}", errors.join("\n  ")),
    }
}

/// Collects findings while reading a file.
#[derive(Debug, Default)]
pub(crate) struct Issues {
    pub list: Vec<RouteIssue>,
}

impl Issues {
    pub fn error(
        &mut self,
        code: IssueCode,
        line: Option<u32>,
        element: impl Into<String>,
        message: impl Into<String>,
    ) {
        self.list.push(RouteIssue {
            severity: Severity::Error,
            code,
            line,
            element: element.into(),
            message: message.into(),
        });
    }

    pub fn warning(
        &mut self,
        code: IssueCode,
        line: Option<u32>,
        element: impl Into<String>,
        message: impl Into<String>,
    ) {
        self.list.push(RouteIssue {
            severity: Severity::Warning,
            code,
            line,
            element: element.into(),
            message: message.into(),
        });
    }

    pub fn has_errors(&self) -> bool {
        self.list.iter().any(|i| i.severity == Severity::Error)
    }

    /// The route if no error was found, else the rejection.
    pub fn finish(self, file: &str, route: impl FnOnce(Vec<RouteIssue>) -> Route) -> Result<Route, RouteError> {
        if self.has_errors() {
            Err(RouteError::Invalid { file: file.to_owned(), issues: self.list })
        } else {
            Ok(route(self.list))
        }
    }
}

/// Reads a route file, choosing the reader by extension (`.rtz`, `.csv`).
pub fn load_route(path: &std::path::Path) -> Result<Route, RouteError> {
    let file = path.display().to_string();
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("rtzp") => Err(RouteError::Invalid {
            file,
            issues: vec![RouteIssue {
                severity: Severity::Error,
                code: IssueCode::Unsupported,
                line: None,
                element: "file".into(),
                message: "RTZP containers (zip) are not read: unpack it and load the .rtz inside".into(),
            }],
        }),
        Some("csv") => {
            let bytes = std::fs::read(path).map_err(|source| RouteError::Read { file: file.clone(), source })?;
            crate::csv::parse_csv(&bytes, &file)
        }
        _ => {
            let bytes = std::fs::read(path).map_err(|source| RouteError::Read { file: file.clone(), source })?;
            crate::rtz::parse_rtz(&bytes, &file, &crate::rtz::RtzOptions::default())
        }
    }
}
