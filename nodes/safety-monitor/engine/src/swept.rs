//! The strip the hull sweeps, and the channel it must fit in.
//!
//! Frames and signs: the body frame is x forward, y to starboard, from the
//! CG (as `HullPoint.offset_body_m`). The drift angle γ = COG − heading
//! (`CgState.drift_angle_rad`), positive when the ship is set to starboard
//! of her heading: the body x axis points at COG − γ. Extents are measured
//! from the CG's track across it, along its normal, positive outward on
//! their side: `port_m` to port of the track, `starboard_m` to starboard.
//!
//! - **Straight course**: a hull point (x, y) lies `−x·sin γ + y·cos γ` to
//!   starboard of the CG track; the extents are the largest of that to
//!   each side over the outline's corners (a convex outline's extreme in a
//!   direction is a corner). A 200 m × 32 m rectangle at γ = 10° sweeps
//!   200·sin 10° + 32·cos 10° = 66.2 m.
//! - **Turn**: the CG on a circle of radius R about a centre on the inside
//!   of the turn, the hull yawed by its drift angle in the turn. The strip
//!   swept while turning steadily is the annulus between the least and the
//!   greatest distance of the outline from the centre: outer extent =
//!   max |P − C| − R (a corner), inner extent = R − min |P − C| (a point of
//!   an edge, or 0 when the centre is inside the hull).
//! - **Drift angle in the turn** ([`turn_drift_angle`]): the planner's seed
//!   003 model has none (`planner_engine::turn`: "the model has no drift
//!   angle"), so the kinematic one of a ship turning about her pivot point
//!   is used: the pivot point, `x_p` forward of the CG, moves along the
//!   heading (no lateral velocity), so the CG's lateral velocity is
//!   v = −r·x_p and γ = −atan(x_p/R) in a starboard turn (the bow inside the
//!   circle), +atan(x_p/R) to port. The vessel simulator's turn drift
//!   (sway v = −cβ·L·r) is the same model. A 200 m ship with her pivot point
//!   L/3 from the stem (33.3 m forward of a CG at mid-length) turning on
//!   R = 600 m: γ = 3.18°, inner extent 16.9 m, outer 29.4 m.

use usv_navmath::GeoPoint;

/// The distances from a point to the channel's edges along the normal of a
/// course \[m\]: to port and to starboard, positive while the point is
/// inside the channel (negative beyond that edge).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossSection {
    pub port_m: f64,
    pub starboard_m: f64,
}

/// The charted channel (fairway) geometry the swept path is checked
/// against: given at construction of the engine; the node implements it
/// from fairway polygons.
pub trait Channel {
    /// The distances from `position` (WGS 84) to the channel's edges along
    /// the normal of `course_rad` (true, clockwise from north), to port and
    /// to starboard; `None` outside any charted channel (then nothing is
    /// checked there).
    fn edges_across(&self, position: &GeoPoint, course_rad: f64) -> Option<CrossSection>;
}

/// How far the hull reaches from the CG track, to each side \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extent {
    pub port_m: f64,
    pub starboard_m: f64,
}

impl Extent {
    pub fn width_m(&self) -> f64 {
        self.port_m + self.starboard_m
    }

    /// The larger on each side.
    pub fn max(self, other: Extent) -> Extent {
        Extent { port_m: self.port_m.max(other.port_m), starboard_m: self.starboard_m.max(other.starboard_m) }
    }
}

/// The hull's outline: a convex polygon in the body frame (x forward, y
/// starboard, from the CG) \[m\], counter-clockwise in (x, y).
#[derive(Debug, Clone, PartialEq)]
pub struct HullOutline {
    vertices: Vec<(f64, f64)>,
}

impl HullOutline {
    /// The rectangle from `stern_x_m` to `bow_x_m`, `beam_m` wide about the
    /// centre line.
    pub fn rectangle(stern_x_m: f64, bow_x_m: f64, beam_m: f64) -> HullOutline {
        HullOutline::convex_hull(&rectangle_corners(stern_x_m, bow_x_m, beam_m))
    }

    /// The outline from the hull points of `nav/cg` and the beam: the
    /// rectangle of the beam over the points' length (from the aftmost to
    /// the foremost point; `default_stern_x_m..default_bow_x_m` when they
    /// span none), widened to every point outside it (convex hull).
    /// Conservative: a real hull is narrower at the ends than its beam.
    pub fn from_points(
        points: &[(f64, f64)],
        beam_m: f64,
        default_stern_x_m: f64,
        default_bow_x_m: f64,
    ) -> HullOutline {
        let lo = points.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let hi = points.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        let (stern, bow) = if hi > lo { (lo, hi) } else { (default_stern_x_m, default_bow_x_m) };
        let mut all = rectangle_corners(stern, bow, beam_m);
        all.extend_from_slice(points);
        HullOutline::convex_hull(&all)
    }

