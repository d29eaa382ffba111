//! Parameters of the `planner` node: its own (ship file, route file, plan
//! id, diagnostics period, and the plan check's area file, d_min and
//! under-keel clearance) beside the engine's `PlanSettings`
//! (`leg_spacing_m`, `arc_step`, `draught_m`, `default_speed_mps`,
//! `default_xtd_m`, `braking`), all in one `ros__parameters` map.

use planner_engine::PlanSettings;
use planner_engine::plan_check::CheckSettings;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_yaml::Mapping;
use usv_node::params::{check, engine_part, merged_map, take_key};

#[derive(Debug, Clone, PartialEq)]
pub struct PlannerParams {
    /// The ship file (YAML: particulars, turning and braking tables). Required.
    /// A relative path is taken from the parameter file's directory.
    pub ship_file: String,
    /// A route (RTZ or CSV) to plan at start; empty: wait for `plan/route`.
    pub route_file: String,
    /// Identity of this node's plans in `Trajectory.plan_id`; empty: the route name.
    pub plan_id: String,
    /// Period of /diagnostics [s], [0.1, 60].
    pub diagnostics_period_s: f64,
    /// The plan in force is published again this often [s], 0 = only when it
    /// changes, else [1, 3600]. plan/trajectory is transient local, so a late
    /// joiner should get it at once; this covers a subscriber that lost the
    /// many-fragment sample (RustDDS has been seen not to repair it under
    /// load) or a restarted node whose DDS did not hand it over.
    pub republish_period_s: f64,
    /// Fairway and no-go areas for the plan check (GeoJSON, RFC 7946, see
    /// `usv_fairway::file`); empty: no area check. A relative path is taken
    /// from the parameter file's directory. A broken file stops the node.
    pub fairway_file: String,
    /// Least distance from the ship's side to the edge of navigable water
    /// (seed 004's d_min) \[m\], [0, 1000].
    pub d_min_m: f64,
    /// Least under-keel clearance against the route's RTZ safetyDepth and
    /// safetyContour \[m\], [0, 50].
    pub under_keel_clearance_m: f64,
    /// The engine's settings.
    pub settings: PlanSettings,
}

impl Default for PlannerParams {
    fn default() -> Self {
        PlannerParams {
            ship_file: String::new(),
            route_file: String::new(),
            plan_id: String::new(),
            diagnostics_period_s: 1.0,
            republish_period_s: 10.0,
            fairway_file: String::new(),
            d_min_m: CheckSettings::default().d_min_m,
            under_keel_clearance_m: CheckSettings::default().under_keel_clearance_m,
            settings: PlanSettings::default(),
        }
    }
}

const NODE_KEYS: [&str; 8] = [
    "ship_file",
    "route_file",
    "plan_id",
    "diagnostics_period_s",
    "republish_period_s",
    "fairway_file",
    "d_min_m",
    "under_keel_clearance_m",
];

impl<'de> Deserialize<'de> for PlannerParams {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut map = Mapping::deserialize(d)?;
        let mut p = PlannerParams::default();
        if let Some(v) = take_key(&mut map, "ship_file")? {
            p.ship_file = v;
        }
        if let Some(v) = take_key(&mut map, "route_file")? {
            p.route_file = v;
        }
        if let Some(v) = take_key(&mut map, "plan_id")? {
            p.plan_id = v;
        }
        if let Some(v) = take_key(&mut map, "diagnostics_period_s")? {
            p.diagnostics_period_s = v;
        }
        if let Some(v) = take_key(&mut map, "republish_period_s")? {
            p.republish_period_s = v;
        }
        if let Some(v) = take_key(&mut map, "fairway_file")? {
            p.fairway_file = v;
        }
        if let Some(v) = take_key(&mut map, "d_min_m")? {
            p.d_min_m = v;
        }
        if let Some(v) = take_key(&mut map, "under_keel_clearance_m")? {
            p.under_keel_clearance_m = v;
        }
        p.settings = engine_part(map, &NODE_KEYS)?;
        Ok(p)
    }
}

