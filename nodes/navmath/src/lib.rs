//! Navigation maths shared by every engine of the usv-nav stack.
//!
//! Everything inside is SI and radians: metres, seconds, m/s, radians for
//! latitude, longitude, heading and course. Degrees, minutes, knots and cables
//! appear only in [`units`] (conversions) and in the human-facing formatting
//! and parsing of [`angle`].
//!
//! Sign conventions, once for the whole stack:
//! - latitude positive north, longitude positive east, both on the configured
//!   ellipsoid (WGS 84 unless a caller says otherwise);
//! - heading and course clockwise from true north in `[0, 2π)`;
//! - ROS REP-103 yaw is counter-clockwise from east (`yaw_enu = π/2 − heading`);
//! - local level frame NED (x north, y east, z down); body frame x forward,
//!   y starboard, z down; `NavSatFix` covariances are ENU (the ROS convention).
//!
//! No crate on crates.io computes an ellipsoidal rhumb line (methods.md §2,
//! dependencies.md), hence [`rhumb`]; it is checked against GeographicLib's
//! exact rhumb (via pygeodesy) in `tests/rhumb_reference.rs`.

pub mod angle;
pub mod ellipsoid;
pub mod frames;
pub mod geodetic;
pub mod rhumb;
pub mod track;
pub mod units;

pub use ellipsoid::Ellipsoid;
pub use geodetic::GeoPoint;
pub use rhumb::RhumbLeg;
