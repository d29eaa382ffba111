//! ROS 2 parameter files, typed.
//!
//! A node's parameters are one struct (`serde(default, deny_unknown_fields)`),
//! so a misspelt key is an error at start instead of a silently ignored
//! setting, the defaults are printable, and `validate` checks ranges once,
//! before anything runs. Nested YAML maps are ROS 2's dotted parameter names
//! (`antenna: {position_m: [..]}` is `antenna.position_m`).

use serde::{Serialize, de::DeserializeOwned};
use serde_yaml::{Mapping, Value};
use std::path::{Path, PathBuf};

pub trait NodeParams: Serialize + DeserializeOwned + Default {
    /// Every problem found, each naming its parameter. Empty when valid.
    fn validate(&self) -> Vec<String>;
}

#[derive(Debug, thiserror::Error)]
pub enum ParamsError {
    #[error("{file}: cannot read: {source}")]
    Read { file: PathBuf, source: std::io::Error },
    #[error("{file}: not YAML: {source}")]
    Yaml { file: PathBuf, source: serde_yaml::Error },
    #[error("{file}: {reason}")]
    Layout { file: PathBuf, reason: String },
    #[error("{file}: {}{reason}", if path == "." { String::new() } else { format!("parameter `{path}`: ") })]
    Field { file: PathBuf, path: String, reason: String },
    #[error("{file}: invalid parameters:\n  {}", problems.join("\n  "))]
    Invalid { file: PathBuf, problems: Vec<String> },
}

const ROS_PARAMETERS: &str = "ros__parameters";
const USE_SIM_TIME: &str = "use_sim_time";

/// ROS 2's `use_sim_time` for `node_name` from `file` (any section that
/// applies to the node, in the same precedence as [`load`]); false without
/// a file or the key.
pub fn use_sim_time(file: Option<&Path>, namespace: &str, node_name: &str) -> Result<bool, ParamsError> {
    let Some(file) = file else { return Ok(false) };
    let text = std::fs::read_to_string(file).map_err(|source| ParamsError::Read { file: file.to_owned(), source })?;
    let doc: Value =
        serde_yaml::from_str(&text).map_err(|source| ParamsError::Yaml { file: file.to_owned(), source })?;
    let ns = namespace.trim_end_matches('/');
    let keys = ["/**".to_owned(), format!("/**/{node_name}"), node_name.to_owned(), format!("{ns}/{node_name}")];
    let mut value = false;
    for key in &keys {
        let Some(v) = doc
            .get(key.as_str())
            .and_then(|section| section.get(ROS_PARAMETERS))
            .and_then(|params| params.get(USE_SIM_TIME))
        else {
            continue;
        };
        value = v.as_bool().ok_or_else(|| ParamsError::Field {
            file: file.to_owned(),
            path: USE_SIM_TIME.into(),
            reason: format!("must be true or false, not {v:?}"),
        })?;
    }
    Ok(value)
}

/// The parameters of `node_name` in namespace `namespace` from `file`, or the
/// defaults when there is no file. Sections are applied in ROS 2's order of
/// precedence: `/**`, then `/**/<node>`, then `<node>`, then `/<ns>/<node>`.
/// Sections of other nodes are left alone (one file can serve a whole launch).
pub fn load<P: NodeParams>(file: Option<&Path>, namespace: &str, node_name: &str) -> Result<P, ParamsError> {
    let Some(file) = file else {
        let params = P::default();
        return check(params, Path::new("<defaults>"));
    };
    let text = std::fs::read_to_string(file).map_err(|source| ParamsError::Read { file: file.to_owned(), source })?;
    from_str(&text, file, namespace, node_name)
}