impl Serialize for PlannerParams {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut node = Mapping::new();
        node.insert("ship_file".into(), self.ship_file.clone().into());
        node.insert("route_file".into(), self.route_file.clone().into());
        node.insert("plan_id".into(), self.plan_id.clone().into());
        node.insert("diagnostics_period_s".into(), self.diagnostics_period_s.into());
        node.insert("republish_period_s".into(), self.republish_period_s.into());
        node.insert("fairway_file".into(), self.fairway_file.clone().into());
        node.insert("d_min_m".into(), self.d_min_m.into());
        node.insert("under_keel_clearance_m".into(), self.under_keel_clearance_m.into());
        merged_map::<S>(node, &self.settings)?.serialize(s)
    }
}

impl usv_node::NodeParams for PlannerParams {
    fn validate(&self) -> Vec<String> {
        let mut problems = Vec::new();
        check::in_range(&mut problems, "diagnostics_period_s", self.diagnostics_period_s, 0.1, 60.0, "s");
        if self.republish_period_s != 0.0 {
            check::in_range(&mut problems, "republish_period_s", self.republish_period_s, 1.0, 3600.0, "s");
        }
        check::in_range(&mut problems, "d_min_m", self.d_min_m, 0.0, 1000.0, "m");
        check::in_range(&mut problems, "under_keel_clearance_m", self.under_keel_clearance_m, 0.0, 50.0, "m");
        if self.ship_file.is_empty() {
            problems.push("ship_file: required (the ship's particulars, turning and braking tables)".into());
        }
        problems
    }
}

pub use usv_node::params::resolve_path as resolve;

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn load(text: &str) -> Result<PlannerParams, usv_node::params::ParamsError> {
        usv_node::params::from_str(text, Path::new("planner.yaml"), "/usv", "planner")
    }

    #[test]
    fn node_keys_and_engine_settings_share_one_map() {
        let p =
            load("planner:\n  ros__parameters:\n    ship_file: ships/a.yaml\n    arc_step: '5'\n    draught_m: 9.5\n")
                .unwrap();
        assert_eq!(p.ship_file, "ships/a.yaml");
        assert_eq!(p.settings.draught_m, Some(9.5));
        assert_eq!(p.settings.arc_step, planner_engine::plan::ArcStep::Deg5);
    }

    #[test]
    fn unknown_keys_and_a_missing_ship_file_are_refused() {
        let err =
            load("planner:\n  ros__parameters:\n    ship_file: a.yaml\n    leg_spacing: 10\n").unwrap_err().to_string();
        assert!(err.contains("leg_spacing") && err.contains("`route_file`"), "{err}");
        let err = load("planner:\n  ros__parameters:\n    route_file: r.csv\n").unwrap_err().to_string();
        assert!(err.contains("ship_file"), "{err}");
    }

    #[test]
    fn printed_defaults_load_back_once_a_ship_is_named() {
        let p = PlannerParams { ship_file: "ship.yaml".into(), ..PlannerParams::default() };
        let text = serde_yaml::to_string(&p).unwrap();
        let text =
            format!("planner:\n  ros__parameters:\n{}", text.lines().map(|l| format!("    {l}\n")).collect::<String>());
        assert_eq!(load(&text).unwrap(), p);
    }

    #[test]
    fn plan_check_parameters_are_read_and_checked() {
        let p = load(
            "planner:\n  ros__parameters:\n    ship_file: a.yaml\n    fairway_file: areas/approach.geojson\n    d_min_m: 15\n    under_keel_clearance_m: 0.8\n",
        )
        .unwrap();
        assert_eq!(
            (p.fairway_file.as_str(), p.d_min_m, p.under_keel_clearance_m),
            ("areas/approach.geojson", 15.0, 0.8)
        );
        for bad in ["d_min_m: -1", "d_min_m: .nan", "under_keel_clearance_m: 60"] {
            let err = load(&format!("planner:\n  ros__parameters:\n    ship_file: a.yaml\n    {bad}\n"))
                .unwrap_err()
                .to_string();
            assert!(err.contains(bad.split(':').next().unwrap_or("")), "{bad}: {err}");
        }
    }

    #[test]
    fn relative_paths_are_taken_from_the_parameter_file() {
        assert_eq!(
            resolve("ships/a.yaml", Some(Path::new("/etc/usv/planner.yaml"))),
            Path::new("/etc/usv/ships/a.yaml")
        );
        assert_eq!(resolve("/abs/a.yaml", Some(Path::new("/etc/usv/planner.yaml"))), Path::new("/abs/a.yaml"));
        assert_eq!(resolve("a.yaml", None), Path::new("a.yaml"));
    }
}
