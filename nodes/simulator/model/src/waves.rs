//! Wave-induced (first-order) yaw: the oscillation of the hull at the wave
//! encounter frequency that the gyro, the rate-of-turn indicator and a GNSS
//! antenna off the CG see on top of the ship's own (low-frequency) motion.
//!
//! # Model
//!
//! The standard superposition (Fossen 2011, *Handbook of Marine Craft
//! Hydrodynamics and Motion Control*, §8.2 and ch. 10): the total heading is
//! ψ = ψ_LF + ψ_w, where ψ_LF is the manoeuvring model's heading
//! ([`crate::vessel`]) and ψ_w the wave-frequency yaw, which does *not* drive
//! the low-frequency motion. ψ_w has the spectrum of Fossen's linear
//! second-order wave response model driven by white noise,
//!
//! ```text
//! h(s) = K_w·s / (s² + 2λω₀·s + ω₀²),    S(ω) ∝ ω² / ((ω₀² − ω²)² + (2λω₀ω)²)
//! ```
//!
//! (ω₀ the peak encounter frequency, λ ≈ 0.1 the relative damping; |h(jω)|
//! peaks exactly at ω₀). It is realised as a sum of N sinusoids with that
//! spectrum (the "deterministic amplitude, random phase" method, Fossen 2011
//! §8.2.4): N equal frequency bins over [0.3·ω₀, 2.5·ω₀], one component per
//! bin at a random frequency inside it (so the sum never repeats), amplitude
//! a_i = √(2·S(ω_i)·Δω), random phase; the amplitudes are then scaled so that
//! the RMS is exactly the requested one:
//!
//! ```text
//! ψ_w(t) = Σ a_i·cos(ω_i·t + φ_i),   ψ̇_w(t) = −Σ a_i·ω_i·sin(ω_i·t + φ_i),   Σ a_i²/2 = σ²
//! ```
//!
//! Why a sum of sinusoids and not the shaping filter integrated with white
//! noise: the rate of turn indicator shows ψ̇_w, and the derivative of the
//! filter's output has a white-noise part (h(s)·s is not strictly proper),
//! i.e. an infinite variance that depends on the step size. The sum has a
//! finite, exact rate at any time, is independent of the caller's step and
//! costs no state. The cut at 2.5·ω₀ drops the filter's ω⁻² tail (a real
//! yaw spectrum falls much faster, as the Pierson–Moskowitz ω⁻⁵ does); it
//! holds about 5 % of the filter's variance, which the scaling gives back to
//! the band.
//!
//! The amplitude is given as the **RMS** σ of ψ_w. For this narrow-band
//! process the significant amplitude (mean of the highest third of the
//! single amplitudes) is 2σ, the significant double amplitude 4σ.

use crate::ParamError;
use crate::rng::SplitMix64;
use std::f64::consts::TAU;

/// Number of sinusoids: ~13 across the peak's half-power width 2λω₀ at λ = 0.1.
pub const COMPONENTS: usize = 200;
/// The band of the components, in units of ω₀.
pub const BAND: (f64, f64) = (0.3, 2.5);

/// What the sea does to the heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveYawSpec {
    /// RMS of the wave-frequency yaw ψ_w \[rad\], [0, 0.5].
    pub rms_rad: f64,
    /// Peak (modal) encounter period 2π/ω₀ \[s\], [2, 60].
    pub peak_period_s: f64,
    /// Relative damping λ of the spectrum, [0.02, 0.5].
    pub damping: f64,
    /// Seed of the frequencies and phases.
    pub seed: u64,
}

impl WaveYawSpec {
    /// ω₀ = 2π / peak period \[rad/s\].
    pub fn peak_frequency_radps(&self) -> f64 {
        TAU / self.peak_period_s
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        ParamError::check("waves.rms_rad", self.rms_rad, (0.0..=0.5).contains(&self.rms_rad), "[0, 0.5]")?;
        let p = self.peak_period_s;
        ParamError::check("waves.peak_period_s", p, (2.0..=60.0).contains(&p), "[2, 60]")?;
        let l = self.damping;
        ParamError::check("waves.damping", l, (0.02..=0.5).contains(&l), "[0.02, 0.5]")
    }

