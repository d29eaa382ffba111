//! Seeded random numbers: SplitMix64 and Box–Muller Gaussians.
//!
//! Why our own generator and not `rand`/`rand_distr`: the noise of a test
//! run must be the same next year. `rand` documents that its `StdRng` stream
//! may change between releases, and `rand_distr` is not in the workspace's
//! lockfile; SplitMix64 (Steele, Lea & Flood 2014, the seeding generator of
//! xoshiro) is ten lines, passes BigCrush, has a 2⁶⁴ period (ample for sensor
//! noise: 10⁹ samples use a 10⁻¹⁰ part of it) and a published reference
//! sequence that the tests check bit for bit. Box–Muller turns two uniforms
//! into two exact standard normals; no tables, no rejection loop.
//!
//! Every noise channel of [`crate::sensors`] has its own stream, derived from
//! the one seed and the channel's number, so changing one σ (or adding a
//! channel) does not change the noise of the others.

use std::f64::consts::TAU;

/// SplitMix64 (the reference `splitmix64.c` by Vigna): a 64-bit state
/// advanced by the golden-ratio increment and finalised by a mixer.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator whose first output is the reference's first output for `seed`.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` with 53 random bits (every representable multiple of 2⁻⁵³).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// An independent stream for channel `channel` of the same seed: the
    /// seed is mixed with the channel number through one SplitMix64 output,
    /// so neighbouring channels start at unrelated states.
    pub fn derive(seed: u64, channel: u64) -> SplitMix64 {
        let mut mixer = SplitMix64::new(seed ^ channel.wrapping_mul(0xD1B5_4A32_D192_ED03));
        SplitMix64::new(mixer.next_u64())
    }
}

/// Standard normal numbers from a [`SplitMix64`] by the Box–Muller transform.
#[derive(Debug, Clone, PartialEq)]
pub struct Gaussian {
    rng: SplitMix64,
    spare: Option<f64>,
}

impl Gaussian {
    pub fn new(rng: SplitMix64) -> Gaussian {
        Gaussian { rng, spare: None }
    }

    /// One N(0, 1) sample. Box–Muller yields two per pair of uniforms; the
    /// second is kept for the next call.
    pub fn standard(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        // u1 in (0, 1] so that ln(u1) is finite.
        let u1 = 1.0 - self.rng.next_f64();
        let u2 = self.rng.next_f64();
        let radius = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (TAU * u2).sin_cos();
        self.spare = Some(radius * s);
        radius * c
    }

    /// One N(0, σ²) sample. σ = 0 gives exactly 0 (a noise-free channel still
    /// draws, so its stream stays aligned with a noisy run of the same seed).
    pub fn sample(&mut self, sigma: f64) -> f64 {
        let z = self.standard();
        if sigma == 0.0 { 0.0 } else { sigma * z }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_reference_sequence() {
        // Rosetta Code "Pseudo-random numbers/Splitmix64", seed 1234567, which
        // reproduces Vigna's splitmix64.c.
        let mut r = SplitMix64::new(1_234_567);
        for want in [
            6_457_827_717_110_365_317u64,
            3_203_168_211_198_807_973,
            9_817_491_932_198_370_423,
            4_593_380_528_125_082_431,
            16_408_922_859_458_223_821,
        ] {
            assert_eq!(r.next_u64(), want);
        }
        // Seed 0: the first output of splitmix64.c.
        assert_eq!(SplitMix64::new(0).next_u64(), 0xE220_A839_7B1D_CDAF);
    }

    #[test]
    fn uniform_moments_and_range() {
        let mut r = SplitMix64::new(42);
        let n = 100_000;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let u = r.next_f64();
            assert!((0.0..1.0).contains(&u));
            sum += u;
            sum2 += u * u;
        }
        let mean = sum / n as f64;
        let var = sum2 / n as f64 - mean * mean;
        // Standard error of the mean: sqrt(1/12/n) = 0.0009.
        assert!((mean - 0.5).abs() < 0.004, "mean {mean}");
        assert!((var - 1.0 / 12.0).abs() < 0.002, "variance {var}");
    }

    #[test]
    fn gaussian_moments_and_tails() {
        let mut g = Gaussian::new(SplitMix64::new(7));
        let n = 200_000;
        let (mut sum, mut sum2, mut sum4, mut within1) = (0.0, 0.0, 0.0, 0usize);
        for _ in 0..n {
            let z = g.standard();
            assert!(z.is_finite());
            sum += z;
            sum2 += z * z;
            sum4 += z * z * z * z;
            if z.abs() < 1.0 {
                within1 += 1;
            }
        }
        let nf = n as f64;
        let mean = sum / nf;
        let var = sum2 / nf - mean * mean;
        // Standard errors: mean 0.0022, variance 0.0032, kurtosis 0.011, P(|z|<1) 0.001.
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.015, "variance {var}");
        assert!((sum4 / nf - 3.0).abs() < 0.06, "fourth moment {}", sum4 / nf);
        assert!((within1 as f64 / nf - 0.682_689).abs() < 0.005);
    }

    #[test]
    fn zero_sigma_is_exactly_zero_and_streams_are_reproducible() {
        let mut a = Gaussian::new(SplitMix64::derive(99, 3));
        let mut b = Gaussian::new(SplitMix64::derive(99, 3));
        let mut c = Gaussian::new(SplitMix64::derive(99, 4));
        let mut differs = false;
        for _ in 0..100 {
            let (x, y, z) = (a.sample(0.5), b.sample(0.5), c.sample(0.5));
            assert_eq!(x.to_bits(), y.to_bits());
            differs |= x != z;
        }
        assert!(differs, "channels 3 and 4 gave the same stream");
        assert_eq!(a.sample(0.0), 0.0);
    }
}
