//! Planning the trajectory matrices (methods.md §7, seed 001 "Discussion").
//!
//! 1. Leg courses and distances (rhumb line, or geodesic for orthodrome legs);
//!    turn angle Θ = K2 − K1 at each waypoint, the short way round.
//! 2. Rudder for the turn (seed 001 eq. 8): 5° for |Θ| < 30°, 10° for
//!    30°–60°, 15° above.
//! 3. Turning model for that rudder at the present draught ([`crate::ship`]).
//! 4. The two-phase turn solved and integrated ([`crate::turn`]), slid along
//!    the old leg until it ends on the new one: wheel-over point and end of
//!    turn. A turn that does not fit between its legs is an error, never a
//!    bent plan.
//! 5. Arc points at every heading step, plus the counter-rudder moment.
//! 6. Leg points every 0.2 cable from the end of one turn to the wheel-over of
//!    the next (the last interval shorter).
//! 7. Braking start: the braking distance of the chosen manoeuvre laid back
//!    along the last leg from the stop point.
//! 8. Speeds: the speed falls linearly on the arc towards the steady turning
//!    speed (eq. 2–7); times follow from the speeds.
//!
//! The result is a "sum of matrices": one [`Segment`] per straight leg and per
//! arc, each row a point of the centre of gravity. Each point belongs to one
//! segment only: an arc holds its wheel-over, its arc points and its end of
//! turn; a leg holds the points strictly between the previous end of turn
//! and the next wheel-over (the route start, a waypoint passed without a turn
//! and the braking start and stop belong to legs).

use crate::geometry::{Earth, LegGeometry, LegPath};
use crate::route::Route;
use crate::ship::{Braking, Manoeuvre, Ship, ShipAtDraught, ShipError};
use crate::turn::{ArcSpeed, TurnError, TurnModel, TurnTrack, TwoPhaseTurn, integrate_track, place_turn};
use nalgebra::{Dyn, OMatrix, U6, Vector3};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::fmt;
use usv_navmath::GeoPoint;
use usv_navmath::angle::{angle_diff, wrap_2pi};
use usv_navmath::geodetic::{ned_between, offset_ned};
use usv_navmath::units::{CABLE_M, KNOT_MPS};

/// Seed 001: straight-leg points every 0.2 cable.
pub const DEFAULT_LEG_SPACING_M: f64 = 0.2 * CABLE_M;
/// A heading change below this at a waypoint is passed straight through
/// (0.05°: 1 m off line after 1.1 km).
pub const MIN_TURN_RAD: f64 = 0.05 * PI / 180.0;
/// A course reversal beyond this cannot be placed by sliding the turn along
/// the old leg (the end of turn runs off to infinity as Θ → 180°).
pub const MAX_TURN_RAD: f64 = 170.0 * PI / 180.0;
/// Legs shorter than this are "zero length" \[m\].
pub const MIN_LEG_M: f64 = 0.01;

/// Heading step between arc points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ArcStep {
    #[serde(rename = "1")]
    Deg1,
    #[serde(rename = "5")]
    Deg5,
    #[serde(rename = "10")]
    Deg10,
    /// Chosen from the turn angle: 1° below 10°, 5° up to 50°, 10° above, so
    /// that an arc has between about 5 and 17 points.
    #[default]
    #[serde(rename = "auto")]
    Auto,
}

impl ArcStep {
    /// The step for a turn of |Θ| = `turn_abs_rad` \[rad\].
    pub fn step_rad(self, turn_abs_rad: f64) -> f64 {
        let deg = match self {
            ArcStep::Deg1 => 1.0,
            ArcStep::Deg5 => 5.0,
            ArcStep::Deg10 => 10.0,
            ArcStep::Auto => {
                let t = turn_abs_rad.to_degrees();
                if t < 10.0 {
                    1.0
                } else if t <= 50.0 {
                    5.0
                } else {
                    10.0
                }
            }
        };
        f64::to_radians(deg)
    }
}

/// Where the ship stops and how it brakes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrakingSettings {
    /// The braking manoeuvre (seed 001: slow ahead → half astern).
    pub manoeuvre: Manoeuvre,
    /// The stop point (the CG at the berth) lies this far before the last
    /// waypoint along the last leg \[m\]; 0: the last waypoint is the stop point.
    #[serde(default)]
    pub stop_short_of_last_wp_m: f64,
}

/// Planner settings (the node's parameters): SI units, every field with a
/// default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlanSettings {
    /// Spacing of straight-leg points \[m\], default 0.2 cable = 37.04 m.
    pub leg_spacing_m: f64,
    /// Heading step of arc points.
    pub arc_step: ArcStep,
    /// Present mean draught \[m\]; `None`: from the route's first leg with
    /// draughtForward/draughtAft, else an error.
    pub draught_m: Option<f64>,
    /// Planned speed where the route gives none \[m/s\]; `None`: the ship's
    /// service speed (with a warning).
    pub default_speed_mps: Option<f64>,
    /// Allowed cross-track deviation where the route gives none \[m\].
    pub default_xtd_m: f64,
    /// Stop and braking at the end; `None`: the plan ends at the last
    /// waypoint under way.
    pub braking: Option<BrakingSettings>,
}

