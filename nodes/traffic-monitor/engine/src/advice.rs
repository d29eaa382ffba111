//! Decision support for a dangerous target: the smallest course alteration
//! to starboard, and separately to port, and the smallest speed reduction,
//! that open its CPA to the goal (D_min + `advice.margin_m`). A proposal for
//! the shore operator; nothing here steers.
//!
//! Assumptions, the same for every option:
//! - the manoeuvre starts now, from the own ship's present course and speed
//!   over ground (a turn in progress is not modelled);
//! - the target keeps its course and speed;
//! - the CPA is the least distance over the whole future (t ≥ 0), so a
//!   manoeuvre that only postpones the approach does not count.
//!
//! **Course.** The turn is seed 003's two-phase turn ([`planner_engine::turn`]:
//! rudder β until the counter-rudder, −β until the rate of turn is zero;
//! `TurnModel::solve`, `integrate_track`) for the rudder and model of
//! `advice.turning`, at the own ship's speed (aω ∝ V, T ∝ 1/V as the planner
//! scales it, so the track of the turn is the same at any speed and only its
//! time scales: the tracks are integrated once, at the reference speed, for
//! every whole degree). No speed loss in the turn (small alterations). The
//! own ship follows the integrated track (samples every 2° of heading, the
//! counter-rudder moment and the end of the turn: the end point is the
//! turn's advance and transfer, reached after its duration τ), then holds
//! the new course. The alteration is searched in 1° steps from 1° to
//! `advice.max_alteration_rad` and refined by bisection inside the first
//! step that opens the CPA to the goal (to 1/256°); the proposal is the
//! upper end of that last bracket, which is known to open it.
//!
//! **Speed.** A first-order speed change to the new speed v1 with the time
//! constant T = `advice.speed_time_constant_s`, no change of course:
//! v(t) = v1 + (v0 − v1)·e^(−t/T), distance run v1·t + (v0 − v1)·T·(1 − e^(−t/T)).
//! Searched in steps of 2 % of the present speed down to a stop, refined by
//! bisection; "none" when even stopping does not open the CPA (head-on: the
//! target runs into a stopped ship just the same).
//!
//! Each proposal lists the other targets it would bring within D_min inside
//! T_min (`conflicts`): the operator chooses.

use crate::cpa::{Cpa, OwnPath, path_cpa};
use nalgebra::Vector2;
use planner_engine::turn::{ArcSpeed, TurnModel, integrate_track};
use usv_msgs::builtin_interfaces::Time;

/// Below this speed the own ship is not steered by a turning model (it has
/// no steerage way) \[m/s\] (≈ 1 kn).
pub const MIN_STEERING_SPEED_MPS: f64 = 0.5;
/// Heading step of the samples along an integrated turn \[rad\]: the chord
/// of a 2° arc is within R·1.5e-4 of the arc (0.15 m at R = 1 km).
const TURN_SAMPLE_STEP_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;
/// Bisection steps inside the 1° bracket (1°/256) and the 2 % speed bracket.
const REFINE_STEPS: usize = 8;
/// Speed steps from the present speed to a stop.
const SPEED_STEPS: usize = 50;

/// A course alteration and what it gives.
#[derive(Debug, Clone, PartialEq)]
pub struct CourseAlteration {
    /// Signed alteration \[rad\], positive to starboard.
    pub alteration_rad: f64,
    /// Course to steer after the turn \[rad\], [0, 2π).
    pub new_course_rad: f64,
    /// Rudder the turning model is for \[rad\] (unsigned).
    pub rudder_rad: f64,
    /// Duration of the turn τ, from rudder over to steady on the new course \[s\].
    pub turn_time_s: f64,
    /// End of the turn from the own ship's position now: along the present
    /// course (advance) and across it, to the side of the turn (transfer) \[m\].
    pub advance_m: f64,
    pub transfer_m: f64,
    /// The CPA of the dangerous target with this manoeuvre.
    pub cpa: Cpa,
    /// Other targets this manoeuvre brings within D_min inside T_min (MMSI).
    pub conflicts: Vec<u32>,
}

