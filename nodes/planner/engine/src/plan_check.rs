//! The plan check before a plan is activated (issue "Safety monitors",
//! depth and grounding; seed 004: the channel width B_k and the least
//! distance d_min from the ship's side to the channel edge).
//!
//! A computed plan is checked as the CG will sail it — every chord between
//! consecutive trajectory points, on the legs and on the arcs, not only the
//! waypoints:
//!
//! 1. **Areas** (when an area file is given, [`usv_fairway`]): the whole
//!    trajectory in navigable water (inside a fairway when the file has
//!    fairways, outside every no-go area), and at every point of it the
//!    distance to the edge, less half the ship's beam, at least d_min. The
//!    chord between two points is checked as a segment, so a leg that cuts
//!    out over a corner and back between two points is caught. On an arc the
//!    CG's path bulges off the chord by at most the sagitta (c/2)·tan(Δψ/4)
//!    for a chord c over a heading change Δψ (a circular arc; 0.6 m for
//!    10° steps at a 150 m radius): it is taken off the clearance. The
//!    ship's half beam stands for the swept half-width, as seed 004's d_min
//!    is measured from the ship's side; the drift angle on the turn (which
//!    widens the swept path) is not modelled by the planner.
//! 2. **Depth** per leg, where the route gives them (RTZ `safetyDepth`,
//!    `safetyContour`): the deepest draught (the plan's, or the leg's
//!    `draughtForward`/`draughtAft` if deeper) plus the required under-keel
//!    clearance must not exceed either. The clearance is the largest of the
//!    setting and the leg's RTZ `staticUKC` and `dynamicUKC` ("minimum UKC on
//!    the leg": without a squat model, draught + dynamic UKC ≤ depth is only
//!    a necessary condition).
//!
//! Every violation is returned, each naming its place (leg or arc, the
//! waypoints' ids and names), the worst position in degrees and minutes,
//! how far it is short, the area's name, and over what stretch of track.
//! Consecutive chords with the same problem against the same area are one
//! violation.

use crate::plan::{Plan, SegmentKind};
use crate::route::Route;
use crate::ship::Ship;
use std::fmt;
use usv_fairway::{FairwayMap, Water};
use usv_navmath::angle::{angle_diff, format_lat_dm, format_lon_dm};
use usv_navmath::geodetic::ned_between;
use usv_navmath::{Ellipsoid, GeoPoint};

/// What the check requires (the planner node's parameters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckSettings {
    /// Least distance from the ship's side to the edge of navigable water
    /// (seed 004's d_min) \[m\], ≥ 0.
    pub d_min_m: f64,
    /// Least under-keel clearance \[m\], ≥ 0.
    pub under_keel_clearance_m: f64,
}

impl Default for CheckSettings {
    /// 10 m from the edge and 1 m under the keel: this project's choice for
    /// a harbour approach (seed 004 names d_min without a value).
    fn default() -> Self {
        CheckSettings { d_min_m: 10.0, under_keel_clearance_m: 1.0 }
    }
}

/// A waypoint as a violation names it.
#[derive(Debug, Clone, PartialEq)]
pub struct WaypointRef {
    /// Index in the route.
    pub index: usize,
    pub id: String,
    pub name: Option<String>,
}

impl fmt::Display for WaypointRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.name {
            Some(n) => write!(f, "WP {} {n:?}", self.id),
            None => write!(f, "WP {}", self.id),
        }
    }
}

/// Where on the plan.
#[derive(Debug, Clone, PartialEq)]
pub enum Place {
    /// The straight part of the leg from `from` to `to`.
    Leg { from: WaypointRef, to: WaypointRef },
    /// The turn at `at`.
    Arc { at: WaypointRef },
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::Leg { from, to } => write!(f, "leg {from} → {to}"),
            Place::Arc { at } => write!(f, "arc at {at}"),
        }
    }
}

/// Which depth of the route a leg fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DepthLimit {
    /// RTZ `safetyDepth`.
    SafetyDepth,
    /// RTZ `safetyContour`.
    SafetyContour,
}

