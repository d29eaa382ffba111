//! Fairway and no-go areas for the plan check and the live swept-path
//! monitor (issue "Safety monitors", depth and grounding; seed 004: the
//! channel width B_k and the least distance d_min from the ship's side to
//! the channel edge).
//!
//! ```text
//! map  = FairwayMap::load(path)?                 // GeoJSON FeatureCollection, checked (file.rs)
//! map.is_navigable(&p)                           // in a fairway (if any is given), in no no-go area
//! map.clearance(&p)                              // signed distance to the edge: + inside, − outside
//! map.segment_clearance(&a, &b)                  // the least clearance along the chord a–b
//! map.segment_crossings(&a, &b)                  // where a–b crosses the edge
//! map.edges_across(&p, course_rad)               // (port_m, starboard_m) along the normal
//! ```
//!
//! **Navigable water** is the union of the fairway areas (all the plane
//! when the file has none) less the union of the no-go areas. Its edge is
//! worked out once at load: every ring edge is split where other edges meet
//! it, and each piece is kept only if navigable water lies on exactly one
//! side of it. So overlapping or adjoining fairways do not make false edges
//! where they meet, a no-go area biting into a fairway replaces the fairway's
//! edge there, and a no-go area wholly outside the fairways adds nothing.
//!
//! **Geometry** is done in one local plane around the areas ([`plane`]:
//! orthographic onto the tangent plane at the centre, through ECEF). A
//! length in the plane is short of the same length on the ellipsoid by at
//! most [`FairwayMap::scale_error_bound`] of itself: ρ²/(2R²) for the
//! areas' radius ρ — 7.6·10⁻⁸ (8 µm in 100 m) for the 2.5 km of the Chornomorsk
//! approach, 1.2·10⁻⁴ at the limit [`MAX_RADIUS_M`] of 100 km. Positions
//! farther than [`FAR_M`] from the centre are not projected (the plane folds
//! over beyond 90°): they are outside every area, and their clearance is a
//! lower bound.
//!
//! Units SI, angles radians, courses clockwise from true north; port and
//! starboard as seen by a ship on that course.

pub mod file;
mod geometry;
pub mod plane;

pub use file::{AREA_PROPERTY, AreaKind, FairwayError, FeatureProblem};

use crate::geometry::{Polygon, point_segment, ray_segment, segment_segment, split_params};
use crate::plane::{LocalPlane, PlanePoint};
use usv_navmath::GeoPoint;

/// The areas may reach this far from their centre \[m\]; a larger file is
/// refused (split it): the plane's scale error there is 1.2·10⁻⁴.
pub const MAX_RADIUS_M: f64 = 100_000.0;
/// Beyond this from the centre a position is not projected \[m\].
pub const FAR_M: f64 = 1_000_000.0;
/// Sampling step when measuring how deep a chord goes outside \[m\]; the
/// deepest sample is then refined between its neighbours. (A spike of the
/// edge thinner than this may be missed in the depth, never in the
/// crossing: the crossings are exact.)
pub const OUTSIDE_SAMPLE_M: f64 = 1.0;

/// One feature of the file.
#[derive(Debug, Clone)]
pub struct Area {
    pub kind: AreaKind,
    /// The feature's `name`, or `feature #i`.
    pub name: String,
    /// Index of the feature in the file's `features` (0-based).
    pub feature_index: usize,
    polygons: Vec<Polygon>,
}

impl Area {
    fn contains(&self, q: &PlanePoint) -> bool {
        self.polygons.iter().any(|p| p.contains(q))
    }
}

/// Where a position is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Water {
    /// In navigable water.
    Navigable,
    /// Inside the no-go area with this index in [`FairwayMap::areas`].
    NoGo(usize),
    /// Outside every fairway (and in no no-go area).
    OutsideFairways,
}

/// The clearance of a position, or the least along a chord.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// Distance to the nearest edge of navigable water \[m\]: positive
    /// inside, negative outside (then how far outside).
    pub clearance_m: f64,
    /// Where: the position itself, or the point of the chord where the
    /// clearance is least.
    pub position: GeoPoint,
    /// That point's fraction along the chord (0 at its start; 0 for a position).
    pub fraction: f64,
    /// The area whose edge is nearest (index in [`FairwayMap::areas`]);
    /// outside, the area that was left (the no-go area entered, or the
    /// nearest fairway). `None` only when navigable water has no edge.
    pub area: Option<usize>,
    pub water: Water,
}

