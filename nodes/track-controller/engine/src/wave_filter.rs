//! Wave filtering of the heading (issue 8; seed 004's "wave filtering of
//! heading into high- and low-frequency yaw" and "adaptive filtering"): the
//! heading loop steers on the low-frequency heading and rate of turn, so the
//! rudder does not chase the yaw the waves put on the hull.
//!
//! # Why an observer, and what adapts
//!
//! A notch in the measured heading cannot do it alone: the heading PID's
//! derivative acts on the rate of turn, and the wave yaw's rate is ω₀ times
//! its angle (1.5° RMS at 8 s is 1.2°/s RMS, which with Kd = 74 s asks for
//! ±87° of rudder). Taking that out by filtering takes ~40 dB over the whole
//! wave band, and a low-pass that strong lags the heading loop. A
//! model-based observer (Fossen 2011, §11.3: a Kalman filter with the Nomoto
//! ship model and a linear wave model; Fossen & Strand's passive observer is
//! the same structure with fixed gains) separates the two by their dynamics
//! instead: the low-frequency heading is predicted from the rudder through
//! the Nomoto model, the wave yaw by a resonance at the encounter frequency,
//! and the gyro corrects both. What the observer cannot be told — the
//! encounter frequency ω₀ (it changes with the sea, the speed and the
//! heading) and how much wave yaw there is — is learnt online by an
//! exponentially-forgetting least-squares (RLS) fit, seed 004's adaptive
//! filtering; what the ship's model gets wrong (K at large rudder, a steady
//! yaw moment) by two slow states of the observer.
//!
//! # Observer
//!
//! States x = [ξ, ψ_w, c, ψ, r, b, δ_h, κ]:
//!
//! ```text
//! ξ̇   = ψ_w                                          wave yaw ψ_w = s/(s² + 2λω̂s + ω̂²) · c  (Fossen's h(s))
//! ψ̇_w = −ω̂²·ξ − 2λω̂·ψ_w + c                          ψ̇_w is the wave's rate of turn
//! ċ   = −ω_c·c + w_c,   ω_c = 2ω̂                     coloured drive: the rate's spectrum rolls off above 2ω̂
//! ψ̇   = r
//! ṙ   = (−r + K·(1 + κ)·δ_h + K·b) / T₁ + w_r         T₂ = `rudder_lag_ratio`·T, T₁ = T − T₂
//! δ̇_h = (δ − δ_h) / T₂                                the rudder as the hull answers it
//! ḃ   = w_b,   κ̇ = w_κ                                rudder bias, relative error of K
//! y_ψ = ψ + ψ_w + v_ψ,    y_r = r + ψ̇_w + v_r          gyro heading, rate of turn (optional)
//! ```
//!
//! K, T: the heading loop's first-order Nomoto model; δ: the rudder order
//! held over the period. The s in h(s) matters: the wave model has no
//! response at the heading loop's low frequencies, so nothing the ship does
//! there is taken for waves. T₂ matters too: the first-order model answers a
//! rudder moved at wave frequency four times as strongly as a ship with
//! T₁ = 30 s, T₂ = 6 s does, and that error fed back through the rudder into
//! the estimate (in the closed loop with the 1.5° sea: 2.1 times the XTE
//! RMS and 2.6 times the rudder RMS without it). κ takes up K's error in a turn (Norrbin's term: −30 % at
//! 10° of rudder for the example ship), b a steady rudder offset.
//!
//! Discretisation: exp([[A, B], [0, 0]]·Δt) for Φ and Γ (exact for the
//! rudder held, A taken with the step's δ_h in the κ column), Q_d by the
//! trapezoid ½(Q + ΦQΦᵀ)Δt; the two measurements applied one after the other
//! (Joseph form). Process noise: q_c = 10 · 4λω̂(ω̂² + ω_c²)·σ̂², which gives
//! the wave model ten times the measured wave yaw variance σ̂² (floored at
//! (0.02°/s / ω̂)²: calm water); `model_noise_radps2`² for w_r,
//! `rudder_bias_noise_radps`² for w_b, (0.01/√s)² for w_κ.
//!
//! # Frequency estimator (RLS, forgetting time τ = `adaptation_time_s`)
//!
//! The heading (unwrapped) through three first-order high-pass stages at
//! ω_min/2 (the turns out) and a resonator at the present estimate,
//! x₁ = 2ζω̂²/(s² + 2ζω̂s + ω̂²)·ψ_hp (ζ = 0.3, gain 1 at ω̂), x₂ = ẋ₁. The
//! least-squares θ of the oscillator ẍ₁ = −θ·x₁ over the forgetting window
//! is, after integrating by parts,
//!
//! ```text
//! θ̂ = ω̂² = Σ e^(−t_k/τ)·x₂,k² / Σ e^(−t_k/τ)·x₁,k²,        σ̂² = Σ e^(−t_k/τ)·x₁,k² / Σ e^(−t_k/τ)
//! ```
//!
//! the form that needs no second derivative of a noisy signal (Rice's
//! mean-square frequency). For a sinusoid it is exact wherever the resonator
//! sits (x₁ and x₂ are the same sinusoid and its derivative), so it
//! converges from anywhere in the range; for a spread sea the resonator,
//! following ω̂, weights it to the peak. On the heading, not the rate: the
//! rate of Fossen's spectrum is flat above the peak and would bias ω̂ by
//! +4…+7 %; on the heading the bias is +0.1 % (5 s) to +2.5 % (18 s).
//! ω̂ is kept within `min_frequency_radps` … `max_frequency_radps`.
//!
//! # Robustness
//!
//! Inputs that are not finite never get here (the engine refuses them). A
//! heading (rate) innovation beyond 6 σ of its predicted spread *and* beyond
//! 10° (5°/s) is not used and reported; if they keep coming for 2 s (a gyro
//! changed over, a real jump) the observer starts again from the measurement.
//! It also starts again when the heading was lost, after a gap of more than
//! 1 s, or if its state is ever not finite; it never returns a non-finite
//! estimate. The frequency estimate, b and κ survive those restarts (the sea
//! and the ship did not change), and mode changes: the observer runs in
//! every mode, whoever has the rudder, so it has converged when the heading
//! loop takes over.
//!
//! # Limits
//!
//! - The encounter frequency must lie above the heading loop's bandwidth:
//!   following or quartering seas with encounter periods beyond ~20 s
//!   (ω₀ < `min_frequency_radps`) are inside the band the ship must steer
//!   in, and no filter can tell them from a real heading change.
//! - One spectral peak; a swell under a wind sea is taken as one sea at the
//!   mean-square frequency.
//! - K, T, T₂ are one speed's, as the PID's gains are; κ and b take up what
//!   they get wrong, slowly (minutes).

