//! Reading an area file: a GeoJSON FeatureCollection (RFC 7946) of Polygon
//! and MultiPolygon features, each saying what it is in its properties:
//!
//! ```json
//! { "type": "Feature",
//!   "properties": { "usv:area": "fairway", "name": "Approach channel" },
//!   "geometry": { "type": "Polygon", "coordinates": [[[30.69, 46.31], ...]] } }
//! ```
//!
//! `"usv:area"` is `"fairway"` (water the ship may use; holes allowed) or
//! `"no_go"` (never enter); `"name"` is optional. Positions are longitude,
//! latitude in decimal degrees on WGS 84 (RFC 7946 §3.1.1, §4), an optional
//! third number (height) is ignored. Every ring is checked as RFC 7946
//! §3.1.6 asks: at least four positions, the last equal to the first; and
//! beyond it: finite numbers in range, a ring with area, no ring crossing
//! itself, each hole inside its exterior ring. Winding order is not
//! enforced (§3.1.6: parsers SHOULD NOT reject polygons that do not follow
//! the right-hand rule). Every problem is reported with the feature's index
//! in `features` (0-based) and its name, not just the first.

use crate::geometry::{Ring, intersect};
use crate::plane::{LocalPlane, PlanePoint};
use std::fmt;
use usv_navmath::GeoPoint;

/// The property that says what an area is.
pub const AREA_PROPERTY: &str = "usv:area";
/// Larger files are refused unread (an area file is kilobytes).
pub const MAX_FILE_BYTES: usize = 16 * 1024 * 1024;
/// Positions over all rings; the boundary is worked out once at load by a
/// sweep over the edges, and every query runs over the boundary.
pub const MAX_POSITIONS: usize = 100_000;

/// What an area is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AreaKind {
    /// Water the ship may use (`"usv:area": "fairway"`).
    Fairway,
    /// Never to be entered (`"usv:area": "no_go"`): a breakwater, a pier, a wreck.
    NoGo,
}

impl AreaKind {
    pub fn as_str(self) -> &'static str {
        match self {
            AreaKind::Fairway => "fairway",
            AreaKind::NoGo => "no_go",
        }
    }
}

/// One problem of an area file.
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureProblem {
    /// Index of the feature in the collection's `features` (0-based);
    /// `None` for a problem of the file as a whole.
    pub feature: Option<usize>,
    /// The feature's `name`, where it has one.
    pub name: Option<String>,
    pub reason: String,
}

impl fmt::Display for FeatureProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.feature, &self.name) {
            (Some(i), Some(n)) => write!(f, "feature #{i} ({n:?}): {}", self.reason),
            (Some(i), None) => write!(f, "feature #{i}: {}", self.reason),
            (None, _) => write!(f, "{}", self.reason),
        }
    }
}

/// Why an area file was not taken.
#[derive(Debug, thiserror::Error)]
pub enum FairwayError {
    #[error("{file}: cannot read: {source}")]
    Read {
        file: String,
        #[source]
        source: std::io::Error,
    },
    /// Every problem found.
    #[error("{file}: area file refused: {}", summary(problems))]
    Invalid { file: String, problems: Vec<FeatureProblem> },
}

impl FairwayError {
    pub fn problems(&self) -> &[FeatureProblem] {
        match self {
            FairwayError::Read { .. } => &[],
            FairwayError::Invalid { problems, .. } => problems,
        }
    }
}

fn summary(problems: &[FeatureProblem]) -> String {
    match problems {
        [] => "no reason (internal)".to_owned(),
        [one] => one.to_string(),
        many => format!(
            "{} problems:\n  {}",
            many.len(),
            many.iter().map(|p| p.to_string()).collect::<Vec<_>>().join("\n  ")
        ),
    }
}

/// One feature as read: its rings in degrees (longitude, latitude).
#[derive(Debug, Clone)]
pub(crate) struct RawArea {
    pub kind: AreaKind,
    pub name: Option<String>,
    pub feature_index: usize,
    /// Polygons, each a list of rings (exterior first), each a closed list of
    /// (lon°, lat°).
    pub polygons: Vec<Vec<Vec<(f64, f64)>>>,
}