/// A crossing of a chord over the edge of navigable water.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeCrossing {
    /// Fraction along the chord (0 at its start).
    pub fraction: f64,
    pub position: GeoPoint,
    /// The area whose edge it is.
    pub area: usize,
}

/// A piece of the edge of navigable water.
#[derive(Debug, Clone, Copy)]
struct Edge {
    a: PlanePoint,
    b: PlanePoint,
    area: usize,
}

/// The areas of one file, ready for queries.
#[derive(Debug, Clone)]
pub struct FairwayMap {
    plane: LocalPlane,
    areas: Vec<Area>,
    has_fairway: bool,
    edges: Vec<Edge>,
    radius_m: f64,
}

impl FairwayMap {
    /// Reads and checks an area file.
    pub fn load(path: &std::path::Path) -> Result<FairwayMap, FairwayError> {
        let file = path.display().to_string();
        let text = std::fs::read(path).map_err(|source| FairwayError::Read { file: file.clone(), source })?;
        match String::from_utf8(text) {
            Ok(t) => FairwayMap::parse(&t, &file),
            Err(_) => Err(FairwayError::Invalid {
                file,
                problems: vec![FeatureProblem { feature: None, name: None, reason: "not UTF-8 (RFC 7946 §1)".into() }],
            }),
        }
    }

    /// Checks the GeoJSON `text`; `file` names it in messages.
    pub fn parse(text: &str, file: &str) -> Result<FairwayMap, FairwayError> {
        let mut problems = Vec::new();
        let raw = file::read_features(text, &mut problems);
        let invalid = |problems| Err(FairwayError::Invalid { file: file.to_owned(), problems });
        if !problems.is_empty() {
            return invalid(problems);
        }
        // The centre: the mean of the corners' unit vectors in space, on the
        // ellipsoid (no trouble at the antimeridian).
        let mut sum = nalgebra::Vector3::zeros();
        let mut count = 0.0_f64;
        for a in &raw {
            // Each ring's closing position repeats its first: counted once.
            for (lon, lat) in a.polygons.iter().flatten().flat_map(|r| &r[..r.len().saturating_sub(1)]) {
                let (sl, cl) = lat.to_radians().sin_cos();
                let (so, co) = lon.to_radians().sin_cos();
                sum += nalgebra::Vector3::new(cl * co, cl * so, sl);
                count += 1.0;
            }
        }
        let mean = sum / count.max(1.0);
        if mean.norm() < 0.5 {
            return invalid(vec![FeatureProblem {
                feature: None,
                name: None,
                reason: "the areas are spread over the globe: one file is one local area".into(),
            }]);
        }
        let origin = GeoPoint::new(mean.z.atan2(mean.x.hypot(mean.y)), mean.y.atan2(mean.x), 0.0);
        let plane = LocalPlane::new(origin);

        let mut areas = Vec::with_capacity(raw.len());
        let mut radius_m: f64 = 0.0;
        for a in raw {
            let name = a.name.clone().unwrap_or_else(|| format!("feature #{}", a.feature_index));
            let mut bad = |reason: String| {
                problems.push(FeatureProblem { feature: Some(a.feature_index), name: a.name.clone(), reason })
            };
            let mut polygons = Vec::with_capacity(a.polygons.len());
            for (k, rings) in a.polygons.iter().enumerate() {
                let label = if a.polygons.len() > 1 { format!("polygon {k}, ") } else { String::new() };
                let mut plane_rings = Vec::with_capacity(rings.len());
                for (r, ring) in rings.iter().enumerate() {
                    let far = ring
                        .iter()
                        .map(|(lon, lat)| plane.chord_from_origin_m(&GeoPoint::from_degrees(*lat, *lon, 0.0)))
                        .fold(0.0, f64::max);
                    radius_m = radius_m.max(far);
                    if far > MAX_RADIUS_M {
                        bad(format!(
                            "{label}ring {r} reaches {:.0} km from the centre of the areas, beyond {:.0} km: split the file",
                            far / 1000.0,
                            MAX_RADIUS_M / 1000.0
                        ));
                        continue;
                    }
                    match file::plane_ring(&plane, ring) {
                        Ok(pr) => plane_rings.push(pr),
                        Err(reason) => {
                            bad(format!("{label}ring {r}{}: {reason}", if r == 0 { " (exterior)" } else { " (hole)" }))
                        }
                    }
                }
                if plane_rings.len() != rings.len() {
                    continue;
                }
                let mut it = plane_rings.into_iter();
                let Some(exterior) = it.next() else { continue };
                let holes: Vec<_> = it.collect();
                for (h, hole) in holes.iter().enumerate() {
                    if !exterior.contains(&hole.pts[0]) {
                        bad(format!("{label}ring {} (hole) lies outside the exterior ring", h + 1));
                    }
                }
                polygons.push(Polygon { exterior, holes });
            }
            areas.push(Area { kind: a.kind, name, feature_index: a.feature_index, polygons });
        }
        if !problems.is_empty() {
            return invalid(problems);
        }
        let has_fairway = areas.iter().any(|a| a.kind == AreaKind::Fairway);
        let mut map = FairwayMap { plane, areas, has_fairway, edges: Vec::new(), radius_m };
        map.edges = map.boundary();
        Ok(map)
    }

