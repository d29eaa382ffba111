//! Cutting the record into manoeuvres: rudder plateaus (the rudder held
//! still), a steady straight approach, then the rudder steps of a turn, a
//! turn with counter-rudder (seed 003's two-phase turn) or a zig-zag.

use super::record::Grid;
use super::{IdentifySettings, ManoeuvreKind, RecordedManoeuvre};

/// The rudder held within the tolerance from `start` to `end` (inclusive
/// grid indices).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Plateau {
    pub start: usize,
    pub end: usize,
    pub level_rad: f64,
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 }
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s.get(s.len() / 2).copied().unwrap_or(0.0)
}

/// Plateaus of the rudder within one run `[a, b)`: samples where the
/// 1 s-smoothed rudder changes by less than the tolerance over ±0.5 s,
/// stretches of at least 2 s, neighbours at the same level (within the
/// tolerance, less than 3 s apart) merged.
pub(crate) fn plateaus(g: &Grid, a: usize, b: usize, s: &IdentifySettings) -> Vec<Plateau> {
    let dt = g.dt_s;
    let hw = ((0.5 / dt).round() as usize).max(1);
    let delta = &g.rudder_rad[a..b];
    let n = delta.len();
    let smooth: Vec<f64> = (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(hw), (i + hw + 1).min(n));
            mean(&delta[lo..hi])
        })
        .collect();
    let moving: Vec<bool> = (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(hw), (i + hw).min(n - 1));
            (smooth[hi] - smooth[lo]).abs() > s.rudder_tolerance_rad
        })
        .collect();
    let min_len = ((2.0 / dt).ceil() as usize).max(2);
    let mut raw: Vec<Plateau> = Vec::new();
    let mut i = 0;
    while i < n {
        if moving[i] {
            i += 1;
            continue;
        }
        let st = i;
        while i < n && !moving[i] {
            i += 1;
        }
        if i - st >= min_len {
            // The smoothing window blurs the edges by its half-width: the
            // hold runs on as long as the rudder itself stays at the level.
            let level = median(&delta[st..i]);
            let (mut lo, mut hi) = (st, i - 1);
            while lo > 0 && (delta[lo - 1] - level).abs() <= s.rudder_tolerance_rad {
                lo -= 1;
            }
            while hi + 1 < n && (delta[hi + 1] - level).abs() <= s.rudder_tolerance_rad {
                hi += 1;
            }
            raw.push(Plateau { start: a + lo, end: a + hi, level_rad: level });
        }
    }
    let mut merged: Vec<Plateau> = Vec::new();
    for p in raw {
        match merged.last_mut() {
            Some(q)
                if (q.level_rad - p.level_rad).abs() <= s.rudder_tolerance_rad
                    && p.start.saturating_sub(q.end) as f64 * dt < 3.0 =>
            {
                q.end = q.end.max(p.end);
                q.level_rad = median(&g.rudder_rad[q.start..=q.end]);
            }
            _ => merged.push(p),
        }
    }
    merged
}

/// The approach window at the end of `p`, if it is a steady straight
/// course: its last `approach_min_s` with the rate of turn small and not
/// drifting, extended back (up to `approach_max_s`) while the rate, averaged
/// over ±2 s, stays within 0.3·`quiet_rate_radps` of that — so a ship still
/// settling from the previous manoeuvre is not taken as being at rest,
/// which the fit's zero initial state assumes. `Err` says why not.
fn approach(g: &Grid, p: &Plateau, s: &IdentifySettings) -> Result<(usize, usize), String> {
    let dt = g.dt_s;
    let dur = (p.end - p.start) as f64 * dt;
    let min_len = ((s.approach_min_s / dt).ceil() as usize).max(2);
    if p.end - p.start < min_len {
        return Err(format!(
            "the rudder was steady for {dur:.0} s before, less than the {:.0} s of straight approach asked",
            s.approach_min_s
        ));
    }
    let core = p.end - min_len;
    let r = &g.rate_radps[core..=p.end];
    let half = r.len() / 2;
    let (m, m1, m2) = (mean(r), mean(&r[..half]), mean(&r[half..]));
    if m.abs() > s.quiet_rate_radps || (m2 - m1).abs() > 0.5 * s.quiet_rate_radps {
        return Err(format!(
            "not from a steady straight course: rate of turn {:.3}°/s (first half {:.3}, second {:.3}) in the {:.0} s \
             before the rudder order",
            m.to_degrees(),
            m1.to_degrees(),
            m2.to_degrees(),
            s.approach_min_s
        ));
    }
    let hw = ((2.0 / dt).round() as usize).max(1);
    let smooth = |i: usize| mean(&g.rate_radps[i.saturating_sub(hw).max(p.start)..=(i + hw).min(p.end)]);
    let max_len = ((s.approach_max_s / dt) as usize).max(min_len);
    let mut a = core;
    while a > p.start && p.end - a < max_len && (smooth(a - 1) - m).abs() <= 0.3 * s.quiet_rate_radps {
        a -= 1;
    }
    Ok((a, p.end))
}

/// The last index at the approach level before the rudder left it (the
/// execute time of the order).
fn execute_index(g: &Grid, p: &Plateau, next: &Plateau, s: &IdentifySettings) -> usize {
    let mut i = p.end;
    while i + 1 < next.start && (g.rudder_rad[i + 1] - p.level_rad).abs() <= 0.5 * s.rudder_tolerance_rad {
        i += 1;
    }
    i
}

