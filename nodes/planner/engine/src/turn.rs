//! The two-phase turn of seed 003 (methods.md §6).
//!
//! Heading response to a rudder step at `t = 0` (seed 003 eq. 4, with the
//! misprinted "T1²/1" read as T1²):
//!
//! ```text
//! K(t) = aω·{ t − [T1²(1 − e^(−t/T1)) − T2²(1 − e^(−t/T2))] / (T1 − T2) }
//! ω(t) = aω·[ 1 − (T1·e^(−t/T1) − T2·e^(−t/T2)) / (T1 − T2) ]
//! ```
//!
//! The turn: rudder β for Δt1, then −β for Δt2 until the rate of turn is zero.
//! The model is linear, so phase 2 is the superposition of the first step and a
//! step of −2β at Δt1: `ψ(t) = K(t) − 2·K(t − Δt1)`. The seed's printed eq. 5
//! factors one bracket out of both exponentials, which is not that
//! superposition (it matches only when Δt1 ≫ T1); the superposition is used.
//!
//! Δt1, Δt2 are solved numerically (the seed: "simple iterations"): for a
//! given Δt1, Δt2 is the first zero of the phase-2 rate; Δt1 is then found so
//! that the total heading change is the turn angle. The track is integrated
//! with Simpson's rule at a step of at most 1 s (the seed takes h = 1 s and
//! n = 2·Trunc(Δt/2), which drops up to 2 s of the turn; here n is rounded up
//! and h shortened instead, so the integral always covers the whole phase).
//!
//! Everything here is SI and radians; signs: heading change and rudder are
//! positive to starboard.

use std::f64::consts::PI;

/// Why a turn could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TurnError {
    /// aω, T1 or T2 not finite or not positive, or T1 ≤ T2.
    #[error("turning model {what}")]
    BadModel { what: String },
    /// The turn angle is not finite or is beyond what the model can be asked for.
    #[error("turn angle {turn_deg:.3}° {why}")]
    BadTurn { turn_deg: f64, why: &'static str },
    /// The speed is not finite or not positive.
    #[error("speed {speed_mps} m/s is not a positive finite speed")]
    BadSpeed { speed_mps: f64 },
    /// The numerical solution did not converge (should not happen for valid input).
    #[error("the two-phase turn did not converge ({what})")]
    NoConvergence { what: &'static str },
}

/// Second-order heading response of a ship to a rudder step (seed 003 eq. 4):
/// steady rate of turn `a_omega_rad_s` for the rudder angle in question and
/// the two time constants, `t1_s > t2_s > 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnModel {
    pub a_omega_rad_s: f64,
    pub t1_s: f64,
    pub t2_s: f64,
}

/// Rate of turn in the phase-2 superposition below which it counts as zero
/// relative to aω: the solver is run to far better than that.
const RATE_TOL: f64 = 1e-12;

impl TurnModel {
    /// Checks the parameters; T1 must be the larger time constant.
    pub fn new(a_omega_rad_s: f64, t1_s: f64, t2_s: f64) -> Result<TurnModel, TurnError> {
        let bad = |what: String| Err(TurnError::BadModel { what });
        if !(a_omega_rad_s.is_finite() && a_omega_rad_s > 0.0) {
            return bad(format!("aω = {a_omega_rad_s} rad/s is not a positive finite rate"));
        }
        if !(t1_s.is_finite() && t2_s.is_finite() && t2_s > 0.0) {
            return bad(format!("time constants T1 = {t1_s} s, T2 = {t2_s} s are not positive finite"));
        }
        // T1 = T2 is the 0/0 of eq. 4; so close to it the formula loses all
        // digits, and a ship's two time constants are never that close.
        if t1_s <= t2_s * (1.0 + 1e-6) {
            return bad(format!("T1 = {t1_s} s must exceed T2 = {t2_s} s (T1 is the larger time constant)"));
        }
        Ok(TurnModel { a_omega_rad_s, t1_s, t2_s })
    }

