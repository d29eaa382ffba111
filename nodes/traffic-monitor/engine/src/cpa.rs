//! Closest point of approach by relative motion in the own ship's local
//! tangent plane (NED, horizontal part: x north, y east, metres).
//!
//! With the target's position relative to the own ship `r` and the relative
//! velocity `w = v_target − v_own`, both constant:
//!
//! ```text
//! TCPA = −(r·w)/|w|²          D_CPA = |r + w·TCPA|
//! ```
//!
//! Special cases: no relative motion (|w| below [`MIN_RELATIVE_SPEED_MPS`]):
//! every moment is as close as any other, TCPA is undefined (`None`, "never
//! nearer") and D_CPA is the present range; moving apart: TCPA < 0, and
//! D_CPA is the distance at that past moment (as an ARPA shows it).
//!
//! For a manoeuvre the own ship's track is a polyline of samples (the turn,
//! or the speed change) followed by a straight line; [`path_cpa`] takes the
//! exact minimum of the distance on each piece (relative motion is linear
//! on each), over t ≥ 0 only.

use nalgebra::Vector2;

/// Below this relative speed there is no relative motion \[m/s\]: AIS speed
/// comes in 0.1 kn (0.05 m/s) steps, so this is far below one step; it only
/// keeps 0/0 out.
pub const MIN_RELATIVE_SPEED_MPS: f64 = 1e-3;

/// A closest point of approach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cpa {
    /// D_CPA \[m\].
    pub distance_m: f64,
    /// T_CPA from now \[s\]: negative when the targets are opening, `None`
    /// when there is no relative motion.
    pub time_s: Option<f64>,
}

/// Straight relative motion: relative position `r` \[m\] and velocity `w` \[m/s\].
pub fn linear_cpa(r: Vector2<f64>, w: Vector2<f64>) -> Cpa {
    let w2 = w.norm_squared();
    if w2 < MIN_RELATIVE_SPEED_MPS * MIN_RELATIVE_SPEED_MPS {
        return Cpa { distance_m: r.norm(), time_s: None };
    }
    let t = -r.dot(&w) / w2;
    Cpa { distance_m: (r + w * t).norm(), time_s: Some(t) }
}

/// The own ship's track from now: `samples` (time from now \[s\], position
/// relative to the own ship's position now \[m\]) from t = 0 in time order,
/// then straight on with `velocity_after` from the last sample.
#[derive(Debug, Clone, PartialEq)]
pub struct OwnPath {
    pub samples: Vec<(f64, Vector2<f64>)>,
    pub velocity_after: Vector2<f64>,
}

impl OwnPath {
    /// Straight on: the present course and speed.
    pub fn straight(velocity: Vector2<f64>) -> OwnPath {
        OwnPath { samples: vec![(0.0, Vector2::zeros())], velocity_after: velocity }
    }

    /// Position at `t` ≥ 0 (linear between samples).
    pub fn position(&self, t: f64) -> Vector2<f64> {
        for pair in self.samples.windows(2) {
            let ((t0, p0), (t1, p1)) = (pair[0], pair[1]);
            if t <= t1 {
                let f = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
                return p0 + (p1 - p0) * f.clamp(0.0, 1.0);
            }
        }
        let (tn, pn) = self.samples.last().copied().unwrap_or((0.0, Vector2::zeros()));
        pn + self.velocity_after * (t - tn).max(0.0)
    }
}

/// Closest approach over t ≥ 0 of a target at `r0` now moving with `v_target`
/// (straight) to the own ship following `path`. The time is `None` only when
/// the distance never changes after the last sample and the minimum is there
/// (no relative motion at all).
pub fn path_cpa(path: &OwnPath, r0: Vector2<f64>, v_target: Vector2<f64>) -> Cpa {
    let rel = |t: f64, p: Vector2<f64>| r0 + v_target * t - p;
    let mut best = Cpa { distance_m: r0.norm(), time_s: Some(0.0) };
    let consider = |d: f64, t: Option<f64>, best: &mut Cpa| {
        if d < best.distance_m {
            *best = Cpa { distance_m: d, time_s: t };
        }
    };
    for pair in path.samples.windows(2) {
        let ((t0, p0), (t1, p1)) = (pair[0], pair[1]);
        let dt = t1 - t0;
        if dt <= 0.0 {
            continue;
        }
        let d0 = rel(t0, p0);
        let w = v_target - (p1 - p0) / dt;
        let w2 = w.norm_squared();
        let tau = if w2 > 0.0 { (-d0.dot(&w) / w2).clamp(0.0, dt) } else { 0.0 };
        consider((d0 + w * tau).norm(), Some(t0 + tau), &mut best);
    }
    let (tn, pn) = path.samples.last().copied().unwrap_or((0.0, Vector2::zeros()));
    let dn = rel(tn, pn);
    let w = v_target - path.velocity_after;
    let w2 = w.norm_squared();
    if w2 < MIN_RELATIVE_SPEED_MPS * MIN_RELATIVE_SPEED_MPS {
        if path.samples.len() <= 1 {
            // Straight on with no relative motion at all.
            return Cpa { distance_m: dn.norm(), time_s: None };
        }
        // Constant distance from tn on: a minimum there is first reached at tn.
        consider(dn.norm(), Some(tn), &mut best);
    } else {
        let tau = (-dn.dot(&w) / w2).max(0.0);
        consider((dn + w * tau).norm(), Some(tn + tau), &mut best);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_path_matches_the_linear_formula_ahead() {
        let r = Vector2::new(3000.0, 4000.0);
        let vt = Vector2::new(-5.0, -3.0);
        let vo = Vector2::new(5.0, 0.0);
        let lin = linear_cpa(r, vt - vo);
        let p = path_cpa(&OwnPath::straight(vo), r, vt);
        assert!(lin.time_s.unwrap() > 0.0);
        assert!((lin.distance_m - p.distance_m).abs() < 1e-9);
        assert!((lin.time_s.unwrap() - p.time_s.unwrap()).abs() < 1e-9);
    }

    #[test]
    fn path_cpa_is_the_present_range_when_opening() {
        let r = Vector2::new(1000.0, 0.0);
        let p = path_cpa(&OwnPath::straight(Vector2::new(-1.0, 0.0)), r, Vector2::new(2.0, 0.0));
        assert_eq!(p, Cpa { distance_m: 1000.0, time_s: Some(0.0) });
        let l = linear_cpa(r, Vector2::new(3.0, 0.0));
        assert!(l.time_s.unwrap() < 0.0);
    }

    #[test]
    fn no_relative_motion() {
        let r = Vector2::new(0.0, 1852.0);
        let v = Vector2::new(5.0, 0.0);
        assert_eq!(linear_cpa(r, v - v), Cpa { distance_m: 1852.0, time_s: None });
        assert_eq!(path_cpa(&OwnPath::straight(v), r, v), Cpa { distance_m: 1852.0, time_s: None });
    }
}
