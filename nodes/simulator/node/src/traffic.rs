//! Other ships: AIS targets for the traffic monitor's closed-loop tests.
//!
//! A target sails over the ground: its course and speed are over ground (as
//! AIS reports COG and SOG), its true heading is its course, and the
//! scenario's current and wind do not move it (a target is where its AIS
//! says it is). Between manoeuvres it follows a rhumb line on the WGS 84
//! ellipsoid at constant speed (exact, [`rhumb_direct`]). A course change
//! turns at the target's constant rate of turn, the short way (180° to
//! starboard); a speed change ramps at its constant acceleration; both start
//! at full rate (no build-up). A turn is integrated in steps of at most
//! [`MAX_TURN_STEP_S`] with the exact chord of each step's circular arc.
//!
//! ## Encounters
//!
//! [`place`] starts a target so that, if the own ship kept her start course
//! and speed over ground and the target its own, the closest point of
//! approach would be `cpa_m` at `tcpa_s`: the own ship's position at TCPA
//! (along her rhumb line), plus `cpa_m` along the normal of the relative
//! velocity w = v_target − v_own (in the local tangent plane there), is the
//! target's position at TCPA; run back along its course by `tcpa_s`, that is
//! its start. Of the two normals, `cpa_side` picks the one on that side of
//! the own ship: **`starboard` means that at the CPA the target is on the own
//! ship's starboard side, its relative bearing from her start heading in
//! (0°, 180°)**; `port`, in (180°, 360°). (A crossing target from starboard
//! that passes `port` crosses ahead of her; one that passes `starboard`
//! passes astern.) When the normal is along her heading, the target would be
//! dead ahead or astern at the CPA, on neither side: refused.
//!
//! ## Reporting
//!
//! [`report_interval_s`]: class A position reports (message 1) at the
//! nominal intervals of ITU-R M.1371-5 Annex 1 Table 1 for a ship under way,
//! class B "CS" (message 18) at those of IEC 62287-1 (M.1371-5 Table 2);
//! static data (message 5, or 24 A and B) at the first report and every
//! [`STATIC_INTERVAL_S`]. A change to a shorter interval (a turn begins, the
//! speed crosses into a faster band) takes effect at once:
//! [`Track::next_report_s`].

use nalgebra::Vector3;
use usv_navmath::angle::{ssa, wrap_2pi};
use usv_navmath::frames::{course_speed_from_ne, ne_from_course_speed};
use usv_navmath::geodetic::offset_ned;
use usv_navmath::rhumb::{RhumbError, rhumb_direct};
use usv_navmath::units::KNOT_MPS;
use usv_navmath::{Ellipsoid, GeoPoint};

const ELL: Ellipsoid = Ellipsoid::WGS84;

/// Longest integration step of a turn \[s\].
pub const MAX_TURN_STEP_S: f64 = 1.0;

/// Static and voyage data every 6 min (ITU-R M.1371-5 Annex 2 §4.2.1; class B "CS": IEC 62287-1).
pub const STATIC_INTERVAL_S: f64 = 360.0;

/// Relative speeds below this \[m/s\] (one AIS SOG step, 0.1 kn) have no CPA worth placing.
pub const MIN_RELATIVE_SPEED_MPS: f64 = 0.05;

/// AIS transceiver class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AisClass {
    /// SOTDMA class A (message 1, static data message 5).
    #[default]
    A,
    /// Class B "CS" (message 18, static data message 24 parts A and B).
    B,
}

/// The AIS reference point (the target's GNSS antenna) from the hull's
/// extremities \[m\], as messages 5 and 24B carry them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Dimensions {
    pub to_bow_m: u16,
    pub to_stern_m: u16,
    pub to_port_m: u8,
    pub to_starboard_m: u8,
}

/// A target's position at t = 0 and its course \[rad\] and speed \[m/s\] over ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    pub position: GeoPoint,
    pub course_rad: f64,
    pub speed_mps: f64,
}

/// Which side of the own ship a target is on at the CPA (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Port,
    Starboard,
}