    /// The same ship at another speed. Nomoto's non-dimensional gain and time
    /// constants (K' = K·L/U, T' = T·U/L) are constant with speed in deep
    /// water, so aω scales with U and T1, T2 with 1/U: the track of a turn is
    /// the same at any speed, only run faster or slower.
    pub fn at_speed(&self, reference_speed_mps: f64, speed_mps: f64) -> TurnModel {
        let k = speed_mps / reference_speed_mps;
        TurnModel { a_omega_rad_s: self.a_omega_rad_s * k, t1_s: self.t1_s / k, t2_s: self.t2_s / k }
    }

    /// Heading change after a rudder step at `t = 0` \[rad\] (eq. 4); 0 for t ≤ 0.
    pub fn step_heading(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let (t1, t2) = (self.t1_s, self.t2_s);
        // 1 − e^(−x) through expm1: no cancellation for small t.
        let lag = (t1 * t1 * (-(-t / t1).exp_m1()) - t2 * t2 * (-(-t / t2).exp_m1())) / (t1 - t2);
        self.a_omega_rad_s * (t - lag)
    }

    /// Rate of turn after a rudder step at `t = 0` \[rad/s\]; 0 for t ≤ 0.
    pub fn step_rate(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let (t1, t2) = (self.t1_s, self.t2_s);
        // 1 − (T1 e^(−t/T1) − T2 e^(−t/T2))/(T1 − T2), rewritten with expm1 so
        // the value near t = 0 (where it starts from exactly 0) keeps its digits.
        let g = (t1 * (-t / t1).exp_m1() - t2 * (-t / t2).exp_m1()) / (t1 - t2);
        -self.a_omega_rad_s * g
    }

    /// Solves the two-phase turn for `turn_rad` (signed, + starboard).
    pub fn solve(&self, turn_rad: f64) -> Result<TwoPhaseTurn, TurnError> {
        let turn_deg = turn_rad.to_degrees();
        if !turn_rad.is_finite() {
            return Err(TurnError::BadTurn { turn_deg, why: "is not finite" });
        }
        let target = turn_rad.abs();
        if target <= 1e-9 {
            return Err(TurnError::BadTurn { turn_deg, why: "is too small to need a turn" });
        }
        if target > PI {
            return Err(TurnError::BadTurn { turn_deg, why: "is more than a half circle" });
        }
        // Outer problem: total heading change as a function of Δt1, which
        // grows monotonically from 0.
        let total = |dt1: f64| -> Result<(f64, f64), TurnError> {
            let dt2 = self.counter_rudder_time(dt1)?;
            Ok((self.step_heading(dt1 + dt2) - 2.0 * self.step_heading(dt2), dt2))
        };
        let mut hi = target / self.a_omega_rad_s;
        let mut grow = 0;
        while total(hi)?.0 < target {
            hi *= 2.0;
            grow += 1;
            if grow > 200 {
                return Err(TurnError::NoConvergence { what: "no bracket for Δt1" });
            }
        }
        let dt1 = illinois(|x| total(x).map(|(k, _)| k - target), 0.0, hi, 1e-10)?;
        let dt2 = self.counter_rudder_time(dt1)?;
        let dk1 = self.step_heading(dt1);
        let sign = turn_rad.signum();
        Ok(TwoPhaseTurn {
            model: *self,
            sign,
            dt1_s: dt1,
            dt2_s: dt2,
            dk1_rad: sign * dk1,
            dk2_rad: sign * (target - dk1),
        })
    }