/// Where the required under-keel clearance came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UkcSource {
    /// The check's setting (`under_keel_clearance_m`).
    Setting,
    /// The leg's RTZ `staticUKC`.
    StaticUkc,
    /// The leg's RTZ `dynamicUKC`.
    DynamicUkc,
}

/// What is wrong.
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// The CG leaves the fairways: `outside_m` beyond the edge of `area`
    /// (the nearest fairway) at the worst point.
    OutsideFairway { outside_m: f64, area: String },
    /// The CG enters the no-go `area`, `inside_m` deep at the worst point.
    InNoGo { inside_m: f64, area: String },
    /// The ship's side passes only `side_m` from the edge of `area` (negative:
    /// the hull is over it), less than `d_min_m`.
    TooClose { side_m: f64, d_min_m: f64, area: String },
    /// Draught + under-keel clearance exceed the leg's depth limit.
    TooShallow { limit: DepthLimit, limit_m: f64, draught_m: f64, ukc_m: f64, ukc_source: UkcSource },
}

/// One violation of the check.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    pub place: Place,
    pub problem: Problem,
    /// The worst point (for a depth limit: the leg's first waypoint).
    pub position: GeoPoint,
    /// Length of track over which it holds \[m\] (for a depth limit: the leg).
    pub stretch_m: f64,
}

impl Violation {
    /// How far short \[m\]: outside the fairway, inside the no-go area, short
    /// of d_min, short of the depth needed.
    pub fn short_m(&self) -> f64 {
        match &self.problem {
            Problem::OutsideFairway { outside_m, .. } => *outside_m,
            Problem::InNoGo { inside_m, .. } => *inside_m,
            Problem::TooClose { side_m, d_min_m, .. } => d_min_m - side_m,
            Problem::TooShallow { limit_m, draught_m, ukc_m, .. } => draught_m + ukc_m - limit_m,
        }
    }

    /// The measured value and its limit \[m\], as an alert condition carries
    /// them: outside a fairway or inside a no-go area, minus the CG's
    /// distance beyond the edge against 0; too close, the ship's side's
    /// distance from the edge against d_min; too shallow, the leg's depth
    /// limit against draught + under-keel clearance.
    pub fn value_and_limit(&self) -> (f64, f64) {
        match &self.problem {
            Problem::OutsideFairway { outside_m, .. } => (-outside_m, 0.0),
            Problem::InNoGo { inside_m, .. } => (-inside_m, 0.0),
            Problem::TooClose { side_m, d_min_m, .. } => (*side_m, *d_min_m),
            Problem::TooShallow { limit_m, draught_m, ukc_m, .. } => (*limit_m, draught_m + ukc_m),
        }
    }
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let at = format!("{} {}", format_lat_dm(self.position.lat_rad), format_lon_dm(self.position.lon_rad));
        let over =
            if self.stretch_m > 0.5 { format!(" (over {:.0} m of track)", self.stretch_m) } else { String::new() };
        match &self.problem {
            Problem::OutsideFairway { outside_m, area } => {
                write!(f, "{}: the CG leaves the fairway {area:?} by {outside_m:.1} m at {at}{over}", self.place)
            }
            Problem::InNoGo { inside_m, area } => {
                write!(f, "{}: the CG enters the no-go area {area:?} by {inside_m:.1} m at {at}{over}", self.place)
            }
            Problem::TooClose { side_m, d_min_m, area } => write!(
                f,
                "{}: the ship's side passes {side_m:.1} m from the edge of {area:?} at {at}, d_min {d_min_m:.1} m: \
                 {:.1} m short{over}",
                self.place,
                d_min_m - side_m
            ),
            Problem::TooShallow { limit, limit_m, draught_m, ukc_m, ukc_source } => {
                let limit = match limit {
                    DepthLimit::SafetyDepth => "safety depth",
                    DepthLimit::SafetyContour => "safety contour",
                };
                let source = match ukc_source {
                    UkcSource::Setting => "under-keel clearance",
                    UkcSource::StaticUkc => "the leg's staticUKC",
                    UkcSource::DynamicUkc => "the leg's dynamicUKC",
                };
                write!(
                    f,
                    "{} (from {at}): {limit} {limit_m:.2} m is less than draught {draught_m:.2} m + {source} \
                     {ukc_m:.2} m = {:.2} m: {:.2} m short",
                    self.place,
                    draught_m + ukc_m,
                    draught_m + ukc_m - limit_m
                )
            }
        }
    }
}

