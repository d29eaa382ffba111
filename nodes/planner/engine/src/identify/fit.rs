//! The models fitted and the least-squares machinery: linear Nomoto models
//! driven by the recorded rudder, output error on the rate of turn,
//! Levenberg–Marquardt, covariance from the Jacobian.
//!
//! Second order (the seed 003 model): `T1·T2·r̈ + (T1 + T2)·ṙ + r = K·δ`,
//! whose response to a rudder step β from rest is seed 003's
//! `ω1(t) = aω·[1 − (T1·e^(−t/T1) − T2·e^(−t/T2))/(T1 − T2)]` with aω = K·β.
//! First order (Nomoto 1957): `T·ṙ + r = K·δ`.
//!
//! Speed scaling (Nomoto's non-dimensional constants, as the ship file and
//! the simulator assume): at the speed ratio s = U/U_ref, K → K·s and
//! T → T/s. The recorded speed drives the model, so a ship that slows in the
//! turn is fitted with the same speed-free constants (curvature per radian
//! of rudder K/U, lag lengths T·U) throughout.

use nalgebra::{DMatrix, DVector};

/// One manoeuvre's data on the uniform grid, ready for the fit.
#[derive(Debug, Clone)]
pub(crate) struct FitData {
    pub dt_s: f64,
    /// Rudder deviation from the approach trim, δ − δ0 \[rad\].
    pub input_rad: Vec<f64>,
    /// Rate-of-turn deviation from the approach, r − r0 \[rad/s\].
    pub rate_radps: Vec<f64>,
    /// U/U_ref at each sample (speed scaling).
    pub speed_ratio: Vec<f64>,
}

impl FitData {
    pub fn len(&self) -> usize {
        self.rate_radps.len()
    }
}

/// Model coefficients at the reference speed: gain K \[1/s\], and either one
/// time constant (`t2_s = None`) or two.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Coefficients {
    pub k_per_s: f64,
    pub t1_s: f64,
    pub t2_s: Option<f64>,
}

/// Most RK4 sub-steps per grid step (a ship slowed to 5 % of its reference
/// speed would need no more than 160).
const MAX_SUBSTEPS: usize = 400;

/// The smallest time constant the fit admits \[s\]: a quarter of the grid
/// step. Below it nothing in the data can tell it from zero, and it sets the
/// sub-steps of the integrator.
pub(crate) fn t_floor(dt_s: f64) -> f64 {
    0.25 * dt_s
}