impl Default for PlanSettings {
    fn default() -> Self {
        PlanSettings {
            leg_spacing_m: DEFAULT_LEG_SPACING_M,
            arc_step: ArcStep::Auto,
            draught_m: None,
            default_speed_mps: None,
            // Seed 001's worked example uses d_allowed = 10 m.
            default_xtd_m: 10.0,
            braking: Some(BrakingSettings {
                manoeuvre: Manoeuvre::SLOW_AHEAD_TO_HALF_ASTERN,
                stop_short_of_last_wp_m: 0.0,
            }),
        }
    }
}

impl PlanSettings {
    fn validate(&self) -> Result<(), PlanError> {
        let bad = |field: &str, reason: String| Err(PlanError::BadSettings { field: field.to_owned(), reason });
        if !(self.leg_spacing_m.is_finite() && self.leg_spacing_m >= 1.0) {
            return bad("leg_spacing_m", format!("{} m: at least 1 m", self.leg_spacing_m));
        }
        if let Some(d) = self.draught_m
            && !(d.is_finite() && d > 0.0)
        {
            return bad("draught_m", format!("{d} m is not a draught"));
        }
        if let Some(v) = self.default_speed_mps
            && !(v.is_finite() && v > 0.0)
        {
            return bad("default_speed_mps", format!("{v} m/s is not a speed"));
        }
        if !(self.default_xtd_m.is_finite() && self.default_xtd_m > 0.0) {
            return bad("default_xtd_m", format!("{} m is not a deviation", self.default_xtd_m));
        }
        if let Some(b) = &self.braking {
            if !b.manoeuvre.decelerates() {
                return bad("braking.manoeuvre", format!("{} does not slow the ship down", b.manoeuvre));
            }
            if !(b.stop_short_of_last_wp_m.is_finite() && b.stop_short_of_last_wp_m >= 0.0) {
                return bad("braking.stop_short_of_last_wp_m", format!("{} m", b.stop_short_of_last_wp_m));
            }
        }
        Ok(())
    }
}

/// What a trajectory point is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointKind {
    /// On a straight leg (also the route start and a waypoint passed without a turn).
    Leg,
    /// Rudder put over: start of a turn.
    WheelOver,
    /// On a turn: at a heading step, or the counter-rudder moment.
    Arc,
    /// Rate of turn zero, on the new leg.
    EndOfTurn,
    /// Braking order given.
    BrakingStart,
    /// The ship stopped (CG at the stop point).
    Stop,
}

impl PointKind {
    /// The kind as the number `usv_msgs/TrajectoryPoint.kind` carries
    /// (KIND_LEG 0 … KIND_STOP 5).
    pub fn code(self) -> u8 {
        match self {
            PointKind::Leg => 0,
            PointKind::WheelOver => 1,
            PointKind::Arc => 2,
            PointKind::EndOfTurn => 3,
            PointKind::BrakingStart => 4,
            PointKind::Stop => 5,
        }
    }

    /// The inverse of [`PointKind::code`]; `None` for an unknown number.
    pub fn from_code(code: u8) -> Option<PointKind> {
        Some(match code {
            0 => PointKind::Leg,
            1 => PointKind::WheelOver,
            2 => PointKind::Arc,
            3 => PointKind::EndOfTurn,
            4 => PointKind::BrakingStart,
            5 => PointKind::Stop,
            _ => return None,
        })
    }
}

/// A planned point of the centre of gravity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryPoint {
    pub lat_rad: f64,
    pub lon_rad: f64,
    /// Course \[rad\] clockwise from true north (on arcs: the heading; the drift
    /// angle on the turn is not modelled).
    pub course_rad: f64,
    pub speed_mps: f64,
    /// Planned time since the start of the plan \[s\].
    pub t_s: f64,
    /// Rudder ordered from this point on \[rad\], + starboard.
    pub rudder_rad: f64,
    pub kind: PointKind,
}

impl TrajectoryPoint {
    pub fn position(&self) -> GeoPoint {
        GeoPoint::new(self.lat_rad, self.lon_rad, 0.0)
    }
}

/// Columns of a segment matrix.
pub mod col {
    pub const LAT: usize = 0;
    pub const LON: usize = 1;
    pub const COURSE: usize = 2;
    pub const SPEED: usize = 3;
    pub const T: usize = 4;
    pub const RUDDER: usize = 5;
}

/// What a segment covers.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SegmentKind {
    /// The straight part of the leg from `from_wp` to `to_wp`.
    Leg { from_wp: String, to_wp: String },
    /// The turn at waypoint `wp`.
    Arc { wp: String },
}

/// One matrix of the plan: a row per point, columns [`col`]; the point kinds
/// beside it (an enum is not a float).
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    pub kind: SegmentKind,
    /// Index in the route of the waypoint the leg arrives at, or of the
    /// waypoint the turn is made at (as `usv_msgs/TrajectorySegment`).
    pub waypoint_index: usize,
    pub rows: OMatrix<f64, Dyn, U6>,
    pub kinds: Vec<PointKind>,
    /// Allowed deviation to port and starboard on this segment \[m\] (an arc:
    /// the smaller of its two legs').
    pub xtd_port_m: f64,
    pub xtd_starboard_m: f64,
}

