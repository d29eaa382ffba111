//! A simulated ship for testing the navigation stack honestly: test
//! equipment, not part of the vessel graph. No DDS, no async, no clock, no
//! threads — [`Vessel::step`]`(inputs, dt)` returns the next state, and every
//! random number comes from a seed.
//!
//! - [`ship`]: parameters. Heading by second-order Nomoto with Norrbin's
//!   cubic term, T1·T2·r̈ + (T1+T2)·ṙ + r + α·r³ = K·(δ + T3·δ̇), optionally
//!   speed-scaled; surge with a first-order response and a speed loss in turns;
//!   turn drift and wind leeway (Matusevich). Reference ship:
//!   [`ShipParams::mariner`] (Fossen's MSS Mariner); any ship by
//!   [`ShipParams::from_nomoto`], or fitted to a turning table by
//!   [`ShipParams::from_turning_rows`].
//! - [`servo`]: steering gear with hard-over and rate limit (exact in closed form).
//! - [`environment`]: current and wind as constants, steps in time, or fields
//!   of time and position; waves.
//! - [`waves`]: wave-induced (first-order) yaw with Fossen's second-order
//!   wave spectrum, seen by the instruments on top of the low-frequency
//!   motion (superposition).
//! - [`vessel`]: the integrator (RK4, ≤ 0.1 s sub-steps) and the CG position
//!   on the WGS 84 ellipsoid through `usv-navmath`.
//! - [`sensors`]: GNSS antenna (lever arm, COG/SOG with r × arm), gyro, log,
//!   anemometer, rudder indicator, sounder, all with seeded Gaussian noise.
//! - [`manoeuvres`]: turning circle, zig-zag and the IMO MSC.137(76) criteria,
//!   to compare the model with published trials.
//! - [`rng`]: SplitMix64 and Box–Muller (why our own: see there).
//!
//! Units: SI and radians everywhere, unit suffixes on every field. Sign
//! conventions: heading and course clockwise from true north in `[0, 2π)`;
//! rate of turn positive to starboard (heading increasing); rudder positive
//! to starboard (turns the bow to starboard); sway, leeway and drift angle
//! positive to starboard; wind direction is where it blows FROM; current set
//! is where it flows TOWARDS; body frame x forward, y starboard, z down.
//!
//! How close the model is to the MSS Mariner, and where it is not: see the
//! crate's README.md and `tests/calibration_mss.rs`.

pub mod environment;
pub mod manoeuvres;
pub mod rng;
pub mod sensors;
pub mod servo;
pub mod ship;
pub mod vessel;
pub mod waves;

pub use environment::{Current, Environment, SetDrift, TrueWind, Wind};
pub use manoeuvres::{ImoCriterion, ManoeuvreError, ManoeuvreOptions, TurningCircle, ZigZag, turning_circle, zigzag};
pub use sensors::{GnssReading, NoiseSigmas, SensorConfig, SensorReadings, Sensors};
pub use servo::RudderParams;
pub use ship::{LeewayParams, NomotoParams, ShipParams, SteadyTurn, SurgeParams, TurnSpeedLoss, TurningRow};
pub use vessel::{InitialState, Inputs, Vessel, VesselState};
pub use waves::{WaveYaw, WaveYawSpec};

/// A parameter (of the ship, the start, the sensors or a manoeuvre) is out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    #[error("{name} = {value} is out of range ({range})")]
    OutOfRange { name: &'static str, value: f64, range: &'static str },
    #[error("the environment gives non-finite current or wind at the start")]
    NonFiniteEnvironment,
}

impl ParamError {
    /// `Ok` when `ok`, else [`ParamError::OutOfRange`]. NaN fails every range
    /// test written as a comparison, so callers need no separate check.
    pub(crate) fn check(name: &'static str, value: f64, ok: bool, range: &'static str) -> Result<(), ParamError> {
        if ok { Ok(()) } else { Err(ParamError::OutOfRange { name, value, range }) }
    }
}

/// Why a step was refused. The vessel's state is unchanged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    #[error("time step {dt_s} s is not in (0, {max} s]", max = vessel::MAX_STEP_S)]
    InvalidTimeStep { dt_s: f64 },
    #[error("the environment gave a non-finite current or wind at t = {time_s} s")]
    NonFiniteEnvironment { time_s: f64 },
    #[error("position update failed: {0}")]
    Geodesy(usv_navmath::rhumb::RhumbError),
    #[error("the integration diverged at t = {time_s} s")]
    Diverged { time_s: f64 },
}