    /// The areas in file order (fairways and no-go areas).
    pub fn areas(&self) -> &[Area] {
        &self.areas
    }

    /// The centre of the local plane.
    pub fn origin(&self) -> GeoPoint {
        self.plane.origin()
    }

    /// How far the areas reach from the centre \[m\].
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    /// The largest relative error of a length measured in the plane within
    /// the areas (ρ²/(2R²) for their radius ρ).
    pub fn scale_error_bound(&self) -> f64 {
        self.plane.scale_error_bound(self.radius_m)
    }

    /// Whether the file has any fairway (else all water outside the no-go
    /// areas is navigable).
    pub fn has_fairway(&self) -> bool {
        self.has_fairway
    }

    fn project(&self, p: &GeoPoint) -> Option<PlanePoint> {
        (p.is_valid() && self.plane.chord_from_origin_m(p) <= FAR_M).then(|| self.plane.project(p))
    }

    fn water_at(&self, q: &PlanePoint) -> Water {
        if let Some(i) = self.areas.iter().position(|a| a.kind == AreaKind::NoGo && a.contains(q)) {
            return Water::NoGo(i);
        }
        if self.has_fairway && !self.areas.iter().any(|a| a.kind == AreaKind::Fairway && a.contains(q)) {
            return Water::OutsideFairways;
        }
        Water::Navigable
    }

    fn navigable_at(&self, q: &PlanePoint) -> bool {
        self.water_at(q) == Water::Navigable
    }

    /// In navigable water: inside a fairway (when the file has one) and in
    /// no no-go area. An invalid or far position is not.
    pub fn is_navigable(&self, p: &GeoPoint) -> bool {
        match self.project(p) {
            Some(q) => self.navigable_at(&q),
            None => !self.has_fairway && p.is_valid(),
        }
    }

    /// Where `p` is: navigable, in which no-go area, or outside the fairways.
    pub fn water(&self, p: &GeoPoint) -> Water {
        match self.project(p) {
            Some(q) => self.water_at(&q),
            None if self.has_fairway || !p.is_valid() => Water::OutsideFairways,
            None => Water::Navigable,
        }
    }

    /// Nearest edge to `q`: distance, edge index.
    fn nearest_edge(&self, q: &PlanePoint) -> Option<(f64, usize)> {
        self.edges
            .iter()
            .enumerate()
            .map(|(i, e)| (point_segment(q, &e.a, &e.b).0, i))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// The fairway whose rings pass nearest to `q`.
    fn nearest_fairway(&self, q: &PlanePoint) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        for (i, a) in self.areas.iter().enumerate().filter(|(_, a)| a.kind == AreaKind::Fairway) {
            for ring in a.polygons.iter().flat_map(|p| p.rings()) {
                for (u, v) in ring.edges() {
                    let d = point_segment(q, &u, &v).0;
                    if best.is_none_or(|b| d < b.0) {
                        best = Some((d, i));
                    }
                }
            }
        }
        best.map(|b| b.1)
    }

    fn clearance_at(&self, q: &PlanePoint, position: GeoPoint, fraction: f64) -> Clearance {
        let water = self.water_at(q);
        let nearest = self.nearest_edge(q);
        let dist = nearest.map_or(f64::INFINITY, |n| n.0);
        let area = match water {
            Water::Navigable => nearest.map(|n| self.edges[n.1].area),
            Water::NoGo(i) => Some(i),
            Water::OutsideFairways => self.nearest_fairway(q),
        };
        let clearance_m = if water == Water::Navigable { dist } else { -dist };
        Clearance { clearance_m, position, fraction, area, water }
    }

