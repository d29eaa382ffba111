//! IMO MSC.137(76) "Standards for ship manoeuvrability" §5.3 on the
//! recorded manoeuvres (definitions of MSC/Circ.1053, as the simulator's
//! `manoeuvres.rs` uses them):
//!
//! - turning ability: advance ≤ 4.5 L (distance along the approach course
//!   from the rudder order to 90° of heading change), tactical diameter ≤ 5 L
//!   (distance across it at 180°) — the standard asks for hard over;
//! - initial turning ability: with 10° rudder, 10° of heading change within
//!   2.5 L of track;
//! - yaw checking: 10°/10° zig-zag first overshoot ≤ 10° if L/V < 10 s,
//!   ≤ 20° if L/V ≥ 30 s, 5° + ½·(L/V)° between; second overshoot ≤ 25°,
//!   40°, 17.5° + 0.75·(L/V)°; 20°/20° first overshoot ≤ 25°.
//!
//! Positions are corrected for the current estimated on the approach
//! (module doc of [`super`]). Crossings are interpolated linearly between
//! grid samples; overshoots are taken on the heading smoothed over 2 s so
//! that gyro noise does not add to the maximum.

use super::record::Grid;
use super::{IdentifySettings, ManoeuvreKind, RecordedManoeuvre, SpeedSource};

/// Turning-circle figures of one recorded turn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurningCircleResult {
    pub execute_s: f64,
    /// Signed rudder step \[rad\] (+ starboard).
    pub rudder_rad: f64,
    pub approach_speed_mps: f64,
    pub advance_m: f64,
    pub transfer_m: f64,
    /// `None` when the turn did not reach 180° under the rudder.
    pub tactical_diameter_m: Option<f64>,
    /// Current taken out of the positions (north, east) \[m/s\], if estimated.
    pub current_ne_mps: Option<(f64, f64)>,
}

/// Initial turning ability of one 10° manoeuvre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialTurning {
    pub execute_s: f64,
    pub rudder_rad: f64,
    /// Track run from the order to 10° of heading change \[m\].
    pub distance_m: f64,
}

/// Zig-zag figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZigZagResult {
    pub execute_s: f64,
    /// First rudder step \[rad\] (signed).
    pub rudder_rad: f64,
    /// Heading change at the first reversal \[rad\] (unsigned).
    pub switch_heading_rad: f64,
    pub first_overshoot_rad: f64,
    /// `None` without a third rudder step (the second overshoot needs one).
    pub second_overshoot_rad: Option<f64>,
    pub approach_speed_mps: f64,
}

/// One criterion: value against limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Criterion {
    pub name: String,
    pub value: f64,
    pub limit: f64,
    pub pass: bool,
    /// Unit for people: "m" or "°" (value and limit are SI: m, rad).
    pub unit: &'static str,
    pub note: Option<String>,
}

/// The IMO figures and criteria.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MscReport {
    pub length_m: Option<f64>,
    pub turning_circles: Vec<TurningCircleResult>,
    pub initial_turning: Vec<InitialTurning>,
    pub zigzags: Vec<ZigZagResult>,
    /// Empty without a ship's length.
    pub criteria: Vec<Criterion>,
    pub notes: Vec<String>,
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 }
}