impl Segment {
    fn from_points(kind: SegmentKind, waypoint_index: usize, points: &[TrajectoryPoint], xtd: (f64, f64)) -> Segment {
        let rows = OMatrix::<f64, Dyn, U6>::from_row_iterator(
            points.len(),
            points.iter().flat_map(|p| [p.lat_rad, p.lon_rad, p.course_rad, p.speed_mps, p.t_s, p.rudder_rad]),
        );
        Segment {
            kind,
            waypoint_index,
            rows,
            kinds: points.iter().map(|p| p.kind).collect(),
            xtd_port_m: xtd.0,
            xtd_starboard_m: xtd.1,
        }
    }

    pub fn len(&self) -> usize {
        self.kinds.len()
    }

    pub fn is_empty(&self) -> bool {
        self.kinds.is_empty()
    }

    /// Row `i` as a named point.
    pub fn point(&self, i: usize) -> TrajectoryPoint {
        let r = self.rows.row(i);
        TrajectoryPoint {
            lat_rad: r[col::LAT],
            lon_rad: r[col::LON],
            course_rad: r[col::COURSE],
            speed_mps: r[col::SPEED],
            t_s: r[col::T],
            rudder_rad: r[col::RUDDER],
            kind: self.kinds[i],
        }
    }

    pub fn points(&self) -> impl Iterator<Item = TrajectoryPoint> + '_ {
        (0..self.len()).map(|i| self.point(i))
    }

    /// The kinds as numbers (Leg 0, WheelOver 1, Arc 2, EndOfTurn 3,
    /// BrakingStart 4, Stop 5, as in `usv_msgs/TrajectoryPoint`).
    pub fn kind_codes(&self) -> Vec<u8> {
        self.kinds.iter().map(|k| k.code()).collect()
    }
}

/// One leg of the plan.
#[derive(Debug, Clone, PartialEq)]
pub struct LegRecord {
    pub from_wp: String,
    pub to_wp: String,
    pub geometry: LegGeometry,
    pub length_m: f64,
    pub course_start_rad: f64,
    pub course_end_rad: f64,
    pub speed_mps: f64,
    pub safety_coefficient: f64,
}

/// Everything about one turn.
#[derive(Debug, Clone, PartialEq)]
pub struct TurnRecord {
    pub wp: String,
    pub wp_index: usize,
    /// Θ \[rad\], + starboard.
    pub turn_rad: f64,
    /// Rudder β of phase 1 \[rad\], signed like the turn.
    pub rudder_rad: f64,
    pub wheel_over: GeoPoint,
    pub end_of_turn: GeoPoint,
    pub t_wheel_over_s: f64,
    pub t_end_of_turn_s: f64,
    pub dt1_s: f64,
    pub dt2_s: f64,
    pub tau_s: f64,
    /// Heading change in phase 1 and 2 \[rad\], signed like the turn.
    pub dk1_rad: f64,
    pub dk2_rad: f64,
    /// Along and across the old course from wheel-over to end of turn \[m\]
    /// (transfer unsigned).
    pub advance_m: f64,
    pub transfer_m: f64,
    /// Wheel-over point's distance before the waypoint \[m\].
    pub wheel_over_distance_m: f64,
    /// End of turn's distance after the waypoint \[m\].
    pub end_of_turn_distance_m: f64,
    /// The model used (at the approach speed).
    pub model: TurnModel,
    pub approach_speed_mps: f64,
    /// Steady relative speed on the circle for this rudder (seed 001 eq. 2).
    pub steady_speed_ratio: f64,
    pub end_speed_mps: f64,
    /// Planar turn against the legs on the ellipsoid: distance spread over the
    /// arc to make it end exactly on the next leg \[m\] (centimetres).
    pub closure_m: f64,
}

/// The braking at the end.
#[derive(Debug, Clone, PartialEq)]
pub struct BrakingRecord {
    pub braking: Braking,
    pub wp: String,
    pub start: GeoPoint,
    pub stop: GeoPoint,
    pub t_start_s: f64,
    pub t_stop_s: f64,
}

/// The plan: the sum of matrices and what it was made of.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub route_name: String,
    pub ship_name: String,
    pub draught_m: f64,
    pub segments: Vec<Segment>,
    pub legs: Vec<LegRecord>,
    pub turns: Vec<TurnRecord>,
    pub braking: Option<BrakingRecord>,
    /// Planned time of the last point \[s\].
    pub passage_time_s: f64,
    /// Methods.md §8, t_s = Σ S_i/V_i over the legs waypoint to waypoint \[s\].
    pub route_time_s: f64,
    /// Methods.md §8, f = Σ (S_i + ΔS_i)/P_i, ΔS_i = S_i·(V_nom/V_i − 1) \[m\].
    pub cost_m: f64,
    pub warnings: Vec<String>,
}

impl Plan {
    /// Every point in order, over all segments.
    pub fn points(&self) -> impl Iterator<Item = TrajectoryPoint> + '_ {
        self.segments.iter().flat_map(|s| s.points())
    }

    pub fn point_count(&self) -> usize {
        self.segments.iter().map(Segment::len).sum()
    }
}