/// A speed reduction and what it gives.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedReduction {
    /// New speed to order \[m/s\] (0: stop).
    pub new_speed_mps: f64,
    /// Time constant of the speed change it assumes \[s\].
    pub time_constant_s: f64,
    pub cpa: Cpa,
    pub conflicts: Vec<u32>,
}

/// The proposals for one dangerous target.
#[derive(Debug, Clone, PartialEq)]
pub struct Advice {
    pub stamp: Time,
    pub mmsi: u32,
    pub name: String,
    /// The own ship's course and speed over ground the proposals start from.
    pub own_course_rad: f64,
    pub own_speed_mps: f64,
    /// The CPA standing on (over t ≥ 0).
    pub present: Cpa,
    /// The distance the proposals open the CPA to \[m\].
    pub goal_m: f64,
    /// False when standing on already passes at the goal distance or more
    /// (the alarm is held by its hysteresis): no manoeuvre is proposed.
    pub manoeuvre_needed: bool,
    /// `None`: no alteration up to `advice.max_alteration_rad` opens the CPA
    /// to the goal (or the own ship is too slow to steer).
    pub starboard: Option<CourseAlteration>,
    pub port: Option<CourseAlteration>,
    /// `None`: not even stopping opens the CPA to the goal.
    pub speed: Option<SpeedReduction>,
    /// For people: the options in degrees, knots, nautical miles, minutes.
    pub text: String,
}

/// The track of one turn at the reference speed: (t, x along the old
/// course, y to starboard) with t = 0 at rudder over and the last sample at
/// the end of the turn.
#[derive(Debug, Clone, PartialEq)]
struct TurnShape {
    alteration_rad: f64,
    samples: Vec<(f64, f64, f64)>,
}

/// The turning model and the turns for every whole degree, both sides.
#[derive(Debug, Clone)]
pub(crate) struct Turns {
    model: TurnModel,
    rudder_rad: f64,
    reference_speed_mps: f64,
    starboard: Vec<TurnShape>,
    port: Vec<TurnShape>,
}

impl Turns {
    pub fn new(model: TurnModel, rudder_rad: f64, reference_speed_mps: f64, max_alteration_rad: f64) -> Turns {
        let n = max_alteration_rad.to_degrees().floor().max(1.0) as usize;
        let mut t = Turns { model, rudder_rad, reference_speed_mps, starboard: Vec::new(), port: Vec::new() };
        for k in 1..=n {
            let a = (k as f64).to_radians();
            if let (Some(s), Some(p)) = (t.shape(a), t.shape(-a)) {
                t.starboard.push(s);
                t.port.push(p);
            }
        }
        t
    }

    fn shape(&self, alteration_rad: f64) -> Option<TurnShape> {
        let turn = self.model.solve(alteration_rad).ok()?;
        let track = integrate_track(
            &turn,
            &ArcSpeed::constant(self.reference_speed_mps),
            TURN_SAMPLE_STEP_RAD,
            self.rudder_rad,
        )
        .ok()?;
        Some(TurnShape { alteration_rad, samples: track.samples.iter().map(|s| (s.t_s, s.x_m, s.y_m)).collect() })
    }

    /// The own ship's path for `shape` from course `course_rad` at `speed_mps`.
    fn path(&self, shape: &TurnShape, course_rad: f64, speed_mps: f64) -> OwnPath {
        let k = self.reference_speed_mps / speed_mps;
        let (s, c) = course_rad.sin_cos();
        let ahead = Vector2::new(c, s);
        let starboard = Vector2::new(-s, c);
        let samples = shape.samples.iter().map(|&(t, x, y)| (t * k, ahead * x + starboard * y)).collect();
        let (s1, c1) = (course_rad + shape.alteration_rad).sin_cos();
        OwnPath { samples, velocity_after: Vector2::new(c1, s1) * speed_mps }
    }

    fn alteration(
        &self,
        shape: &TurnShape,
        sit: &Situation,
        cpa: Cpa,
        conflicts: impl Fn(&OwnPath) -> Vec<u32>,
    ) -> CourseAlteration {
        let path = self.path(shape, sit.course_rad, sit.speed_mps);
        let &(t_end, x, y) = shape.samples.last().unwrap_or(&(0.0, 0.0, 0.0));
        CourseAlteration {
            alteration_rad: shape.alteration_rad,
            new_course_rad: usv_navmath::angle::wrap_2pi(sit.course_rad + shape.alteration_rad),
            rudder_rad: self.rudder_rad,
            turn_time_s: t_end * self.reference_speed_mps / sit.speed_mps,
            advance_m: x,
            transfer_m: y.abs(),
            cpa,
            conflicts: conflicts(&path),
        }
    }
}

