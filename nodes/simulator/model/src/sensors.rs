//! What the ship's instruments would report, with seeded Gaussian noise.
//!
//! - GNSS antenna: position = CG + R(ψ)·lever arm (level ship; the arm is
//!   forward/starboard/up of the CG), moved on the ellipsoid by
//!   [`usv_navmath::geodetic::offset_ned`]; velocity = CG ground velocity +
//!   r × arm; course and speed over ground from the (noisy) velocity.
//! - Gyro: true heading, rate of turn — of the hull, i.e. with the wave
//!   yaw ([`crate::waves`]) on top of the low-frequency motion; so does the
//!   GNSS antenna's lever arm (position and r × arm).
//! - Log (NMEA VBW style): speed through the water, longitudinal (+ ahead)
//!   and transverse (+ to starboard).
//! - Anemometer: apparent wind, FROM angle relative to the bow in `[0, 2π)`
//!   and speed (at the CG; no mast lever arm).
//! - Rudder angle indicator (+ starboard), echo sounder (a constant depth,
//!   or the caller's sea bed through [`Sensors::read_at_depth`]; optional).
//!
//! Every channel has its own σ and its own random stream (derived from the
//! one seed and the channel number), so changing one σ does not change the
//! noise of another channel. σ = 0 gives the exact value. GNSS position noise
//! is white, or a first-order Gauss–Markov process of the given correlation
//! time (real receivers wander slowly; white noise is too easy to filter) with
//! the same stationary σ. Speeds that cannot be negative (wind, depth) are
//! clamped at 0 after adding the noise.

use crate::ParamError;
use crate::rng::{Gaussian, SplitMix64};
use crate::vessel::VesselState;
use nalgebra::Vector3;
use usv_navmath::angle::wrap_2pi;
use usv_navmath::frames::{course_speed_from_ne, lever_arm_ned};
use usv_navmath::geodetic::offset_ned;
use usv_navmath::{Ellipsoid, GeoPoint};

/// Noise standard deviations, all ≥ 0 (0 = exact).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoiseSigmas {
    /// GNSS position, per horizontal axis (north, east) \[m\].
    pub gnss_horizontal_m: f64,
    /// GNSS height \[m\].
    pub gnss_vertical_m: f64,
    /// GNSS velocity, per axis (north, east) \[m/s\].
    pub gnss_velocity_mps: f64,
    /// Gyro heading \[rad\].
    pub heading_rad: f64,
    /// Rate of turn \[rad/s\].
    pub rate_of_turn_radps: f64,
    /// Log, per axis \[m/s\].
    pub water_speed_mps: f64,
    /// Apparent wind angle \[rad\].
    pub wind_angle_rad: f64,
    /// Apparent wind speed \[m/s\].
    pub wind_speed_mps: f64,
    /// Rudder angle indicator \[rad\].
    pub rudder_rad: f64,
    /// Echo sounder \[m\].
    pub depth_m: f64,
}

impl NoiseSigmas {
    /// No noise at all.
    pub const NONE: NoiseSigmas = NoiseSigmas {
        gnss_horizontal_m: 0.0,
        gnss_vertical_m: 0.0,
        gnss_velocity_mps: 0.0,
        heading_rad: 0.0,
        rate_of_turn_radps: 0.0,
        water_speed_mps: 0.0,
        wind_angle_rad: 0.0,
        wind_speed_mps: 0.0,
        rudder_rad: 0.0,
        depth_m: 0.0,
    };

    /// Orders of magnitude of ordinary ship's equipment: single-frequency GNSS
    /// (1 m horizontal, 2 m vertical, 0.05 m/s), a gyro (0.1°, 0.01°/s),
    /// a speed log (0.05 m/s), an ultrasonic anemometer (2°, 0.3 m/s),
    /// a rudder indicator (0.2°) and an echo sounder (0.1 m).
    pub fn typical() -> NoiseSigmas {
        NoiseSigmas {
            gnss_horizontal_m: 1.0,
            gnss_vertical_m: 2.0,
            gnss_velocity_mps: 0.05,
            heading_rad: 0.1f64.to_radians(),
            rate_of_turn_radps: 0.01f64.to_radians(),
            water_speed_mps: 0.05,
            wind_angle_rad: 2f64.to_radians(),
            wind_speed_mps: 0.3,
            rudder_rad: 0.2f64.to_radians(),
            depth_m: 0.1,
        }
    }