use nalgebra::{Matrix2, SMatrix, SVector, Vector2};
use serde::{Deserialize, Serialize};
use usv_navmath::angle::{ssa, wrap_2pi};

const N: usize = 8;
type V6 = SVector<f64, N>;
type M6 = SMatrix<f64, N, N>;
type R6 = SMatrix<f64, 1, N>;
type MA = SMatrix<f64, { N + 1 }, { N + 1 }>;

/// The observer's states: ξ (ψ_w = ξ̇), the wave yaw ψ_w, the coloured
/// noise c that drives it, the low-frequency heading ψ and rate r, the
/// rudder bias b.
const XI: usize = 0;
const WAVE: usize = 1;
const COLOUR: usize = 2;
const PSI: usize = 3;
const RATE: usize = 4;
const BIAS: usize = 5;
/// The rudder as the hull feels it, lagging the order (module doc).
const LAG: usize = 6;
/// The relative error κ of the Nomoto gain K: the ship answers K·(1 + κ).
const GAIN_ERROR: usize = 7;
/// Corner of the coloured noise driving the wave model, in units of ω̂:
/// the wave rate's spectrum rolls off above it, as a sea's does.
const COLOUR_CORNER: f64 = 2.0;

/// Damping of the frequency estimator's resonator: wide enough to see a
/// sea anywhere in the range from the start, narrow enough to weight it to
/// the peak (the estimate's bias for Fossen's spectrum at λ = 0.1 is then
/// +0.1 % at 5 s, +0.6 % at 8 s, +2.5 % at 18 s).
const RESONATOR_DAMPING: f64 = 0.3;
/// First-order high-pass stages in front of it, each at ω_min/2.
const HIGH_PASS_STAGES: usize = 3;
/// Innovation gate, in standard deviations of the predicted innovation ...
const GATE_SIGMA: f64 = 6.0;
/// ... and never below these: the wave yaw itself is several degrees.
const GATE_MIN_HEADING_RAD: f64 = 10.0 * std::f64::consts::PI / 180.0;
const GATE_MIN_RATE_RADPS: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// Measurements refused this long in a row are a real change: start again [s].
const REFUSED_RESET_S: f64 = 2.0;
/// A longer gap between ticks starts the observer again [s].
const MAX_GAP_S: f64 = 1.0;
/// Floor of the wave rate the observer assumes [rad/s] (0.02°/s): keeps the
/// observer well posed in calm water, where it then passes the heading through.
const WAVE_RATE_FLOOR_RADPS: f64 = 3.5e-4;
/// The wave model is given this many times the measured wave yaw variance.
/// Its yaw has no low-frequency response (the s in Fossen's h(s)), so more
/// variance only deepens its notch and leaves the heading loop's band alone;
/// and the measured variance is short (the resonator passes ~70 % of the
/// spectrum). In the closed-loop test with the 1.5° sea (tests/waves.rs)
/// 10 instead of 3 cuts the rudder activity the waves add to that of calm
/// water from 6.3 to 1.5°/min, with the same XTE.
const WAVE_VARIANCE_GAIN: f64 = 10.0;
/// How fast the gain error κ may wander (random walk σ per √s): 0.1 in ~100 s.
const GAIN_ERROR_NOISE: f64 = 0.01;
/// A rate of turn beyond this is not a ship's [rad/s] (1 rad/s, as the engine's bounds).
const MAX_RATE_RADPS: f64 = 1.0;

