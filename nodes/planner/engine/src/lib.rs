//! Planner engine: from a waypoint table and the ship's own manoeuvring data
//! to the trajectory of its centre of gravity (methods.md §6–§8; seeds 001,
//! 003).
//!
//! Library only: no DDS, no async, no clock. The planner node and the
//! `planner` command line are shells around these calls:
//!
//! ```text
//! route  = route::load_route(path)?            // RTZ 1.0/1.1/1.2 or CSV, validated
//! ship   = ship::Ship::load(path)?             // YAML ship file, validated
//! plan   = plan::plan(&route, &ship, &settings)?
//! check  = plan_check::PlanChecker::new(check_settings, Some(FairwayMap::load(areas)?))?
//! found  = check.check(&plan, &route, &ship)   // every violation, named (empty: the plan may be activated)
//! json   = export::plan_to_json(&plan)         // `planner plan --out`
//! svg    = svg::plan_svg(&plan, &route, &SvgOptions::default())
//! report = turn::turn_report(a_omega_deg_s, t1_s, t2_s, turn_deg, speed_kn)?   // `planner turn`
//! found  = identify::identify(&record, &IdentifySettings::default())?          // `planner identify`
//! ```
//!
//! Units: SI and radians everywhere inside and in every Rust type; degrees,
//! knots and nautical miles only where files and people are (RTZ, CSV, the
//! ship file, the JSON documents, the SVG labels). Signs: courses clockwise
//! from true north in `[0, 2π)`; turn angles and rudder positive to starboard.

pub mod csv;
pub mod export;
pub mod geometry;
pub mod identify;
pub mod plan;
pub mod plan_check;
pub mod route;
pub mod rtz;
pub mod ship;
pub mod svg;
pub mod turn;
pub mod wire;

pub use plan::{Plan, PlanError, PlanSettings, PointKind, Segment, TrajectoryPoint, plan};
pub use plan_check::{CheckSettings, PlanChecker, Violation};
pub use route::{Route, RouteError, load_route};
pub use ship::{Ship, ShipError};