    /// Δt2 for a given Δt1: the first zero of ω(s) = ω1(Δt1 + s) − 2·ω1(s).
    /// ω starts at ω1(Δt1) > 0, may rise for a moment (the ship is still
    /// accelerating its turn when the counter-rudder goes on), then falls to
    /// −aω; the zero is bracketed by doubling from a fraction of T2.
    fn counter_rudder_time(&self, dt1: f64) -> Result<f64, TurnError> {
        if dt1 <= 0.0 {
            return Ok(0.0);
        }
        let rate = |s: f64| self.step_rate(dt1 + s) - 2.0 * self.step_rate(s);
        if rate(0.0) <= RATE_TOL * self.a_omega_rad_s {
            return Ok(0.0);
        }
        let mut lo = 0.0;
        let mut hi = self.t2_s / 8.0;
        let mut grow = 0;
        while rate(hi) > 0.0 {
            lo = hi;
            hi *= 2.0;
            grow += 1;
            if grow > 200 {
                return Err(TurnError::NoConvergence { what: "no bracket for Δt2" });
            }
        }
        illinois(|s| Ok(rate(s)), lo, hi, 1e-12)
    }
}

/// A solved two-phase turn: rudder ±β for `dt1_s`, ∓β for `dt2_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoPhaseTurn {
    /// The model at the speed of the turn.
    pub model: TurnModel,
    /// +1 for a turn to starboard, −1 to port.
    pub sign: f64,
    pub dt1_s: f64,
    pub dt2_s: f64,
    /// Heading change during phase 1 \[rad\], signed like the turn.
    pub dk1_rad: f64,
    /// Heading change during phase 2 \[rad\], signed like the turn.
    pub dk2_rad: f64,
}

impl TwoPhaseTurn {
    /// Duration of the turn τ = Δt1 + Δt2 \[s\].
    pub fn tau_s(&self) -> f64 {
        self.dt1_s + self.dt2_s
    }

    /// The turn angle ΔK = ΔK1 + ΔK2 \[rad\], signed.
    pub fn turn_rad(&self) -> f64 {
        self.dk1_rad + self.dk2_rad
    }

    /// Unsigned heading change since the wheel-over at `t` \[rad\]; held at the
    /// final value after τ (the plan has the ship steady on the new course).
    pub fn heading_abs(&self, t: f64) -> f64 {
        let t = t.clamp(0.0, self.tau_s());
        self.model.step_heading(t) - 2.0 * self.model.step_heading(t - self.dt1_s)
    }

    /// Signed heading change since the wheel-over at `t` \[rad\].
    pub fn heading(&self, t: f64) -> f64 {
        self.sign * self.heading_abs(t)
    }

    /// Signed rate of turn at `t` \[rad/s\].
    pub fn rate(&self, t: f64) -> f64 {
        if t <= 0.0 || t >= self.tau_s() {
            return 0.0;
        }
        self.sign * (self.model.step_rate(t) - 2.0 * self.model.step_rate(t - self.dt1_s))
    }

    /// The time at which the unsigned heading change reaches `psi_abs`
    /// (0 ≤ ψ ≤ |ΔK|). The heading grows monotonically during the turn.
    pub fn time_at_heading(&self, psi_abs: f64) -> Result<f64, TurnError> {
        let total = self.turn_rad().abs();
        if psi_abs <= 0.0 {
            return Ok(0.0);
        }
        if psi_abs >= total {
            return Ok(self.tau_s());
        }
        illinois(|t| Ok(self.heading_abs(t) - psi_abs), 0.0, self.tau_s(), 1e-10)
    }
}

/// Speed along the turn as a function of the heading change so far: seed 001
/// (eq. 2, 7) has the speed fall about linearly from the approach speed to the
/// steady turning speed, reached after ~180° of turn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcSpeed {
    /// Approach speed \[m/s\].
    pub approach_mps: f64,
    /// Steady relative speed on the circle V̄ = V_cons/V_plan (eq. 2), in (0, 1].
    pub steady_ratio: f64,
}

impl ArcSpeed {
    /// No speed loss (the turn calculator, which has no ship).
    pub fn constant(speed_mps: f64) -> ArcSpeed {
        ArcSpeed { approach_mps: speed_mps, steady_ratio: 1.0 }
    }