/// Parameters of the wave filter (`wave_filter.*` in the parameter file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WaveFilterParams {
    /// Steer on the low-frequency heading and rate of the observer instead
    /// of the raw gyro. On by default: in calm water the observer passes the
    /// heading through (its wave model falls to a floor), and in a seaway a
    /// heading loop without it works the rudder at its rate limit.
    pub enabled: bool,
    /// The range of encounter frequencies the filter adapts within [rad/s]:
    /// 0 < min < max ≤ 3; min above the heading loop's natural frequency
    /// (default 0.3–1.5 rad/s, periods 21–4.2 s).
    pub min_frequency_radps: f64,
    pub max_frequency_radps: f64,
    /// Where the estimate starts [rad/s], within the range (0.6: a 10 s period).
    pub initial_frequency_radps: f64,
    /// Relative damping λ of the wave model, (0, 1) (0.1: Fossen's typical value).
    pub damping: f64,
    /// Forgetting time of the frequency and wave-amplitude estimates [s], [10, 3600].
    pub adaptation_time_s: f64,
    /// The ship's second Nomoto time constant as a part of the first-order
    /// T, T₂ / (T₁ + T₂ − T₃), [0, 0.5]: the hull answers the rudder through
    /// T₁ and T₂, which the first-order model cannot show at wave
    /// frequencies — where, without it, the model's answer to a rudder
    /// working in the waves is four times the ship's and feeds back into the
    /// estimate. A ratio, because T₂ scales with speed as T does: 1/6 for
    /// the planner's example container ship (6.0 of 36.1 s at 15.9 kn) and
    /// patrol vessel (2.5 of 15.3 s), 0.06 for the MSS Mariner; 0: none.
    pub rudder_lag_ratio: f64,
    /// How much the rate of turn may change beyond the Nomoto model's
    /// prediction: σ of a white yaw acceleration (intensity σ²·1 s) [rad/s²], > 0.
    pub model_noise_radps2: f64,
    /// How fast the rudder bias (the rudder that holds a straight course,
    /// plus the model's error in a turn) may change: σ of its random walk
    /// (intensity σ²·1 s) [rad/s], > 0.
    pub rudder_bias_noise_radps: f64,
    /// Measurement noise of the gyro heading [rad] and of the rate of turn [rad/s], > 0.
    pub heading_noise_rad: f64,
    pub rate_noise_radps: f64,
}