    fn all(&self) -> [(&'static str, f64); 10] {
        [
            ("noise.gnss_horizontal_m", self.gnss_horizontal_m),
            ("noise.gnss_vertical_m", self.gnss_vertical_m),
            ("noise.gnss_velocity_mps", self.gnss_velocity_mps),
            ("noise.heading_rad", self.heading_rad),
            ("noise.rate_of_turn_radps", self.rate_of_turn_radps),
            ("noise.water_speed_mps", self.water_speed_mps),
            ("noise.wind_angle_rad", self.wind_angle_rad),
            ("noise.wind_speed_mps", self.wind_speed_mps),
            ("noise.rudder_rad", self.rudder_rad),
            ("noise.depth_m", self.depth_m),
        ]
    }
}

/// Sensor installation and noise.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorConfig {
    /// GNSS antenna forward of the CG \[m\].
    pub antenna_forward_m: f64,
    /// GNSS antenna to starboard of the CG \[m\].
    pub antenna_starboard_m: f64,
    /// GNSS antenna above the CG \[m\].
    pub antenna_up_m: f64,
    /// Water depth under the keel reported by the echo sounder \[m\]; `None` = no sounder.
    pub depth_m: Option<f64>,
    pub noise: NoiseSigmas,
    /// Correlation time of the GNSS position noise \[s\]; 0 = white.
    pub gnss_position_correlation_s: f64,
    /// Seed of every noise stream.
    pub seed: u64,
}

impl SensorConfig {
    /// The lever arm in the body frame (x forward, y starboard, z down) \[m\].
    pub fn lever_arm_body(&self) -> Vector3<f64> {
        Vector3::new(self.antenna_forward_m, self.antenna_starboard_m, -self.antenna_up_m)
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        for (name, v) in [
            ("antenna_forward_m", self.antenna_forward_m),
            ("antenna_starboard_m", self.antenna_starboard_m),
            ("antenna_up_m", self.antenna_up_m),
        ] {
            ParamError::check(name, v, v.abs() <= 500.0, "[-500, 500]")?;
        }
        if let Some(d) = self.depth_m {
            ParamError::check("depth_m", d, d.is_finite() && d >= 0.0, "≥ 0")?;
        }
        for (name, s) in self.noise.all() {
            ParamError::check(name, s, s.is_finite() && s >= 0.0, "≥ 0")?;
        }
        let tau = self.gnss_position_correlation_s;
        ParamError::check("gnss_position_correlation_s", tau, tau.is_finite() && tau >= 0.0, "≥ 0")
    }
}

/// GNSS antenna reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GnssReading {
    /// Antenna position.
    pub position: GeoPoint,
    /// Antenna velocity over the ground \[m/s\].
    pub velocity_north_mps: f64,
    pub velocity_east_mps: f64,
    /// Course over the ground \[rad\], `[0, 2π)` (0 when not moving).
    pub cog_rad: f64,
    /// Speed over the ground \[m/s\].
    pub sog_mps: f64,
}

/// One reading of every instrument.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorReadings {
    pub time_s: f64,
    pub gnss: GnssReading,
    /// True heading \[rad\], `[0, 2π)`.
    pub heading_rad: f64,
    /// Rate of turn \[rad/s\], + to starboard.
    pub rate_of_turn_radps: f64,
    /// Speed through the water along the hull \[m/s\], + ahead.
    pub water_speed_longitudinal_mps: f64,
    /// Speed through the water across the hull \[m/s\], + to starboard.
    pub water_speed_transverse_mps: f64,
    /// Apparent wind FROM, relative to the bow \[rad\], `[0, 2π)`.
    pub apparent_wind_angle_rad: f64,
    /// Apparent wind speed \[m/s\], ≥ 0.
    pub apparent_wind_speed_mps: f64,
    /// Rudder angle \[rad\], + to starboard.
    pub rudder_angle_rad: f64,
    /// Depth \[m\], when a sounder is fitted.
    pub depth_m: Option<f64>,
}

/// The antenna position for the CG state `state` and body lever arm `lever_body`:
/// CG + R(ψ)·arm on the WGS 84 ellipsoid, ψ the hull's total heading (with
/// the wave yaw).
pub fn antenna_position(state: &VesselState, lever_body: &Vector3<f64>) -> GeoPoint {
    offset_ned(&Ellipsoid::WGS84, &state.position, &lever_arm_ned(state.total_heading_rad(), lever_body))
}

/// The antenna's velocity over the ground \[m/s\] (north, east): the CG's plus
/// r × R(ψ)·arm (rotation about the down axis: (−r·ρE, r·ρN)), ψ and r the
/// hull's total heading and rate (with the wave yaw).
pub fn antenna_velocity_ne(state: &VesselState, lever_body: &Vector3<f64>) -> (f64, f64) {
    let rho = lever_arm_ned(state.total_heading_rad(), lever_body);
    let r = state.total_yaw_rate_radps();
    (state.ground_north_mps - r * rho.y, state.ground_east_mps + r * rho.x)
}