/// What the segmentation found: manoeuvres, and rudder activity that is not
/// one (with why).
pub(crate) struct Segmentation {
    pub manoeuvres: Vec<RecordedManoeuvre>,
    pub not_manoeuvres: Vec<(f64, String)>,
}

pub(crate) fn segment(g: &Grid, s: &IdentifySettings) -> Segmentation {
    let mut out = Segmentation { manoeuvres: Vec::new(), not_manoeuvres: Vec::new() };
    let dt = g.dt_s;
    for &(a, b) in &g.runs {
        let ps = plateaus(g, a, b, s);
        let mut i = 0;
        while i < ps.len() {
            let p0 = ps[i];
            // Active plateaus: until the rudder is back at the approach level.
            let mut j = i + 1;
            while j < ps.len() && (ps[j].level_rad - p0.level_rad).abs() > s.rudder_tolerance_rad {
                j += 1;
            }
            let actives: Vec<Plateau> = ps[i + 1..j].to_vec();
            if actives.is_empty() {
                i = j;
                continue;
            }
            let d1 = actives[0].level_rad - p0.level_rad;
            let t_exec = g.t_s[execute_index(g, &p0, &actives[0], s)];
            if d1.abs() < s.min_rudder_step_rad {
                out.not_manoeuvres.push((
                    t_exec,
                    format!(
                        "rudder step of {:.1}° is below the {:.1}° asked: too small to excite the ship above the noise",
                        d1.abs().to_degrees(),
                        s.min_rudder_step_rad.to_degrees()
                    ),
                ));
                i = j;
                continue;
            }
            let (approach_start, approach_end) = match approach(g, &p0, s) {
                Ok(w) => w,
                Err(why) => {
                    out.not_manoeuvres.push((t_exec, format!("rudder {:+.1}°: {why}", d1.to_degrees())));
                    i = j;
                    continue;
                }
            };
            let exec = execute_index(g, &p0, &actives[0], s);
            let levels: Vec<f64> = actives.iter().map(|p| p.level_rad - p0.level_rad).collect();
            let similar = |x: f64| (x.abs() - d1.abs()).abs() <= s.rudder_tolerance_rad.max(0.15 * d1.abs());
            let alternating = levels.windows(2).all(|w| w[0].signum() != w[1].signum());
            let (kind, used, note) = if levels.len() == 1 {
                (ManoeuvreKind::Turn, 1, None)
            } else if levels.len() == 2 && alternating && similar(levels[1]) {
                (ManoeuvreKind::TwoPhaseTurn, 2, None)
            } else if levels.len() >= 3 && alternating && levels.iter().all(|&x| similar(x)) {
                (ManoeuvreKind::ZigZag, levels.len(), None)
            } else {
                let shown: Vec<String> = levels.iter().map(|x| format!("{:+.1}°", x.to_degrees())).collect();
                (
                    ManoeuvreKind::Turn,
                    1,
                    Some(format!(
                        "rudder then went to {} (not a standard manoeuvre): only the first hold is used",
                        shown[1..].join(", ")
                    )),
                )
            };
            let last_active = actives[used - 1];
            // Tail: the response after the last rudder step of the manoeuvre,
            // while the rudder is still (back at the approach level, or the
            // next level when only the first hold is used).
            let end = if used == actives.len() {
                match ps.get(j) {
                    Some(trim) => {
                        let tail = ((s.tail_max_s / dt) as usize).min(trim.end - last_active.end);
                        last_active.end + tail
                    }
                    None => b - 1,
                }
            } else {
                last_active.end
            };
            let hold_s = (actives[0].end - exec) as f64 * dt;
            let approach_speed = mean(&g.speed_mps[approach_start..=approach_end]);
            let mut m = RecordedManoeuvre {
                kind,
                approach_start_s: g.t_s[approach_start],
                execute_s: g.t_s[exec],
                end_s: g.t_s[end],
                rudder_rad: d1,
                levels_rad: levels[..used].to_vec(),
                reversals_s: actives[..used].iter().map(|p| g.t_s[p.end]).collect(),
                hold_s,
                approach_trim_rad: p0.level_rad,
                approach_speed_mps: approach_speed,
                approach_heading_rad: g.heading_rad[exec],
                max_speed_change: 0.0,
                skipped: None,
                notes: note.into_iter().collect(),
                index: Indices { approach_start, exec, end },
            };
            let u = &g.speed_mps[exec..=end];
            let change = u.iter().map(|x| (x / approach_speed - 1.0).abs()).fold(0.0, f64::max);
            m.max_speed_change = change;
            if approach_speed < s.min_speed_mps {
                m.skipped = Some(format!(
                    "approach speed {:.2} m/s is below {:.2} m/s: Nomoto's model is for a ship making way",
                    approach_speed, s.min_speed_mps
                ));
            } else if change > s.max_speed_change {
                m.skipped = Some(format!(
                    "speed changed by up to {:.0} % of the approach speed {:.1} kn during the manoeuvre (limit {:.0} %): \
                     beyond what the speed-scaled model can be trusted with",
                    100.0 * change,
                    usv_navmath::units::mps_to_knots(approach_speed),
                    100.0 * s.max_speed_change
                ));
            } else if hold_s < s.min_hold_s {
                m.skipped = Some(format!(
                    "rudder held {hold_s:.1} s, less than the {:.0} s asked: too short a step",
                    s.min_hold_s
                ));
            }
            out.manoeuvres.push(m);
            i = j;
        }
    }
    out
}

/// Grid indices of a manoeuvre: approach window start, execute, end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Indices {
    pub approach_start: usize,
    pub exec: usize,
    pub end: usize,
}