/// Parses and checks the JSON text; the rings are not yet in the plane.
pub(crate) fn read_features(text: &str, problems: &mut Vec<FeatureProblem>) -> Vec<RawArea> {
    let file_problem = |problems: &mut Vec<FeatureProblem>, reason: String| {
        problems.push(FeatureProblem { feature: None, name: None, reason })
    };
    if text.len() > MAX_FILE_BYTES {
        file_problem(problems, format!("{} bytes, above the limit of {MAX_FILE_BYTES}", text.len()));
        return Vec::new();
    }
    let value: serde_json::Value = match serde_json::from_str(text) {
        Ok(v) => v,
        Err(e) => {
            file_problem(problems, format!("not JSON: {e}"));
            return Vec::new();
        }
    };
    let Some(obj) = value.as_object() else {
        file_problem(problems, "not a GeoJSON object: the top level must be a FeatureCollection".into());
        return Vec::new();
    };
    match obj.get("type").and_then(|t| t.as_str()) {
        Some("FeatureCollection") => {}
        Some(other) => {
            file_problem(problems, format!("top-level type is {other:?}: a FeatureCollection is expected"));
            return Vec::new();
        }
        None => {
            file_problem(problems, "no \"type\": a FeatureCollection is expected".into());
            return Vec::new();
        }
    }
    let Some(features) = obj.get("features").and_then(|f| f.as_array()) else {
        file_problem(problems, "FeatureCollection without a \"features\" array".into());
        return Vec::new();
    };
    if features.is_empty() {
        file_problem(
            problems,
            "no features: an area file without areas is a mistake, leave the parameter empty".into(),
        );
    }
    let mut areas = Vec::with_capacity(features.len());
    let mut positions = 0usize;
    for (i, v) in features.iter().enumerate() {
        let name_of = |v: &serde_json::Value| {
            v.get("properties").and_then(|p| p.get("name")).and_then(|n| n.as_str()).map(str::to_owned)
        };
        let name = name_of(v);
        let mut bad = |reason: String| problems.push(FeatureProblem { feature: Some(i), name: name.clone(), reason });
        let feature: geojson::Feature = match serde_json::from_value(v.clone()) {
            Ok(f) => f,
            Err(e) => {
                bad(format!("not a GeoJSON Feature: {e}"));
                continue;
            }
        };
        let kind = match feature.property(AREA_PROPERTY) {
            Some(serde_json::Value::String(s)) if s == "fairway" => Some(AreaKind::Fairway),
            Some(serde_json::Value::String(s)) if s == "no_go" => Some(AreaKind::NoGo),
            Some(other) => {
                bad(format!("property {AREA_PROPERTY:?} is {other}: \"fairway\" or \"no_go\""));
                None
            }
            None => {
                bad(format!("no property {AREA_PROPERTY:?}: say whether it is a \"fairway\" or a \"no_go\" area"));
                None
            }
        };
        if let Some(n) = feature.property("name")
            && !n.is_string()
        {
            bad(format!("property \"name\" is {n}: a string is expected"));
        }
        let polygons: Vec<&Vec<Vec<geojson::Position>>> = match feature.geometry.as_ref().map(|g| &g.value) {
            Some(geojson::GeometryValue::Polygon { coordinates }) => vec![coordinates],
            Some(geojson::GeometryValue::MultiPolygon { coordinates }) => coordinates.iter().collect(),
            Some(other) => {
                bad(format!("geometry is a {}: an area is a Polygon or a MultiPolygon", other.type_name()));
                continue;
            }
            None => {
                bad("no geometry".into());
                continue;
            }
        };
        if polygons.is_empty() {
            bad("MultiPolygon without polygons".into());
            continue;
        }
        let mut out_polygons = Vec::with_capacity(polygons.len());
        let mut ok = true;
        for (k, rings) in polygons.iter().enumerate() {
            let polygon_label = if polygons.len() > 1 { format!("polygon {k}, ") } else { String::new() };
            if rings.is_empty() {
                bad(format!("{polygon_label}no rings"));
                ok = false;
                continue;
            }
            let mut out_rings = Vec::with_capacity(rings.len());
            for (r, ring) in rings.iter().enumerate() {
                let label = format!("{polygon_label}ring {r}{}", if r == 0 { " (exterior)" } else { " (hole)" });
                positions += ring.len();
                match check_ring(ring) {
                    Ok(pts) => out_rings.push(pts),
                    Err(reason) => {
                        bad(format!("{label}: {reason}"));
                        ok = false;
                    }
                }
            }
            out_polygons.push(out_rings);
        }
        if positions > MAX_POSITIONS {
            file_problem(problems, format!("more than {MAX_POSITIONS} positions: simplify the areas"));
            return Vec::new();
        }
        if let (true, Some(kind)) = (ok, kind) {
            areas.push(RawArea { kind, name, feature_index: i, polygons: out_polygons });
        }
    }
    areas
}

/// RFC 7946 §3.1.1 and §3.1.6 for one linear ring.
fn check_ring(ring: &[geojson::Position]) -> Result<Vec<(f64, f64)>, String> {
    if ring.len() < 4 {
        return Err(format!("{} positions: a linear ring has at least 4 (RFC 7946 §3.1.6)", ring.len()));
    }
    let mut pts = Vec::with_capacity(ring.len());
    for (j, p) in ring.iter().enumerate() {
        let c = p.as_slice();
        if !(2..=3).contains(&c.len()) {
            return Err(format!("position {j} has {} numbers: longitude, latitude and an optional height", c.len()));
        }
        let (lon, lat) = (c[0], c[1]);
        if !c.iter().all(|v| v.is_finite()) {
            return Err(format!("position {j} {c:?} is not finite"));
        }
        if !(-180.0..=180.0).contains(&lon) {
            return Err(format!("position {j}: longitude {lon}° out of [−180°, 180°] (positions are [lon, lat])"));
        }
        if !(-90.0..=90.0).contains(&lat) {
            return Err(format!("position {j}: latitude {lat}° out of [−90°, 90°] (positions are [lon, lat])"));
        }
        pts.push((lon, lat));
    }
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    if first != last {
        return Err(format!(
            "not closed: the first position [{}, {}] and the last [{}, {}] differ (RFC 7946 §3.1.6)",
            first.0, first.1, last.0, last.1
        ));
    }
    Ok(pts)
}