impl Default for WaveFilterParams {
    fn default() -> Self {
        WaveFilterParams {
            enabled: true,
            min_frequency_radps: 0.3,
            max_frequency_radps: 1.5,
            initial_frequency_radps: 0.6,
            damping: 0.1,
            adaptation_time_s: 120.0,
            rudder_lag_ratio: 1.0 / 6.0,
            model_noise_radps2: 3e-5,
            rudder_bias_noise_radps: 1.7e-3,
            heading_noise_rad: 0.2f64.to_radians(),
            rate_noise_radps: 0.05f64.to_radians(),
        }
    }
}

impl WaveFilterParams {
    /// Problems, each naming its key under `wave_filter.`.
    pub fn problems(&self, heading_natural_frequency_radps: f64) -> Vec<String> {
        let mut errors = Vec::new();
        let mut check = |name: &str, v: f64, ok: bool, what: &str| {
            if !(v.is_finite() && ok) {
                errors.push(format!("wave_filter.{name} = {v} must be {what}"));
            }
        };
        let (lo, hi) = (self.min_frequency_radps, self.max_frequency_radps);
        check(
            "min_frequency_radps",
            lo,
            lo > heading_natural_frequency_radps && lo < hi,
            "above heading_natural_frequency_radps and below max_frequency_radps",
        );
        check("max_frequency_radps", hi, hi > 0.0 && hi <= 3.0, "in (0, 3]");
        let i = self.initial_frequency_radps;
        check("initial_frequency_radps", i, i >= lo && i <= hi, "within [min, max]_frequency_radps");
        check("damping", self.damping, self.damping > 0.0 && self.damping < 1.0, "in (0, 1)");
        let a = self.adaptation_time_s;
        check("adaptation_time_s", a, (10.0..=3600.0).contains(&a), "in [10, 3600]");
        let l = self.rudder_lag_ratio;
        check("rudder_lag_ratio", l, (0.0..=0.5).contains(&l), "in [0, 0.5]");
        for (name, v) in [
            ("model_noise_radps2", self.model_noise_radps2),
            ("rudder_bias_noise_radps", self.rudder_bias_noise_radps),
            ("heading_noise_rad", self.heading_noise_rad),
            ("rate_noise_radps", self.rate_noise_radps),
        ] {
            check(name, v, v > 0.0, "> 0");
        }
        errors
    }
}

/// One gyro reading for the filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    pub heading_rad: f64,
    pub rate_radps: Option<f64>,
    /// Its time stamp [s] (any epoch): a reading is used once.
    pub time_s: f64,
}

/// What the filter says after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveEstimate {
    /// Low-frequency heading [rad], `[0, 2π)`, and rate of turn [rad/s].
    pub heading_rad: f64,
    pub rate_radps: f64,
    /// Wave-frequency yaw [rad] and its rate [rad/s] now.
    pub wave_yaw_rad: f64,
    pub wave_rate_radps: f64,
    /// Encounter frequency estimate ω̂ [rad/s].
    pub frequency_radps: f64,
    /// RMS of the wave yaw estimated from the rate: σ̂_r / ω̂ [rad].
    pub wave_yaw_rms_rad: f64,
    /// Rudder bias b [rad].
    pub rudder_bias_rad: f64,
    /// Relative error κ of the Nomoto gain: the ship answers K·(1 + κ).
    pub nomoto_gain_error: f64,
}

/// Something the engine should report.
#[derive(Debug, Clone, PartialEq)]
pub enum Note {
    /// A reading not used (beyond the gate).
    Refused(String),
    /// The observer started again from the measurement, and why.
    Restarted(String),
}

/// The adaptive frequency estimator (module doc).
#[derive(Debug, Clone)]
struct FrequencyEstimator {
    omega_radps: f64,
    /// Forgetting-weighted sums of x₁², x₂² and of the weights (for the means).
    sum_x1: f64,
    sum_x2: f64,
    weight: f64,
    /// The heading unwrapped (a sum of smallest differences) [rad], the
    /// high-pass stages' low-pass states and the resonator's states.
    unwrapped_rad: f64,
    low: Option<[f64; HIGH_PASS_STAGES]>,
    x: Vector2<f64>,
    last_heading_rad: Option<f64>,
}