    /// Signed distance from `p` to the edge of navigable water \[m\]: positive
    /// inside, negative outside. A position beyond [`FAR_M`] gets a lower
    /// bound (its distance from the centre less the areas' radius).
    pub fn clearance(&self, p: &GeoPoint) -> Clearance {
        match self.project(p) {
            Some(q) => self.clearance_at(&q, *p, 0.0),
            None => {
                let off = if p.is_valid() { self.plane.chord_from_origin_m(p) - self.radius_m } else { f64::NAN };
                let (water, sign, area) = if self.has_fairway || !p.is_valid() {
                    (Water::OutsideFairways, -1.0, self.areas.iter().position(|a| a.kind == AreaKind::Fairway))
                } else {
                    (Water::Navigable, 1.0, self.edges.first().map(|e| e.area))
                };
                Clearance { clearance_m: sign * off, position: *p, fraction: 0.0, area, water }
            }
        }
    }

    /// Distance from `p` to the nearest edge of navigable water \[m\],
    /// inside or out.
    pub fn distance_to_edge_m(&self, p: &GeoPoint) -> f64 {
        self.clearance(p).clearance_m.abs()
    }

    /// Where the straight chord from `a` to `b` (in space, as the plan's
    /// points are joined) crosses the edge of navigable water, in order.
    /// A chord that leaves and comes back between its ends has two.
    pub fn segment_crossings(&self, a: &GeoPoint, b: &GeoPoint) -> Vec<EdgeCrossing> {
        let (Some(pa), Some(pb)) = (self.project(a), self.project(b)) else { return Vec::new() };
        let mut out: Vec<EdgeCrossing> = Vec::new();
        let mut ts = Vec::new();
        for e in &self.edges {
            ts.clear();
            split_params(&pa, &pb, &e.a, &e.b, &mut ts);
            for &t in &ts {
                let q = pa + (pb - pa) * t;
                out.push(EdgeCrossing { fraction: t, position: self.plane.unproject(&q), area: e.area });
            }
        }
        out.sort_by(|x, y| x.fraction.total_cmp(&y.fraction));
        // A crossing through a corner of the edge is found on both edges.
        out.dedup_by(|x, y| (x.fraction - y.fraction).abs() * (pb - pa).norm() < 1e-6);
        out
    }

    /// The least clearance along the chord from `a` to `b` (straight in
    /// space: straight in the plane). Inside all along, it is the exact
    /// least distance from the chord to the edge; where the chord goes
    /// outside — also between its ends, when both are inside — it is minus
    /// the depth of its deepest point outside (sampled every
    /// [`OUTSIDE_SAMPLE_M`] and refined).
    pub fn segment_clearance(&self, a: &GeoPoint, b: &GeoPoint) -> Clearance {
        let (Some(pa), Some(pb)) = (self.project(a), self.project(b)) else {
            let (ca, cb) = (self.clearance(a), self.clearance(b));
            return if cb.clearance_m < ca.clearance_m { Clearance { fraction: 1.0, ..cb } } else { ca };
        };
        let ab = pb - pa;
        let len = ab.norm();
        // Pieces between crossings, and whether each is inside.
        let mut cuts = vec![0.0, 1.0];
        for e in &self.edges {
            split_params(&pa, &pb, &e.a, &e.b, &mut cuts);
        }
        cuts.sort_by(f64::total_cmp);
        let depth_at = |t: f64| self.nearest_edge(&(pa + ab * t)).map_or(0.0, |x| x.0);
        let mut deepest: Option<(f64, f64)> = None;
        for w in cuts.windows(2) {
            let (t0, t1) = (w[0], w[1]);
            if (t1 - t0) * len < 1e-6 && len > 0.0 {
                continue;
            }
            if self.navigable_at(&(pa + ab * (0.5 * (t0 + t1)))) {
                continue;
            }
            let piece = (t1 - t0) * len;
            let n = ((piece / OUTSIDE_SAMPLE_M).ceil() as usize).clamp(2, 100_000);
            let step = (t1 - t0) / n as f64;
            let mut best = (f64::NEG_INFINITY, t0);
            for k in 0..=n {
                let t = t0 + step * k as f64;
                let d = depth_at(t);
                if d > best.0 {
                    best = (d, t);
                }
            }
            // Refine between the neighbouring samples (ternary search: the
            // depth is a ridge of distances there).
            let (mut lo, mut hi) = ((best.1 - step).max(t0), (best.1 + step).min(t1));
            for _ in 0..60 {
                let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
                if depth_at(m1) < depth_at(m2) {
                    lo = m1;
                } else {
                    hi = m2;
                }
            }
            let t = 0.5 * (lo + hi);
            let d = depth_at(t);
            if d > best.0 {
                best = (d, t);
            }
            if deepest.is_none_or(|x| best.0 > x.0) {
                deepest = Some(best);
            }
        }
        if let Some((depth, t)) = deepest {
            let q = pa + ab * t;
            let mut c = self.clearance_at(&q, self.plane.unproject(&q), t);
            // At a crossing sampled exactly on the edge, name it as outside.
            if c.water == Water::Navigable {
                c.water = self.water_at(&(pa + ab * (t + 1e-9).min(1.0)));
            }
            c.clearance_m = -depth;
            return c;
        }
        let mut best: Option<(f64, f64, usize)> = None;
        for (i, e) in self.edges.iter().enumerate() {
            let (d, t) = segment_segment(&pa, &pb, &e.a, &e.b);
            if best.is_none_or(|b| d < b.0) {
                best = Some((d, t, i));
            }
        }
        match best {
            Some((d, t, i)) => {
                let q = pa + ab * t;
                Clearance {
                    clearance_m: d,
                    position: self.plane.unproject(&q),
                    fraction: t,
                    area: Some(self.edges[i].area),
                    water: Water::Navigable,
                }
            }
            None => Clearance {
                clearance_m: f64::INFINITY,
                position: *a,
                fraction: 0.0,
                area: None,
                water: Water::Navigable,
            },
        }
    }

