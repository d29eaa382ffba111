//! Parameters of the `cg_reducer` node, as they appear in its ROS 2
//! parameter file. Hull points are a map name → position so that each is a
//! plain ROS 2 parameter (`hull_points.bow: [80.0, 0.0, 0.0]`), in file order.

use cg_reducer_engine::{CgReducerConfig, NamedPoint};
use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use usv_node::params::check;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Antenna {
    /// GNSS antenna phase centre relative to the CG, body frame [m]:
    /// x forward, y starboard, z down (an antenna above the CG has z < 0).
    pub position_m: [f64; 3],
}

impl Default for Antenna {
    fn default() -> Self {
        Antenna { position_m: [0.0; 3] }
    }
}

/// Named hull points relative to the CG, body frame [m], in file order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HullPoints(pub Vec<(String, [f64; 3])>);

impl Serialize for HullPoints {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for HullPoints {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = HullPoints;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a map of point name to [x, y, z] metres")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<HullPoints, A::Error> {
                let mut points = Vec::new();
                while let Some((k, v)) = map.next_entry::<String, [f64; 3]>()? {
                    points.push((k, v));
                }
                Ok(HullPoints(points))
            }
            fn visit_unit<E>(self) -> Result<HullPoints, E> {
                Ok(HullPoints::default())
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CgReducerParams {
    pub antenna: Antenna,
    /// e.g. `bow: [80.0, 0.0, 0.0]`, `stern: [-75.0, 0.0, 0.0]`, `pivot_point: [40.0, 0.0, 0.0]`.
    pub hull_points: HullPoints,
    /// Largest |fix time − heading time| a fix may be reduced with [s], (0, 60].
    pub max_heading_age_s: f64,
    /// Largest |fix time − velocity time| for the CG's COG/SOG [s], (0, 60].
    pub max_velocity_age_s: f64,
    /// Heading standard deviation carried across the lever arm into the covariance [rad].
    pub heading_sigma_rad: f64,
    /// Period of /diagnostics [s], [0.1, 60].
    pub diagnostics_period_s: f64,
}

impl Default for CgReducerParams {
    fn default() -> Self {
        let engine = CgReducerConfig::default();
        CgReducerParams {
            antenna: Antenna { position_m: engine.antenna_position_m },
            hull_points: HullPoints::default(),
            max_heading_age_s: engine.max_heading_age_s,
            max_velocity_age_s: engine.max_velocity_age_s,
            heading_sigma_rad: engine.heading_sigma_rad,
            diagnostics_period_s: 1.0,
        }
    }
}

impl CgReducerParams {
    pub fn engine_config(&self) -> CgReducerConfig {
        CgReducerConfig {
            antenna_position_m: self.antenna.position_m,
            hull_points: self
                .hull_points
                .0
                .iter()
                .map(|(name, p)| NamedPoint { name: name.clone(), position_m: *p })
                .collect(),
            max_heading_age_s: self.max_heading_age_s,
            max_velocity_age_s: self.max_velocity_age_s,
            heading_sigma_rad: self.heading_sigma_rad,
            ..CgReducerConfig::default()
        }
    }
}

impl usv_node::NodeParams for CgReducerParams {
    fn validate(&self) -> Vec<String> {
        let mut problems = Vec::new();
        check::in_range(&mut problems, "diagnostics_period_s", self.diagnostics_period_s, 0.1, 60.0, "s");
        if let Err(invalid) = self.engine_config().validate() {
            for e in invalid.0 {
                // The engine names its flat fields; say them as they are written here.
                let field = match e.field.as_str() {
                    f if f.starts_with("antenna_position_m") => {
                        f.replacen("antenna_position_m", "antenna.position_m", 1)
                    }
                    f => f.to_owned(),
                };
                problems.push(format!("{field}: {}", e.problem));
            }
        }
        problems
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;
    use usv_node::NodeParams;

    fn load(text: &str) -> Result<CgReducerParams, usv_node::params::ParamsError> {
        usv_node::params::from_str(text, Path::new("cg.yaml"), "/usv", "cg_reducer")
    }

    #[test]
    fn hull_points_keep_file_order_and_reach_the_engine() {
        let p = load("cg_reducer:\n  ros__parameters:\n    antenna: {position_m: [-60.0, 4.0, -30.0]}\n    hull_points:\n      stern: [-90.0, 0.0, 0.0]\n      bow: [90.0, 0.0, 0.0]\n").unwrap();
        let e = p.engine_config();
        assert_eq!(e.antenna_position_m, [-60.0, 4.0, -30.0]);
        assert_eq!(e.hull_points.iter().map(|h| h.name.as_str()).collect::<Vec<_>>(), ["stern", "bow"]);
    }

    #[test]
    fn defaults_are_valid_and_print_back() {
        assert!(CgReducerParams::default().validate().is_empty());
        let text = usv_node::params::defaults_yaml::<CgReducerParams>("cg_reducer");
        assert_eq!(load(&text).unwrap(), CgReducerParams::default());
    }

    #[test]
    fn invalid_values_are_named() {
        let err = load("cg_reducer:\n  ros__parameters:\n    max_heading_age_s: -1.0\n").unwrap_err().to_string();
        assert!(err.contains("max_heading_age_s"), "{err}");
        let err =
            load("cg_reducer:\n  ros__parameters:\n    antenna: {position_m: [1.0, 2.0]}\n").unwrap_err().to_string();
        assert!(err.contains("antenna"), "{err}");
        let err = load("cg_reducer:\n  ros__parameters:\n    antena: {position_m: [1.0, 2.0, 3.0]}\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("antena"), "{err}");
    }
}