    /// Speed after an unsigned heading change `psi_abs` \[m/s\].
    pub fn at(&self, psi_abs: f64) -> f64 {
        let frac = (psi_abs / PI).clamp(0.0, 1.0);
        self.approach_mps * (1.0 - (1.0 - self.steady_ratio) * frac)
    }
}

/// What a sample of the turn track is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SampleKind {
    /// t = 0: rudder put over.
    WheelOver,
    /// A heading step (or the counter-rudder moment, see `counter_rudder`).
    Arc,
    /// t = τ: rate of turn zero, ship on the new course.
    EndOfTurn,
}

/// A point of the turn track in the turn frame: origin at the wheel-over
/// point, x along the old course, y to starboard of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnSample {
    pub kind: SampleKind,
    /// Time since the wheel-over \[s\].
    pub t_s: f64,
    /// Signed heading change since the wheel-over \[rad\].
    pub heading_change_rad: f64,
    pub x_m: f64,
    pub y_m: f64,
    /// Distance run along the track since the wheel-over \[m\].
    pub run_m: f64,
    pub speed_mps: f64,
    /// Rudder ordered from this point on \[rad\], + starboard.
    pub rudder_rad: f64,
    /// This is the moment the counter-rudder goes on (t = Δt1).
    pub counter_rudder: bool,
}

/// The integrated track of a turn.
#[derive(Debug, Clone, PartialEq)]
pub struct TurnTrack {
    /// Wheel-over first, end of turn last, in time order.
    pub samples: Vec<TurnSample>,
}

impl TurnTrack {
    /// End of the turn (point M of seed 003).
    pub fn end(&self) -> &TurnSample {
        // The constructor always pushes the wheel-over and the end of turn.
        &self.samples[self.samples.len() - 1]
    }
}

/// Integrates the track of `turn` with the speed profile `speed`, putting a
/// sample at every multiple of `step_rad` of heading change (exclusive of the
/// end), at the counter-rudder moment Δt1 and at the end τ. `rudder_rad` is
/// the unsigned rudder angle β (the sign follows the turn and the phase).
pub fn integrate_track(
    turn: &TwoPhaseTurn,
    speed: &ArcSpeed,
    step_rad: f64,
    rudder_rad: f64,
) -> Result<TurnTrack, TurnError> {
    let total = turn.turn_rad().abs();
    let tau = turn.tau_s();
    // (time, kind, counter-rudder?) of every sample, then sorted by time.
    let mut marks: Vec<(f64, SampleKind, bool)> = vec![(0.0, SampleKind::WheelOver, false)];
    if step_rad.is_finite() && step_rad > 0.0 {
        let mut k = 1.0;
        // A step within a micro-radian of the end is the end itself.
        while k * step_rad < total - 1e-6 {
            marks.push((turn.time_at_heading(k * step_rad)?, SampleKind::Arc, false));
            k += 1.0;
        }
    }
    let dt1 = turn.dt1_s;
    match marks.iter_mut().find(|m| (m.0 - dt1).abs() < 1e-6) {
        // The counter-rudder falls on a heading step: one point, not two.
        Some(m) => m.2 = true,
        None if dt1 > 0.0 && dt1 < tau => marks.push((dt1, SampleKind::Arc, true)),
        None => {}
    }
    marks.push((tau, SampleKind::EndOfTurn, false));
    marks.sort_by(|a, b| a.0.total_cmp(&b.0));

    let beta = rudder_rad.abs() * turn.sign;
    let v = |t: f64| speed.at(turn.heading_abs(t));
    let mut samples = Vec::with_capacity(marks.len());
    let (mut x, mut y, mut run, mut t_prev) = (0.0, 0.0, 0.0, 0.0);
    for (t, kind, counter) in marks {
        if t > t_prev {
            // Simpson between consecutive marks; Δt1 is always a mark, so no
            // interval straddles the kink in ω̇ at the counter-rudder.
            let (dx, dy, ds) = simpson3(
                |s| {
                    let (sn, cs) = turn.heading(s).sin_cos();
                    let vs = v(s);
                    (vs * cs, vs * sn, vs)
                },
                t_prev,
                t,
                1.0,
            );
            x += dx;
            y += dy;
            run += ds;
        }
        t_prev = t;
        let rudder = match kind {
            SampleKind::EndOfTurn => 0.0,
            _ if counter || t > dt1 => -beta,
            _ => beta,
        };
        samples.push(TurnSample {
            kind,
            t_s: t,
            heading_change_rad: turn.heading(t),
            x_m: x,
            y_m: y,
            run_m: run,
            speed_mps: v(t),
            rudder_rad: rudder,
            counter_rudder: counter,
        });
    }
    Ok(TurnTrack { samples })
}