/// Current on the approach: least-squares ground velocity of the positions
/// minus the mean water velocity (log along the heading, plus the transverse
/// log where recorded). Needs speed through the water and ≥ 10 s of fixes.
fn approach_current(g: &Grid, m: &RecordedManoeuvre) -> Option<(f64, f64)> {
    let (a, e) = (m.index.approach_start, m.index.exec);
    let pts: Vec<(f64, f64, f64)> = (a..=e).filter_map(|i| g.ne_m[i].map(|(n, east)| (g.t_s[i], n, east))).collect();
    if pts.len() < 5 || pts[pts.len() - 1].0 - pts[0].0 < 10.0 {
        return None;
    }
    let tm = mean(&pts.iter().map(|p| p.0).collect::<Vec<_>>());
    let nm = mean(&pts.iter().map(|p| p.1).collect::<Vec<_>>());
    let em = mean(&pts.iter().map(|p| p.2).collect::<Vec<_>>());
    let stt: f64 = pts.iter().map(|p| (p.0 - tm).powi(2)).sum();
    let vn = pts.iter().map(|p| (p.0 - tm) * (p.1 - nm)).sum::<f64>() / stt;
    let ve = pts.iter().map(|p| (p.0 - tm) * (p.2 - em)).sum::<f64>() / stt;
    let (mut wn, mut we) = (0.0, 0.0);
    for i in a..=e {
        let (s, c) = g.heading_rad[i].sin_cos();
        let u = g.speed_mps[i];
        let v = g.transverse_mps[i].unwrap_or(0.0);
        wn += u * c - v * s;
        we += u * s + v * c;
    }
    let k = (e - a + 1) as f64;
    Some((vn - wn / k, ve - we / k))
}

fn smoothed_heading(g: &Grid, a: usize, b: usize) -> Vec<f64> {
    let hw = ((1.0 / g.dt_s).round() as usize).max(1);
    (a..=b)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(hw).max(a), (i + hw).min(b));
            mean(&g.heading_rad[lo..=hi])
        })
        .collect()
}

fn index_at(g: &Grid, t_s: f64) -> usize {
    (((t_s - g.t_s[0]) / g.dt_s).round().max(0.0) as usize).min(g.t_s.len() - 1)
}

fn turning_circle(g: &Grid, m: &RecordedManoeuvre, speed: SpeedSource) -> Option<TurningCircleResult> {
    let exec = m.index.exec;
    let hold_end = index_at(g, m.reversals_s[0]);
    let origin = g.ne_m[exec]?;
    let current = if speed == SpeedSource::ThroughWater { approach_current(g, m) } else { None };
    let (c_n, c_e) = current.unwrap_or((0.0, 0.0));
    let psi0 = g.heading_rad[exec];
    let (s0, c0) = psi0.sin_cos();
    let side = m.rudder_rad.signum();
    let t0 = g.t_s[exec];
    let local = |i: usize| -> Option<(f64, f64)> {
        let (n, e) = g.ne_m[i]?;
        let dt = g.t_s[i] - t0;
        let (dn, de) = (n - origin.0 - c_n * dt, e - origin.1 - c_e * dt);
        Some((dn * c0 + de * s0, side * (-dn * s0 + de * c0)))
    };
    let turned = |i: usize| side * (g.heading_rad[i] - psi0);
    let crossing = |mark: f64| -> Option<(f64, f64)> {
        for i in exec..hold_end {
            let (h0, h1) = (turned(i), turned(i + 1));
            if h0 < mark && h1 >= mark {
                let f = (mark - h0) / (h1 - h0);
                let (a, b) = (local(i)?, local(i + 1)?);
                return Some((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)));
            }
        }
        None
    };
    let at90 = crossing(std::f64::consts::FRAC_PI_2)?;
    let at180 = crossing(std::f64::consts::PI);
    Some(TurningCircleResult {
        execute_s: m.execute_s,
        rudder_rad: m.rudder_rad,
        approach_speed_mps: m.approach_speed_mps,
        advance_m: at90.0,
        transfer_m: at90.1,
        tactical_diameter_m: at180.map(|p| p.1),
        current_ne_mps: current,
    })
}

