//! The recording on one uniform time grid: heading unwrapped, rate of turn
//! (gyro ROT or differentiated heading), rudder, speed, positions; split
//! into runs without gaps.

use super::{IdentifySettings, RateSource, Record, RudderSource};
use usv_navmath::Ellipsoid;
use usv_navmath::angle::wrap_pi;
use usv_navmath::geodetic::ned_between;

/// The record resampled.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    pub dt_s: f64,
    pub t_s: Vec<f64>,
    /// Unwrapped heading \[rad\] (continuous through 0/2π).
    pub heading_rad: Vec<f64>,
    pub rate_radps: Vec<f64>,
    pub rudder_rad: Vec<f64>,
    pub speed_mps: Vec<f64>,
    /// Transverse speed through the water (+ starboard), where recorded.
    pub transverse_mps: Vec<Option<f64>>,
    /// CG north, east from the first position \[m\], where recorded.
    pub ne_m: Vec<Option<(f64, f64)>>,
    /// Contiguous stretches `[start, end)` where every required series is valid.
    pub runs: Vec<(usize, usize)>,
    pub rate_source: RateSource,
    pub notes: Vec<String>,
}

/// Finite samples in time order, one per time (the last of equal times).
fn clean(samples: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = samples.filter(|(t, x)| t.is_finite() && x.is_finite()).collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(v.len());
    for s in v {
        match out.last_mut() {
            Some(last) if last.0 == s.0 => *last = s,
            _ => out.push(s),
        }
    }
    out
}

/// Linear interpolation of `s` at the (increasing) times `t`; `None` outside
/// the samples or across a gap longer than `max_gap_s`.
fn resample(s: &[(f64, f64)], t: &[f64], max_gap_s: f64) -> Vec<Option<f64>> {
    let mut out = Vec::with_capacity(t.len());
    let mut j = 0usize;
    for &tk in t {
        while j + 1 < s.len() && s[j + 1].0 <= tk {
            j += 1;
        }
        let v = match s.get(j) {
            None => None,
            Some(&(tj, vj)) if tj == tk => Some(vj),
            Some(&(tj, _)) if tj > tk => None,
            Some(&(tj, vj)) => match s.get(j + 1) {
                Some(&(tn, vn)) if tn - tj <= max_gap_s => Some(vj + (vn - vj) * (tk - tj) / (tn - tj)),
                _ => None,
            },
        };
        out.push(v);
    }
    out
}

/// A step signal (each sample holds until the next: a rudder order) as its
/// mean over each grid cell `[t − dt/2, t + dt/2]`. Linear interpolation
/// between these means keeps the integral of the signal, so a step between
/// grid points acts at its true time on the heading, not at the nearest grid
/// point (a step sampled at the grid's own instants would otherwise always be
/// off by half a step, and T2 would soak the difference up). `None` where the
/// cell reaches before the first sample or over a gap.
fn cell_means_of_steps(s: &[(f64, f64)], t: &[f64], dt: f64, max_gap_s: f64) -> Vec<Option<f64>> {
    let mut out = Vec::with_capacity(t.len());
    let mut j = 0usize;
    for &tk in t {
        let (a, b) = (tk - 0.5 * dt, tk + 0.5 * dt);
        while j + 1 < s.len() && s[j + 1].0 <= a {
            j += 1;
        }
        if s.is_empty() || s[j].0 > a || j + 1 >= s.len() && s[j].0 < b && b - s[j].0 > max_gap_s {
            out.push(None);
            continue;
        }
        let (mut acc, mut k, mut from, mut ok) = (0.0, j, a, true);
        loop {
            let until = s.get(k + 1).map_or(b, |n| n.0.min(b));
            if s.get(k + 1).map_or(b - s[k].0, |n| n.0 - s[k].0) > max_gap_s {
                ok = false;
                break;
            }
            acc += s[k].1 * (until - from);
            if until >= b {
                break;
            }
            from = until;
            k += 1;
        }
        out.push(ok.then_some(acc / dt));
    }
    out
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len() / 2])
}

