//! The plan in force, flattened from the trajectory matrices of
//! `plan/trajectory` into one time-ordered polyline of CG points, with the
//! turns and the leg limits: what the track controller follows and the
//! deviation alarm checks against, so both read the plan the same way and
//! measure XTE with the one function [`usv_navmath::track::cross_track`]
//! (+ = starboard of the track).

use usv_msgs::builtin_interfaces::Time;
use usv_msgs::usv::Trajectory;
use usv_msgs::usv::{TrajectoryPoint, TrajectorySegment};
use usv_navmath::angle::{angle_diff, interpolate_angle};
use usv_navmath::rhumb::{rhumb_direct, rhumb_inverse};
use usv_navmath::track::{TrackPosition, cross_track};
use usv_navmath::{Ellipsoid, GeoPoint};

#[derive(Debug, Clone)]
pub struct PlanPoint {
    pub pos: GeoPoint,
    pub course_rad: f64,
    pub speed_mps: f64,
    pub time_s: f64,
    pub segment: usize,
    pub segment_kind: u8,
    pub waypoint: usize,
    /// Distance along the plan from its first point \[m\].
    pub cum_m: f64,
    /// Planned rudder from this point on \[rad\], + starboard.
    pub rudder_rad: f64,
    /// `TrajectoryPoint::KIND_*`.
    pub kind: u8,
    /// Index of the point within its segment.
    pub index_in_segment: usize,
}

#[derive(Debug, Clone)]
pub struct Turn {
    pub name: String,
    /// Route waypoint the turn is made at.
    pub waypoint: usize,
    pub wheel_over_s: f64,
    pub end_of_turn_s: f64,
    /// Distance along the plan of the wheel-over point and of the end of turn \[m\].
    pub wheel_over_along_m: f64,
    pub end_of_turn_along_m: f64,
    /// Turn angle \[rad\], + to starboard (from the plan's turn record; 0 when it has none).
    pub turn_rad: f64,
}

#[derive(Debug, Clone)]
pub struct Plan {
    pub plan_id: String,
    pub revision: u32,
    pub start_time: Time,
    pub points: Vec<PlanPoint>,
    /// (port, starboard) limits of the leg arriving at each waypoint \[m\], 0 = none.
    pub xtd: Vec<(f64, f64)>,
    pub turns: Vec<Turn>,
    pub end_s: f64,
}

/// The plan interpolated at one time.
#[derive(Debug, Clone, Copy)]
pub struct PlanState {
    pub pos: GeoPoint,
    pub course_rad: f64,
    pub speed_mps: f64,
    pub along_m: f64,
}

/// The track abeam the CG.
#[derive(Debug, Clone, Copy)]
pub struct Abeam {
    pub track: TrackPosition,
    /// Plan time of the abeam point \[s\].
    pub time_s: f64,
    /// Distance along the plan of the abeam point \[m\].
    pub along_m: f64,
    /// Planned course at the abeam point \[rad\].
    pub course_rad: f64,
    pub segment: usize,
    pub waypoint: usize,
    pub segment_kind: u8,
    /// Index into [`Plan::points`] of the point abeam is after (the track is
    /// from it to the next point), and its index within its segment.
    pub point_index: usize,
    pub index_in_segment: usize,
    /// Planned rudder of that stretch \[rad\], + starboard.
    pub rudder_rad: f64,
}

fn waypoint_name(t: &Trajectory, k: usize) -> String {
    match t.waypoints.get(k) {
        Some(w) if !w.id.is_empty() && w.id.len() <= 64 => w.id.clone(),
        _ => format!("WP{k}"),
    }
}

fn usable(p: &TrajectoryPoint) -> bool {
    GeoPoint::new(p.latitude_rad, p.longitude_rad, 0.0).is_valid()
        && p.course_rad.is_finite()
        && p.speed_mps.is_finite()
        && p.time_s.is_finite()
}

/// Where the planned track lies off the chord between two points whose
/// planned courses differ (a turn arc) \[m\], + to starboard of the chord,
/// `along_m` from the first point: the circular arc tangent to both courses,
/// sagitta (c/2)·tan(Δψ/4), taken as a parabola across the chord. A
/// starboard turn bulges to port of its chords; without this, a CG exactly
/// on the planned arc would show the sagitta as cross-track error (6.5 m
/// on a 300 m chord with 10° arc steps), and the controller would steer
/// against it.
fn arc_offset_m(course_a_rad: f64, course_b_rad: f64, chord_m: f64, along_m: f64) -> f64 {
    let turn = angle_diff(course_b_rad, course_a_rad);
    if turn.abs() < 1e-9 || chord_m <= 0.0 {
        return 0.0;
    }
    let f = (along_m / chord_m).clamp(0.0, 1.0);
    -(0.5 * chord_m * (0.25 * turn).tan()) * 4.0 * f * (1.0 - f)
}