/// The model's rate of turn at every sample of `d`, starting from
/// (r, ṙ) = (`r_init`, 0) (the approach is near an equilibrium; `r_init`
/// takes up what is left of an earlier manoeuvre's decay). RK4 with the input and
/// the speed ratio linear between samples, sub-steps of half the smallest
/// admissible time constant ([`t_floor`]) at the speed of the step. The
/// sub-step count depends on the data only, never on the parameters: a
/// count that changed with them would put steps of the discretisation error
/// into the finite-difference Jacobian.
pub(crate) fn simulate(c: &Coefficients, d: &FitData, r_init: f64, out: &mut Vec<f64>) {
    out.clear();
    let n = d.len();
    if n == 0 {
        return;
    }
    out.push(r_init);
    let (k, t1) = (c.k_per_s, c.t1_s);
    let fastest = t_floor(d.dt_s);
    // (r, ṙ); ṙ unused in first order.
    let mut x = [r_init, 0.0f64];
    let deriv = |x: &[f64; 2], u: f64, s: f64| -> [f64; 2] {
        let s = s.max(0.05);
        match c.t2_s {
            None => [(k * s * u - x[0]) * s / t1, 0.0],
            Some(t2) => {
                let (ts, t2s) = (t1 / s, t2 / s);
                [x[1], (k * s * u - x[0] - (ts + t2s) * x[1]) / (ts * t2s)]
            }
        }
    };
    for i in 0..n - 1 {
        let (u0, u1) = (d.input_rad[i], d.input_rad[i + 1]);
        let (s0, s1) = (d.speed_ratio[i], d.speed_ratio[i + 1]);
        let s_max = s0.max(s1).max(0.05);
        let m = ((d.dt_s * s_max / (0.5 * fastest)).ceil() as usize).clamp(1, MAX_SUBSTEPS);
        let h = d.dt_s / m as f64;
        for j in 0..m {
            let f = |tau: f64| {
                let w = (j as f64 * h + tau) / d.dt_s;
                (u0 + (u1 - u0) * w, s0 + (s1 - s0) * w)
            };
            let (ua, sa) = f(0.0);
            let (um, sm) = f(0.5 * h);
            let (ub, sb) = f(h);
            let k1 = deriv(&x, ua, sa);
            let k2 = deriv(&[x[0] + 0.5 * h * k1[0], x[1] + 0.5 * h * k1[1]], um, sm);
            let k3 = deriv(&[x[0] + 0.5 * h * k2[0], x[1] + 0.5 * h * k2[1]], um, sm);
            let k4 = deriv(&[x[0] + h * k3[0], x[1] + h * k3[1]], ub, sb);
            for q in 0..2 {
                x[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
            }
        }
        out.push(x[0]);
    }
}

/// Result of a Levenberg–Marquardt minimisation.
#[derive(Debug, Clone)]
pub(crate) struct LmResult {
    pub theta: DVector<f64>,
    pub residuals: DVector<f64>,
    pub jacobian: DMatrix<f64>,
    pub converged: bool,
}

/// Forward-difference Jacobian of `f` at `theta` (parameters are logarithms,
/// so one absolute step suits them all).
fn jacobian(f: &dyn Fn(&DVector<f64>) -> Option<DVector<f64>>, theta: &DVector<f64>, r: &DVector<f64>) -> DMatrix<f64> {
    let h = 1e-6;
    let mut j = DMatrix::zeros(r.len(), theta.len());
    for c in 0..theta.len() {
        let mut t = theta.clone();
        t[c] += h;
        if let Some(rp) = f(&t) {
            j.set_column(c, &((rp - r) / h));
        }
    }
    j
}

/// Levenberg–Marquardt (Marquardt's scaling by diag(JᵀJ)). `f` returns the
/// residual vector, or `None` where the parameters make no model. `None` if
/// `f` fails at the start.
pub(crate) fn levenberg_marquardt(
    f: &dyn Fn(&DVector<f64>) -> Option<DVector<f64>>,
    theta0: DVector<f64>,
) -> Option<LmResult> {
    let mut theta = theta0;
    let mut r = f(&theta)?;
    let mut cost = r.norm_squared();
    let mut mu = 1e-3;
    let mut converged = false;
    for _ in 0..200 {
        let j = jacobian(f, &theta, &r);
        let h = j.transpose() * &j;
        let g = j.transpose() * &r;
        let mut accepted = None;
        for _ in 0..30 {
            let mut a = h.clone();
            for i in 0..a.nrows() {
                a[(i, i)] += mu * h[(i, i)].max(1e-12);
            }
            let Some(chol) = a.cholesky() else {
                mu *= 10.0;
                continue;
            };
            let step = chol.solve(&(-&g));
            let next = &theta + &step;
            match f(&next) {
                Some(rn) if rn.norm_squared() < cost => {
                    accepted = Some((next, rn, step));
                    break;
                }
                _ => mu *= 4.0,
            }
        }
        let Some((next, rn, step)) = accepted else {
            // No step lowers the cost: at the minimum (to rounding).
            converged = true;
            break;
        };
        let new_cost = rn.norm_squared();
        let gain = cost - new_cost;
        theta = next;
        r = rn;
        cost = new_cost;
        mu = (mu / 3.0).max(1e-12);
        if gain <= 1e-12 * cost || step.amax() < 1e-9 {
            converged = true;
            break;
        }
    }
    let jacobian = jacobian(f, &theta, &r);
    Some(LmResult { theta, residuals: r, jacobian, converged })
}

/// Factor by which coloured residuals widen the white-noise covariance:
/// 1 + 2·Σ(1 − k/(M+1))·ρk (Bartlett-weighted sum of the residuals'
/// autocorrelation over lags up to M), computed per manoeuvre and
/// sample-weighted. Differentiated heading, waves and model error all make
/// the residuals correlated, and σ²(JᵀJ)⁻¹ alone would then promise
/// intervals several times too narrow.
pub(crate) fn correlation_factor(residuals: &[f64], lengths: &[usize], max_lag: usize) -> f64 {
    let (mut acc, mut weight, mut start) = (0.0, 0.0, 0usize);
    for &n in lengths {
        let e = &residuals[start..start + n];
        start += n;
        if n < 8 {
            continue;
        }
        let mean = e.iter().sum::<f64>() / n as f64;
        let c0: f64 = e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        if c0 <= 0.0 {
            continue;
        }
        let m = max_lag.min(n / 4);
        let mut f = 1.0;
        for k in 1..=m {
            let ck: f64 = (0..n - k).map(|i| (e[i] - mean) * (e[i + k] - mean)).sum::<f64>() / n as f64;
            f += 2.0 * (1.0 - k as f64 / (m as f64 + 1.0)) * ck / c0;
        }
        acc += f.max(1.0) * n as f64;
        weight += n as f64;
    }
    if weight > 0.0 { (acc / weight).max(1.0) } else { 1.0 }
}

/// A fitted model with its statistics.
#[derive(Debug, Clone)]
pub(crate) struct Estimate {
    pub coefficients: Coefficients,
    /// Covariance of (K, T1\[, T2\]) at the reference speed, the order of
    /// [`Coefficients`] (T1 ≥ T2), σ²·f·(JᵀJ)⁻¹ mapped from the log parameters.
    /// `None` when JᵀJ is singular (a parameter the data cannot see).
    pub covariance: Option<DMatrix<f64>>,
    pub rms_radps: f64,
    /// Share of the rate variance explained, 1 − SSR/Σy².
    pub fit_fraction: f64,
    pub correlation_factor: f64,
    pub converged: bool,
    pub samples: usize,
}

impl Estimate {
    /// 95 % half-width of parameter `i` (normal approximation: 1.96 σ).
    pub fn half_width(&self, i: usize) -> Option<f64> {
        self.covariance.as_ref().map(|c| 1.96 * c[(i, i)].max(0.0).sqrt())
    }
}

/// Parameters: ln K, ln T1 \[, ln T2\], then per manoeuvre a rate offset
/// (what the approach mean r0 got wrong: a gyro bias, an equilibrium rate)
/// and an initial rate (the rest of an earlier manoeuvre's decay). Both are
/// nuisance parameters, fitted so that their uncertainty is in the
/// covariance of the ones that matter.
fn residual_fn<'a>(
    data: &'a [FitData],
    second: bool,
    floor_s: f64,
) -> impl Fn(&DVector<f64>) -> Option<DVector<f64>> + 'a {
    let p = if second { 3 } else { 2 };
    let m = data.len();
    move |theta: &DVector<f64>| {
        if theta.iter().take(p).any(|x| !x.is_finite() || x.abs() > 30.0) {
            return None;
        }
        let c = Coefficients {
            k_per_s: theta[0].exp(),
            t1_s: theta[1].exp().max(floor_s),
            t2_s: second.then(|| theta[2].exp().max(floor_s)),
        };
        if c.t1_s > 1e4 || c.t2_s.is_some_and(|t| t > 1e4) {
            return None;
        }
        let total: usize = data.iter().map(FitData::len).sum();
        let mut r = DVector::zeros(total);
        let mut sim = Vec::new();
        let mut at = 0;
        for (j, d) in data.iter().enumerate() {
            let (bias, init) = (theta[p + j], theta[p + m + j]);
            simulate(&c, d, init, &mut sim);
            for (i, (x, y)) in sim.iter().zip(&d.rate_radps).enumerate() {
                r[at + i] = x + bias - y;
            }
            at += d.len();
        }
        r.iter().all(|x| x.is_finite()).then_some(r)
    }
}