impl FrequencyEstimator {
    fn new(omega_radps: f64) -> FrequencyEstimator {
        FrequencyEstimator {
            omega_radps,
            sum_x1: 0.0,
            sum_x2: 0.0,
            weight: 0.0,
            unwrapped_rad: 0.0,
            low: None,
            x: Vector2::zeros(),
            last_heading_rad: None,
        }
    }

    /// Forget the signal's filter states (after a jump), not what was learnt.
    fn restart(&mut self) {
        self.low = None;
        self.x = Vector2::zeros();
        self.last_heading_rad = None;
        self.unwrapped_rad = 0.0;
    }

    /// The mean of x₁², the wave yaw's variance [rad²].
    fn yaw_variance(&self) -> f64 {
        if self.weight > 0.0 { self.sum_x1 / self.weight } else { 0.0 }
    }

    fn update(&mut self, heading_rad: f64, dt_s: f64, p: &WaveFilterParams) {
        let Some(last) = self.last_heading_rad.replace(heading_rad) else { return };
        if dt_s.is_nan() || dt_s <= 0.0 {
            return;
        }
        self.unwrapped_rad += ssa(heading_rad - last);
        let u = self.unwrapped_rad;
        // High-pass stages at ω_min/2: a turn (the heading a ramp, its start
        // and end curves) leaves almost nothing.
        let alpha = 1.0 - (-0.5 * p.min_frequency_radps * dt_s).exp();
        let low = self.low.get_or_insert_with(|| {
            let mut l = [0.0; HIGH_PASS_STAGES];
            l[0] = u;
            l
        });
        let mut high = u;
        for l in low.iter_mut() {
            *l += alpha * (high - *l);
            high -= *l;
        }
        // Keep the unwrapped heading near zero in an endless turn (the first
        // stage's state moves with it; the later stages see differences).
        if u.abs() > 1000.0 {
            let shift = u - u.rem_euclid(std::f64::consts::TAU);
            self.unwrapped_rad -= shift;
            low[0] -= shift;
        }
        let (phi, gamma) = resonator(self.omega_radps, RESONATOR_DAMPING, dt_s);
        self.x = phi * self.x + gamma * high;
        // Weighted by the time each sample stands for, so an irregular
        // gyro's bursts do not count for more.
        let keep = (-dt_s / p.adaptation_time_s).exp();
        self.sum_x1 = keep * self.sum_x1 + self.x[0] * self.x[0] * dt_s;
        self.sum_x2 = keep * self.sum_x2 + self.x[1] * self.x[1] * dt_s;
        self.weight = keep * self.weight + dt_s;
        if self.sum_x1 > 1e-30 {
            let omega = (self.sum_x2 / self.sum_x1).sqrt();
            if omega.is_finite() {
                self.omega_radps = omega.clamp(p.min_frequency_radps, p.max_frequency_radps);
            }
        }
    }
}

/// e^{AΔt} of the damped oscillator A = [[0, 1], [−ω², −2ζω]] (ζ < 1).
fn oscillator(omega: f64, zeta: f64, dt: f64) -> Matrix2<f64> {
    let sigma = zeta * omega;
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    let (s, c) = (wd * dt).sin_cos();
    let a_plus = Matrix2::new(sigma, 1.0, -omega * omega, -sigma);
    (Matrix2::identity() * c + a_plus * (s / wd)) * (-sigma * dt).exp()
}

/// The resonator 2ζω²/(s² + 2ζωs + ω²) over `dt` with its input held: (Φ, Γ),
/// Γ = A⁻¹(Φ − I)·B with B = [0, 2ζω²].
fn resonator(omega: f64, zeta: f64, dt: f64) -> (Matrix2<f64>, Vector2<f64>) {
    let phi = oscillator(omega, zeta, dt);
    let a_inv = Matrix2::new(-2.0 * zeta / omega, -1.0 / (omega * omega), 1.0, 0.0);
    let b = Vector2::new(0.0, 2.0 * zeta * omega * omega);
    (phi, a_inv * (phi - Matrix2::identity()) * b)
}

/// The wave filter: observer and frequency estimator.
#[derive(Debug, Clone)]
pub struct WaveFilter {
    p: WaveFilterParams,
    nomoto_gain_per_s: f64,
    nomoto_time_constant_s: f64,
    x: V6,
    cov: M6,
    running: bool,
    last_sample_s: Option<f64>,
    refused_since_s: Option<f64>,
    frequency: FrequencyEstimator,
    estimate: Option<WaveEstimate>,
    restarts: u64,
    refused: u64,
}

