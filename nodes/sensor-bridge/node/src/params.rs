//! Parameters of the `sensor_bridge` node: the node's own (`inputs`, periods)
//! beside the engine's sections (`framing`, `gnss`, `heading`, ... — see
//! `sensor_bridge_engine::BridgeConfig`), all in one `ros__parameters` map.

use sensor_bridge_engine::BridgeConfig;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_yaml::{Mapping, Value};
use usv_node::params::{check, engine_part, merged_map, take_key};

#[derive(Debug, Clone, PartialEq)]
pub struct BridgeParams {
    /// Input URIs (see `--input`); `--input` on the command line replaces the list.
    pub inputs: Vec<String>,
    /// Period of `sensors/health` and of stale checks [s], [0.1, 10].
    pub health_period_s: f64,
    /// Period of /diagnostics [s], [0.1, 60].
    pub diagnostics_period_s: f64,
    /// The engine's sections.
    pub engine: BridgeConfig,
}

impl Default for BridgeParams {
    fn default() -> Self {
        BridgeParams {
            inputs: vec!["udp://0.0.0.0:10110".into()],
            health_period_s: 1.0,
            diagnostics_period_s: 1.0,
            engine: BridgeConfig::default(),
        }
    }
}

const NODE_KEYS: [&str; 3] = ["inputs", "health_period_s", "diagnostics_period_s"];

impl<'de> Deserialize<'de> for BridgeParams {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut map = Mapping::deserialize(d)?;
        let mut p = BridgeParams::default();
        if let Some(v) = take_key(&mut map, "inputs")? {
            p.inputs = v;
        }
        if let Some(v) = take_key(&mut map, "health_period_s")? {
            p.health_period_s = v;
        }
        if let Some(v) = take_key(&mut map, "diagnostics_period_s")? {
            p.diagnostics_period_s = v;
        }
        p.engine = engine_part(map, &NODE_KEYS)?;
        Ok(p)
    }
}

impl Serialize for BridgeParams {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut node = Mapping::new();
        node.insert("inputs".into(), self.inputs.iter().map(|i| Value::from(i.as_str())).collect::<Vec<_>>().into());
        node.insert("health_period_s".into(), self.health_period_s.into());
        node.insert("diagnostics_period_s".into(), self.diagnostics_period_s.into());
        merged_map::<S>(node, &self.engine)?.serialize(s)
    }
}

impl usv_node::NodeParams for BridgeParams {
    fn validate(&self) -> Vec<String> {
        let mut problems = Vec::new();
        check::in_range(&mut problems, "health_period_s", self.health_period_s, 0.1, 10.0, "s");
        check::in_range(&mut problems, "diagnostics_period_s", self.diagnostics_period_s, 0.1, 60.0, "s");
        for (i, uri) in self.inputs.iter().enumerate() {
            if let Err(e) = crate::inputs::InputSpec::parse(uri) {
                problems.push(format!("inputs[{i}]: {e}"));
            }
        }
        if let Err(e) = self.engine.validate() {
            problems.push(e.to_string());
        }
        problems
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn load(text: &str) -> Result<BridgeParams, usv_node::params::ParamsError> {
        usv_node::params::from_str(text, Path::new("bridge.yaml"), "/usv", "sensor_bridge")
    }

    #[test]
    fn node_and_engine_keys_share_one_map() {
        let p = load("sensor_bridge:\n  ros__parameters:\n    inputs: ['udp://0.0.0.0:4000', 'file:/tmp/x.nmea?pace=fast']\n    heading:\n      gyro_error_rad: 0.01\n").unwrap();
        assert_eq!(p.inputs.len(), 2);
        assert_eq!(p.engine.heading.gyro_error_rad, 0.01);
    }

    #[test]
    fn unknown_keys_and_bad_inputs_are_refused() {
        let err =
            load("sensor_bridge:\n  ros__parameters:\n    headin: {gyro_error_rad: 0.01}\n").unwrap_err().to_string();
        assert!(err.contains("headin"), "{err}");
        let err = load("sensor_bridge:\n  ros__parameters:\n    inputs: ['ftp://x']\n").unwrap_err().to_string();
        assert!(err.contains("inputs[0]"), "{err}");
        let err =
            load("sensor_bridge:\n  ros__parameters:\n    heading: {gyro_error_rad: 3.0}\n").unwrap_err().to_string();
        assert!(err.contains("heading.gyro_error_rad"), "{err}");
    }

    #[test]
    fn printed_defaults_load_back() {
        let text = usv_node::params::defaults_yaml::<BridgeParams>("sensor_bridge");
        assert_eq!(load(&text).unwrap(), BridgeParams::default(), "{text}");
    }
}