    /// The shape of the one-sided spectrum at ω, ω²/((ω₀² − ω²)² + (2λω₀ω)²)
    /// (not normalised).
    pub fn spectrum_shape(&self, omega_radps: f64) -> f64 {
        let w0 = self.peak_frequency_radps();
        let w = omega_radps;
        let a = w0 * w0 - w * w;
        let b = 2.0 * self.damping * w0 * w;
        w * w / (a * a + b * b)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Component {
    amplitude_rad: f64,
    omega_radps: f64,
    phase_rad: f64,
}

/// The wave-frequency yaw of one sea (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct WaveYaw {
    spec: WaveYawSpec,
    components: Vec<Component>,
}

impl WaveYaw {
    pub fn new(spec: WaveYawSpec) -> Result<WaveYaw, ParamError> {
        spec.validate()?;
        let w0 = spec.peak_frequency_radps();
        let (lo, hi) = (BAND.0 * w0, BAND.1 * w0);
        let dw = (hi - lo) / COMPONENTS as f64;
        let mut rng = SplitMix64::new(spec.seed);
        let mut components: Vec<Component> = (0..COMPONENTS)
            .map(|i| {
                let omega = lo + (i as f64 + rng.next_f64()) * dw;
                let phase = TAU * rng.next_f64();
                Component {
                    amplitude_rad: (2.0 * spec.spectrum_shape(omega) * dw).sqrt(),
                    omega_radps: omega,
                    phase_rad: phase,
                }
            })
            .collect();
        let variance: f64 = components.iter().map(|c| c.amplitude_rad * c.amplitude_rad / 2.0).sum();
        let scale = if variance > 0.0 { spec.rms_rad / variance.sqrt() } else { 0.0 };
        for c in &mut components {
            c.amplitude_rad *= scale;
        }
        Ok(WaveYaw { spec, components })
    }

    pub fn spec(&self) -> &WaveYawSpec {
        &self.spec
    }

    /// ψ_w \[rad\] and ψ̇_w \[rad/s\] at `time_s`.
    pub fn at(&self, time_s: f64) -> (f64, f64) {
        let (mut yaw, mut rate) = (0.0, 0.0);
        for c in &self.components {
            let (s, co) = (c.omega_radps * time_s + c.phase_rad).sin_cos();
            yaw += c.amplitude_rad * co;
            rate -= c.amplitude_rad * c.omega_radps * s;
        }
        (yaw, rate)
    }

    /// The RMS of ψ_w over all time \[rad\] (= the spec's, by construction).
    pub fn rms_rad(&self) -> f64 {
        self.components.iter().map(|c| c.amplitude_rad * c.amplitude_rad / 2.0).sum::<f64>().sqrt()
    }

    /// The RMS of ψ̇_w over all time \[rad/s\].
    pub fn rate_rms_radps(&self) -> f64 {
        self.components.iter().map(|c| (c.amplitude_rad * c.omega_radps).powi(2) / 2.0).sum::<f64>().sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> WaveYawSpec {
        WaveYawSpec { rms_rad: 1.5f64.to_radians(), peak_period_s: 8.0, damping: 0.1, seed: 4 }
    }

    #[test]
    fn the_spectrum_peaks_at_the_encounter_frequency() {
        let s = spec();
        let w0 = s.peak_frequency_radps();
        let peak = s.spectrum_shape(w0);
        for f in [0.9, 0.99, 1.01, 1.1, 0.5, 2.0] {
            assert!(s.spectrum_shape(f * w0) < peak, "{f}");
        }
        // Half power at about ω₀(1 ± λ) for small λ.
        let half = s.spectrum_shape(w0 * (1.0 + s.damping)) / peak;
        assert!((half - 0.5).abs() < 0.05, "{half}");
    }

    #[test]
    fn rms_is_the_requested_and_the_rate_is_the_derivative() {
        let w = WaveYaw::new(spec()).unwrap_or_else(|e| panic!("{e}"));
        assert!((w.rms_rad() - 1.5f64.to_radians()).abs() < 1e-12);
        // The rate is the derivative of the yaw (central difference).
        for t in [0.0, 13.7, 1000.0, 86_400.0] {
            let h = 1e-4;
            let numeric = (w.at(t + h).0 - w.at(t - h).0) / (2.0 * h);
            assert!((numeric - w.at(t).1).abs() < 1e-7, "{t}: {numeric} vs {}", w.at(t).1);
        }
        // Narrow band: the rate RMS is about ω₀ times the yaw RMS.
        let ratio = w.rate_rms_radps() / w.rms_rad() / spec().peak_frequency_radps();
        assert!((0.95..1.25).contains(&ratio), "{ratio}");
        // No yaw at all is allowed, and is exactly zero.
        let calm = WaveYaw::new(WaveYawSpec { rms_rad: 0.0, ..spec() }).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(calm.at(12.3), (0.0, 0.0));
    }

    #[test]
    fn bad_specs_are_refused() {
        for bad in [
            WaveYawSpec { rms_rad: f64::NAN, ..spec() },
            WaveYawSpec { rms_rad: -0.01, ..spec() },
            WaveYawSpec { peak_period_s: 0.5, ..spec() },
            WaveYawSpec { peak_period_s: f64::INFINITY, ..spec() },
            WaveYawSpec { damping: 0.0, ..spec() },
        ] {
            assert!(WaveYaw::new(bad).is_err(), "{bad:?}");
        }
    }
}