/// Composite Simpson of a vector-valued (3 components) integrand over
/// `[a, b]` with an even number of intervals of at most `h_max`.
fn simpson3(f: impl Fn(f64) -> (f64, f64, f64), a: f64, b: f64, h_max: f64) -> (f64, f64, f64) {
    let span = b - a;
    let mut n = (span / h_max).ceil() as usize;
    n = n.max(2);
    if n % 2 == 1 {
        n += 1;
    }
    let h = span / n as f64;
    let mut acc = (0.0, 0.0, 0.0);
    for i in 0..=n {
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let (p, q, r) = f(a + i as f64 * h);
        acc.0 += w * p;
        acc.1 += w * q;
        acc.2 += w * r;
    }
    (acc.0 * h / 3.0, acc.1 * h / 3.0, acc.2 * h / 3.0)
}

/// Root of a function with a sign change on `[lo, hi]` (f(lo) < 0 < f(hi) or
/// the reverse) by the Illinois variant of regula falsi: bracketing, so it
/// cannot run away, and superlinear. Stops when the bracket is below `tol`.
pub(crate) fn illinois(
    f: impl Fn(f64) -> Result<f64, TurnError>,
    mut lo: f64,
    mut hi: f64,
    tol: f64,
) -> Result<f64, TurnError> {
    let mut flo = f(lo)?;
    let mut fhi = f(hi)?;
    if flo == 0.0 {
        return Ok(lo);
    }
    if fhi == 0.0 {
        return Ok(hi);
    }
    if flo.signum() == fhi.signum() || !flo.is_finite() || !fhi.is_finite() {
        return Err(TurnError::NoConvergence { what: "no sign change in the bracket" });
    }
    let mut side = 0i8;
    for _ in 0..200 {
        let mid = (lo * fhi - hi * flo) / (fhi - flo);
        // Fall back to bisection when the secant point is not strictly inside.
        let x = if mid > lo && mid < hi { mid } else { 0.5 * (lo + hi) };
        let fx = f(x)?;
        if fx == 0.0 || (hi - lo).abs() < tol {
            return Ok(x);
        }
        if fx.signum() == flo.signum() {
            lo = x;
            flo = fx;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        } else {
            hi = x;
            fhi = fx;
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        }
        if (hi - lo).abs() < tol {
            return Ok(0.5 * (lo + hi));
        }
    }
    Err(TurnError::NoConvergence { what: "iteration limit" })
}

/// Where a turn is placed between two straight legs (seed 003 eq. 1, in the
/// frame of the old leg, so no ctg K1 singularity at K1 = 0°, 180°): the
/// track is slid along the old course until its end M lies on the new leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnPlacement {
    /// Wheel-over point's distance before the waypoint, along the old leg \[m\].
    pub wheel_over_distance_m: f64,
    /// End of turn's distance after the waypoint, along the new leg \[m\].
    pub end_of_turn_distance_m: f64,
}

