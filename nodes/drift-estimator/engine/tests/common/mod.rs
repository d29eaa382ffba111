//! Shared helpers of the integration tests: message builders and a small
//! deterministic Gaussian generator (no rand dependency).
#![allow(dead_code)]

use drift_estimator_engine::DriftEstimate;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{CgState, WaterSpeed, Wind};

/// SplitMix64 + Box–Muller.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    pub fn gauss(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

pub fn t(secs: f64) -> Time {
    Time::from_secs_f64(secs)
}

fn header(stamp: Time) -> Header {
    Header { stamp, frame_id: String::new() }
}

pub fn cg(stamp: Time, heading_rad: f64, cog_rad: f64, sog_mps: f64) -> CgState {
    CgState {
        header: header(stamp),
        heading_rad,
        course_over_ground_rad: cog_rad,
        speed_over_ground_mps: sog_mps,
        velocity_valid: true,
        ..Default::default()
    }
}

pub fn log(stamp: Time, longitudinal_mps: f64, transverse_mps: Option<f64>) -> WaterSpeed {
    WaterSpeed {
        header: header(stamp),
        longitudinal_mps,
        transverse_mps: transverse_mps.unwrap_or(0.0),
        transverse_valid: transverse_mps.is_some(),
        source_sentence: if transverse_mps.is_some() { WaterSpeed::SOURCE_VBW } else { WaterSpeed::SOURCE_VHW },
        ..Default::default()
    }
}

pub fn apparent_wind(stamp: Time, from_relative_rad: f64, speed_mps: f64) -> Wind {
    Wind {
        header: header(stamp),
        direction_rad: from_relative_rad,
        speed_mps,
        reference: Wind::REFERENCE_APPARENT,
        ..Default::default()
    }
}

/// Every float of an estimate is finite.
pub fn assert_finite(e: &DriftEstimate) {
    let values = [
        e.current_north_mps,
        e.current_east_mps,
        e.set_rad,
        e.drift_mps,
        e.drift_sigma_mps,
        e.set_sigma_rad,
        e.leeway_rad,
        e.drift_angle_rad,
        e.course_made_good_rad,
        e.speed_made_good_mps,
        e.last_nis,
    ];
    assert!(values.iter().chain(e.covariance_ne.iter()).all(|v| v.is_finite()), "non-finite output: {e:?}");
}