impl WaveFilter {
    pub fn new(p: WaveFilterParams, nomoto_gain_per_s: f64, nomoto_time_constant_s: f64) -> WaveFilter {
        let omega = p.initial_frequency_radps;
        WaveFilter {
            p,
            nomoto_gain_per_s,
            nomoto_time_constant_s,
            x: V6::zeros(),
            cov: M6::zeros(),
            running: false,
            last_sample_s: None,
            refused_since_s: None,
            frequency: FrequencyEstimator::new(omega),
            estimate: None,
            restarts: 0,
            refused: 0,
        }
    }

    pub fn params(&self) -> &WaveFilterParams {
        &self.p
    }

    /// The last estimate (`None` before the first reading or after a loss).
    pub fn estimate(&self) -> Option<WaveEstimate> {
        self.estimate
    }

    /// Times the observer started again after it had run, and readings refused.
    pub fn restarts(&self) -> u64 {
        self.restarts
    }

    pub fn refused(&self) -> u64 {
        self.refused
    }

    /// The heading was lost: the next reading starts the observer again.
    pub fn lose(&mut self) {
        self.running = false;
        self.estimate = None;
        self.refused_since_s = None;
        self.frequency.restart();
    }

    /// Advances the observer by `dt_s` with the rudder `rudder_rad` held over
    /// it, then applies `m` if it is a new reading. Returns the estimate (the
    /// low-frequency heading is never anything but finite) and what to report.
    pub fn step(&mut self, m: Measurement, rudder_rad: f64, dt_s: f64) -> (Option<WaveEstimate>, Vec<Note>) {
        let mut notes = Vec::new();
        if !(m.heading_rad.is_finite() && m.time_s.is_finite()) {
            self.lose();
            return (None, notes);
        }
        let m = Measurement {
            heading_rad: wrap_2pi(m.heading_rad),
            rate_radps: m.rate_radps.filter(|r| r.is_finite() && r.abs() < MAX_RATE_RADPS),
            ..m
        };
        let new_sample = self.last_sample_s.is_none_or(|t| m.time_s > t);
        let rudder = if rudder_rad.is_finite() { rudder_rad } else { 0.0 };
        let gap = dt_s.is_nan() || dt_s > MAX_GAP_S;
        if !self.running || gap {
            if self.running {
                notes.push(Note::Restarted(format!("{dt_s:.1} s without a tick")));
            }
            self.start(&m, rudder);
            return (self.estimate, notes);
        }
        if dt_s > 0.0 {
            self.predict(rudder, dt_s);
        }
        if new_sample {
            let sample_dt = self.last_sample_s.map_or(0.0, |t| (m.time_s - t).min(MAX_GAP_S));
            self.frequency.update(m.heading_rad, sample_dt, &self.p);
            self.last_sample_s = Some(m.time_s);
            let heading_ok = self.update_heading(m.heading_rad);
            let rate_ok = m.rate_radps.is_none_or(|r| self.update_rate(r));
            if heading_ok && rate_ok {
                self.refused_since_s = None;
            } else {
                self.refused += 1;
                let since = *self.refused_since_s.get_or_insert(m.time_s);
                let predicted = wrap_2pi(self.x[PSI] + self.x[WAVE]);
                let what = if heading_ok { "rate of turn" } else { "heading" };
                notes.push(Note::Refused(format!(
                    "{what} beyond the wave filter's gate (heading {:.1}°, predicted {:.1}°)",
                    m.heading_rad.to_degrees(),
                    predicted.to_degrees()
                )));
                if m.time_s - since >= REFUSED_RESET_S {
                    notes.push(Note::Restarted(format!("readings beyond the gate for {REFUSED_RESET_S:.0} s")));
                    self.start(&m, rudder);
                    return (self.estimate, notes);
                }
            }
        }
        if !(self.x.iter().all(|v| v.is_finite()) && self.cov.iter().all(|v| v.is_finite())) {
            notes.push(Note::Restarted("state not finite".into()));
            self.start(&m, rudder);
            return (self.estimate, notes);
        }
        self.x[PSI] = wrap_2pi(self.x[PSI]);
        self.x[GAIN_ERROR] = self.x[GAIN_ERROR].clamp(-0.7, 1.0);
        self.estimate = Some(self.current());
        (self.estimate, notes)
    }