/// Slides the track ending at (x_m, y_m) with total heading change
/// `turn_rad` so that it ends on the line through the waypoint at that
/// heading. Undefined for a zero turn (no line to meet).
pub fn place_turn(x_m: f64, y_m: f64, turn_rad: f64) -> TurnPlacement {
    let (s, c) = turn_rad.sin_cos();
    // Waypoint at the origin, old leg along −x → 0, new leg along (c, s).
    // M = (x − d, y) on the new leg: (x − d)·s − y·c = 0.
    let d = x_m - y_m * c / s;
    let e = (x_m - d) * c + y_m * s;
    TurnPlacement { wheel_over_distance_m: d, end_of_turn_distance_m: e }
}

/// What `planner turn` prints: the turn calculator of seed 003 for one turn
/// without a ship file (no speed loss), at the human edge (degrees, knots).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TurnReport {
    pub dt1_s: f64,
    pub dt2_s: f64,
    pub tau_s: f64,
    /// Heading change in phase 1 \[°\], signed like the turn (+ starboard).
    pub dk1_deg: f64,
    /// Heading change in phase 2 \[°\], signed like the turn.
    pub dk2_deg: f64,
    /// Distance along the old course from wheel-over to end of turn \[m\].
    pub advance_m: f64,
    /// Distance across the old course from wheel-over to end of turn \[m\],
    /// unsigned (to the side of the turn).
    pub transfer_m: f64,
    /// Wheel-over point's distance before the waypoint along the old leg \[m\].
    pub wheel_over_distance_m: f64,
}

/// The turn calculator (`planner turn --a-omega DEG_S --t1 S --t2 S --turn DEG
/// --speed-kn KN`): inputs at the human edge, converted here once.
pub fn turn_report(
    a_omega_deg_s: f64,
    t1_s: f64,
    t2_s: f64,
    turn_deg: f64,
    speed_kn: f64,
) -> Result<TurnReport, TurnError> {
    let speed = usv_navmath::units::knots_to_mps(speed_kn);
    if !(speed.is_finite() && speed > 0.0) {
        return Err(TurnError::BadSpeed { speed_mps: speed });
    }
    let model = TurnModel::new(a_omega_deg_s.to_radians(), t1_s, t2_s)?;
    let turn = model.solve(turn_deg.to_radians())?;
    let track = integrate_track(&turn, &ArcSpeed::constant(speed), 0.0, 0.0)?;
    let end = track.end();
    let place = place_turn(end.x_m, end.y_m, turn.turn_rad());
    Ok(TurnReport {
        dt1_s: turn.dt1_s,
        dt2_s: turn.dt2_s,
        tau_s: turn.tau_s(),
        dk1_deg: turn.dk1_rad.to_degrees(),
        dk2_deg: turn.dk2_rad.to_degrees(),
        advance_m: end.x_m,
        transfer_m: end.y_m.abs(),
        wheel_over_distance_m: place.wheel_over_distance_m,
    })
}

/// Turning-circle geometry of the model for a constant rudder (no counter-
/// rudder): advance and transfer at 90° of heading change, tactical diameter
/// (transfer at 180°), all \[m\] at speed `speed_mps`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurningCircle {
    pub advance_m: f64,
    pub transfer_m: f64,
    pub tactical_diameter_m: f64,
}

/// Turning-circle geometry of `model` at `speed_mps` (the trial manoeuvre).
pub fn turning_circle(model: &TurnModel, speed_mps: f64) -> TurningCircle {
    let r = speed_mps / model.a_omega_rad_s;
    let (a, t, d) = unit_circle(model.a_omega_rad_s * model.t1_s, model.t2_s / model.t1_s);
    TurningCircle { advance_m: a * r, transfer_m: t * r, tactical_diameter_m: d * r }
}

