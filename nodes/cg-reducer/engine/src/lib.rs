//! The GNSS-antenna → centre-of-gravity reducer (methods.md §1), as an engine:
//! a plain struct whose [`CgReducer::step`] takes one input message and the
//! current time and returns what to publish. The node binary subscribes,
//! converts, calls `step` and publishes; it holds no logic of its own.
//!
//! For every accepted antenna fix ([`usv_msgs::sensor_msgs::NavSatFix`]) the
//! engine:
//! 1. pairs it with the heading at the fix's stamp: interpolated the short way
//!    between two samples within `max_heading_age_s` on either side, else the
//!    nearest sample within `max_heading_age_s`, extrapolated by its rate of
//!    turn when that is valid. No such heading: the fix is dropped and counted
//!    (`no_fresh_heading`), never reduced with an older heading;
//! 2. moves from the antenna to the CG by the 3-D lever arm rotated by the
//!    heading, exactly through ECEF (`usv_navmath::geodetic::offset_ned`), height
//!    included, and from the CG to each configured hull point the same way;
//! 3. takes the antenna velocity nearest in time (within `max_velocity_age_s`)
//!    and removes the lever arm's rotation, v_cg = v_ant − ω × r_ant, so the
//!    CG's course and speed over ground are right in a turn;
//! 4. adds the heading uncertainty, carried across the lever arm, to the
//!    antenna's covariance.
//!
//! Frames and signs: body x forward, y starboard, z down; NED locally; the
//! covariances are ENU as in `NavSatFix`; heading and rate of turn positive
//! clockwise seen from above (to starboard). The ship is taken as level: the
//! messages carry no roll and pitch, so an antenna high above the CG is
//! reduced without the sideways shift that heel gives it (30 m up at 5° of
//! heel is 2.6 m).
//!
//! Bad input is counted, never a panic: fixes with no fix status or
//! non-finite fields are rejected; headings and velocities with non-finite
//! values are ignored. Time is only ever the `now` argument and the header
//! stamps.

mod buffer;
pub mod config;
pub mod reducer;

pub use config::{CgReducerConfig, ConfigError, InvalidConfig, NamedPoint};
pub use reducer::{CgReducer, Counters, FixRejection, Health, Input, Output};