/// Why the record cannot be put on a grid.
pub(crate) fn build(record: &Record, settings: &IdentifySettings) -> Result<Grid, String> {
    let mut notes = Vec::new();
    // Unwrap the heading sample by sample before interpolating, so that an
    // interpolation across north does not swing through 180°.
    let mut heading_raw: Vec<(f64, f64)> = clean(record.heading.iter().map(|h| (h.t_s, h.heading_rad)));
    let mut prev: Option<f64> = None;
    for s in heading_raw.iter_mut() {
        let u = match prev {
            None => s.1,
            Some(p) => p + wrap_pi(s.1 - p),
        };
        s.1 = u;
        prev = Some(u);
    }
    let rot = clean(record.heading.iter().filter_map(|h| h.rate_of_turn_radps.map(|r| (h.t_s, r))));
    let rudder = clean(record.rudder.iter().copied());
    let speed = clean(record.speed.iter().copied());
    for (name, s) in [("heading", &heading_raw), ("rudder", &rudder), ("speed", &speed)] {
        if s.len() < 10 {
            return Err(format!("{} {name} samples: a record needs heading, rudder and speed series", s.len()));
        }
    }
    let dt = match settings.sample_interval_s {
        Some(dt) if dt.is_finite() && dt > 0.0 => dt.clamp(0.05, 2.0),
        _ => {
            let intervals: Vec<f64> = heading_raw.windows(2).map(|w| w[1].0 - w[0].0).collect();
            median(intervals).unwrap_or(1.0).clamp(0.2, 1.0)
        }
    };
    let start = heading_raw[0].0.max(rudder[0].0).max(speed[0].0);
    let end = heading_raw[heading_raw.len() - 1].0.min(rudder[rudder.len() - 1].0).min(speed[speed.len() - 1].0);
    if end <= start + 10.0 * dt {
        return Err(format!(
            "heading, rudder and speed overlap for {:.1} s only: nothing to identify",
            (end - start).max(0.0)
        ));
    }
    let n = ((end - start) / dt).floor() as usize + 1;
    if n > 5_000_000 {
        return Err(format!("{:.0} s at {dt} s steps is more than this tool handles at once", end - start));
    }
    let t: Vec<f64> = (0..n).map(|i| start + i as f64 * dt).collect();
    let gap = settings.max_gap_s;
    let heading = resample(&heading_raw, &t, gap);
    let rudder_g = match record.rudder_source {
        RudderSource::Order => cell_means_of_steps(&rudder, &t, dt, gap),
        RudderSource::Feedback => resample(&rudder, &t, gap),
    };
    let speed_g = resample(&speed, &t, gap);

    // Differentiated heading: central difference over ±1 s (at least one step).
    let m = ((1.0 / dt).round() as usize).max(1);
    let diff: Vec<Option<f64>> = (0..n)
        .map(|i| {
            if i < m || i + m >= n {
                return None;
            }
            match (heading[i - m], heading[i + m]) {
                (Some(a), Some(b)) => Some((b - a) / (2.0 * m as f64 * dt)),
                _ => None,
            }
        })
        .collect();
    let rot_g = resample(&rot, &t, gap);
    let rot_share = rot.len() as f64 / heading_raw.len() as f64;
    let mut rate_source = if rot_share >= 0.9 { RateSource::Gyro } else { RateSource::DifferentiatedHeading };
    if rate_source == RateSource::DifferentiatedHeading && !rot.is_empty() {
        notes.push(format!(
            "rate of turn valid on {:.0} % of the heading samples only: differentiated heading used",
            100.0 * rot_share
        ));
    }
    if rate_source == RateSource::Gyro {
        // The gyro's ROT against the heading's own derivative, both averaged
        // over the same ±1 s: a rate with the wrong sign or scale (a
        // misconfigured ROT sentence) is not trusted. Only where the two
        // correlate well does a scale mean anything (noise decorrelates them).
        let (mut dd, mut dr, mut rr) = (0.0, 0.0, 0.0);
        for i in m..n.saturating_sub(m) {
            let window = &rot_g[i - m..=i + m];
            let (Some(d), true) = (diff[i], window.iter().all(Option::is_some)) else { continue };
            let r = window.iter().flatten().sum::<f64>() / window.len() as f64;
            dd += d * d;
            dr += d * r;
            rr += r * r;
        }
        if dd > 0.0 && rr > 0.0 {
            let rho = dr / (dd * rr).sqrt();
            let slope = (dd / rr).sqrt();
            if rho < -0.5 || (rho > 0.8 && !(0.75..=1.33).contains(&slope)) {
                notes.push(format!(
                    "the gyro's rate of turn disagrees with the heading's derivative (correlation {rho:.2}, scale \
                     {slope:.2}: sign or scale wrong?): differentiated heading used instead"
                ));
                rate_source = RateSource::DifferentiatedHeading;
            }
        }
    }
    let rate = if rate_source == RateSource::Gyro { rot_g } else { diff };

    let transverse = clean(record.transverse_speed.iter().copied());
    let transverse_g = if transverse.is_empty() { vec![None; n] } else { resample(&transverse, &t, gap) };
    let ne = positions(record, &t, gap);

    let mut runs = Vec::new();
    let mut open: Option<usize> = None;
    for i in 0..=n {
        let ok = i < n
            && heading[i].is_some()
            && rate[i].is_some()
            && rudder_g[i].is_some()
            && speed_g[i].is_some_and(|u| u >= 0.0);
        match (ok, open) {
            (true, None) => open = Some(i),
            (false, Some(s)) => {
                if i - s >= 2 {
                    runs.push((s, i));
                }
                open = None;
            }
            _ => {}
        }
    }
    if runs.len() > 1 {
        notes.push(format!(
            "the record has {} stretches without gaps longer than {gap} s; manoeuvres do not span gaps",
            runs.len()
        ));
    }
    let val = |v: Vec<Option<f64>>| v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect::<Vec<f64>>();
    // The speed scaling needs the speed's trend, not the log's noise (which
    // would otherwise enter the model as a noisy gain): a centred 10 s mean
    // within each run.
    let mut speed = val(speed_g);
    let hw = ((5.0 / dt).round() as usize).max(1);
    for &(a, b) in &runs {
        let raw: Vec<f64> = speed[a..b].to_vec();
        let mut prefix = vec![0.0; raw.len() + 1];
        for (i, u) in raw.iter().enumerate() {
            prefix[i + 1] = prefix[i] + u;
        }
        for i in 0..raw.len() {
            let (lo, hi) = (i.saturating_sub(hw), (i + hw + 1).min(raw.len()));
            speed[a + i] = (prefix[hi] - prefix[lo]) / (hi - lo) as f64;
        }
    }
    Ok(Grid {
        dt_s: dt,
        t_s: t,
        heading_rad: val(heading),
        rate_radps: val(rate),
        rudder_rad: val(rudder_g),
        speed_mps: speed,
        transverse_mps: transverse_g,
        ne_m: ne,
        runs,
        rate_source,
        notes,
    })
}