fn initial_turning(g: &Grid, m: &RecordedManoeuvre) -> Option<InitialTurning> {
    let exec = m.index.exec;
    let hold_end = index_at(g, m.reversals_s[0]);
    let side = m.rudder_rad.signum();
    let psi0 = g.heading_rad[exec];
    let mark = 10f64.to_radians();
    let mut run = 0.0;
    for i in exec..hold_end.min(g.t_s.len() - 1) {
        let (h0, h1) = (side * (g.heading_rad[i] - psi0), side * (g.heading_rad[i + 1] - psi0));
        let step = 0.5 * (g.speed_mps[i] + g.speed_mps[i + 1]) * g.dt_s;
        if h0 < mark && h1 >= mark {
            let f = (mark - h0) / (h1 - h0);
            return Some(InitialTurning {
                execute_s: m.execute_s,
                rudder_rad: m.rudder_rad,
                distance_m: run + f * step,
            });
        }
        run += step;
    }
    None
}

fn zigzag(g: &Grid, m: &RecordedManoeuvre) -> Option<ZigZagResult> {
    let exec = m.index.exec;
    let end = m.index.end;
    let psi = smoothed_heading(g, exec, end);
    let side = m.rudder_rad.signum();
    let rel = |i: usize| side * (psi[i - exec] - psi[0]);
    let r: Vec<usize> = m.reversals_s.iter().map(|&t| index_at(g, t).clamp(exec, end)).collect();
    if r.len() < 2 {
        return None;
    }
    // Overshoots are beyond the ordered switching heading (IMO; the
    // simulator's runner), which a 2 Hz record sees only to within a
    // sample's turn: the heading at the reversal, to the whole degree.
    let switch = (rel(r[0]).to_degrees().round()).to_radians();
    let first = (r[0]..=r[1]).map(|i| rel(i) - switch).fold(f64::NEG_INFINITY, f64::max);
    let second = if r.len() >= 3 {
        let switch2 = (-rel(r[1])).to_degrees().round().to_radians();
        Some((r[1]..=r[2]).map(|i| -rel(i) - switch2).fold(f64::NEG_INFINITY, f64::max))
    } else {
        None
    };
    Some(ZigZagResult {
        execute_s: m.execute_s,
        rudder_rad: m.rudder_rad,
        switch_heading_rad: switch,
        first_overshoot_rad: first.max(0.0),
        second_overshoot_rad: second.map(|x| x.max(0.0)),
        approach_speed_mps: m.approach_speed_mps,
    })
}

fn near_deg(x_rad: f64, deg: f64) -> bool {
    (x_rad.abs().to_degrees() - deg).abs() <= 1.0
}