/// A turn or the braking that does not fit.
#[derive(Debug, Clone, PartialEq)]
pub enum FitProblem {
    /// The turn at `wp` needs its wheel-over `wheel_over_distance_m` before
    /// `wp`, but only `free_m` of its leg are free (after the route start or
    /// the previous turn's end).
    TurnDoesNotFit {
        wp: String,
        turn_deg: f64,
        rudder_deg: f64,
        leg_from_wp: String,
        leg_length_m: f64,
        /// The previous turn's end distance after `leg_from_wp` (0 for the start).
        previous_end_m: f64,
        previous_turn: bool,
        wheel_over_distance_m: f64,
    },
    /// The sliding put the wheel-over at or after the waypoint.
    WheelOverAfterWaypoint { wp: String, wheel_over_distance_m: f64 },
    /// The turn at `wp` ends beyond the next waypoint `next_wp`: the leg
    /// after it is shorter than the turn needs to settle on it.
    EndOfTurnBeyondLeg { wp: String, next_wp: String, end_of_turn_distance_m: f64, leg_length_m: f64 },
    /// The braking distance (plus the stop offset) does not fit on the last
    /// leg after the last turn's end.
    BrakingDoesNotFit {
        wp: String,
        manoeuvre: Manoeuvre,
        braking_distance_m: f64,
        stop_short_m: f64,
        leg_length_m: f64,
        previous_end_m: f64,
    },
}

impl fmt::Display for FitProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FitProblem::TurnDoesNotFit {
                wp,
                turn_deg,
                rudder_deg,
                leg_from_wp,
                leg_length_m,
                previous_end_m,
                previous_turn,
                wheel_over_distance_m,
            } => {
                let free = leg_length_m - previous_end_m;
                let room = if *previous_turn {
                    format!(
                        "of the {leg_length_m:.0} m leg from WP {leg_from_wp} only {free:.0} m are free after the turn \
                         at WP {leg_from_wp} ends {previous_end_m:.0} m past it"
                    )
                } else {
                    format!("the leg from WP {leg_from_wp} is only {leg_length_m:.0} m long")
                };
                write!(
                    f,
                    "turn at WP {wp} ({:.1}° to {}, {rudder_deg:.0}° rudder) does not fit: its wheel-over is \
                     {wheel_over_distance_m:.0} m before WP {wp}, but {room} ({:.0} m short)",
                    turn_deg.abs(),
                    if *turn_deg > 0.0 { "starboard" } else { "port" },
                    wheel_over_distance_m - free
                )
            }
            FitProblem::WheelOverAfterWaypoint { wp, wheel_over_distance_m } => write!(
                f,
                "turn at WP {wp}: sliding the turn onto the next leg puts the wheel-over {:.0} m after the waypoint",
                -wheel_over_distance_m
            ),
            FitProblem::EndOfTurnBeyondLeg { wp, next_wp, end_of_turn_distance_m, leg_length_m } => write!(
                f,
                "turn at WP {wp} ends {end_of_turn_distance_m:.0} m past WP {wp}, beyond WP {next_wp}: the leg between \
                 them is only {leg_length_m:.0} m"
            ),
            FitProblem::BrakingDoesNotFit {
                wp,
                manoeuvre,
                braking_distance_m,
                stop_short_m,
                leg_length_m,
                previous_end_m,
            } => {
                let free = (leg_length_m - previous_end_m - stop_short_m).max(0.0);
                write!(
                    f,
                    "braking for the stop at WP {wp} does not fit: {manoeuvre} needs {braking_distance_m:.0} m, the \
                     last leg ({leg_length_m:.0} m) has {free:.0} m free{} ({:.0} m short)",
                    if *previous_end_m > 0.0 { " after the last turn ends" } else { "" },
                    braking_distance_m - free
                )
            }
        }
    }
}

/// Why no plan was made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error("route {route:?} has {count} waypoint(s): a plan needs at least two")]
    TooFewWaypoints { route: String, count: usize },
    #[error("WP {wp}: {reason}")]
    BadWaypoint { wp: String, reason: String },
    #[error("the leg from WP {from_wp} to WP {to_wp} has zero length")]
    ZeroLengthLeg { from_wp: String, to_wp: String },
    #[error("leg to WP {wp}: speed {speed_mps} m/s is not a speed to plan with")]
    BadSpeed { wp: String, speed_mps: f64 },
    #[error("no draught: give the present draught (the route's legs have no draughtForward/draughtAft)")]
    NoDraught,
    #[error(
        "turn at WP {wp} is {turn_deg:.1}°: a reversal beyond 170° cannot be planned by sliding the turn; add a waypoint"
    )]
    TurnTooSharp { wp: String, turn_deg: f64 },
    #[error("turn at WP {wp}: {source}")]
    Turn {
        wp: String,
        #[source]
        source: TurnError,
    },
    #[error("ship file: {0}")]
    Ship(#[from] ShipError),
    #[error(
        "braking at WP {wp}: the last leg is planned at {leg_speed_kn:.1} kn, faster than the {table_speed_kn:.1} kn the \
         braking table assumes for {manoeuvre}; plan the last leg at that speed or below"
    )]
    BrakingTooFast { wp: String, manoeuvre: Manoeuvre, leg_speed_kn: f64, table_speed_kn: f64 },
    #[error("the plan does not fit:\n  {}", .problems.iter().map(|p| p.to_string()).collect::<Vec<_>>().join("\n  "))]
    DoesNotFit { problems: Vec<FitProblem> },
    #[error("settings: {field}: {reason}")]
    BadSettings { field: String, reason: String },
}