    /// Andrew's monotone chain.
    fn convex_hull(points: &[(f64, f64)]) -> HullOutline {
        let mut p: Vec<(f64, f64)> = points.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite()).collect();
        p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        p.dedup();
        if p.len() < 3 {
            return HullOutline { vertices: p };
        }
        let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
        let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * p.len());
        for &q in &p {
            while hull.len() >= 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
                hull.pop();
            }
            hull.push(q);
        }
        // The upper chain must not pop the lower one.
        let lower = hull.len() + 1;
        for &q in p.iter().rev().skip(1) {
            while hull.len() >= lower && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
        HullOutline { vertices: hull }
    }

    pub fn vertices(&self) -> &[(f64, f64)] {
        &self.vertices
    }

    /// Length over the outline (x extent) \[m\].
    pub fn length_m(&self) -> f64 {
        let lo = self.vertices.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let hi = self.vertices.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        (hi - lo).max(0.0)
    }

    /// The corners in the track frame: (along the COG, across it to
    /// starboard) for drift angle `drift_rad`.
    fn in_track_frame(&self, drift_rad: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let (s, c) = drift_rad.sin_cos();
        self.vertices.iter().map(move |&(x, y)| (x * c + y * s, -x * s + y * c))
    }

    /// Extents on a straight course at drift angle `drift_rad`.
    pub fn straight_extent(&self, drift_rad: f64) -> Extent {
        let mut e = Extent { port_m: f64::NEG_INFINITY, starboard_m: f64::NEG_INFINITY };
        for (_, across) in self.in_track_frame(drift_rad) {
            e.starboard_m = e.starboard_m.max(across);
            e.port_m = e.port_m.max(-across);
        }
        if self.vertices.is_empty() { Extent { port_m: 0.0, starboard_m: 0.0 } } else { e }
    }

    /// Extents in a steady turn of the CG on radius `radius_m` (> 0), to
    /// starboard when `to_starboard`, at drift angle `drift_rad`.
    pub fn turn_extent(&self, radius_m: f64, to_starboard: bool, drift_rad: f64) -> Extent {
        if self.vertices.is_empty() {
            return Extent { port_m: 0.0, starboard_m: 0.0 };
        }
        let side = if to_starboard { 1.0 } else { -1.0 };
        let centre = (0.0, side * radius_m);
        let pts: Vec<(f64, f64)> = self.in_track_frame(drift_rad).collect();
        let far = pts.iter().map(|p| (p.0 - centre.0).hypot(p.1 - centre.1)).fold(0.0, f64::max);
        let near = if contains(&pts, centre) {
            0.0
        } else {
            (0..pts.len())
                .map(|i| segment_distance(centre, pts[i], pts[(i + 1) % pts.len()]))
                .fold(f64::INFINITY, f64::min)
        };
        let (outer, inner) = (far - radius_m, radius_m - near);
        if to_starboard {
            Extent { port_m: outer, starboard_m: inner }
        } else {
            Extent { port_m: inner, starboard_m: outer }
        }
    }
}

fn rectangle_corners(stern_x_m: f64, bow_x_m: f64, beam_m: f64) -> Vec<(f64, f64)> {
    let h = 0.5 * beam_m;
    vec![(stern_x_m, -h), (bow_x_m, -h), (bow_x_m, h), (stern_x_m, h)]
}

/// `q` inside or on the convex polygon `poly` (either orientation).
fn contains(poly: &[(f64, f64)], q: (f64, f64)) -> bool {
    if poly.len() < 3 {
        return false;
    }
    let mut sign = 0.0f64;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let c = (b.0 - a.0) * (q.1 - a.1) - (b.1 - a.1) * (q.0 - a.0);
        if c != 0.0 {
            if sign != 0.0 && c.signum() != sign {
                return false;
            }
            sign = c.signum();
        }
    }
    true
}

fn segment_distance(q: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let f = if len2 > 0.0 { (((q.0 - a.0) * dx + (q.1 - a.1) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (q.0 - (a.0 + f * dx)).hypot(q.1 - (a.1 + f * dy))
}

/// The kinematic drift angle γ = COG − heading of a ship turning steadily
/// on radius `radius_m` with her pivot point `pivot_forward_m` forward of
/// the CG \[rad\]: −atan(x_p/R) to starboard, +atan(x_p/R) to port.
pub fn turn_drift_angle(pivot_forward_m: f64, radius_m: f64, to_starboard: bool) -> f64 {
    let g = pivot_forward_m.atan2(radius_m);
    if to_starboard { -g } else { g }
}