    fn current(&self) -> WaveEstimate {
        let omega = self.frequency.omega_radps;
        WaveEstimate {
            heading_rad: self.x[PSI],
            rate_radps: self.x[RATE],
            wave_yaw_rad: self.x[WAVE],
            wave_rate_radps: (self.wave_rate_row() * self.x)[(0, 0)],
            frequency_radps: omega,
            wave_yaw_rms_rad: self.frequency.yaw_variance().sqrt(),
            rudder_bias_rad: self.x[BIAS],
            nomoto_gain_error: self.x[GAIN_ERROR],
        }
    }

    /// From the measurement: no wave yaw, the heading and rate as read, the
    /// bias kept (it belongs to the ship, not to the reading).
    fn start(&mut self, m: &Measurement, rudder_rad: f64) {
        if self.estimate.is_some() || self.running {
            self.restarts += 1;
        }
        let bias = if self.x[BIAS].is_finite() { self.x[BIAS].clamp(-0.35, 0.35) } else { 0.0 };
        let kappa = if self.x[GAIN_ERROR].is_finite() { self.x[GAIN_ERROR].clamp(-0.7, 1.0) } else { 0.0 };
        self.x = V6::zeros();
        self.x[PSI] = m.heading_rad;
        // Not the measured rate: it is mostly the wave's (1.5° RMS at 8 s is
        // 1.2°/s RMS of rate) and the heading loop's derivative would act on
        // it for the first minute. The first readings share it out between
        // the ship and the waves by the variances below.
        self.x[RATE] = 0.0;
        self.x[BIAS] = bias;
        self.x[LAG] = rudder_rad;
        self.x[GAIN_ERROR] = kappa;
        let omega = self.frequency.omega_radps;
        let d = 1f64.to_radians();
        let mut p0 = V6::zeros();
        p0[XI] = (d / omega).powi(2);
        p0[WAVE] = d * d;
        p0[COLOUR] = (d * omega).powi(2);
        p0[PSI] = d * d;
        p0[RATE] = d * d + m.rate_radps.unwrap_or(0.0).powi(2);
        p0[BIAS] = (5.0 * d).powi(2);
        p0[LAG] = if self.p.rudder_lag_ratio > 0.0 { d * d } else { 0.0 };
        p0[GAIN_ERROR] = 0.3 * 0.3;
        self.cov = M6::from_diagonal(&p0);
        self.running = true;
        self.last_sample_s = Some(m.time_s);
        self.refused_since_s = None;
        self.frequency.restart();
        self.frequency.last_heading_rad = Some(m.heading_rad);
        self.estimate = Some(self.current());
    }

    /// The wave yaw's rate as a row on the state: ψ̇_w = −ω̂²ξ − 2λω̂ψ_w + c.
    fn wave_rate_row(&self) -> R6 {
        let omega = self.frequency.omega_radps;
        let mut h = R6::zeros();
        h[XI] = -omega * omega;
        h[WAVE] = -2.0 * self.p.damping * omega;
        h[COLOUR] = 1.0;
        h
    }

    /// ẋ = A·x + B·δ (module doc), with the present ω̂.
    fn model(&self, rudder_rad: f64) -> (M6, V6) {
        let omega = self.frequency.omega_radps;
        let (k, t) = (self.nomoto_gain_per_s, self.nomoto_time_constant_s);
        let mut a = M6::zeros();
        a[(XI, WAVE)] = 1.0;
        a.fixed_view_mut::<1, N>(WAVE, 0).copy_from(&self.wave_rate_row());
        a[(COLOUR, COLOUR)] = -COLOUR_CORNER * omega;
        a[(PSI, RATE)] = 1.0;
        // T1 + T2 = T: the lag takes its part of T, so the low-frequency
        // response (K, T) is the heading loop's.
        let lag = self.p.rudder_lag_ratio * t;
        let t = t - lag;
        a[(RATE, RATE)] = -1.0 / t;
        a[(RATE, BIAS)] = k / t;
        let mut b = V6::zeros();
        if lag > 0.0 {
            a[(RATE, LAG)] = k / t;
            a[(LAG, LAG)] = -1.0 / lag;
            b[LAG] = 1.0 / lag;
        } else {
            b[RATE] = k / t;
        }
        // K·κ·δ, linear in κ for the rudder of this step (the lagged one when there is a lag).
        let felt = if lag > 0.0 { self.x[LAG] } else { rudder_rad };
        a[(RATE, GAIN_ERROR)] = k * felt / t;
        (a, b)
    }