/// A turn as computed before the plan is laid out.
struct TurnCalc {
    turn_rad: f64,
    rudder_rad: f64,
    solution: TwoPhaseTurn,
    track: TurnTrack,
    wheel_over_distance_m: f64,
    end_of_turn_distance_m: f64,
    steady_ratio: f64,
    speed_in: f64,
}

/// The rudder of seed 001 eq. 8 for a turn of |Θ| \[rad\] (unsigned).
pub fn rudder_for_turn(turn_abs_rad: f64) -> f64 {
    // A nanodegree of slack so that 30° and 60° written in degrees and
    // converted to radians and back land on the side eq. 8 puts them.
    let deg = turn_abs_rad.to_degrees();
    let rudder = if deg < 30.0 - 1e-9 {
        5.0
    } else if deg <= 60.0 + 1e-9 {
        10.0
    } else {
        15.0
    };
    f64::to_radians(rudder)
}

/// Plans `route` for `ship` with `settings`.
pub fn plan(route: &Route, ship: &Ship, settings: &PlanSettings) -> Result<Plan, PlanError> {
    settings.validate()?;
    let earth = Earth::wgs84();
    let wps = &route.waypoints;
    let n = wps.len();
    if n < 2 {
        return Err(PlanError::TooFewWaypoints { route: route.name.clone(), count: n });
    }
    for w in wps {
        if !w.position.is_valid() {
            return Err(PlanError::BadWaypoint {
                wp: w.id.clone(),
                reason: "position is not a valid latitude and longitude".into(),
            });
        }
    }
    let mut warnings: Vec<String> = route.warnings.iter().map(|w| w.to_string()).collect();

    // 1. Legs.
    let mut paths: Vec<LegPath> = Vec::with_capacity(n - 1);
    for i in 1..n {
        let p = earth.leg(wps[i - 1].position, wps[i].position, wps[i].leg.geometry);
        // NaN lengths (cannot happen for valid positions) count as zero too.
        if p.length_m.is_nan() || p.length_m < MIN_LEG_M {
            return Err(PlanError::ZeroLengthLeg { from_wp: wps[i - 1].id.clone(), to_wp: wps[i].id.clone() });
        }
        paths.push(p);
    }

    // Draught and the ship at it.
    let draught = match settings.draught_m {
        Some(d) => d,
        None => {
            let from_route = wps.iter().skip(1).find_map(|w| match (w.leg.draught_forward_m, w.leg.draught_aft_m) {
                (Some(f), Some(a)) => Some((0.5 * (f + a), w.id.clone())),
                _ => None,
            });
            let (d, wp) = from_route.ok_or(PlanError::NoDraught)?;
            warnings.push(format!("draught {d:.2} m taken from the route (leg to WP {wp})"));
            d
        }
    };
    let at = ship.at_draught(draught)?;

    // Speeds per leg.
    let mut speeds = Vec::with_capacity(n - 1);
    for w in &wps[1..] {
        let l = &w.leg;
        let mut v = match (l.planned_speed_mps, settings.default_speed_mps) {
            (Some(v), _) => v,
            (None, Some(v)) => v,
            (None, None) => {
                let v = at.service_speed_mps();
                warnings.push(format!(
                    "leg to WP {}: no planned speed, planned at the ship's service speed {:.1} kn",
                    w.id,
                    v / KNOT_MPS
                ));
                v
            }
        };
        if let Some(max) = l.speed_max_mps
            && v > max + 1e-9
        {
            warnings.push(format!(
                "leg to WP {}: speed {:.1} kn above the leg's speedMax, planned at {:.1} kn",
                w.id,
                v / KNOT_MPS,
                max / KNOT_MPS
            ));
            v = max;
        }
        if let Some(min) = l.speed_min_mps
            && v < min - 1e-9
        {
            warnings.push(format!(
                "leg to WP {}: speed {:.1} kn below the leg's speedMin {:.1} kn",
                w.id,
                v / KNOT_MPS,
                min / KNOT_MPS
            ));
        }
        if !(v.is_finite() && v > 0.0) {
            return Err(PlanError::BadSpeed { wp: w.id.clone(), speed_mps: v });
        }
        speeds.push(v);
    }

    // 2.–5. Turns.
    let mut turns: Vec<Option<TurnCalc>> = Vec::with_capacity(n);
    turns.push(None);
    for i in 1..n - 1 {
        let k1 = paths[i - 1].course_end_rad;
        let k2 = paths[i].course_start_rad;
        let theta = angle_diff(k2, k1);
        if theta.abs() < MIN_TURN_RAD {
            turns.push(None);
            continue;
        }
        if theta.abs() > MAX_TURN_RAD {
            return Err(PlanError::TurnTooSharp { wp: wps[i].id.clone(), turn_deg: theta.to_degrees() });
        }
        turns.push(Some(compute_turn(&at, theta, speeds[i - 1], settings.arc_step).map_err(|e| match e {
            TurnOrShip::Turn(source) => PlanError::Turn { wp: wps[i].id.clone(), source },
            TurnOrShip::Ship(s) => PlanError::Ship(s),
        })?));
    }
    turns.push(None);

    // 7. Braking.
    let braking = match &settings.braking {
        Some(b) => {
            let tab = at.braking(b.manoeuvre)?;
            let v_last = speeds[n - 2];
            if v_last > tab.initial_speed_mps + 0.25 * KNOT_MPS {
                return Err(PlanError::BrakingTooFast {
                    wp: wps[n - 1].id.clone(),
                    manoeuvre: b.manoeuvre,
                    leg_speed_kn: v_last / KNOT_MPS,
                    table_speed_kn: tab.initial_speed_mps / KNOT_MPS,
                });
            }
            Some((tab, b.stop_short_of_last_wp_m))
        }
        None => None,
    };

    // 4. Fit: every leg must hold the end of the turn before it, the
    // wheel-over of the turn after it (or the braking), in that order.
    let mut problems = Vec::new();
    for j in 1..n {
        let len = paths[j - 1].length_m;
        let prev_end = turns[j - 1].as_ref().map_or(0.0, |t| t.end_of_turn_distance_m);
        if prev_end > len + 1e-6 {
            problems.push(FitProblem::EndOfTurnBeyondLeg {
                wp: wps[j - 1].id.clone(),
                next_wp: wps[j].id.clone(),
                end_of_turn_distance_m: prev_end,
                leg_length_m: len,
            });
        }
        if let Some(t) = &turns[j] {
            if t.wheel_over_distance_m <= 0.0 {
                problems.push(FitProblem::WheelOverAfterWaypoint {
                    wp: wps[j].id.clone(),
                    wheel_over_distance_m: t.wheel_over_distance_m,
                });
            } else if prev_end + t.wheel_over_distance_m > len + 1e-6 {
                problems.push(FitProblem::TurnDoesNotFit {
                    wp: wps[j].id.clone(),
                    turn_deg: t.turn_rad.to_degrees(),
                    rudder_deg: t.rudder_rad.abs().to_degrees(),
                    leg_from_wp: wps[j - 1].id.clone(),
                    leg_length_m: len,
                    previous_end_m: prev_end,
                    previous_turn: turns[j - 1].is_some(),
                    wheel_over_distance_m: t.wheel_over_distance_m,
                });
            }
        }
        if j == n - 1
            && let Some((tab, short)) = &braking
            && prev_end + tab.distance_m + short > len + 1e-6
        {
            problems.push(FitProblem::BrakingDoesNotFit {
                wp: wps[j].id.clone(),
                manoeuvre: tab.manoeuvre,
                braking_distance_m: tab.distance_m,
                stop_short_m: *short,
                leg_length_m: len,
                previous_end_m: prev_end,
            });
        }
    }
    if !problems.is_empty() {
        return Err(PlanError::DoesNotFit { problems });
    }

    for (i, t) in turns.iter().enumerate() {
        if let (Some(t), Some(r)) = (t, wps[i].turn_radius_m)
            && r > 0.0
        {
            let route_d = r * (0.5 * t.turn_rad.abs()).tan();
            if t.wheel_over_distance_m > 1.1 * route_d {
                warnings.push(format!(
                    "turn at WP {}: the ship's turn is wider than the route's radius {:.0} m: wheel-over {:.0} m before \
                     the waypoint against {:.0} m for the route's arc",
                    wps[i].id, r, t.wheel_over_distance_m, route_d
                ));
            }
        }
    }

    // 6., 8. Lay out the points.
    let mut out = Layout { earth: &earth, spacing: settings.leg_spacing_m, segments: Vec::new() };
    let xtd = |j: usize| {
        let l = &wps[j].leg;
        (l.xtd_port_m.unwrap_or(settings.default_xtd_m), l.xtd_starboard_m.unwrap_or(settings.default_xtd_m))
    };
    let mut records = Vec::new();
    let mut braking_record = None;
    // The last point laid: distance along the current leg, time, speed.
    let mut cursor = Cursor { s_m: 0.0, t_s: 0.0, v_mps: speeds[0] };
    for j in 1..n {
        let path = &paths[j - 1];
        let v = speeds[j - 1];
        let mut pts: Vec<TrajectoryPoint> = Vec::new();
        let first_s = match &turns[j - 1] {
            Some(t) => t.end_of_turn_distance_m,
            None => {
                // Route start, or a waypoint passed straight through.
                let (p, c) = out.earth.point_at(path, 0.0);
                pts.push(point(p, c, v, cursor.t_s, 0.0, PointKind::Leg));
                cursor = Cursor { s_m: 0.0, t_s: cursor.t_s, v_mps: v };
                0.0
            }
        };
        let last = j == n - 1;
        match (&turns[j], last, &braking) {
            (Some(t), _, _) => {
                let s_wo = path.length_m - t.wheel_over_distance_m;
                out.grid(path, first_s, s_wo, v, &mut cursor, &mut pts);
                out.push_leg(j, wps, &pts, xtd(j));
                let rec = out.arc(j, wps, path, &paths[j], t, s_wo, &mut cursor, xtd(j), xtd(j + 1));
                records.push(rec);
            }
            (None, true, Some((tab, short))) => {
                let s_stop = path.length_m - short;
                let s_b = s_stop - tab.distance_m;
                out.grid(path, first_s, s_b, v, &mut cursor, &mut pts);
                let (pb, cb) = out.earth.point_at(path, s_b);
                cursor.advance(s_b, v);
                pts.push(point(pb, cb, v, cursor.t_s, 0.0, PointKind::BrakingStart));
                let t_b = cursor.t_s;
                // Speed V(τ) = V0·(1 − τ/T′)^p and distance S·(1 − (1 − τ/T′)^(p+1)):
                // p from the table (S = V0·T′/(p + 1)); p = 1 is uniform
                // deceleration. From a lower speed than the table's the table's
                // distance is kept (conservative) and the time stretched.
                let p = (v * tab.time_s / tab.distance_m - 1.0).max(0.0);
                let t_total = tab.distance_m * (p + 1.0) / v;
                let mut k = 1.0;
                loop {
                    let s = s_b + k * out.spacing;
                    if s >= s_stop - 0.01 {
                        break;
                    }
                    let frac = (s - s_b) / tab.distance_m;
                    let rem = (1.0 - frac).powf(1.0 / (p + 1.0));
                    let (pp, cc) = out.earth.point_at(path, s);
                    pts.push(point(pp, cc, v * rem.powf(p), t_b + t_total * (1.0 - rem), 0.0, PointKind::Leg));
                    k += 1.0;
                }
                let (ps, cs) = out.earth.point_at(path, s_stop);
                pts.push(point(ps, cs, 0.0, t_b + t_total, 0.0, PointKind::Stop));
                cursor = Cursor { s_m: s_stop, t_s: t_b + t_total, v_mps: 0.0 };
                braking_record = Some(BrakingRecord {
                    braking: *tab,
                    wp: wps[j].id.clone(),
                    start: pb,
                    stop: ps,
                    t_start_s: t_b,
                    t_stop_s: t_b + t_total,
                });
                out.push_leg(j, wps, &pts, xtd(j));
            }
            (None, true, None) => {
                out.grid(path, first_s, path.length_m, v, &mut cursor, &mut pts);
                cursor.advance(path.length_m, v);
                pts.push(point(path.to, path.course_end_rad, v, cursor.t_s, 0.0, PointKind::Leg));
                out.push_leg(j, wps, &pts, xtd(j));
            }
            (None, false, _) => {
                // Passed straight through: the next leg starts with the waypoint.
                out.grid(path, first_s, path.length_m, v, &mut cursor, &mut pts);
                cursor.advance(path.length_m, v);
                out.push_leg(j, wps, &pts, xtd(j));
            }
        }
    }

    // Methods.md §8.
    let v_nom = at.service_speed_mps();
    let legs: Vec<LegRecord> = (1..n)
        .map(|j| LegRecord {
            from_wp: wps[j - 1].id.clone(),
            to_wp: wps[j].id.clone(),
            geometry: paths[j - 1].geometry,
            length_m: paths[j - 1].length_m,
            course_start_rad: paths[j - 1].course_start_rad,
            course_end_rad: paths[j - 1].course_end_rad,
            speed_mps: speeds[j - 1],
            safety_coefficient: wps[j].leg.safety_coefficient.unwrap_or(1.0),
        })
        .collect();
    let route_time_s = legs.iter().map(|l| l.length_m / l.speed_mps).sum();
    let cost_m = legs.iter().map(|l| l.length_m * (v_nom / l.speed_mps) / l.safety_coefficient).sum();
    let passage_time_s = out.segments.iter().rev().find_map(|s| (!s.is_empty()).then(|| s.point(s.len() - 1).t_s));
    Ok(Plan {
        route_name: route.name.clone(),
        ship_name: ship.name().to_owned(),
        draught_m: draught,
        segments: out.segments,
        legs,
        turns: records,
        braking: braking_record,
        passage_time_s: passage_time_s.unwrap_or(0.0),
        route_time_s,
        cost_m,
        warnings,
    })
}

