//! Current/drift estimator engine (`nav/drift`, issue 4): no DDS, no async, no
//! clock — `DriftEstimator::step(input, now)` returns what the node publishes.
//!
//! - [`estimator`]: set and drift of the current with its covariance, a Kalman
//!   filter on the velocity triangle of seed 002 (methods.md §5), GNSS-jump
//!   gating, observability, drift angle γ and course made good.
//! - [`leeway`]: Matusevich's leeway (seed 000 eq. 1, methods.md §4).
//! - [`steer`]: course to steer for a track in wind and current (eq. 2, 3/5)
//!   and speed over ground (eq. 7–9/11), for the controller's feed-forward.
//!
//! Units: SI and radians everywhere. Directions clockwise from true north in
//! [0, 2π). A current's **set** is where it flows TOWARDS; a wind's direction
//! is where it comes FROM. Leeway α, drift angle γ and current angle β are
//! positive when the ship is set to **starboard** (γ as in `usv_msgs/CgState`).

pub mod estimator;
pub mod leeway;
pub mod params;
pub mod steer;

pub use estimator::{Counters, DriftEstimate, DriftEstimator, Input};
pub use leeway::{LeewayError, LeewayModel, ShipParticulars};
pub use params::{DriftEstimatorParams, InvalidParams};
pub use steer::{
    CourseToSteer, SteerError, SteeringWind, course_to_steer, current_drift_angle, speed_over_ground,
    true_wind_from_apparent,
};