/// An encounter as the scenario asks for it: CPA `cpa_m` at `tcpa_s` on
/// `side`, the target on `course_rad` at `speed_mps` over ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Encounter {
    pub tcpa_s: f64,
    pub cpa_m: f64,
    /// `None` only for a collision course (`cpa_m` = 0).
    pub side: Option<Side>,
    pub course_rad: f64,
    pub speed_mps: f64,
}

/// A course and/or speed alteration beginning at `at_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Change {
    pub at_s: f64,
    pub course_rad: Option<f64>,
    pub speed_mps: Option<f64>,
}

/// A target, resolved: SI, start placed.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Maritime Mobile Service Identity, 9 digits.
    pub mmsi: u32,
    /// At most 20 characters of the AIS 6-bit set.
    pub name: String,
    /// At most 7 characters of the AIS 6-bit set; may be empty.
    pub call_sign: String,
    pub class: AisClass,
    /// ITU-R M.1371 type of ship and cargo (70: cargo).
    pub ship_type: u8,
    pub dimensions: Dimensions,
    pub start: Motion,
    /// The encounter the start was placed for, if it was.
    pub encounter: Option<Encounter>,
    /// In time order.
    pub changes: Vec<Change>,
    /// Rate of turn of a course change \[rad/s\], > 0 (the scenario allows 1–720 °/min: a
    /// slower turn would make every query integrate hours of arc).
    pub turn_rate_radps: f64,
    /// Acceleration of a speed change \[m/s²\], > 0.
    pub speed_change_mps2: f64,
    /// From this time on the target transmits nothing (a lost target).
    pub silent_from_s: Option<f64>,
}

/// The own ship at the start, as an encounter is placed against.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OwnStart {
    /// CG position.
    pub position: GeoPoint,
    pub heading_rad: f64,
    /// Velocity over ground \[m/s\]: through the water plus current (and leeway).
    pub ground_north_mps: f64,
    pub ground_east_mps: f64,
}

/// Why an encounter cannot be placed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlacementError {
    #[error(
        "the target's velocity over ground equals the own ship's at the start (relative speed {0:.3} m/s): there is no closest approach"
    )]
    NoRelativeMotion(f64),
    #[error(
        "at the CPA the target would be dead ahead or astern of the own ship, on neither side: alter course_deg a little"
    )]
    NoSide,
    #[error("{0}")]
    Geodesy(#[from] RhumbError),
}

/// The target's start for encounter `e` against the own ship's start `own`
/// (see the module doc for the geometry and the meaning of the side).
pub fn place(own: &OwnStart, e: &Encounter) -> Result<Motion, PlacementError> {
    let (tn, te) = ne_from_course_speed(e.course_rad, e.speed_mps);
    let (wn, we) = (tn - own.ground_north_mps, te - own.ground_east_mps);
    let w = wn.hypot(we);
    if w < MIN_RELATIVE_SPEED_MPS {
        return Err(PlacementError::NoRelativeMotion(w));
    }
    let (own_course, own_speed) = course_speed_from_ne(own.ground_north_mps, own.ground_east_mps);
    let own_at_cpa = rhumb_direct(&ELL, &own.position, own_course, own_speed * e.tcpa_s)?;
    // w turned 90° clockwise, and the own ship's starboard beam.
    let normal = (-we / w, wn / w);
    let beam = (-own.heading_rad.sin(), own.heading_rad.cos());
    let on_starboard = normal.0 * beam.0 + normal.1 * beam.1;
    let sign = match e.side {
        _ if e.cpa_m == 0.0 => 1.0,
        _ if on_starboard.abs() < 1e-9 => return Err(PlacementError::NoSide),
        Some(Side::Starboard) | None => on_starboard.signum(),
        Some(Side::Port) => -on_starboard.signum(),
    };
    let offset = Vector3::new(sign * normal.0 * e.cpa_m, sign * normal.1 * e.cpa_m, 0.0);
    let at_cpa = offset_ned(&ELL, &own_at_cpa, &offset);
    let at_cpa = GeoPoint::new(at_cpa.lat_rad, at_cpa.lon_rad, 0.0);
    let start = rhumb_direct(&ELL, &at_cpa, e.course_rad, -e.speed_mps * e.tcpa_s)?;
    Ok(Motion { position: start, course_rad: e.course_rad, speed_mps: e.speed_mps })
}