/// Edges are cut into pieces no longer than this in the plane \[m\]. RFC
/// 7946 §3.1.1 draws an edge as a straight line in longitude and latitude;
/// such a line bends against the plane's straight line by about
/// L²·tan φ/(8R) over a length L (a parallel's curvature): 2 cm over 1 km
/// at 46°N, 0.2 mm·tan φ over the 100 m pieces.
pub const DENSIFY_M: f64 = 100.0;

/// The ring in the plane, or why it is no area: fewer than three distinct
/// corners, no area, or crossing itself.
pub(crate) fn plane_ring(plane: &LocalPlane, pts: &[(f64, f64)]) -> Result<Ring, String> {
    let mut q: Vec<PlanePoint> = Vec::with_capacity(pts.len());
    let push = |p: PlanePoint, q: &mut Vec<PlanePoint>| {
        // Repeated positions (allowed by RFC 7946) are dropped.
        if q.last().is_none_or(|l| (l - p).norm() > 1e-6) {
            q.push(p);
        }
    };
    let project = |lon: f64, lat: f64| plane.project(&GeoPoint::from_degrees(lat, lon, 0.0));
    for (j, w) in pts.windows(2).enumerate() {
        let ((lon0, lat0), (lon1, lat1)) = (w[0], w[1]);
        if (lon1 - lon0).abs() > 180.0 {
            return Err(format!(
                "the edge from position {j} to {} crosses the antimeridian: split the polygon there (RFC 7946 §3.1.9)",
                j + 1
            ));
        }
        let (a, b) = (project(lon0, lat0), project(lon1, lat1));
        let pieces = ((b - a).norm() / DENSIFY_M).ceil().max(1.0) as usize;
        for k in 0..pieces {
            let f = k as f64 / pieces as f64;
            push(project(lon0 + f * (lon1 - lon0), lat0 + f * (lat1 - lat0)), &mut q);
        }
    }
    if let Some((lon, lat)) = pts.last() {
        push(project(*lon, *lat), &mut q);
    }
    if q.len() < 4 {
        return Err("fewer than three distinct corners".into());
    }
    // All corners within a millimetre of one line: no area.
    let far = q.iter().max_by(|a, b| (*a - q[0]).norm().total_cmp(&(*b - q[0]).norm())).copied().unwrap_or(q[0]);
    let axis = far - q[0];
    let off_line =
        q.iter().map(|p| (axis.x * (p - q[0]).y - axis.y * (p - q[0]).x).abs() / axis.norm()).fold(0.0, f64::max);
    if off_line.is_nan() || off_line <= 1e-3 {
        return Err("the ring has no area (its corners lie on one line)".into());
    }
    let ring = Ring::new(q);
    if let Some((i, j)) = self_crossing(&ring) {
        let at = ring.pts[i];
        let p = plane.unproject(&at);
        return Err(format!(
            "the ring crosses itself: edges {i} and {j} (near {} {})",
            usv_navmath::angle::format_lat_dm(p.lat_rad),
            usv_navmath::angle::format_lon_dm(p.lon_rad)
        ));
    }
    Ok(ring)
}

/// Two edges of the ring that meet other than at their shared corner.
fn self_crossing(ring: &Ring) -> Option<(usize, usize)> {
    let n = ring.pts.len() - 1;
    let mut order: Vec<usize> = (0..n).collect();
    let lo = |i: usize| ring.pts[i].x.min(ring.pts[i + 1].x);
    let hi = |i: usize| ring.pts[i].x.max(ring.pts[i + 1].x);
    order.sort_by(|a, b| lo(*a).total_cmp(&lo(*b)));
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if lo(j) > hi(i) {
                break;
            }
            let adjacent = j == (i + 1) % n || i == (j + 1) % n;
            let (a, b, c, d) = (&ring.pts[i], &ring.pts[i + 1], &ring.pts[j], &ring.pts[j + 1]);
            if let Some((t, u)) = intersect(a, b, c, d) {
                if adjacent {
                    // Neighbours share one corner; meeting anywhere else
                    // means they fold back on each other.
                    let shared_ok =
                        if j == (i + 1) % n { t > 1.0 - 1e-9 && u < 1e-9 } else { t < 1e-9 && u > 1.0 - 1e-9 };
                    if !shared_ok || folds_back(a, b, c, d) {
                        return Some((i.min(j), i.max(j)));
                    }
                } else {
                    return Some((i.min(j), i.max(j)));
                }
            }
        }
    }
    None
}

/// Two neighbouring edges lying on one line, pointing back over each other.
fn folds_back(a: &PlanePoint, b: &PlanePoint, c: &PlanePoint, d: &PlanePoint) -> bool {
    let u = b - a;
    let v = d - c;
    let cross = u.x * v.y - u.y * v.x;
    cross.abs() <= 1e-12 * u.norm() * v.norm() && u.dot(&v) < 0.0
}