    fn predict(&mut self, rudder_rad: f64, dt: f64) {
        let p = &self.p;
        let omega = self.frequency.omega_radps;
        let (a, b) = self.model(rudder_rad);
        // Exact zero-order-hold discretisation: exp([[A, B], [0, 0]]·dt).
        let mut m = MA::zeros();
        m.fixed_view_mut::<N, N>(0, 0).copy_from(&(a * dt));
        m.fixed_view_mut::<N, 1>(0, N).copy_from(&(b * dt));
        let e = m.exp();
        let phi: M6 = e.fixed_view::<N, N>(0, 0).into_owned();
        let gamma: V6 = e.fixed_view::<N, 1>(0, N).into_owned();
        self.x = phi * self.x + gamma * rudder_rad;

        // Wave noise so that the model's stationary yaw variance is the
        // measured one: for s/((s² + 2λω s + ω²)(s + ω_c)) driven by white
        // noise of intensity q, Var ψ_w ≈ q / (4λω·(ω² + ω_c²)) (narrow band).
        let floor = WAVE_RATE_FLOOR_RADPS / omega;
        let sigma2 = self.frequency.yaw_variance().max(floor * floor);
        let corner = COLOUR_CORNER * omega;
        let q_wave = 4.0 * p.damping * omega * (omega * omega + corner * corner) * sigma2 * WAVE_VARIANCE_GAIN;
        let mut q = M6::zeros();
        q[(COLOUR, COLOUR)] = q_wave;
        q[(RATE, RATE)] = p.model_noise_radps2 * p.model_noise_radps2;
        q[(BIAS, BIAS)] = p.rudder_bias_noise_radps * p.rudder_bias_noise_radps;
        q[(GAIN_ERROR, GAIN_ERROR)] = GAIN_ERROR_NOISE * GAIN_ERROR_NOISE;
        // Q_d ≈ ½(Q + Φ·Q·Φᵀ)·dt: the trapezoid of ∫Φ(τ)·Q·Φ(τ)ᵀ dτ.
        let q_d = (q + phi * q * phi.transpose()) * (0.5 * dt);
        self.cov = phi * self.cov * phi.transpose() + q_d;
    }

    /// One scalar measurement y = h·x + v with innovation `nu`; false when
    /// beyond the gate (nothing changed then).
    fn update(&mut self, h: R6, nu: f64, noise_var: f64, gate_min: f64) -> bool {
        let s = (h * self.cov * h.transpose())[(0, 0)] + noise_var;
        if s.is_nan() || s <= 0.0 || (nu * nu > GATE_SIGMA * GATE_SIGMA * s && nu.abs() > gate_min) {
            return false;
        }
        let gain = self.cov * h.transpose() / s;
        self.x += gain * nu;
        let i_kh = M6::identity() - gain * h;
        self.cov = i_kh * self.cov * i_kh.transpose() + gain * gain.transpose() * noise_var;
        true
    }

    fn update_heading(&mut self, heading_rad: f64) -> bool {
        let mut h = R6::zeros();
        h[WAVE] = 1.0;
        h[PSI] = 1.0;
        let nu = ssa(heading_rad - self.x[PSI] - self.x[WAVE]);
        let r = self.p.heading_noise_rad * self.p.heading_noise_rad;
        self.update(h, nu, r, GATE_MIN_HEADING_RAD)
    }

    fn update_rate(&mut self, rate_radps: f64) -> bool {
        let mut h = self.wave_rate_row();
        h[RATE] = 1.0;
        let nu = rate_radps - (h * self.x)[(0, 0)];
        let r = self.p.rate_noise_radps * self.p.rate_noise_radps;
        self.update(h, nu, r, GATE_MIN_RATE_RADPS)
    }
}