/// One target as the advice sees it: position relative to the own ship now
/// and velocity, in the own ship's NED plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Other {
    pub mmsi: u32,
    pub r: Vector2<f64>,
    pub v: Vector2<f64>,
}

pub(crate) struct Situation<'a> {
    pub course_rad: f64,
    pub speed_mps: f64,
    pub target: Other,
    /// Every other target with a relative position.
    pub others: &'a [Other],
    pub cpa_limit_m: f64,
    pub tcpa_limit_s: f64,
    pub goal_m: f64,
    pub speed_time_constant_s: f64,
}

impl Situation<'_> {
    fn cpa(&self, path: &OwnPath) -> Cpa {
        path_cpa(path, self.target.r, self.target.v)
    }

    fn conflicts(&self, path: &OwnPath) -> Vec<u32> {
        self.others
            .iter()
            .filter(|o| o.mmsi != self.target.mmsi)
            .filter(|o| {
                let c = path_cpa(path, o.r, o.v);
                c.distance_m < self.cpa_limit_m && c.time_s.is_some_and(|t| (0.0..self.tcpa_limit_s).contains(&t))
            })
            .map(|o| o.mmsi)
            .collect()
    }

    fn velocity(&self, speed_mps: f64) -> Vector2<f64> {
        let (s, c) = self.course_rad.sin_cos();
        Vector2::new(c, s) * speed_mps
    }

    /// Own path for a first-order speed change to `v1`.
    pub fn speed_path(&self, v1: f64) -> OwnPath {
        speed_path(self.course_rad, self.speed_mps, v1, self.speed_time_constant_s)
    }
}

/// The own ship's path for a first-order speed change from `v0` to `v1` on
/// course `course_rad` with time constant `t_s` (0: at once).
pub fn speed_path(course_rad: f64, v0: f64, v1: f64, t_s: f64) -> OwnPath {
    let (s, c) = course_rad.sin_cos();
    let ahead = Vector2::new(c, s);
    if t_s <= 0.0 {
        return OwnPath::straight(ahead * v1);
    }
    // Samples every T/8 for 6 T; after that the speed is within e^−6 = 0.25 %
    // of the difference from v1 and the rest is straight on at v1.
    let samples = (0..=48)
        .map(|k| {
            let t = k as f64 * t_s / 8.0;
            let run = v1 * t + (v0 - v1) * t_s * (-(-t / t_s).exp_m1());
            (t, ahead * run)
        })
        .collect();
    OwnPath { samples, velocity_after: ahead * v1 }
}

pub(crate) fn advise(turns: &Turns, sit: &Situation, stamp: Time, name: &str) -> Advice {
    let present = sit.cpa(&OwnPath::straight(sit.velocity(sit.speed_mps)));
    let needed = present.distance_m < sit.goal_m;
    let mut advice = Advice {
        stamp,
        mmsi: sit.target.mmsi,
        name: name.to_owned(),
        own_course_rad: sit.course_rad,
        own_speed_mps: sit.speed_mps,
        present,
        goal_m: sit.goal_m,
        manoeuvre_needed: needed,
        starboard: None,
        port: None,
        speed: None,
        text: String::new(),
    };
    if needed {
        if sit.speed_mps >= MIN_STEERING_SPEED_MPS {
            advice.starboard = smallest_alteration(turns, sit, 1.0);
            advice.port = smallest_alteration(turns, sit, -1.0);
        }
        advice.speed = smallest_reduction(sit);
    }
    advice.text = describe(&advice, sit.speed_mps >= MIN_STEERING_SPEED_MPS);
    advice
}