    /// The cross-section of navigable water at `p` across the course
    /// `course_rad`: the distance to the edge along the normal to port and
    /// to starboard \[m\] — the width B_k of the channel there is their sum.
    /// `f64::INFINITY` on a side where nothing bounds the water (a file of
    /// no-go areas only). `None` when `p` is not in navigable water, or is
    /// invalid, or the course is not finite.
    pub fn edges_across(&self, p: &GeoPoint, course_rad: f64) -> Option<(f64, f64)> {
        if !course_rad.is_finite() {
            return None;
        }
        let q = self.project(p)?;
        if !self.navigable_at(&q) {
            return None;
        }
        let ahead = self.plane.direction(p, course_rad);
        // Starboard is 90° clockwise of the course: (x, y) → (−y, x) with x
        // north, y east.
        let starboard = PlanePoint::new(-ahead.y, ahead.x);
        let first_hit = |u: PlanePoint| {
            self.edges.iter().filter_map(|e| ray_segment(&q, &u, &e.a, &e.b)).fold(f64::INFINITY, f64::min)
        };
        Some((first_hit(-starboard), first_hit(starboard)))
    }

    /// The edge of navigable water: every ring edge split where others
    /// meet it, each piece kept if navigable water is on one side only.
    fn boundary(&self) -> Vec<Edge> {
        let mut all: Vec<Edge> = Vec::new();
        for (i, a) in self.areas.iter().enumerate() {
            for ring in a.polygons.iter().flat_map(|p| p.rings()) {
                all.extend(ring.edges().map(|(u, v)| Edge { a: u, b: v, area: i }));
            }
        }
        // Sweep in x: only edges whose x ranges overlap can meet.
        let lo = |e: &Edge| e.a.x.min(e.b.x);
        let hi = |e: &Edge| e.a.x.max(e.b.x);
        let mut order: Vec<usize> = (0..all.len()).collect();
        order.sort_by(|x, y| lo(&all[*x]).total_cmp(&lo(&all[*y])));
        let mut cuts: Vec<Vec<f64>> = vec![vec![0.0, 1.0]; all.len()];
        let mut ts = Vec::new();
        for (k, &i) in order.iter().enumerate() {
            for &j in &order[k + 1..] {
                if lo(&all[j]) > hi(&all[i]) + 1e-9 {
                    break;
                }
                let (ei, ej) = (all[i], all[j]);
                ts.clear();
                split_params(&ei.a, &ei.b, &ej.a, &ej.b, &mut ts);
                cuts[i].extend_from_slice(&ts);
                ts.clear();
                split_params(&ej.a, &ej.b, &ei.a, &ei.b, &mut ts);
                cuts[j].extend_from_slice(&ts);
            }
        }
        // A millimetre to either side decides which side the water is on.
        const SIDE_M: f64 = 1e-3;
        let mut edges = Vec::new();
        for (e, mut c) in all.into_iter().zip(cuts) {
            c.sort_by(f64::total_cmp);
            let d = e.b - e.a;
            let len = d.norm();
            if len < 2.0 * SIDE_M {
                continue;
            }
            let normal = PlanePoint::new(-d.y, d.x) / len;
            for w in c.windows(2) {
                if (w[1] - w[0]) * len < 2.0 * SIDE_M {
                    continue;
                }
                let mid = e.a + d * (0.5 * (w[0] + w[1]));
                let left = self.navigable_at(&(mid + normal * SIDE_M));
                let right = self.navigable_at(&(mid - normal * SIDE_M));
                if left != right {
                    edges.push(Edge { a: e.a + d * w[0], b: e.a + d * w[1], area: e.area });
                }
            }
        }
        edges
    }

