//! The reducer's parameters, typed and validated once at start-up.

use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::fmt;
use usv_navmath::Ellipsoid;

/// Largest lever-arm component accepted \[m\]: longer than any hull, short enough
/// that nothing downstream can overflow.
pub const MAX_LEVER_ARM_M: f64 = 1000.0;

/// Largest heading or velocity age limit accepted \[s\]. A heading older than a
/// minute says nothing about the heading now.
pub const MAX_AGE_LIMIT_S: f64 = 60.0;

/// A named characteristic point of the hull (bow, stern, pivot point, …).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedPoint {
    /// Unique, non-empty; copied into `HullPoint.name`.
    pub name: String,
    /// Position relative to the CG in the body frame \[m\]: x forward, y to
    /// starboard, z down. Each component finite, |·| ≤ 1000 m.
    pub position_m: [f64; 3],
}

/// Parameters of the CG reducer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CgReducerConfig {
    /// GNSS antenna (phase centre) relative to the CG in the body frame \[m\]:
    /// x forward, y to starboard, z down. An antenna 60 m aft, 4 m to
    /// starboard and 30 m above the CG is `[-60, 4, -30]`. Each component
    /// finite, |·| ≤ 1000 m. Default `[0, 0, 0]` (antenna at the CG).
    pub antenna_position_m: [f64; 3],
    /// Other hull points to reduce with the CG, relative to the CG in the
    /// same frame. Default none.
    pub hull_points: Vec<NamedPoint>,
    /// Largest |fix time − heading time| a fix may be reduced with \[s\],
    /// (0, 60]. A fix without such a heading is dropped, never reduced with
    /// an older heading. Default 1.0 s.
    pub max_heading_age_s: f64,
    /// Largest |fix time − velocity time| for the CG velocity \[s\], (0, 60].
    /// Without one the state is published with `velocity_valid = false`.
    /// Default 1.0 s.
    pub max_velocity_age_s: f64,
    /// Standard deviation of the heading \[rad\], [0, π]: the lever arm turns
    /// it into position error across the arm, added to the covariance.
    /// Default 0.5° (a gyro or GNSS compass is better; a magnetic one worse).
    pub heading_sigma_rad: f64,
    /// Ellipsoid of the fixes' coordinates. Default WGS 84 (`NavSatFix`
    /// is WGS 84 by definition; another datum only changes a 60 m reduction
    /// at the 1e-5 level).
    pub ellipsoid: Ellipsoid,
}

impl Default for CgReducerConfig {
    fn default() -> Self {
        CgReducerConfig {
            antenna_position_m: [0.0; 3],
            hull_points: Vec::new(),
            max_heading_age_s: 1.0,
            max_velocity_age_s: 1.0,
            heading_sigma_rad: 0.5f64.to_radians(),
            ellipsoid: Ellipsoid::WGS84,
        }
    }
}

/// One invalid parameter.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConfigError {
    /// Dotted parameter name, e.g. `hull_points[2].name`.
    pub field: String,
    pub problem: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.problem)
    }
}

/// Every problem of a configuration, each naming its field.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InvalidConfig(pub Vec<ConfigError>);