pub(crate) fn evaluate(
    g: &Grid,
    manoeuvres: &[RecordedManoeuvre],
    speed: SpeedSource,
    s: &IdentifySettings,
) -> MscReport {
    let mut rep = MscReport { length_m: s.length_m, ..MscReport::default() };
    // Skipped manoeuvres too: a turning circle that lost too much speed for
    // the fit is still the turning circle the standard asks for.
    for m in manoeuvres {
        match m.kind {
            ManoeuvreKind::Turn | ManoeuvreKind::TwoPhaseTurn => {
                if let Some(tc) = turning_circle(g, m, speed) {
                    rep.turning_circles.push(tc);
                }
            }
            ManoeuvreKind::ZigZag => {
                if let Some(z) = zigzag(g, m) {
                    rep.zigzags.push(z);
                }
            }
        }
        if near_deg(m.rudder_rad, 10.0)
            && let Some(it) = initial_turning(g, m)
        {
            rep.initial_turning.push(it);
        }
    }
    if rep.turning_circles.iter().any(|c| c.current_ne_mps.is_none()) {
        rep.notes.push(match speed {
            SpeedSource::OverGround => {
                "positions not corrected for current (no speed through the water to tell it from)".into()
            }
            SpeedSource::ThroughWater => {
                "positions not corrected for current on some turns (approach too short)".into()
            }
        });
    }
    let Some(l) = s.length_m.filter(|l| l.is_finite() && *l > 0.0) else {
        if !(rep.turning_circles.is_empty() && rep.zigzags.is_empty() && rep.initial_turning.is_empty()) {
            rep.notes.push("no ship's length (--ship or --length-m): figures without the IMO limits".into());
        }
        return rep;
    };
    let deg = |x: f64| x.to_radians();
    let (mut criteria, mut notes) = (Vec::new(), Vec::new());
    // MSC.137(76) 5.3.1 is for the turning circle at hard over (35° on
    // most ships); a circle at less rudder is no test of it, and is given as
    // figures only.
    let hard_over = 30f64.to_radians();
    for tc in &rep.turning_circles {
        if tc.rudder_rad.abs() < hard_over {
            continue;
        }
        let at = format!(
            "{:.0}° {} at {:.1} kn, t = {:.0} s",
            tc.rudder_rad.abs().to_degrees(),
            if tc.rudder_rad > 0.0 { "stbd" } else { "port" },
            usv_navmath::units::mps_to_knots(tc.approach_speed_mps),
            tc.execute_s
        );
        let mut push = |name: String, value: f64, limit: f64| {
            criteria.push(Criterion { name, value, limit, pass: value <= limit, unit: "m", note: None })
        };
        push(format!("advance ({at})"), tc.advance_m, 4.5 * l);
        if let Some(td) = tc.tactical_diameter_m {
            push(format!("tactical diameter ({at})"), td, 5.0 * l);
        }
    }
    if !rep.turning_circles.is_empty() && rep.turning_circles.iter().all(|c| c.rudder_rad.abs() < hard_over) {
        notes.push(
            "turning ability (advance ≤ 4.5 L, tactical diameter ≤ 5 L) is judged at hard over; the record's \
             turning circles are at less rudder and are given as figures only"
                .to_owned(),
        );
    }
    for it in &rep.initial_turning {
        criteria.push(Criterion {
            name: format!("track to 10° heading change with 10° rudder (t = {:.0} s)", it.execute_s),
            value: it.distance_m,
            limit: 2.5 * l,
            pass: it.distance_m <= 2.5 * l,
            unit: "m",
            note: None,
        });
    }
    for z in &rep.zigzags {
        let lv = l / z.approach_speed_mps;
        let (first, second) = if near_deg(z.rudder_rad, 10.0) && near_deg(z.switch_heading_rad, 10.0) {
            let (f, s2) = if lv < 10.0 {
                (10.0, 25.0)
            } else if lv >= 30.0 {
                (20.0, 40.0)
            } else {
                (5.0 + 0.5 * lv, 17.5 + 0.75 * lv)
            };
            (Some(f), Some(s2))
        } else if near_deg(z.rudder_rad, 20.0) && near_deg(z.switch_heading_rad, 20.0) {
            (Some(25.0), None)
        } else {
            notes.push(format!(
                "zig-zag {:.0}°/{:.0}° at t = {:.0} s is neither 10°/10° nor 20°/20°: no IMO limit",
                z.rudder_rad.abs().to_degrees(),
                z.switch_heading_rad.to_degrees(),
                z.execute_s
            ));
            (None, None)
        };
        let name = format!(
            "{:.0}°/{:.0}° zig-zag (L/V = {lv:.1} s, t = {:.0} s)",
            z.rudder_rad.abs().to_degrees(),
            z.switch_heading_rad.to_degrees(),
            z.execute_s
        );
        if let Some(f) = first {
            criteria.push(Criterion {
                name: format!("first overshoot, {name}"),
                value: z.first_overshoot_rad,
                limit: deg(f),
                pass: z.first_overshoot_rad <= deg(f),
                unit: "°",
                note: None,
            });
        }
        if let (Some(s2), Some(v)) = (second, z.second_overshoot_rad) {
            criteria.push(Criterion {
                name: format!("second overshoot, {name}"),
                value: v,
                limit: deg(s2),
                pass: v <= deg(s2),
                unit: "°",
                note: None,
            });
        }
    }
    rep.criteria = criteria;
    rep.notes.extend(notes);
    rep
}