    /// Number of pieces of the edge of navigable water (for diagnostics).
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// A square in metres around (46.3°N, 30.7°E), as GeoJSON.
    fn square_json(kind: &str, name: &str, half_m: f64, dx_m: f64) -> String {
        let plane = LocalPlane::new(GeoPoint::from_degrees(46.3, 30.7, 0.0));
        let corners = [(-half_m, -half_m), (-half_m, half_m), (half_m, half_m), (half_m, -half_m), (-half_m, -half_m)];
        let pos: Vec<String> = corners
            .iter()
            .map(|(n, e)| {
                let p = plane.unproject(&PlanePoint::new(*n + dx_m, *e));
                format!("[{:.10}, {:.10}]", p.lon_rad.to_degrees(), p.lat_rad.to_degrees())
            })
            .collect();
        format!(
            r#"{{"type":"Feature","properties":{{"usv:area":"{kind}","name":"{name}"}},"geometry":{{"type":"Polygon","coordinates":[[{}]]}}}}"#,
            pos.join(",")
        )
    }

    fn collection(features: &[String]) -> String {
        format!(r#"{{"type":"FeatureCollection","features":[{}]}}"#, features.join(","))
    }

    #[test]
    fn overlapping_fairways_make_no_edge_where_they_overlap() {
        // Two 200 m squares overlapping by 100 m along north: one 300 m long water.
        let text = collection(&[square_json("fairway", "a", 100.0, 0.0), square_json("fairway", "b", 100.0, 100.0)]);
        let map = FairwayMap::parse(&text, "test").unwrap();
        let plane = LocalPlane::new(map.origin());
        // The point at 50 m north of the first square's centre is 50 m from a's
        // northern edge, which lies inside b: no edge there.
        let base = LocalPlane::new(GeoPoint::from_degrees(46.3, 30.7, 0.0));
        let p = base.unproject(&PlanePoint::new(50.0, 0.0));
        let c = map.clearance(&p);
        assert_abs_diff_eq!(c.clearance_m, 100.0, epsilon = 1e-3);
        assert!(plane.scale_error_bound(map.radius_m()) < 1e-9);
        // The edge is the 300 m × 200 m rectangle; the 100 m where both
        // squares run along a long side is there twice (which changes no
        // distance), the inner sides not at all.
        let length: f64 = map.edges.iter().map(|e| (e.b - e.a).norm()).sum();
        assert_abs_diff_eq!(length, 2.0 * 300.0 + 2.0 * 200.0 + 2.0 * 100.0, epsilon = 0.01);
    }

    #[test]
    fn a_no_go_area_biting_into_a_fairway_replaces_its_edge() {
        let text =
            collection(&[square_json("fairway", "channel", 100.0, 0.0), square_json("no_go", "pier", 30.0, 100.0)]);
        let map = FairwayMap::parse(&text, "test").unwrap();
        let base = LocalPlane::new(GeoPoint::from_degrees(46.3, 30.7, 0.0));
        let at = |n: f64, e: f64| base.unproject(&PlanePoint::new(n, e));
        // 40 m south of the pier's southern face (at n = 70 m): 30 m from it.
        let c = map.clearance(&at(40.0, 0.0));
        assert_abs_diff_eq!(c.clearance_m, 30.0, epsilon = 1e-3);
        assert_eq!(map.areas()[c.area.unwrap()].name, "pier");
        assert_eq!(map.water(&at(85.0, 0.0)), Water::NoGo(1));
        assert_eq!(map.water(&at(0.0, 150.0)), Water::OutsideFairways);
        let (port, starboard) = map.edges_across(&at(40.0, 0.0), 0.5 * std::f64::consts::PI).unwrap();
        // Heading east: port is north (the pier, 30 m), starboard south (140 m).
        assert_abs_diff_eq!(port, 30.0, epsilon = 1e-3);
        assert_abs_diff_eq!(starboard, 140.0, epsilon = 1e-3);
    }
}