/// Advance, transfer (90°) and tactical diameter (180°) in units of the steady
/// radius R = V/aω, for lag p = aω·T1 \[rad\] and ratio T2/T1. In the time
/// u = aω·t the heading is u − [p²(1 − e^(−u/p)) − q²(1 − e^(−u/q))]/(p − q)
/// with q = p·ratio, and dx/du = cos ψ, dy/du = sin ψ.
fn unit_circle(p: f64, ratio: f64) -> (f64, f64, f64) {
    let q = p * ratio;
    let psi = |u: f64| {
        if p <= 0.0 {
            return u;
        }
        u - (p * p * (-(-u / p).exp_m1()) - q * q * (-(-u / q).exp_m1())) / (p - q)
    };
    // ψ ≈ u − (p + q) for u ≫ p: the 180° point is near π + p + q. The step
    // grows with the lag so that a huge (implausible) lag cannot make this
    // loop run for ever; for ship-like lags (p + q below 1 rad) it stays
    // within 1.2e-3 rad, far finer than the curvature of the track.
    let du = 1e-3 * (1.0 + (p + q) / 5.0);
    let (mut u, mut x, mut y) = (0.0f64, 0.0f64, 0.0f64);
    let mut at90 = None;
    let mut prev_psi = 0.0;
    loop {
        let (s0, c0) = psi(u).sin_cos();
        let um = u + 0.5 * du;
        let (sm, cm) = psi(um).sin_cos();
        let un = u + du;
        let psin = psi(un);
        let (s1, c1) = psin.sin_cos();
        let nx = x + du / 6.0 * (c0 + 4.0 * cm + c1);
        let ny = y + du / 6.0 * (s0 + 4.0 * sm + s1);
        if at90.is_none() && psin >= PI / 2.0 {
            let f = (PI / 2.0 - prev_psi) / (psin - prev_psi);
            at90 = Some((x + f * (nx - x), y + f * (ny - y)));
        }
        if psin >= PI {
            let f = (PI - prev_psi) / (psin - prev_psi);
            let d = y + f * (ny - y);
            let (a, t) = at90.unwrap_or((nx, ny));
            return (a, t, d);
        }
        x = nx;
        y = ny;
        u = un;
        prev_psi = psin;
    }
}

