//! Depth under the keel from the echo sounder, its spike filter and its
//! trend.
//!
//! - **Depth under the keel** ([`under_keel_m`]): `Depth.below_keel_m` when
//!   the sounder's sample carries it (the sensor bridge computes it from the
//!   DPT offset or its own parameters), else `below_transducer_m − (draught −
//!   transducer depth)` from this monitor's parameters (or the plan's
//!   draught). A sounding of exactly 0 m is the "no bottom" of many sounders
//!   (and of the bottom lost in aerated water): refused and counted, never a
//!   depth.
//! - **Spikes**: the shallow-water test is made on the median of the last
//!   `median_samples` soundings, so fewer than half of them (two of five by
//!   default) being spikes — fish, wake, a second echo — changes nothing.
//! - **Trend** ([`robust_trend`]): a straight line d(t) = a + b·t fitted by
//!   least squares to the soundings of the last `trend_window_s`, after the
//!   outliers were taken out. The outliers are found against a robust line
//!   that spikes cannot pull: the median of the slopes between each sounding
//!   and the one half the window later (a Theil–Sen estimator on n/2 pairs,
//!   breakdown point 25 %), its intercept the median of d − b·t. A sounding
//!   is an outlier when its residual from that line exceeds
//!   `outlier_threshold` robust standard deviations (1.4826 × the median
//!   absolute residual, at least `depth_noise_floor_m`).

use crate::Rejection;
use usv_msgs::usv::Depth;

/// The keel cannot be further than this above the transducer or the bottom
/// this far above the keel \[m\] (a draught): beyond, the value is garbage.
const MAX_KEEL_OFFSET_M: f64 = 30.0;

/// The robust standard deviation of a normal sample from its median
/// absolute deviation.
const MAD_TO_SIGMA: f64 = 1.4826;

/// Depth under the keel of one sounding \[m\] (negative: the reading puts the
/// bottom above the keel, which a spike does), or why it is refused.
pub fn under_keel_m(
    d: &Depth,
    transducer_depth_m: Option<f64>,
    draught_m: Option<f64>,
    max_depth_m: f64,
) -> Result<f64, Rejection> {
    let bt = d.below_transducer_m;
    if !bt.is_finite() {
        return Err(Rejection::DepthNotFinite);
    }
    if bt < 0.0 {
        return Err(Rejection::DepthNegative);
    }
    if bt == 0.0 {
        return Err(Rejection::DepthBottomLost);
    }
    if bt > max_depth_m {
        return Err(Rejection::DepthOutOfRange);
    }
    if d.below_keel_valid {
        let k = d.below_keel_m;
        if !k.is_finite() {
            return Err(Rejection::DepthNotFinite);
        }
        if (k - bt).abs() > MAX_KEEL_OFFSET_M {
            return Err(Rejection::DepthOutOfRange);
        }
        return Ok(k);
    }
    match (transducer_depth_m, draught_m) {
        (Some(t), Some(dr)) => Ok(bt - (dr - t)),
        _ => Err(Rejection::DepthNoKeelReference),
    }
}

/// Median of a non-empty slice (the mean of the middle two for an even
/// count); `None` when empty. NaN-free input expected (soundings are
/// checked on entry).
pub fn median(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) })
}

/// A straight line fitted to the depth under the keel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trend {
    /// The line's depth at t = 0 (now) \[m\].
    pub depth_now_m: f64,
    /// Its slope \[m/s\]: negative when the water shoals.
    pub slope_mps: f64,
    /// Standard error of the slope \[m/s\] (least squares, from the inliers'
    /// residuals; 0 for an exact line).
    pub slope_sigma_mps: f64,
    /// Soundings fitted and soundings left out as outliers.
    pub inliers: usize,
    pub outliers: usize,
    /// Time from the first to the last inlier \[s\].
    pub span_s: f64,
}

impl Trend {
    /// When the line reaches `safety_m` \[s from now\]: 0 when it is already
    /// at or below it and falling, `None` when it is not falling.
    pub fn time_to_m(&self, safety_m: f64) -> Option<f64> {
        if self.slope_mps.is_nan() || self.slope_mps >= 0.0 {
            return None;
        }
        Some(((safety_m - self.depth_now_m) / self.slope_mps).max(0.0))
    }
}

/// The robust least-squares line through `(t_s, depth_m)` samples (time
/// relative to now, ascending), or `None` with fewer than `min_samples`
/// inliers spanning at least `min_span_s`.
pub fn robust_trend(
    samples: &[(f64, f64)],
    outlier_threshold: f64,
    noise_floor_m: f64,
    min_samples: usize,
    min_span_s: f64,
) -> Option<Trend> {
    let n = samples.len();
    if n < min_samples.max(3) {
        return None;
    }
    // Robust seed: median of the slopes of pairs half the window apart.
    let h = n / 2;
    let slopes: Vec<f64> = (0..n - h)
        .filter_map(|i| {
            let (t0, d0) = samples[i];
            let (t1, d1) = samples[i + h];
            (t1 > t0).then(|| (d1 - d0) / (t1 - t0))
        })
        .collect();
    let b0 = median(&slopes)?;
    let a0 = median(&samples.iter().map(|(t, d)| d - b0 * t).collect::<Vec<_>>())?;
    let abs_res: Vec<f64> = samples.iter().map(|(t, d)| (d - (a0 + b0 * t)).abs()).collect();
    let sigma = (MAD_TO_SIGMA * median(&abs_res)?).max(noise_floor_m);
    let inliers: Vec<(f64, f64)> =
        samples.iter().zip(&abs_res).filter(|(_, r)| **r <= outlier_threshold * sigma).map(|(s, _)| *s).collect();
    let m = inliers.len();
    if m < min_samples.max(3) {
        return None;
    }
    let span = inliers[m - 1].0 - inliers[0].0;
    if span.is_nan() || span < min_span_s || span <= 0.0 {
        return None;
    }
    // Least squares on the inliers, about their mean time.
    let mf = m as f64;
    let t_mean = inliers.iter().map(|s| s.0).sum::<f64>() / mf;
    let d_mean = inliers.iter().map(|s| s.1).sum::<f64>() / mf;
    let sxx: f64 = inliers.iter().map(|(t, _)| (t - t_mean).powi(2)).sum();
    let sxy: f64 = inliers.iter().map(|(t, d)| (t - t_mean) * (d - d_mean)).sum();
    if sxx.is_nan() || sxx <= 0.0 {
        return None;
    }
    let b = sxy / sxx;
    let a = d_mean - b * t_mean;
    let rss: f64 = inliers.iter().map(|(t, d)| (d - (a + b * t)).powi(2)).sum();
    let slope_sigma = (rss / (mf - 2.0) / sxx).sqrt();
    Some(Trend {
        depth_now_m: a,
        slope_mps: b,
        slope_sigma_mps: if slope_sigma.is_finite() { slope_sigma } else { 0.0 },
        inliers: m,
        outliers: n - m,
        span_s: span,
    })
}