const CHANNELS: usize = 13;

/// The instruments: a configuration and its noise streams.
#[derive(Debug, Clone)]
pub struct Sensors {
    config: SensorConfig,
    noise: [Gaussian; CHANNELS],
    /// Gauss–Markov GNSS position error (north, east, up) \[m\] and its time.
    gnss_error: Option<(f64, [f64; 3])>,
}

impl Sensors {
    pub fn new(config: SensorConfig) -> Result<Sensors, ParamError> {
        config.validate()?;
        let noise = std::array::from_fn(|i| Gaussian::new(SplitMix64::derive(config.seed, i as u64)));
        Ok(Sensors { config, noise, gnss_error: None })
    }

    pub fn config(&self) -> &SensorConfig {
        &self.config
    }

    /// Read every instrument for `state`. Draws one number from every
    /// channel's stream per call, so a run's noise depends only on the seed
    /// and the number of reads.
    pub fn read(&mut self, state: &VesselState) -> SensorReadings {
        self.read_at_depth(state, self.config.depth_m)
    }

    /// [`Sensors::read`] with the sounder seeing `depth_below_transducer_m`
    /// (the caller's sea bed under the ship now) instead of the configured
    /// constant; `None`: no sounder. The noise streams advance exactly as in
    /// `read`, so a varying sea bed does not change the noise of any other
    /// instrument.
    pub fn read_at_depth(&mut self, state: &VesselState, depth_below_transducer_m: Option<f64>) -> SensorReadings {
        let n = self.config.noise;
        let mut draw = |channel: usize, sigma: f64| self.noise[channel].sample(sigma);
        let white = [draw(0, n.gnss_horizontal_m), draw(1, n.gnss_horizontal_m), draw(2, n.gnss_vertical_m)];
        let (dvn, dve) = (draw(3, n.gnss_velocity_mps), draw(4, n.gnss_velocity_mps));
        let d_heading = draw(5, n.heading_rad);
        let d_rot = draw(6, n.rate_of_turn_radps);
        let (d_long, d_trans) = (draw(7, n.water_speed_mps), draw(8, n.water_speed_mps));
        let (d_wa, d_ws) = (draw(9, n.wind_angle_rad), draw(10, n.wind_speed_mps));
        let d_rudder = draw(11, n.rudder_rad);
        let d_depth = draw(12, n.depth_m);

        let error = self.gnss_position_error(state.time_s, white);
        let lever = self.config.lever_arm_body();
        let lever_ned = lever_arm_ned(state.total_heading_rad(), &lever);
        let noisy = lever_ned + Vector3::new(error[0], error[1], -error[2]);
        let position = offset_ned(&Ellipsoid::WGS84, &state.position, &noisy);
        let (vn, ve) = antenna_velocity_ne(state, &lever);
        let (vn, ve) = (vn + dvn, ve + dve);
        let (cog, sog) = course_speed_from_ne(vn, ve);
        SensorReadings {
            time_s: state.time_s,
            gnss: GnssReading { position, velocity_north_mps: vn, velocity_east_mps: ve, cog_rad: cog, sog_mps: sog },
            heading_rad: wrap_2pi(state.total_heading_rad() + d_heading),
            rate_of_turn_radps: state.total_yaw_rate_radps() + d_rot,
            water_speed_longitudinal_mps: state.surge_mps + d_long,
            water_speed_transverse_mps: state.sway_mps + d_trans,
            apparent_wind_angle_rad: wrap_2pi(state.apparent_wind_angle_rad + d_wa),
            apparent_wind_speed_mps: (state.apparent_wind_speed_mps + d_ws).max(0.0),
            rudder_angle_rad: state.rudder_rad + d_rudder,
            depth_m: depth_below_transducer_m.map(|d| (d + d_depth).max(0.0)),
        }
    }

    /// White noise, or e ← φ·e + √(1 − φ²)·w with φ = exp(−Δt/τ) (stationary σ kept).
    fn gnss_position_error(&mut self, time_s: f64, white: [f64; 3]) -> [f64; 3] {
        let tau = self.config.gnss_position_correlation_s;
        if tau == 0.0 {
            return white;
        }
        let e = match self.gnss_error {
            Some((t0, e)) if time_s >= t0 => {
                let phi = (-(time_s - t0) / tau).exp();
                let g = (1.0 - phi * phi).sqrt();
                std::array::from_fn(|i| phi * e[i] + g * white[i])
            }
            _ => white,
        };
        self.gnss_error = Some((time_s, e));
        e
    }
}