/// A target's kinematic state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetState {
    pub time_s: f64,
    /// The AIS reference point, height 0.
    pub position: GeoPoint,
    /// Course over ground = true heading \[rad\], `[0, 2π)`.
    pub course_rad: f64,
    /// Speed over ground \[m/s\].
    pub speed_mps: f64,
    /// \[rad/s\], + to starboard.
    pub rate_of_turn_radps: f64,
}

/// A piece of the track with constant rate of turn and acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    start_s: f64,
    /// `INFINITY` for the last.
    end_s: f64,
    position: GeoPoint,
    course_rad: f64,
    speed_mps: f64,
    rate_radps: f64,
    accel_mps2: f64,
}

impl Segment {
    fn advance(&self, dt_s: f64) -> Result<GeoPoint, RhumbError> {
        let (c0, v0, r, a) = (self.course_rad, self.speed_mps, self.rate_radps, self.accel_mps2);
        if dt_s <= 0.0 {
            return Ok(self.position);
        }
        if r == 0.0 {
            return rhumb_direct(&ELL, &self.position, c0, v0 * dt_s + 0.5 * a * dt_s * dt_s);
        }
        let n = (dt_s / MAX_TURN_STEP_S).ceil().max(1.0);
        let h = dt_s / n;
        let half = 0.5 * r * h;
        // Chord of an arc turned by r·h over a path of v·h: v·h·sin(r·h/2)/(r·h/2).
        let chord_factor = half.sin() / half;
        let mut p = self.position;
        for k in 0..n as u64 {
            let mid = (k as f64 + 0.5) * h;
            p = rhumb_direct(&ELL, &p, c0 + r * mid, (v0 + a * mid) * h * chord_factor)?;
        }
        Ok(p)
    }
}

/// One piece of the reporting schedule: from `start_s` on, one report per `interval_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    start_s: f64,
    end_s: f64,
    interval_s: f64,
}

/// SOG in the 0.1 kn steps AIS reports it (0…1022).
pub fn sog_tenths_kn(speed_mps: f64) -> u16 {
    (speed_mps / KNOT_MPS * 10.0).round().clamp(0.0, 1022.0) as u16
}

/// The nominal interval \[s\] between position reports of a ship under way:
/// class A after ITU-R M.1371-5 Annex 1 Table 1 (0–14 kn 10 s, changing
/// course 3⅓ s; 14–23 kn 6 s, changing course 2 s; above 23 kn 2 s), class B
/// "CS" after IEC 62287-1 (2 kn or less 3 min, above 30 s). The speed is the
/// reported SOG (`sog_tenths_kn`; 14.0 kn is in the lower band).
pub fn report_interval_s(class: AisClass, sog_tenths_kn: u16, changing_course: bool) -> f64 {
    match class {
        AisClass::A if sog_tenths_kn <= 140 => {
            if changing_course {
                10.0 / 3.0
            } else {
                10.0
            }
        }
        AisClass::A if sog_tenths_kn <= 230 => {
            if changing_course {
                2.0
            } else {
                6.0
            }
        }
        AisClass::A => 2.0,
        AisClass::B if sog_tenths_kn <= 20 => 180.0,
        AisClass::B => 30.0,
    }
}

/// The true speeds \[m/s\] where the reported SOG moves into the next band.
fn band_edges_mps(class: AisClass) -> &'static [f64] {
    const A: [f64; 2] = [14.05 * KNOT_MPS, 23.05 * KNOT_MPS];
    const B: [f64; 1] = [2.05 * KNOT_MPS];
    match class {
        AisClass::A => &A,
        AisClass::B => &B,
    }
}

/// A target's track over time and its reporting schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    segments: Vec<Segment>,
    pieces: Vec<Piece>,
}

impl Track {
    /// The track of `target` from its start through its changes.
    pub fn new(target: &Target) -> Result<Track, RhumbError> {
        let segments = segments(target)?;
        let pieces = pieces(&segments, target.class);
        Ok(Track { segments, pieces })
    }