/// Fits aω and T1 (with T2 = `t2_over_t1`·T1) to a turning circle's advance
/// and tactical diameter measured at `speed_mps`. The model's circle has
/// advance/tactical-diameter ratio ½ with no lag and more with more lag, so
/// the ratio fixes the lag p = aω·T1 and then the diameter fixes aω. The
/// transfer is not used (the model has no drift angle, and real ships show a
/// transfer of 0.38–0.47 D_t against the model's ~0.5): it is returned for
/// comparison in [`turning_circle`].
pub fn fit_turning_circle(
    advance_m: f64,
    tactical_diameter_m: f64,
    speed_mps: f64,
    t2_over_t1: f64,
) -> Result<TurnModel, TurnError> {
    let ratio = advance_m / tactical_diameter_m;
    if !(ratio.is_finite() && ratio > 0.5) {
        return Err(TurnError::BadModel {
            what: format!(
                "advance {advance_m} m must exceed half the tactical diameter {tactical_diameter_m} m (the ship \
                 cannot reach 90° of heading before it has run one steady radius)"
            ),
        });
    }
    let f = |p: f64| {
        let (a, _, d) = unit_circle(p, t2_over_t1);
        Ok(a / d - ratio)
    };
    // p = 20 rad of lag is far beyond any ship (A/D ≈ 10); a ratio beyond is nonsense.
    let p_max = 20.0;
    if f(p_max)? < 0.0 {
        return Err(TurnError::BadModel {
            what: format!("advance {advance_m} m is implausibly long for tactical diameter {tactical_diameter_m} m"),
        });
    }
    let p = illinois(f, 0.0, p_max, 1e-9)?;
    let (_, _, d) = unit_circle(p, t2_over_t1);
    let r = tactical_diameter_m / d;
    let a_omega = speed_mps / r;
    TurnModel::new(a_omega, p / a_omega, t2_over_t1 * p / a_omega)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn step_response_starts_flat_and_tends_to_the_lagged_ramp() {
        let m = TurnModel { a_omega_rad_s: 0.01, t1_s: 12.0, t2_s: 4.0 };
        assert_eq!(m.step_heading(0.0), 0.0);
        assert_eq!(m.step_rate(0.0), 0.0);
        // K ≈ aω t³/(6 T1 T2)·(1 − t·(1/T1 + 1/T2)/4) for small t.
        let t: f64 = 0.01;
        let series = 0.01 * t.powi(3) / (6.0 * 48.0) * (1.0 - t * (1.0 / 12.0 + 0.25) / 4.0);
        assert_abs_diff_eq!(m.step_heading(t) / series, 1.0, epsilon = 1e-5);
        // K → aω (t − (T1 + T2)) for large t.
        assert_abs_diff_eq!(m.step_heading(1000.0), 0.01 * (1000.0 - 16.0), epsilon = 1e-9);
        assert_abs_diff_eq!(m.step_rate(1000.0), 0.01, epsilon = 1e-12);
        // The rate is the derivative of the heading.
        for t in [0.5, 3.0, 10.0, 40.0] {
            let num = (m.step_heading(t + 1e-5) - m.step_heading(t - 1e-5)) / 2e-5;
            assert_abs_diff_eq!(num, m.step_rate(t), epsilon = 1e-9);
        }
    }

    #[test]
    fn solution_ends_with_zero_rate_and_the_right_heading() {
        let m = TurnModel { a_omega_rad_s: 0.88f64.to_radians(), t1_s: 9.61, t2_s: 1.69 };
        for deg in [5.0, 28.0, -28.0, 90.0, -150.0] {
            let turn = m.solve(f64::to_radians(deg)).expect("solves");
            let tau = turn.tau_s();
            let end_rate = m.step_rate(tau) - 2.0 * m.step_rate(tau - turn.dt1_s);
            assert_abs_diff_eq!(end_rate, 0.0, epsilon = 1e-12);
            assert_abs_diff_eq!(turn.heading(tau), f64::to_radians(deg), epsilon = 1e-9);
            assert_abs_diff_eq!(turn.turn_rad(), f64::to_radians(deg), epsilon = 1e-12);
        }
    }

    #[test]
    fn placement_of_a_right_angle_turn() {
        // Turn ending 500 m along and 400 m across, 90° to starboard: the end
        // must be on the new leg x = 0 after sliding, so d = 500.
        let p = place_turn(500.0, 400.0, PI / 2.0);
        assert_abs_diff_eq!(p.wheel_over_distance_m, 500.0, epsilon = 1e-9);
        assert_abs_diff_eq!(p.end_of_turn_distance_m, 400.0, epsilon = 1e-9);
    }

    #[test]
    fn turning_circle_without_lag_is_a_circle() {
        let (a, t, d) = unit_circle(0.0, 0.2);
        assert_abs_diff_eq!(a, 1.0, epsilon = 1e-6);
        assert_abs_diff_eq!(t, 1.0, epsilon = 1e-6);
        assert_abs_diff_eq!(d, 2.0, epsilon = 1e-6);
    }

    #[test]
    fn fit_recovers_the_model() {
        let m = TurnModel { a_omega_rad_s: 0.6f64.to_radians(), t1_s: 30.0, t2_s: 6.0 };
        let c = turning_circle(&m, 8.0);
        let fit = fit_turning_circle(c.advance_m, c.tactical_diameter_m, 8.0, 0.2).expect("fits");
        assert_abs_diff_eq!(fit.a_omega_rad_s, m.a_omega_rad_s, epsilon = 1e-9);
        assert_abs_diff_eq!(fit.t1_s, m.t1_s, epsilon = 1e-5);
        assert!(fit_turning_circle(400.0, 1000.0, 8.0, 0.2).is_err());
    }
}