impl fmt::Display for InvalidConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid cg reducer configuration")?;
        for e in &self.0 {
            write!(f, "\n  {e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for InvalidConfig {}

fn check_position(field: &str, p: &[f64; 3], errors: &mut Vec<ConfigError>) {
    for (i, v) in p.iter().enumerate() {
        if !(v.is_finite() && v.abs() <= MAX_LEVER_ARM_M) {
            errors.push(ConfigError {
                field: format!("{field}[{i}]"),
                problem: format!("{v}: must be finite and within ±{MAX_LEVER_ARM_M} m"),
            });
        }
    }
}

fn check_age(field: &str, v: f64, errors: &mut Vec<ConfigError>) {
    if !(v.is_finite() && v > 0.0 && v <= MAX_AGE_LIMIT_S) {
        errors.push(ConfigError { field: field.into(), problem: format!("{v}: must be in (0, {MAX_AGE_LIMIT_S}] s") });
    }
}

impl CgReducerConfig {
    /// Every problem found; `Ok` when the configuration can run.
    pub fn validate(&self) -> Result<(), InvalidConfig> {
        let mut errors = Vec::new();
        check_position("antenna_position_m", &self.antenna_position_m, &mut errors);
        let mut names = HashSet::new();
        for (i, p) in self.hull_points.iter().enumerate() {
            if p.name.trim().is_empty() {
                errors
                    .push(ConfigError { field: format!("hull_points[{i}].name"), problem: "must not be empty".into() });
            } else if !names.insert(p.name.as_str()) {
                errors.push(ConfigError {
                    field: format!("hull_points[{i}].name"),
                    problem: format!("{:?} used twice: names must be unique", p.name),
                });
            }
            check_position(&format!("hull_points[{i}].position_m"), &p.position_m, &mut errors);
        }
        check_age("max_heading_age_s", self.max_heading_age_s, &mut errors);
        check_age("max_velocity_age_s", self.max_velocity_age_s, &mut errors);
        let s = self.heading_sigma_rad;
        if !(s.is_finite() && (0.0..=std::f64::consts::PI).contains(&s)) {
            errors.push(ConfigError {
                field: "heading_sigma_rad".into(),
                problem: format!("{s}: must be in [0, π] rad"),
            });
        }
        if let Err(e) = self.ellipsoid.validate() {
            let field = match e {
                usv_navmath::ellipsoid::EllipsoidError::SemiMajorAxis(_) => "ellipsoid.a_m",
                usv_navmath::ellipsoid::EllipsoidError::Flattening(_) => "ellipsoid.f",
            };
            errors.push(ConfigError { field: field.into(), problem: e.to_string() });
        }
        if errors.is_empty() { Ok(()) } else { Err(InvalidConfig(errors)) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_documented_values() {
        let c = CgReducerConfig::default();
        assert_eq!(c.validate(), Ok(()));
        assert_eq!(c.max_heading_age_s, 1.0);
        assert!((c.heading_sigma_rad.to_degrees() - 0.5).abs() < 1e-12);
        assert_eq!(c.ellipsoid, Ellipsoid::WGS84);
    }

    #[test]
    fn every_bad_field_is_named() {
        let c = CgReducerConfig {
            antenna_position_m: [f64::NAN, 0.0, 2000.0],
            hull_points: vec![
                NamedPoint { name: "bow".into(), position_m: [100.0, 0.0, 0.0] },
                NamedPoint { name: "".into(), position_m: [0.0, 0.0, 0.0] },
                NamedPoint { name: "bow".into(), position_m: [0.0, f64::INFINITY, 0.0] },
            ],
            max_heading_age_s: 0.0,
            max_velocity_age_s: f64::NAN,
            heading_sigma_rad: -1.0,
            ellipsoid: Ellipsoid { a_m: 6e6, f: 1.5 },
        };
        let Err(InvalidConfig(errors)) = c.validate() else { panic!("accepted") };
        let fields: Vec<&str> = errors.iter().map(|e| e.field.as_str()).collect();
        assert_eq!(
            fields,
            [
                "antenna_position_m[0]",
                "antenna_position_m[2]",
                "hull_points[1].name",
                "hull_points[2].name",
                "hull_points[2].position_m[1]",
                "max_heading_age_s",
                "max_velocity_age_s",
                "heading_sigma_rad",
                "ellipsoid.f",
            ]
        );
    }

    #[test]
    fn unknown_keys_are_rejected_and_missing_ones_default() {
        let ok: Result<CgReducerConfig, _> = serde_json::from_str(r#"{"antenna_position_m": [-60, 4, -30]}"#);
        assert!(matches!(ok, Ok(c) if c.antenna_position_m == [-60.0, 4.0, -30.0] && c.max_velocity_age_s == 1.0));
        let bad: Result<CgReducerConfig, _> = serde_json::from_str(r#"{"antena_position_m": [0, 0, 0]}"#);
        assert!(bad.is_err());
        let bad: Result<CgReducerConfig, _> = serde_json::from_str(r#"{"ellipsoid": {"a_m": 1, "f": 0, "x": 2}}"#);
        assert!(bad.is_err());
    }
}