pub fn from_str<P: NodeParams>(text: &str, file: &Path, namespace: &str, node_name: &str) -> Result<P, ParamsError> {
    let layout = |reason: String| ParamsError::Layout { file: file.to_owned(), reason };
    let doc: Value =
        serde_yaml::from_str(text).map_err(|source| ParamsError::Yaml { file: file.to_owned(), source })?;
    let top = match doc {
        Value::Mapping(m) => m,
        Value::Null => Mapping::new(),
        _ => return Err(layout("top level must be a map of node names".into())),
    };
    let ns = namespace.trim_end_matches('/');
    let keys = ["/**".to_owned(), format!("/**/{node_name}"), node_name.to_owned(), format!("{ns}/{node_name}")];
    let mut merged = Value::Mapping(Mapping::new());
    let mut found = false;
    for key in &keys {
        let Some(section) = top.get(Value::String(key.clone())) else { continue };
        let Some(params) = section.as_mapping().and_then(|m| m.get(ROS_PARAMETERS)) else {
            return Err(layout(format!("section `{key}` has no `{ROS_PARAMETERS}` map")));
        };
        if !params.is_mapping() && !params.is_null() {
            return Err(layout(format!("`{key}.{ROS_PARAMETERS}` must be a map")));
        }
        merge(&mut merged, params.clone());
        found = true;
    }
    if !found {
        tracing::warn!(file = %file.display(), node = node_name, "no section for this node: using defaults");
    }
    // ROS 2's own parameter, read by the shell (see `use_sim_time`), not by the node's struct.
    if let Value::Mapping(m) = &mut merged {
        m.remove(Value::String(USE_SIM_TIME.into()));
    }
    let params: P = serde_path_to_error::deserialize(merged).map_err(|e| ParamsError::Field {
        file: file.to_owned(),
        path: e.path().to_string(),
        reason: e.inner().to_string(),
    })?;
    check(params, file)
}

fn check<P: NodeParams>(params: P, file: &Path) -> Result<P, ParamsError> {
    let problems = params.validate();
    if problems.is_empty() { Ok(params) } else { Err(ParamsError::Invalid { file: file.to_owned(), problems }) }
}

/// Maps merge key by key; anything else (including lists) is replaced whole,
/// as ROS 2 does for array parameters.
fn merge(into: &mut Value, from: Value) {
    match (into, from) {
        (Value::Mapping(a), Value::Mapping(b)) => {
            for (k, v) in b {
                match a.get_mut(&k) {
                    Some(existing) => merge(existing, v),
                    None => {
                        a.insert(k, v);
                    }
                }
            }
        }
        (slot, v) => *slot = v,
    }
}

/// A path as written in a parameter file (a ship file, a fairway file):
/// relative to that file's directory, so a parameter directory can be moved
/// whole; absolute, or without a parameter file, as it stands.
pub fn resolve_path(path: &str, params_file: Option<&Path>) -> std::path::PathBuf {
    let p = Path::new(path);
    match params_file.and_then(|f| f.parent()) {
        Some(dir) if p.is_relative() => dir.join(p),
        _ => p.to_owned(),
    }
}

/// The defaults as a parameter file a user can start from.
pub fn defaults_yaml<P: NodeParams>(node_name: &str) -> String {
    let mut inner = Mapping::new();
    inner.insert(Value::String(ROS_PARAMETERS.into()), serde_yaml::to_value(P::default()).unwrap_or(Value::Null));
    let mut top = Mapping::new();
    top.insert(Value::String(node_name.into()), Value::Mapping(inner));
    serde_yaml::to_string(&Value::Mapping(top)).unwrap_or_default()
}

/// For nodes whose own parameters share one `ros__parameters` map with their
/// engine's configuration: takes the node's `key` out of `map`.
pub fn take_key<T: DeserializeOwned, E: serde::de::Error>(map: &mut Mapping, key: &str) -> Result<Option<T>, E> {
    match map.remove(key) {
        None => Ok(None),
        Some(v) => serde_yaml::from_value(v).map(Some).map_err(|e| E::custom(format!("parameter `{key}`: {e}"))),
    }
}

/// The engine's configuration from what is left of the map once the node took
/// its keys. Unknown keys are refused by the engine's own serde, named with
/// their section (`heading.gyro_eror_rad`); a misspelt top-level key also
/// lists the node's own keys among those expected.
pub fn engine_part<T: DeserializeOwned, E: serde::de::Error>(rest: Mapping, node_keys: &[&str]) -> Result<T, E> {
    serde_path_to_error::deserialize(Value::Mapping(rest)).map_err(|e| {
        let path = e.path().to_string();
        let mut reason = e.inner().to_string();
        if !path.contains('.') && reason.starts_with("unknown field") {
            let keys: Vec<String> = node_keys.iter().map(|k| format!("`{k}`")).collect();
            reason.push_str(&format!(", or one of the node's own {}", keys.join(", ")));
        }
        E::custom(format!("parameter `{path}`: {reason}"))
    })
}

