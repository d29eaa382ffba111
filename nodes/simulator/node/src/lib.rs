//! # vessel-sim
//!
//! A simulated ship as a process, for testing the stack end to end: a
//! scenario in, the NMEA 0183 sentences her instruments would send out (over
//! UDP to the sensor bridge), her rudder obeying `control/rudder_order` (or
//! `control/heading_order` through a built-in autopilot). Test equipment, not
//! part of the vessel graph.
//!
//! This library is the engine: no DDS, no async, no clock reads, no sockets.
//! The binary (`src/main.rs`) paces it in real time and does the I/O.
//!
//! ```text
//! scenario = scenario::Scenario::load(path)?          // YAML, SI inside, errors name file and key
//! sim      = sim::Simulator::new(scenario, start_utc_unix_s)?
//! out      = sim.step(&SimInputs { rudder_orders, heading_orders }, now_s)?
//! out.lines                                           // NMEA sentences due in (last, now]
//! out.truth                                           // the ship's true state at now
//! out.ais                                             // the AIS targets' transmissions, with their truth
//! ```
//!
//! - [`scenario`]: the scenario file (ship, route, start, current, wind,
//!   noise, antenna, faults, steering, rates, duration, seed, output).
//! - [`ship`]: the simulated ship from the planner's ship file.
//! - [`sim`]: the simulator — ship model (`vessel-sim-model`), instruments,
//!   sentence schedules, faults, orders.
//! - [`steering`]: the steering gear's order gate and the autopilot.
//! - [`nmea_out`]: sentence formatting with checksums.
//! - [`traffic`]: AIS targets — encounters placed by CPA/TCPA, rhumb-line
//!   tracks with course and speed changes, reporting intervals.
//! - [`ais_out`]: `!AIVDM` messages 1, 5, 18, 24 (encoding by nmea-0183-rs).
//! - [`seabed`]: the sea bed under the sounder, a flat bottom with shoals.
//!
//! Units: SI and radians inside, unit suffixes on names; the scenario file is
//! at the human edge (degrees, knots). Signs as everywhere in the stack:
//! headings clockwise from true north in `[0, 2π)`, rudder and rate of turn
//! positive to starboard, current set TOWARDS, wind FROM.

pub mod ais_out;
pub mod nmea_out;
pub mod scenario;
pub mod seabed;
pub mod ship;
pub mod sim;
pub mod steering;
pub mod traffic;

pub use scenario::{Scenario, ScenarioError};
pub use sim::{AisReport, SimError, SimInputs, SimOutputs, SimStatus, Simulator};