/// CG positions as north/east metres from the first fix, on the grid.
fn positions(record: &Record, t: &[f64], gap: f64) -> Vec<Option<(f64, f64)>> {
    let fixes: Vec<_> =
        record.positions.iter().filter(|p| p.t_s.is_finite() && p.position.is_valid()).copied().collect();
    let Some(origin) = fixes.first().map(|p| p.position) else {
        return vec![None; t.len()];
    };
    let ell = Ellipsoid::WGS84;
    let ne: Vec<(f64, f64, f64)> = fixes
        .iter()
        .map(|p| {
            let d = ned_between(&ell, &origin, &p.position);
            (p.t_s, d.x, d.y)
        })
        .collect();
    // GNSS more than 2 s apart is a gap at any fix rate a ship uses.
    let gap = gap.max(2.0);
    let north = resample(&clean(ne.iter().map(|p| (p.0, p.1))), t, gap);
    let east = resample(&clean(ne.iter().map(|p| (p.0, p.2))), t, gap);
    north.into_iter().zip(east).map(|(a, b)| a.zip(b)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resampling_interpolates_and_respects_gaps() {
        let s = vec![(0.0, 0.0), (1.0, 10.0), (2.0, 20.0), (10.0, 100.0)];
        let r = resample(&s, &[-1.0, 0.0, 0.5, 2.0, 3.0, 10.0, 11.0], 3.0);
        assert_eq!(r, vec![None, Some(0.0), Some(5.0), Some(20.0), None, Some(100.0), None]);
        let c = clean(vec![(1.0, 1.0), (0.0, f64::NAN), (0.5, 2.0), (1.0, 3.0)].into_iter());
        assert_eq!(c, vec![(0.5, 2.0), (1.0, 3.0)]);
    }

    #[test]
    fn step_signal_cell_means_keep_the_step_time() {
        // Orders at 0, 1, 2.3, 3, 4 s; the level 1 from t = 2.3 s. Grid
        // 0.5 s: the cell [2.25, 2.75] of t = 2.5 s is 0.05 s at 0 and 0.45 s
        // at 1, mean 0.9; the cell of 2.0 s ends at 2.25 s, before the step.
        let s = vec![(0.0, 0.0), (1.0, 0.0), (2.3, 1.0), (3.0, 1.0), (4.0, 1.0)];
        let t = [1.0, 1.5, 2.0, 2.5, 3.0, 3.5];
        let m = cell_means_of_steps(&s, &t, 0.5, 3.0);
        let want = [0.0, 0.0, 0.0, 0.9, 1.0, 1.0];
        for (got, w) in m.iter().zip(want) {
            assert!(got.is_some_and(|g| (g - w).abs() < 1e-12), "{m:?}");
        }
        // Before the first sample, and longer than the largest gap past the
        // last: unknown (a step signal holds its last value for that long).
        assert_eq!(cell_means_of_steps(&s, &[0.0], 0.5, 3.0), vec![None]);
        assert_eq!(cell_means_of_steps(&s, &[4.0, 7.5], 0.5, 3.0), vec![Some(1.0), None]);
    }
}