/// The node's keys followed by the engine's sections, as one map (for
/// `--print-defaults`).
pub fn merged_map<S: serde::Serializer>(mut node: Mapping, engine: &impl Serialize) -> Result<Mapping, S::Error> {
    use serde::ser::Error as _;
    if let Value::Mapping(engine) = serde_yaml::to_value(engine).map_err(S::Error::custom)? {
        for (k, v) in engine {
            node.insert(k, v);
        }
    }
    Ok(node)
}

/// Helpers for `validate` implementations.
pub mod check {
    pub fn finite(problems: &mut Vec<String>, name: &str, v: f64) {
        if !v.is_finite() {
            problems.push(format!("{name} = {v} must be a finite number"));
        }
    }
    pub fn in_range(problems: &mut Vec<String>, name: &str, v: f64, lo: f64, hi: f64, unit: &str) {
        if !(v.is_finite() && v >= lo && v <= hi) {
            problems.push(format!("{name} = {v} must be within [{lo}, {hi}] {unit}"));
        }
    }
    pub fn positive(problems: &mut Vec<String>, name: &str, v: f64, unit: &str) {
        if !(v.is_finite() && v > 0.0) {
            problems.push(format!("{name} = {v} must be a positive number of {unit}"));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    #[serde(default, deny_unknown_fields)]
    struct Antenna {
        position_m: [f64; 3],
    }
    impl Default for Antenna {
        fn default() -> Self {
            Antenna { position_m: [0.0, 0.0, -10.0] }
        }
    }

    #[derive(Debug, Serialize, Deserialize, PartialEq)]
    #[serde(default, deny_unknown_fields)]
    struct P {
        rate_hz: f64,
        name: String,
        antenna: Antenna,
    }
    impl Default for P {
        fn default() -> Self {
            P { rate_hz: 1.0, name: "x".into(), antenna: Antenna::default() }
        }
    }
    impl NodeParams for P {
        fn validate(&self) -> Vec<String> {
            let mut p = Vec::new();
            check::positive(&mut p, "rate_hz", self.rate_hz, "Hz");
            p
        }
    }

    fn load_str(text: &str) -> Result<P, ParamsError> {
        from_str(text, Path::new("test.yaml"), "/usv", "my_node")
    }

    #[test]
    fn missing_keys_keep_their_defaults() {
        let p = load_str("my_node:\n  ros__parameters:\n    rate_hz: 5.0\n").unwrap();
        assert_eq!(p, P { rate_hz: 5.0, ..P::default() });
    }

    #[test]
    fn sections_apply_in_ros_precedence_and_nested_maps_merge() {
        let text = "\
/usv/my_node:
  ros__parameters:
    antenna: {position_m: [1.0, 2.0, 3.0]}
/**:
  ros__parameters:
    rate_hz: 2.0
    name: all
my_node:
  ros__parameters:
    name: mine
other_node:
  ros__parameters:
    whatever: 1
";
        let p = load_str(text).unwrap();
        assert_eq!(p, P { rate_hz: 2.0, name: "mine".into(), antenna: Antenna { position_m: [1.0, 2.0, 3.0] } });
    }

    #[test]
    fn unknown_key_is_an_error_that_names_it() {
        let err = load_str("my_node:\n  ros__parameters:\n    antenna: {positon_m: [1, 2, 3]}\n").unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("test.yaml") && msg.contains("antenna") && msg.contains("positon_m"), "{msg}");
    }

    #[test]
    fn wrong_type_names_the_parameter() {
        let err = load_str("my_node:\n  ros__parameters:\n    rate_hz: fast\n").unwrap_err();
        assert!(err.to_string().contains("rate_hz"), "{err}");
    }

    #[test]
    fn validation_runs_on_loaded_values() {
        let err = load_str("my_node:\n  ros__parameters:\n    rate_hz: -1.0\n").unwrap_err();
        assert!(matches!(err, ParamsError::Invalid { .. }), "{err}");
        assert!(err.to_string().contains("rate_hz = -1"), "{err}");
    }

    #[test]
    fn a_section_without_ros_parameters_is_refused() {
        let err = load_str("my_node:\n  rate_hz: 1.0\n").unwrap_err();
        assert!(err.to_string().contains("ros__parameters"), "{err}");
    }

    #[test]
    fn printed_defaults_load_back_to_the_defaults() {
        let text = defaults_yaml::<P>("my_node");
        assert_eq!(load_str(&text).unwrap(), P::default());
    }
}