/// Why a fit could not be made at all.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum FitFailure {
    /// The rate of turn follows the rudder with a clearly negative gain.
    WrongSign,
    /// The best gain is not distinguishable from zero.
    NotDetermined(String),
    /// No data, or the optimiser could not evaluate the model.
    NoModel(String),
}

/// Gain by linear least squares for a given shape (the output is linear in
/// K): (K, residual sum of squares, Σh²).
fn best_gain(shape: &[Vec<f64>], data: &[FitData]) -> (f64, f64, f64) {
    let (mut hy, mut hh, mut yy) = (0.0, 0.0, 0.0);
    for (h, d) in shape.iter().zip(data) {
        for (a, y) in h.iter().zip(&d.rate_radps) {
            hy += a * y;
            hh += a * a;
            yy += y * y;
        }
    }
    if hh <= 0.0 {
        return (0.0, yy, 0.0);
    }
    let k = hy / hh;
    (k, yy - k * hy, hh)
}

/// Fits the first- (`second = false`) or second-order model to the data of
/// one rudder angle. Start: a grid of time constants (T2 = 0.2·T1 for the
/// second order) with the best gain for each by linear least squares; then
/// Levenberg–Marquardt on (ln K, ln T1\[, ln T2\]).
pub(crate) fn fit(data: &[FitData], second: bool) -> Result<Estimate, FitFailure> {
    let n: usize = data.iter().map(FitData::len).sum();
    let p = if second { 3 } else { 2 };
    if n < 4 * p {
        return Err(FitFailure::NoModel(format!("{n} samples are too few for {p} parameters")));
    }
    let dt = data[0].dt_s;
    let floor = t_floor(dt);
    let mut best: Option<(f64, f64, f64, f64)> = None; // (cost, K, T1, Σh²)
    let mut shapes: Vec<Vec<f64>> = vec![Vec::new(); data.len()];
    let mut t1 = 1.0f64.max(2.0 * dt);
    while t1 <= 800.0 {
        let c = Coefficients { k_per_s: 1.0, t1_s: t1, t2_s: second.then_some(0.2 * t1) };
        for (s, d) in shapes.iter_mut().zip(data) {
            simulate(&c, d, 0.0, s);
        }
        let (k, cost, hh) = best_gain(&shapes, data);
        if best.is_none_or(|b| cost < b.0) {
            best = Some((cost, k, t1, hh));
        }
        t1 *= 1.5;
    }
    let Some((cost0, k0, t10, hh)) = best else {
        return Err(FitFailure::NoModel("no start for the fit".into()));
    };
    if k0 <= 0.0 {
        // White-noise standard error of the linear gain: a negative gain
        // within three of them is noise, not a sign convention.
        let se = (cost0 / (n - 1) as f64 / hh).sqrt();
        return Err(if k0 < -3.0 * se {
            FitFailure::WrongSign
        } else {
            FitFailure::NotDetermined(format!(
                "the gain is not determined: the rate of turn does not follow the rudder above the noise \
                 (K = {k0:.2e} ± {:.1e} 1/s)",
                1.96 * se
            ))
        });
    }
    let mut theta0 = vec![k0.ln(), t10.ln()];
    if second {
        theta0.push((0.2 * t10).ln());
    }
    theta0.extend(std::iter::repeat_n(0.0, 2 * data.len()));
    let f = residual_fn(data, second, floor);
    let lm = levenberg_marquardt(&f, DVector::from_vec(theta0))
        .ok_or_else(|| FitFailure::NoModel("the model cannot be evaluated at the start".into()))?;
    let th = &lm.theta;
    let (k, mut ta, mut tb) = (th[0].exp(), th[1].exp().max(floor), if second { th[2].exp().max(floor) } else { 0.0 });
    let ssr = lm.residuals.norm_squared();
    let yy: f64 = data.iter().flat_map(|d| &d.rate_radps).map(|y| y * y).sum();
    let lengths: Vec<usize> = data.iter().map(FitData::len).collect();
    let max_lag = ((3.0 * (ta + tb)) / dt).ceil() as usize;
    let factor = correlation_factor(lm.residuals.as_slice(), &lengths, max_lag.max(5));
    let q = p + 2 * data.len();
    if n <= q {
        return Err(FitFailure::NoModel(format!("{n} samples are too few for {q} parameters")));
    }
    let sigma2 = ssr / (n - q) as f64;
    let jtj = lm.jacobian.transpose() * &lm.jacobian;
    // (JᵀJ)⁻¹ only where it is well conditioned, judged on its correlation
    // form (the parameters have different units): a near-singular one gives
    // meaningless numbers, not wide intervals.
    let scale: Vec<f64> = (0..q).map(|i| jtj[(i, i)].sqrt()).collect();
    let well_conditioned = scale.iter().all(|d| *d > 0.0 && d.is_finite()) && {
        let corr = DMatrix::from_fn(q, q, |i, j| jtj[(i, j)] / (scale[i] * scale[j]));
        let e = corr.symmetric_eigen().eigenvalues;
        let (lo, hi) = e.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &x| (lo.min(x), hi.max(x)));
        lo > 1e-10 * hi
    };
    let mut cov = if well_conditioned {
        jtj.try_inverse().map(|inv| inv.view((0, 0), (p, p)).into_owned() * (sigma2 * factor))
    } else {
        None
    };
    // Log parameters → linear: Cov(x) = D·Cov(ln x)·D with D = diag(x); a
    // parameter stuck at the floor has no derivative (JᵀJ singular) anyway.
    if let Some(c) = cov.as_mut() {
        let mut scale = vec![k, ta];
        if second {
            scale.push(tb);
        }
        for i in 0..p {
            for j in 0..p {
                c[(i, j)] *= scale[i] * scale[j];
            }
        }
    }
    // The second-order model is symmetric in T1, T2: name the larger T1.
    if second && tb > ta {
        std::mem::swap(&mut ta, &mut tb);
        if let Some(c) = cov.as_mut() {
            c.swap_rows(1, 2);
            c.swap_columns(1, 2);
        }
    }
    Ok(Estimate {
        coefficients: Coefficients { k_per_s: k, t1_s: ta, t2_s: second.then_some(tb) },
        covariance: cov,
        rms_radps: (ssr / n as f64).sqrt(),
        fit_fraction: if yy > 0.0 { 1.0 - ssr / yy } else { 0.0 },
        correlation_factor: factor,
        converged: lm.converged,
        samples: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::turn::TurnModel;

    fn step_data(n: usize, dt: f64, beta: f64) -> FitData {
        FitData { dt_s: dt, input_rad: vec![beta; n], rate_radps: vec![0.0; n], speed_ratio: vec![1.0; n] }
    }

    #[test]
    fn simulated_step_response_is_seed_003_omega1() {
        // A rudder step of β from rest: r(t) = K·β·[1 − (T1 e^(−t/T1) − T2 e^(−t/T2))/(T1 − T2)].
        let beta = 10f64.to_radians();
        let mut d = step_data(201, 0.5, beta);
        d.input_rad[0] = beta; // the step is at t = 0
        let c = Coefficients { k_per_s: 0.05, t1_s: 9.61, t2_s: Some(1.69) };
        let mut out = Vec::new();
        simulate(&c, &d, 0.0, &mut out);
        let m = TurnModel { a_omega_rad_s: 0.05 * beta, t1_s: 9.61, t2_s: 1.69 };
        for (i, r) in out.iter().enumerate() {
            assert!((r - m.step_rate(i as f64 * 0.5)).abs() < 1e-7 * m.a_omega_rad_s, "t = {}", i as f64 * 0.5);
        }
        // First order: K·β·(1 − e^(−t/T)).
        let c = Coefficients { k_per_s: 0.05, t1_s: 12.0, t2_s: None };
        simulate(&c, &d, 0.0, &mut out);
        for (i, r) in out.iter().enumerate() {
            let t = i as f64 * 0.5;
            assert!((r - 0.05 * beta * (1.0 - (-t / 12.0).exp())).abs() < 1e-8);
        }
    }

    #[test]
    fn speed_scaling_keeps_the_radius() {
        // At half the reference speed the steady rate halves (same radius).
        let mut d = step_data(2001, 0.5, 0.1);
        d.speed_ratio = vec![0.5; 2001];
        let c = Coefficients { k_per_s: 0.05, t1_s: 10.0, t2_s: Some(2.0) };
        let mut out = Vec::new();
        simulate(&c, &d, 0.0, &mut out);
        assert!((out[2000] - 0.5 * 0.05 * 0.1).abs() < 1e-9);
    }

    #[test]
    fn white_residuals_have_factor_one_and_smoothed_ones_more() {
        let mut e = Vec::new();
        let mut x: u64 = 12345;
        for _ in 0..4000 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            e.push(((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5);
        }
        let f = correlation_factor(&e, &[4000], 20);
        assert!((f - 1.0).abs() < 0.15, "{f}");
        // A 5-point moving sum of white noise: ρk = (5 − k)/5 for k < 5.
        let s: Vec<f64> = (0..3996).map(|i| e[i..i + 5].iter().sum()).collect();
        // Bartlett weights over 20 lags: 1 + 2·Σ(1 − k/21)(5 − k)/5 = 4.62.
        let f = correlation_factor(&s, &[3996], 20);
        assert!((f - 4.62).abs() < 0.6, "{f}");
    }
}