/// "N violations; first: …", for a log line, a diagnostic and an alert.
pub fn summary(violations: &[Violation]) -> String {
    match violations {
        [] => "no violations".to_owned(),
        [one] => format!("1 violation: {one}"),
        [first, ..] => format!("{} violations; first: {first}", violations.len()),
    }
}

/// The check, set up once (the node: at start).
#[derive(Debug, Clone)]
pub struct PlanChecker {
    settings: CheckSettings,
    areas: Option<FairwayMap>,
}

impl PlanChecker {
    /// Refuses settings that would make the check pass anything (NaN) or
    /// mean nothing (negative).
    pub fn new(settings: CheckSettings, areas: Option<FairwayMap>) -> Result<PlanChecker, String> {
        for (name, v) in [("d_min_m", settings.d_min_m), ("under_keel_clearance_m", settings.under_keel_clearance_m)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v} m: a finite distance ≥ 0"));
            }
        }
        Ok(PlanChecker { settings, areas })
    }

    pub fn settings(&self) -> &CheckSettings {
        &self.settings
    }

    pub fn areas(&self) -> Option<&FairwayMap> {
        self.areas.as_ref()
    }

    /// Every violation of `plan` (made from `route` for `ship`), in the order
    /// of the track; the depth limits first.
    pub fn check(&self, plan: &Plan, route: &Route, ship: &Ship) -> Vec<Violation> {
        let mut out = self.check_depths(plan, route);
        if let Some(map) = &self.areas {
            self.check_areas(map, plan, route, ship, &mut out);
        }
        out
    }

    fn check_depths(&self, plan: &Plan, route: &Route) -> Vec<Violation> {
        let mut out = Vec::new();
        let wps = &route.waypoints;
        for j in 1..wps.len() {
            let leg = &wps[j].leg;
            let draught_m = [leg.draught_forward_m, leg.draught_aft_m]
                .into_iter()
                .flatten()
                .filter(|d| d.is_finite())
                .fold(plan.draught_m, f64::max);
            let (ukc_m, ukc_source) = [
                (Some(self.settings.under_keel_clearance_m), UkcSource::Setting),
                (leg.static_ukc_m, UkcSource::StaticUkc),
                (leg.dynamic_ukc_m, UkcSource::DynamicUkc),
            ]
            .into_iter()
            .filter_map(|(v, s)| v.filter(|v| v.is_finite()).map(|v| (v, s)))
            .fold((0.0, UkcSource::Setting), |best, x| if x.0 > best.0 { x } else { best });
            for (limit, value) in
                [(DepthLimit::SafetyDepth, leg.safety_depth_m), (DepthLimit::SafetyContour, leg.safety_contour_m)]
            {
                let Some(limit_m) = value else { continue };
                // NaN never passes.
                if limit_m >= draught_m + ukc_m {
                    continue;
                }
                out.push(Violation {
                    place: Place::Leg { from: wp_ref(route, j - 1, ""), to: wp_ref(route, j, "") },
                    problem: Problem::TooShallow { limit, limit_m, draught_m, ukc_m, ukc_source },
                    position: wps[j - 1].position,
                    stretch_m: plan.legs.get(j - 1).map_or(0.0, |l| l.length_m),
                });
            }
        }
        out
    }

    fn check_areas(&self, map: &FairwayMap, plan: &Plan, route: &Route, ship: &Ship, out: &mut Vec<Violation>) {
        let half_beam = 0.5 * ship.raw.beam_m;
        let d_min = self.settings.d_min_m;
        let ell = Ellipsoid::WGS84;
        let points: Vec<(crate::plan::TrajectoryPoint, usize)> =
            plan.segments.iter().enumerate().flat_map(|(i, s)| s.points().map(move |p| (p, i))).collect();
        let mut open: Option<(Key, Violation)> = None;
        for w in points.windows(2) {
            let ((p, si), (q, sj)) = (w[0], w[1]);
            let owner = chord_owner(plan, si, sj);
            let (a, b) = (p.position(), q.position());
            let c = map.segment_clearance(&a, &b);
            let chord_m = ned_between(&ell, &a, &b).norm();
            let turn = angle_diff(q.course_rad, p.course_rad).abs();
            let sagitta = 0.5 * chord_m * (0.25 * turn).tan();
            let area_name = |i: Option<usize>| {
                i.and_then(|i| map.areas().get(i)).map_or_else(|| "?".to_owned(), |a| a.name.clone())
            };
            let found = if c.clearance_m < 0.0 {
                match c.water {
                    Water::NoGo(i) => Some((
                        Key { segment: owner, kind: 1, area: Some(i) },
                        Problem::InNoGo { inside_m: -c.clearance_m, area: area_name(Some(i)) },
                    )),
                    _ => Some((
                        Key { segment: owner, kind: 0, area: c.area },
                        Problem::OutsideFairway { outside_m: -c.clearance_m, area: area_name(c.area) },
                    )),
                }
            } else {
                let side_m = c.clearance_m - sagitta - half_beam;
                // NaN (a broken position) is a violation too.
                (side_m.is_nan() || side_m < d_min).then(|| {
                    (
                        Key { segment: owner, kind: 2, area: c.area },
                        Problem::TooClose { side_m, d_min_m: d_min, area: area_name(c.area) },
                    )
                })
            };
            match found {
                None => {
                    if let Some((_, v)) = open.take() {
                        out.push(v);
                    }
                }
                Some((key, problem)) => {
                    let candidate = Violation {
                        place: place_of(plan, route, owner),
                        problem,
                        position: c.position,
                        stretch_m: chord_m,
                    };
                    match &mut open {
                        Some((k, v)) if *k == key => {
                            v.stretch_m += chord_m;
                            if candidate.short_m() > v.short_m() {
                                v.problem = candidate.problem;
                                v.position = candidate.position;
                            }
                        }
                        _ => {
                            if let Some((_, v)) = open.take() {
                                out.push(v);
                            }
                            open = Some((key, candidate));
                        }
                    }
                }
            }
        }
        if let Some((_, v)) = open {
            out.push(v);
        }
    }
}