impl Plan {
    /// Flattens a trajectory; `Err` with the reason when it cannot be followed.
    pub fn from_msg(ell: &Ellipsoid, t: &Trajectory) -> Result<Plan, String> {
        let mut points: Vec<PlanPoint> = Vec::new();
        let mut wo: Vec<(usize, f64, f64)> = Vec::new();
        let mut eot: Vec<(usize, f64, f64)> = Vec::new();
        for (si, seg) in t.segments.iter().enumerate() {
            let seg: &TrajectorySegment = seg;
            let wp = usize::try_from(seg.waypoint_index).unwrap_or(usize::MAX);
            for (index_in_segment, p) in seg.points.iter().enumerate() {
                if !usable(p) || !p.rudder_rad.is_finite() {
                    return Err(format!("segment {si}: a point is not finite or out of range"));
                }
                let pos = GeoPoint::new(p.latitude_rad, p.longitude_rad, 0.0);
                let cum_m = match points.last() {
                    Some(last) if p.time_s < last.time_s => {
                        return Err(format!("segment {si}: time_s goes backwards ({} < {})", p.time_s, last.time_s));
                    }
                    Some(last) => last.cum_m + rhumb_inverse(ell, &last.pos, &pos).distance_m,
                    None => 0.0,
                };
                match p.kind {
                    TrajectoryPoint::KIND_WHEEL_OVER => wo.push((wp, p.time_s, cum_m)),
                    TrajectoryPoint::KIND_END_OF_TURN => eot.push((wp, p.time_s, cum_m)),
                    _ => {}
                }
                points.push(PlanPoint {
                    pos,
                    course_rad: p.course_rad,
                    speed_mps: p.speed_mps,
                    time_s: p.time_s,
                    segment: si,
                    segment_kind: seg.kind,
                    waypoint: wp,
                    cum_m,
                    rudder_rad: p.rudder_rad,
                    kind: p.kind,
                    index_in_segment,
                });
            }
        }
        let (Some(first), Some(last)) = (points.first(), points.last()) else {
            return Err("the plan has no points".into());
        };
        if points.len() < 2 || last.time_s <= first.time_s || !last.cum_m.is_finite() {
            return Err("the plan needs at least two points spanning a positive time".into());
        }
        let end_s = last.time_s;
        let mut turns: Vec<Turn> = Vec::new();
        for (k, t_wo, s_wo) in wo {
            if turns.iter().any(|tn| tn.name == waypoint_name(t, k)) {
                continue;
            }
            let (t_eot, s_eot) =
                eot.iter().find(|(w, te, _)| *w == k && *te >= t_wo).map_or((t_wo, s_wo), |(_, te, se)| (*te, *se));
            turns.push(Turn {
                name: waypoint_name(t, k),
                waypoint: k,
                wheel_over_s: t_wo,
                end_of_turn_s: t_eot,
                wheel_over_along_m: s_wo,
                end_of_turn_along_m: s_eot,
                turn_rad: t
                    .turns
                    .iter()
                    .find(|tp| usize::try_from(tp.waypoint_index).is_ok_and(|w| w == k))
                    .map_or(0.0, |tp| if tp.turn_rad.is_finite() { tp.turn_rad } else { 0.0 }),
            });
        }
        let xtd = t
            .waypoints
            .iter()
            .map(|w| {
                let lim = |v: f64| if v.is_finite() && v > 0.0 { v } else { 0.0 };
                (lim(w.port_xtd_m), lim(w.starboard_xtd_m))
            })
            .collect();
        Ok(Plan {
            plan_id: t.plan_id.chars().take(128).collect(),
            revision: t.revision,
            start_time: t.start_time,
            points,
            xtd,
            turns,
            end_s,
        })
    }

    /// The first turn whose wheel-over point is at or beyond `along_m`.
    pub fn next_turn(&self, along_m: f64) -> Option<&Turn> {
        self.turns.iter().find(|t| t.wheel_over_along_m >= along_m)
    }

    /// The turn whose arc contains `along_m` (wheel-over to end of turn).
    pub fn turn_at(&self, along_m: f64) -> Option<&Turn> {
        self.turns.iter().find(|t| t.wheel_over_along_m <= along_m && along_m <= t.end_of_turn_along_m)
    }