fn smallest_alteration(turns: &Turns, sit: &Situation, side: f64) -> Option<CourseAlteration> {
    let shapes = if side > 0.0 { &turns.starboard } else { &turns.port };
    let opens = |shape: &TurnShape| {
        let c = sit.cpa(&turns.path(shape, sit.course_rad, sit.speed_mps));
        (c.distance_m >= sit.goal_m, c)
    };
    let (k, first) = shapes.iter().enumerate().find(|(_, s)| opens(s).0)?;
    // Bisection between the last alteration that does not open the CPA
    // (standing on, for the first degree) and the first that does.
    let mut lo = if k == 0 { 0.0 } else { shapes[k - 1].alteration_rad.abs() };
    let mut hi_shape = first.clone();
    let mut hi_cpa = opens(first).1;
    for _ in 0..REFINE_STEPS {
        let mid = 0.5 * (lo + hi_shape.alteration_rad.abs());
        let Some(shape) = turns.shape(side * mid) else { break };
        match opens(&shape) {
            (true, c) => {
                hi_shape = shape;
                hi_cpa = c;
            }
            (false, _) => lo = mid,
        }
    }
    Some(turns.alteration(&hi_shape, sit, hi_cpa, |p| sit.conflicts(p)))
}

fn smallest_reduction(sit: &Situation) -> Option<SpeedReduction> {
    let v0 = sit.speed_mps;
    if v0 <= 0.0 {
        return None;
    }
    let opens = |v1: f64| {
        let c = sit.cpa(&sit.speed_path(v1));
        (c.distance_m >= sit.goal_m, c)
    };
    let step = v0 / SPEED_STEPS as f64;
    let j = (1..=SPEED_STEPS).find(|&j| opens(v0 - step * j as f64).0)?;
    // `fails` does not open the CPA, `ok` does.
    let mut fails = v0 - step * (j - 1) as f64;
    let mut ok = (v0 - step * j as f64).max(0.0);
    let mut ok_cpa = opens(ok).1;
    for _ in 0..REFINE_STEPS {
        let mid = 0.5 * (fails + ok);
        match opens(mid) {
            (true, c) => {
                ok = mid;
                ok_cpa = c;
            }
            (false, _) => fails = mid,
        }
    }
    let path = sit.speed_path(ok);
    Some(SpeedReduction {
        new_speed_mps: ok,
        time_constant_s: sit.speed_time_constant_s,
        cpa: ok_cpa,
        conflicts: sit.conflicts(&path),
    })
}

fn describe(a: &Advice, can_steer: bool) -> String {
    use usv_navmath::units::{m_to_nmi, mps_to_knots};
    let who = if a.name.is_empty() { a.mmsi.to_string() } else { format!("{} \"{}\"", a.mmsi, a.name) };
    if !a.manoeuvre_needed {
        return format!(
            "{who}: standing on passes at {:.2} nm, no manoeuvre needed for {:.2} nm",
            m_to_nmi(a.present.distance_m),
            m_to_nmi(a.goal_m)
        );
    }
    let conflicts = |c: &[u32]| {
        if c.is_empty() {
            String::new()
        } else {
            format!(" (brings {} within D_min)", c.iter().map(u32::to_string).collect::<Vec<_>>().join(", "))
        }
    };
    let course = |side: &str, c: &Option<CourseAlteration>| match c {
        Some(c) => format!(
            "{side} {:.1}° to {:05.1}° (turn {:.0} s), CPA {:.2} nm{}",
            c.alteration_rad.abs().to_degrees(),
            c.new_course_rad.to_degrees(),
            c.turn_time_s,
            m_to_nmi(c.cpa.distance_m),
            conflicts(&c.conflicts)
        ),
        None if !can_steer => format!("{side}: too slow to steer"),
        None => format!("{side}: none within the search"),
    };
    let speed = match &a.speed {
        Some(s) => format!(
            "speed {:.1} kn → {:.1} kn, CPA {:.2} nm{}",
            mps_to_knots(a.own_speed_mps),
            mps_to_knots(s.new_speed_mps),
            m_to_nmi(s.cpa.distance_m),
            conflicts(&s.conflicts)
        ),
        None => "speed: even stopping does not open the CPA".to_owned(),
    };
    format!(
        "{who}: CPA {:.2} nm; to open it to {:.2} nm: {}; {}; {}",
        m_to_nmi(a.present.distance_m),
        m_to_nmi(a.goal_m),
        course("starboard", &a.starboard),
        course("port", &a.port),
        speed
    )
}