/// What makes consecutive chords one violation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Key {
    segment: usize,
    kind: u8,
    area: Option<usize>,
}

/// The segment a chord between points of segments `si` and `sj` belongs
/// to: its own; across a joint, the leg between them (a leg may be empty
/// when two turns meet), else the leg of the two.
fn chord_owner(plan: &Plan, si: usize, sj: usize) -> usize {
    if si == sj {
        return si;
    }
    if let Some(m) = (si + 1..sj).find(|m| matches!(plan.segments[*m].kind, SegmentKind::Leg { .. })) {
        return m;
    }
    match plan.segments[sj].kind {
        SegmentKind::Arc { .. } => si,
        SegmentKind::Leg { .. } => sj,
    }
}

fn wp_ref(route: &Route, index: usize, fallback_id: &str) -> WaypointRef {
    match route.waypoints.get(index) {
        Some(w) => WaypointRef { index, id: w.id.clone(), name: w.name.clone() },
        None => WaypointRef { index, id: fallback_id.to_owned(), name: None },
    }
}

fn place_of(plan: &Plan, route: &Route, segment: usize) -> Place {
    let s = &plan.segments[segment];
    match &s.kind {
        SegmentKind::Leg { from_wp, to_wp } => Place::Leg {
            from: wp_ref(route, s.waypoint_index.wrapping_sub(1), from_wp),
            to: wp_ref(route, s.waypoint_index, to_wp),
        },
        SegmentKind::Arc { wp } => Place::Arc { at: wp_ref(route, s.waypoint_index, wp) },
    }
}