    /// Distance along the plan of its last point \[m\].
    pub fn length_m(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.cum_m)
    }

    pub fn first_s(&self) -> f64 {
        self.points.first().map_or(0.0, |p| p.time_s)
    }

    /// The plan point for plan time `t_s` (clamped to the plan).
    pub fn at(&self, ell: &Ellipsoid, t_s: f64) -> Option<PlanState> {
        let n = self.points.len();
        let i = self.points.partition_point(|p| p.time_s <= t_s).clamp(1, n.checked_sub(1)?) - 1;
        let (a, b) = (self.points.get(i)?, self.points.get(i + 1)?);
        let dt = b.time_s - a.time_s;
        let frac = if dt > 0.0 { ((t_s - a.time_s) / dt).clamp(0.0, 1.0) } else { 0.0 };
        let leg = rhumb_inverse(ell, &a.pos, &b.pos);
        let pos = rhumb_direct(ell, &a.pos, leg.course_rad, frac * leg.distance_m).ok()?;
        Some(PlanState {
            pos,
            course_rad: interpolate_angle(a.course_rad, b.course_rad, frac),
            speed_mps: a.speed_mps + frac * (b.speed_mps - a.speed_mps),
            along_m: a.cum_m + frac * (b.cum_m - a.cum_m),
        })
    }

    /// The plan track abeam `p`: the point pair near plan time `t_s`
    /// (± `window_s`) whose segment is closest to `p`.
    pub fn abeam(&self, ell: &Ellipsoid, p: &GeoPoint, t_s: f64, window_s: f64) -> Option<Abeam> {
        self.abeam_where(ell, p, |a, b| b.time_s >= t_s - window_s && a.time_s <= t_s + window_s)
    }

    /// The plan track abeam `p` among the stretches from `along_from_m` to
    /// `along_to_m` along the plan: for a follower that knows where it was.
    pub fn abeam_along(&self, ell: &Ellipsoid, p: &GeoPoint, along_from_m: f64, along_to_m: f64) -> Option<Abeam> {
        self.abeam_where(ell, p, |a, b| b.cum_m >= along_from_m && a.cum_m <= along_to_m)
    }

    /// The stretch (pair of consecutive points) closest to `p` among those
    /// `keep` accepts: |XTE| plus how far `p` is beyond either end of it.
    fn abeam_where(
        &self,
        ell: &Ellipsoid,
        p: &GeoPoint,
        keep: impl Fn(&PlanPoint, &PlanPoint) -> bool,
    ) -> Option<Abeam> {
        let mut best: Option<(f64, Abeam)> = None;
        for (i, (a, b)) in self.points.iter().zip(self.points.iter().skip(1)).enumerate() {
            if !keep(a, b) {
                continue;
            }
            let Ok(mut track) = cross_track(ell, &a.pos, &b.pos, p) else { continue };
            let len = track.leg_length_m;
            track.xte_m -= arc_offset_m(a.course_rad, b.course_rad, len, track.along_track_m);
            let outside = (-track.along_track_m).max(track.along_track_m - len).max(0.0);
            let score = track.xte_m.abs() + outside;
            if best.as_ref().is_some_and(|(s, _)| *s <= score) {
                continue;
            }
            let frac = (track.along_track_m / len).clamp(0.0, 1.0);
            best = Some((
                score,
                Abeam {
                    track,
                    time_s: a.time_s + frac * (b.time_s - a.time_s),
                    along_m: a.cum_m + frac * (b.cum_m - a.cum_m),
                    course_rad: interpolate_angle(a.course_rad, b.course_rad, frac),
                    segment: a.segment,
                    waypoint: a.waypoint,
                    segment_kind: a.segment_kind,
                    point_index: i,
                    index_in_segment: a.index_in_segment,
                    rudder_rad: a.rudder_rad,
                },
            ));
        }
        best.map(|(_, a)| a)
    }

    /// (port, starboard) limits for the track abeam \[m\]: the leg's, or on an
    /// arc the tighter of the legs before and after the turn; `default_m`
    /// where a waypoint gives none.
    pub fn limits(&self, ab: &Abeam, default_m: f64) -> (f64, f64) {
        let get = |k: usize| -> (f64, f64) {
            let (p, s) = self.xtd.get(k).copied().unwrap_or((0.0, 0.0));
            (if p > 0.0 { p } else { default_m }, if s > 0.0 { s } else { default_m })
        };
        let here = get(ab.waypoint);
        if ab.segment_kind == TrajectorySegment::KIND_ARC {
            let next = get(ab.waypoint.saturating_add(1));
            (here.0.min(next.0), here.1.min(next.1))
        } else {
            here
        }
    }
}

#[cfg(test)]
mod tests {
    use super::arc_offset_m;

    #[test]
    fn the_arc_offset_is_the_sagitta_of_the_circle_tangent_to_both_courses() {
        let r = 700.0;
        for deg in [1.0f64, 5.0, 10.0, 20.0] {
            let theta = deg.to_radians();
            let chord = 2.0 * r * (0.5 * theta).sin();
            let sagitta = r * (1.0 - (0.5 * theta).cos());
            // A starboard turn lies to port of its chord, and vice versa.
            let stbd = arc_offset_m(0.0, theta, chord, 0.5 * chord);
            let port = arc_offset_m(theta, 0.0, chord, 0.5 * chord);
            assert!((stbd + sagitta).abs() < 1e-9 * r, "{deg}°: {stbd} vs -{sagitta}");
            assert!((port - sagitta).abs() < 1e-9 * r);
            assert_eq!(arc_offset_m(0.0, theta, chord, 0.0), 0.0);
            assert_eq!(arc_offset_m(0.0, theta, chord, chord), 0.0);
        }
        assert_eq!(arc_offset_m(1.0, 1.0, 100.0, 50.0), 0.0);
    }
}