    fn segment(&self, t_s: f64) -> &Segment {
        let i = self.segments.partition_point(|s| s.start_s <= t_s).saturating_sub(1);
        &self.segments[i.min(self.segments.len() - 1)]
    }

    /// The state at `t_s` (times before 0 give the start).
    pub fn at(&self, t_s: f64) -> Result<TargetState, RhumbError> {
        let t = t_s.max(0.0);
        let s = self.segment(t);
        let dt = t - s.start_s;
        Ok(TargetState {
            time_s: t,
            position: s.advance(dt)?,
            course_rad: wrap_2pi(s.course_rad + s.rate_radps * dt),
            speed_mps: (s.speed_mps + s.accel_mps2 * dt).max(0.0),
            rate_of_turn_radps: s.rate_radps,
        })
    }

    /// The first time ≥ `last_s` + the interval in force then: the next
    /// position report after one at `last_s`. A shorter interval that comes
    /// into force before the current one runs out applies from that moment.
    pub fn next_report_s(&self, last_s: f64) -> f64 {
        let first = self.pieces.partition_point(|p| p.start_s <= last_s).saturating_sub(1);
        for p in &self.pieces[first..] {
            let due = p.start_s.max(last_s + p.interval_s);
            if due < p.end_s {
                return due;
            }
        }
        // Unreachable: the last piece is open-ended.
        last_s + self.pieces.last().map_or(10.0, |p| p.interval_s)
    }
}

fn segments(target: &Target) -> Result<Vec<Segment>, RhumbError> {
    let mut out = Vec::new();
    let (mut t, mut p, mut c, mut v) = (0.0, target.start.position, target.start.course_rad, target.start.speed_mps);
    // The turn and the speed ramp in progress: rate, what is left of them, where they end.
    let (mut rate, mut turn_left, mut course_goal) = (0.0_f64, 0.0_f64, c);
    let (mut accel, mut speed_left, mut speed_goal) = (0.0_f64, 0.0_f64, v);
    let mut changes = target.changes.iter().peekable();
    loop {
        let turn_end = if rate != 0.0 { t + turn_left / rate.abs() } else { f64::INFINITY };
        let ramp_end = if accel != 0.0 { t + speed_left / accel.abs() } else { f64::INFINITY };
        let next_change = changes.peek().map_or(f64::INFINITY, |ch| ch.at_s.max(t));
        let t_next = turn_end.min(ramp_end).min(next_change);
        let seg = Segment {
            start_s: t,
            end_s: t_next,
            position: p,
            course_rad: c,
            speed_mps: v,
            rate_radps: rate,
            accel_mps2: accel,
        };
        if t_next.is_infinite() {
            out.push(seg);
            return Ok(out);
        }
        let dt = t_next - t;
        if dt > 0.0 {
            out.push(seg);
            p = seg.advance(dt)?;
            c = wrap_2pi(c + rate * dt);
            v += accel * dt;
            turn_left -= rate.abs() * dt;
            speed_left -= accel.abs() * dt;
        }
        t = t_next;
        if rate != 0.0 && turn_end <= t {
            (rate, c) = (0.0, course_goal);
        }
        if accel != 0.0 && ramp_end <= t {
            (accel, v) = (0.0, speed_goal);
        }
        while let Some(ch) = changes.next_if(|ch| ch.at_s <= t) {
            if let Some(goal) = ch.course_rad {
                // ssa(π) = +π: a reversal turns to starboard.
                let d = ssa(goal - c);
                (rate, turn_left, course_goal) = (d.signum() * target.turn_rate_radps, d.abs(), goal);
                if d == 0.0 {
                    rate = 0.0;
                }
            }
            if let Some(goal) = ch.speed_mps {
                let d = goal - v;
                (accel, speed_left, speed_goal) = (d.signum() * target.speed_change_mps2, d.abs(), goal);
                if d == 0.0 {
                    accel = 0.0;
                }
            }
        }
    }
}