enum TurnOrShip {
    Turn(TurnError),
    Ship(ShipError),
}

fn compute_turn(at: &ShipAtDraught, theta: f64, speed_in: f64, step: ArcStep) -> Result<TurnCalc, TurnOrShip> {
    let rudder = rudder_for_turn(theta.abs());
    let model = at.turn_model(rudder, speed_in).map_err(TurnOrShip::Ship)?;
    let solution = model.solve(theta).map_err(TurnOrShip::Turn)?;
    let steady_ratio = at.steady_speed_ratio(rudder);
    let speed = ArcSpeed { approach_mps: speed_in, steady_ratio };
    let track = integrate_track(&solution, &speed, step.step_rad(theta.abs()), rudder).map_err(TurnOrShip::Turn)?;
    let end = *track.end();
    let place = place_turn(end.x_m, end.y_m, solution.turn_rad());
    Ok(TurnCalc {
        turn_rad: theta,
        rudder_rad: rudder * theta.signum(),
        solution,
        track,
        wheel_over_distance_m: place.wheel_over_distance_m,
        end_of_turn_distance_m: place.end_of_turn_distance_m,
        steady_ratio,
        speed_in,
    })
}

fn point(p: GeoPoint, course: f64, v: f64, t: f64, rudder: f64, kind: PointKind) -> TrajectoryPoint {
    TrajectoryPoint {
        lat_rad: p.lat_rad,
        lon_rad: p.lon_rad,
        course_rad: wrap_2pi(course),
        speed_mps: v,
        t_s: t,
        rudder_rad: rudder,
        kind,
    }
}

