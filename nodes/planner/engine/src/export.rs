//! The JSON documents of the command-line tools, at the human edge
//! (degrees, knots):
//!
//! - `planner plan --out plan.json`: [`PlanDocument`]
//!   `{"points":[{"lat_deg","lon_deg","course_deg","speed_kn","t_s","rudder_deg","kind"}…],
//!   "turns":[{"wp","turn_deg","rudder_deg","wheel_over":{"lat_deg","lon_deg"},
//!   "end_of_turn":{"lat_deg","lon_deg"},"dt1_s","dt2_s"}…],"passage_time_s","cost"}`;
//! - `planner turn`: [`crate::turn::TurnReport`] `{"dt1_s","dt2_s","tau_s","dk1_deg",
//!   "dk2_deg","advance_m","transfer_m","wheel_over_distance_m"}`.
//!
//! Rows with named fields, never a flat array with an implied column order.
//! `cost` is methods.md §8's f in metres (equivalent distance); `kind` is one
//! of `leg`, `wheel_over`, `arc`, `end_of_turn`, `braking_start`, `stop`;
//! rudder and turn angles are positive to starboard.

use crate::plan::{Plan, PointKind, TrajectoryPoint};
use crate::turn::TurnReport;
use serde::{Deserialize, Serialize};
use usv_navmath::units::KNOT_MPS;

/// A position in degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatLonDoc {
    pub lat_deg: f64,
    pub lon_deg: f64,
}

/// One trajectory point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointDoc {
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub course_deg: f64,
    pub speed_kn: f64,
    pub t_s: f64,
    pub rudder_deg: f64,
    pub kind: PointKind,
}

/// One turn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurnDoc {
    pub wp: String,
    pub turn_deg: f64,
    pub rudder_deg: f64,
    pub wheel_over: LatLonDoc,
    pub end_of_turn: LatLonDoc,
    pub dt1_s: f64,
    pub dt2_s: f64,
}

/// The `planner plan --out` document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanDocument {
    pub points: Vec<PointDoc>,
    pub turns: Vec<TurnDoc>,
    pub passage_time_s: f64,
    pub cost: f64,
}

impl PlanDocument {
    pub fn from_plan(plan: &Plan) -> PlanDocument {
        PlanDocument {
            points: plan.points().map(|p| PointDoc::from_point(&p)).collect(),
            turns: plan
                .turns
                .iter()
                .map(|t| TurnDoc {
                    wp: t.wp.clone(),
                    turn_deg: t.turn_rad.to_degrees(),
                    rudder_deg: t.rudder_rad.to_degrees(),
                    wheel_over: LatLonDoc {
                        lat_deg: t.wheel_over.lat_rad.to_degrees(),
                        lon_deg: t.wheel_over.lon_rad.to_degrees(),
                    },
                    end_of_turn: LatLonDoc {
                        lat_deg: t.end_of_turn.lat_rad.to_degrees(),
                        lon_deg: t.end_of_turn.lon_rad.to_degrees(),
                    },
                    dt1_s: t.dt1_s,
                    dt2_s: t.dt2_s,
                })
                .collect(),
            passage_time_s: plan.passage_time_s,
            cost: plan.cost_m,
        }
    }

    /// Pretty-printed JSON.
    pub fn to_json(&self) -> String {
        // Serialising plain structs of f64, String and a unit enum cannot fail
        // (non-finite floats become null); keep the fallback explicit anyway.
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
    }

    pub fn from_json(text: &str) -> Result<PlanDocument, serde_json::Error> {
        serde_json::from_str(text)
    }

    /// The points back in SI (radians, m/s).
    pub fn to_points(&self) -> Vec<TrajectoryPoint> {
        self.points.iter().map(PointDoc::to_point).collect()
    }
}

impl PointDoc {
    pub fn from_point(p: &TrajectoryPoint) -> PointDoc {
        PointDoc {
            lat_deg: p.lat_rad.to_degrees(),
            lon_deg: p.lon_rad.to_degrees(),
            course_deg: p.course_rad.to_degrees(),
            speed_kn: p.speed_mps / KNOT_MPS,
            t_s: p.t_s,
            rudder_deg: p.rudder_rad.to_degrees(),
            kind: p.kind,
        }
    }

    pub fn to_point(&self) -> TrajectoryPoint {
        TrajectoryPoint {
            lat_rad: self.lat_deg.to_radians(),
            lon_rad: self.lon_deg.to_radians(),
            course_rad: self.course_deg.to_radians(),
            speed_mps: self.speed_kn * KNOT_MPS,
            t_s: self.t_s,
            rudder_rad: self.rudder_deg.to_radians(),
            kind: self.kind,
        }
    }
}

/// `planner plan --out plan.json`.
pub fn plan_to_json(plan: &Plan) -> String {
    PlanDocument::from_plan(plan).to_json()
}

/// `planner turn`.
pub fn turn_report_to_json(report: &TurnReport) -> String {
    serde_json::to_string_pretty(report).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}