fn pieces(segments: &[Segment], class: AisClass) -> Vec<Piece> {
    let mut out: Vec<Piece> = Vec::new();
    for s in segments {
        let mut cuts = vec![s.start_s];
        if s.accel_mps2 != 0.0 {
            for edge in band_edges_mps(class) {
                let t = s.start_s + (edge - s.speed_mps) / s.accel_mps2;
                if t > s.start_s && t < s.end_s {
                    cuts.push(t);
                }
            }
            cuts.sort_by(f64::total_cmp);
        }
        cuts.push(s.end_s);
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            // The speed in the middle of the piece (the start of the open-ended last one, where it is constant).
            let mid = if b.is_finite() { 0.5 * (a + b) } else { a };
            let speed = s.speed_mps + s.accel_mps2 * (mid - s.start_s);
            let interval_s = report_interval_s(class, sog_tenths_kn(speed), s.rate_radps != 0.0);
            match out.last_mut() {
                Some(last) if last.interval_s == interval_s => last.end_s = b,
                _ => out.push(Piece { start_s: a, end_s: b, interval_s }),
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use usv_navmath::geodetic::ned_between;
    use usv_navmath::rhumb::rhumb_inverse;

    const D: f64 = std::f64::consts::PI / 180.0;

    fn target(start: Motion, changes: Vec<Change>, class: AisClass) -> Target {
        Target {
            mmsi: 272_000_001,
            name: "TEST".into(),
            call_sign: String::new(),
            class,
            ship_type: 70,
            dimensions: Dimensions::default(),
            start,
            encounter: None,
            changes,
            turn_rate_radps: 30.0 * D / 60.0,
            speed_change_mps2: KNOT_MPS / 60.0,
            silent_from_s: None,
        }
    }

    fn own(heading_deg: f64, speed_kn: f64, current: (f64, f64)) -> OwnStart {
        let (n, e) = ne_from_course_speed(heading_deg * D, speed_kn * KNOT_MPS);
        OwnStart {
            position: GeoPoint::from_degrees(46.3, 30.9, 0.0),
            heading_rad: heading_deg * D,
            ground_north_mps: n + current.0,
            ground_east_mps: e + current.1,
        }
    }

    /// The CPA of the two rhumb-line tracks by golden-section search on the
    /// exact distance (ECEF): (time, distance, relative bearing of the target
    /// from the own heading at that time, degrees).
    fn exact_cpa(o: &OwnStart, t: &Motion, horizon_s: f64) -> (f64, f64, f64) {
        let (oc, os) = course_speed_from_ne(o.ground_north_mps, o.ground_east_mps);
        let rel = |s: f64| {
            let a = rhumb_direct(&ELL, &o.position, oc, os * s).unwrap_or(o.position);
            let b = rhumb_direct(&ELL, &t.position, t.course_rad, t.speed_mps * s).unwrap_or(t.position);
            ned_between(&ELL, &a, &b)
        };
        let dist = |s: f64| rel(s).xy().norm();
        // Coarse scan, then golden section around the best sample.
        let best = (0..=2000).map(|k| k as f64 * horizon_s / 2000.0).min_by(|a, b| dist(*a).total_cmp(&dist(*b)));
        let c = best.unwrap_or(0.0);
        let (mut lo, mut hi) = ((c - horizon_s / 2000.0).max(0.0), c + horizon_s / 2000.0);
        let g = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..100 {
            let (m1, m2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if dist(m1) < dist(m2) { hi = m2 } else { lo = m1 }
        }
        let s = 0.5 * (lo + hi);
        let r = rel(s);
        (s, r.xy().norm(), wrap_2pi(r.y.atan2(r.x) - o.heading_rad) / D)
    }

    #[test]
    fn encounters_are_placed_at_the_asked_cpa_on_the_asked_side() {
        // (own heading, own speed kn, current north/east m/s, target course, speed kn, tcpa s, cpa m, side)
        let cases = [
            // Crossing from starboard, passing ahead (port side) and astern (starboard side).
            (0.0, 12.0, (0.0, 0.0), 270.0, 12.0, 900.0, 500.0, Side::Port),
            (0.0, 12.0, (0.0, 0.0), 270.0, 12.0, 900.0, 500.0, Side::Starboard),
            // Head-on, port to port; overtaking, the overtaker on her starboard side.
            (225.0, 12.0, (0.0, 0.0), 45.0, 14.0, 1200.0, 926.0, Side::Port),
            (90.0, 10.0, (0.0, 0.0), 90.0, 18.0, 600.0, 300.0, Side::Starboard),
            // In a current (COG ≠ heading), long TCPA, high latitude course.
            (350.0, 12.0, (0.3, 0.6), 120.0, 20.0, 3600.0, 1852.0, Side::Starboard),
            // Collision course.
            (10.0, 12.0, (0.0, 0.0), 300.0, 15.0, 720.0, 0.0, Side::Port),
        ];
        for (h, v, cur, tc, tv, tcpa, cpa, side) in cases {
            let o = own(h, v, cur);
            let e =
                Encounter { tcpa_s: tcpa, cpa_m: cpa, side: Some(side), course_rad: tc * D, speed_mps: tv * KNOT_MPS };
            let m = place(&o, &e).unwrap_or_else(|e| panic!("{e}"));
            let (t, d, bearing) = exact_cpa(&o, &m, 2.0 * tcpa);
            // Exact in the tangent plane at the CPA; on the ellipsoid the
            // target's course there is turned by the meridians' convergence
            // between the ships: 0.02 s at 1 nm and 1 h.
            println!("{h} {tc} {side:?}: TCPA {:+.4} s, CPA {:+.5} m off", t - tcpa, d - cpa);
            assert!((t - tcpa).abs() < 0.03, "{h} {tc}: tcpa {t} vs {tcpa}");
            assert!((d - cpa).abs() < 0.01, "{h} {tc}: cpa {d} vs {cpa}");
            if cpa > 0.0 {
                let starboard = bearing > 0.0 && bearing < 180.0;
                assert_eq!(starboard, side == Side::Starboard, "{h} {tc} {side:?}: bearing {bearing}");
            }
        }
        // Crossing from starboard: `port` is the bow crossing (target ahead of the beam at the CPA).
        let o = own(0.0, 12.0, (0.0, 0.0));
        let e = |side| Encounter {
            tcpa_s: 900.0,
            cpa_m: 500.0,
            side: Some(side),
            course_rad: 270.0 * D,
            speed_mps: 12.0 * KNOT_MPS,
        };
        let ahead = |side| {
            let m = place(&o, &e(side)).unwrap_or_else(|e| panic!("{e}"));
            let b = exact_cpa(&o, &m, 1800.0).2;
            !(90.0..270.0).contains(&b)
        };
        assert!(ahead(Side::Port) && !ahead(Side::Starboard));
    }

    #[test]
    fn impossible_encounters_are_refused() {
        // Own ship 12 kn north. The same velocity: no relative motion.
        let o = own(0.0, 12.0, (0.0, 0.0));
        let same = Encounter {
            tcpa_s: 600.0,
            cpa_m: 500.0,
            side: Some(Side::Port),
            course_rad: 0.0,
            speed_mps: 12.0 * KNOT_MPS,
        };
        assert!(matches!(place(&o, &same), Err(PlacementError::NoRelativeMotion(_))));
        // 12√2 kn on 045: relative motion due east, straight across her bow; the CPA is dead ahead.
        let across = Encounter { course_rad: 45.0 * D, speed_mps: 12.0 * 2f64.sqrt() * KNOT_MPS, ..same };
        assert!(matches!(place(&o, &across), Err(PlacementError::NoSide)));
        // On a collision course there is no side to choose: accepted.
        assert!(place(&o, &Encounter { cpa_m: 0.0, side: None, ..across }).is_ok());
        // A stopped target: relative motion along her track, a side exists.
        assert!(place(&o, &Encounter { speed_mps: 0.0, ..same }).is_ok());
    }

    #[test]
    fn a_course_change_is_a_circular_arc_at_the_turn_rate() {
        // 12 kn north, at 60 s a turn to 090 at 30°/min: 180 s, radius v/r.
        let start =
            Motion { position: GeoPoint::from_degrees(46.3, 30.9, 0.0), course_rad: 0.0, speed_mps: 12.0 * KNOT_MPS };
        let t = target(start, vec![Change { at_s: 60.0, course_rad: Some(90.0 * D), speed_mps: None }], AisClass::A);
        let track = Track::new(&t).unwrap_or_else(|e| panic!("{e}"));
        let v = 12.0 * KNOT_MPS;
        let radius = v / (0.5 * D);
        let at = |s: f64| track.at(s).unwrap_or_else(|e| panic!("{e}"));
        let turn_start = at(60.0).position;
        assert!((rhumb_inverse(&ELL, &start.position, &turn_start).distance_m - 60.0 * v).abs() < 1e-6);
        // In the tangent plane at the turn's start (flat to d²·tan φ/2R: 4 cm at 1 km).
        for (s, course, north, east) in [
            (60.0, 0.0, 0.0, 0.0),
            (105.0, 22.5, radius * 22.5f64.to_radians().sin(), radius * (1.0 - 22.5f64.to_radians().cos())),
            (150.0, 45.0, radius * 45f64.to_radians().sin(), radius * (1.0 - 45f64.to_radians().cos())),
            (240.0, 90.0, radius, radius),
        ] {
            let st = at(s);
            let d = ned_between(&ELL, &turn_start, &st.position);
            assert!((d.x - north).abs() < 0.06 && (d.y - east).abs() < 0.06, "t = {s}: {d:?} vs {north}, {east}");
            assert!((st.course_rad / D - course).abs() < 1e-9, "t = {s}: {}", st.course_rad / D);
        }
        // Then along the parallel: the rhumb line east from the turn's end.
        let end = at(240.0).position;
        let leg = rhumb_inverse(&ELL, &end, &at(300.0).position);
        assert!((leg.distance_m - 60.0 * v).abs() < 1e-6 && (leg.course_rad / D - 90.0).abs() < 1e-9, "{leg:?}");
        assert_eq!(at(100.0).rate_of_turn_radps, 0.5 * D);
        assert_eq!(at(240.0).rate_of_turn_radps, 0.0);
        // A reversal goes to starboard; a later change overrides one in progress.
        let rev = target(start, vec![Change { at_s: 0.0, course_rad: Some(180.0 * D), speed_mps: None }], AisClass::A);
        let rev = Track::new(&rev).unwrap_or_else(|e| panic!("{e}"));
        assert!(rev.at(10.0).map(|s| s.course_rad / D).is_ok_and(|c| (c - 5.0).abs() < 1e-9));
        let over = target(
            start,
            vec![
                Change { at_s: 0.0, course_rad: Some(90.0 * D), speed_mps: None },
                Change { at_s: 20.0, course_rad: Some(350.0 * D), speed_mps: None },
            ],
            AisClass::A,
        );
        let over = Track::new(&over).unwrap_or_else(|e| panic!("{e}"));
        // 10° to starboard by 20 s, then back to port: 20° at 0.5°/s = 40 s.
        for (s, c) in [(20.0, 10.0), (40.0, 0.0), (60.0, 350.0), (100.0, 350.0)] {
            let got = over.at(s).map(|x| x.course_rad / D).unwrap_or(f64::NAN);
            assert!(ssa((got - c) * D).abs() < 1e-9, "t = {s}: {got} vs {c}");
        }
    }

    #[test]
    fn a_speed_change_ramps_along_the_same_rhumb_line() {
        // 10 kn east, at 0 s to 16 kn at 1 kn/min: 6 min; distance (10 + 16)/2 kn × 6 min.
        let start = Motion {
            position: GeoPoint::from_degrees(46.3, 30.9, 0.0),
            course_rad: 90.0 * D,
            speed_mps: 10.0 * KNOT_MPS,
        };
        let t =
            target(start, vec![Change { at_s: 0.0, course_rad: None, speed_mps: Some(16.0 * KNOT_MPS) }], AisClass::A);
        let track = Track::new(&t).unwrap_or_else(|e| panic!("{e}"));
        let s = track.at(360.0).unwrap_or_else(|e| panic!("{e}"));
        assert!((s.speed_mps / KNOT_MPS - 16.0).abs() < 1e-12);
        let leg = rhumb_inverse(&ELL, &start.position, &s.position);
        assert!((leg.distance_m - 13.0 * KNOT_MPS * 360.0).abs() < 1e-6, "{}", leg.distance_m);
        assert!((leg.course_rad / D - 90.0).abs() < 1e-9);
        assert!((track.at(720.0).map(|s| s.speed_mps).unwrap_or(0.0) / KNOT_MPS - 16.0).abs() < 1e-12);
    }

    #[test]
    fn the_reporting_interval_follows_the_tables() {
        use AisClass::{A, B};
        for (class, sog, turning, interval) in [
            (A, 0, false, 10.0),
            (A, 140, false, 10.0),
            (A, 140, true, 10.0 / 3.0),
            (A, 141, false, 6.0),
            (A, 230, false, 6.0),
            (A, 230, true, 2.0),
            (A, 231, false, 2.0),
            (A, 231, true, 2.0),
            (B, 20, false, 180.0),
            (B, 21, false, 30.0),
            (B, 21, true, 30.0),
        ] {
            assert_eq!(report_interval_s(class, sog, turning), interval, "{class:?} {sog} {turning}");
        }
        assert_eq!(sog_tenths_kn(14.04 * KNOT_MPS), 140);
        assert_eq!(sog_tenths_kn(14.06 * KNOT_MPS), 141);
        assert_eq!(sog_tenths_kn(500.0), 1022);
    }

    #[test]
    fn a_shorter_interval_applies_at_once_and_a_longer_one_after_the_report() {
        // 12 kn, turning 21° from 35 s to 35 + 21/0.5 = 77 s; accelerating 12 → 20 kn from 300 s at 1 kn/min.
        let start =
            Motion { position: GeoPoint::from_degrees(46.3, 30.9, 0.0), course_rad: 0.0, speed_mps: 12.0 * KNOT_MPS };
        let t = target(
            start,
            vec![
                Change { at_s: 35.0, course_rad: Some(21.0 * D), speed_mps: None },
                Change { at_s: 300.0, course_rad: None, speed_mps: Some(20.0 * KNOT_MPS) },
            ],
            AisClass::A,
        );
        let track = Track::new(&t).unwrap_or_else(|e| panic!("{e}"));
        let mut times = vec![0.0];
        while let Some(&last) = times.last() {
            if last > 500.0 {
                break;
            }
            times.push(track.next_report_s(last));
        }
        let near = |a: f64, b: f64| (a - b).abs() < 1e-9;
        // 0, 10, 20, 30; the turn begins at 35 (before 40): a report then, every 3⅓ s in it.
        assert!(near(times[1], 10.0) && near(times[3], 30.0) && near(times[4], 35.0), "{times:?}");
        let in_turn: Vec<f64> = times.iter().copied().filter(|&x| (35.0..77.0).contains(&x)).collect();
        assert_eq!(in_turn.len(), 13, "{in_turn:?}");
        assert!(in_turn.windows(2).all(|w| near(w[1] - w[0], 10.0 / 3.0)));
        // After the turn: 10 s after the last report in it, not at once.
        let after = times.iter().copied().find(|&x| x >= 77.0).unwrap_or(f64::NAN);
        assert!(near(after, in_turn[12] + 10.0), "{after} after {}", in_turn[12]);
        // The reported SOG reaches 14.1 kn (true 14.05 kn) 2.05 min after 300 s: 6 s from then.
        let fast = 300.0 + 2.05 * 60.0;
        let k = times.iter().position(|&x| x >= fast).unwrap_or(0);
        let (before, first, second) = (times[k - 1], times[k], times[k + 1]);
        assert!(before + 10.0 >= fast, "{before}: the slow interval ran up to the band edge");
        assert!(near(first, fast.max(before + 6.0)), "{before} → {first}");
        assert!(near(second - first, 6.0), "{first} → {second}");
    }
}