/// The last point laid on the current leg.
#[derive(Debug, Clone, Copy)]
struct Cursor {
    s_m: f64,
    t_s: f64,
    v_mps: f64,
}

impl Cursor {
    /// Moves to `s_m` at speed `v_mps`; the time of the interval uses the mean
    /// of the two speeds (after a turn the speed comes back to the leg speed).
    fn advance(&mut self, s_m: f64, v_mps: f64) {
        let ds = s_m - self.s_m;
        self.t_s += ds / (0.5 * (self.v_mps + v_mps));
        self.s_m = s_m;
        self.v_mps = v_mps;
    }
}

struct Layout<'e> {
    earth: &'e Earth,
    spacing: f64,
    segments: Vec<Segment>,
}

impl Layout<'_> {
    /// Leg points every `spacing` after `from_s` and before `to_s` (both
    /// exclusive; one closer than 1 cm to `to_s` is dropped).
    fn grid(&self, path: &LegPath, from_s: f64, to_s: f64, v: f64, cur: &mut Cursor, pts: &mut Vec<TrajectoryPoint>) {
        let mut k = 1.0;
        loop {
            let s = from_s + k * self.spacing;
            if s >= to_s - 0.01 {
                break;
            }
            let (p, c) = self.earth.point_at(path, s);
            cur.advance(s, v);
            pts.push(point(p, c, v, cur.t_s, 0.0, PointKind::Leg));
            k += 1.0;
        }
    }

    fn push_leg(&mut self, j: usize, wps: &[crate::route::Waypoint], pts: &[TrajectoryPoint], xtd: (f64, f64)) {
        self.segments.push(Segment::from_points(
            SegmentKind::Leg { from_wp: wps[j - 1].id.clone(), to_wp: wps[j].id.clone() },
            j,
            pts,
            xtd,
        ));
    }

    /// The arc of the turn at waypoint `j`, from the wheel-over at `s_wo`
    /// along `path_in` to the end of turn on `path_out`.
    #[allow(clippy::too_many_arguments)]
    fn arc(
        &mut self,
        j: usize,
        wps: &[crate::route::Waypoint],
        path_in: &LegPath,
        path_out: &LegPath,
        t: &TurnCalc,
        s_wo: f64,
        cur: &mut Cursor,
        xtd_in: (f64, f64),
        xtd_out: (f64, f64),
    ) -> TurnRecord {
        let (wo, k1) = self.earth.point_at(path_in, s_wo);
        cur.advance(s_wo, t.speed_in);
        let t0 = cur.t_s;
        let (eot, k2) = self.earth.point_at(path_out, t.end_of_turn_distance_m);
        let ell = &self.earth.ellipsoid;
        let (s1, c1) = k1.sin_cos();
        let to_ned = |x: f64, y: f64| Vector3::new(x * c1 - y * s1, x * s1 + y * c1, 0.0);
        let end = *t.track.end();
        let m_ned = to_ned(end.x_m, end.y_m);
        let mut target = ned_between(ell, &wo, &eot);
        target.z = 0.0;
        // The turn is computed in the plane of the wheel-over point, the legs
        // on the ellipsoid; the few centimetres between the two ends are
        // spread along the arc in proportion to the distance run.
        let residual = target - m_ned;
        let run_total = end.run_m.max(f64::MIN_POSITIVE);
        let mut pts = Vec::with_capacity(t.track.samples.len());
        for (i, s) in t.track.samples.iter().enumerate() {
            let kind = match s.kind {
                crate::turn::SampleKind::WheelOver => PointKind::WheelOver,
                crate::turn::SampleKind::Arc => PointKind::Arc,
                crate::turn::SampleKind::EndOfTurn => PointKind::EndOfTurn,
            };
            let (pos, course) = if i == 0 {
                (wo, k1)
            } else if i == t.track.samples.len() - 1 {
                (eot, k2)
            } else {
                let mut p = offset_ned(ell, &wo, &(to_ned(s.x_m, s.y_m) + residual * (s.run_m / run_total)));
                p.alt_m = 0.0;
                (p, k1 + s.heading_change_rad)
            };
            pts.push(point(pos, course, s.speed_mps, t0 + s.t_s, s.rudder_rad, kind));
        }
        let xtd = (xtd_in.0.min(xtd_out.0), xtd_in.1.min(xtd_out.1));
        self.segments.push(Segment::from_points(SegmentKind::Arc { wp: wps[j].id.clone() }, j, &pts, xtd));
        *cur = Cursor { s_m: t.end_of_turn_distance_m, t_s: t0 + end.t_s, v_mps: end.speed_mps };
        TurnRecord {
            wp: wps[j].id.clone(),
            wp_index: j,
            turn_rad: t.turn_rad,
            rudder_rad: t.rudder_rad,
            wheel_over: wo,
            end_of_turn: eot,
            t_wheel_over_s: t0,
            t_end_of_turn_s: t0 + end.t_s,
            dt1_s: t.solution.dt1_s,
            dt2_s: t.solution.dt2_s,
            tau_s: t.solution.tau_s(),
            dk1_rad: t.solution.dk1_rad,
            dk2_rad: t.solution.dk2_rad,
            advance_m: end.x_m,
            transfer_m: end.y_m.abs(),
            wheel_over_distance_m: t.wheel_over_distance_m,
            end_of_turn_distance_m: t.end_of_turn_distance_m,
            model: t.solution.model,
            approach_speed_mps: t.speed_in,
            steady_speed_ratio: t.steady_ratio,
            end_speed_mps: end.speed_mps,
            closure_m: residual.norm(),
        }
    }
}
