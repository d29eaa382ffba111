//! The ship file: particulars, turning and braking tables for the loaded and
//! the ballast condition, interpolated to the present draught (seed 001: "the
//! tables are compact and interpolate well").
//!
//! YAML, read with serde, unknown keys rejected. It is a file people write,
//! so it is at the human edge: degrees, degrees per second and knots appear
//! in it (named so: `rudder_deg`, `a_omega_deg_s`, `speed_kn`) and are
//! converted to SI once, here. An example with the origin of every number is
//! `ships/example_container_2100teu.yaml` beside this crate.
//!
//! Turning, per rudder angle: the model of seed 003 (aω, T1, T2 at a reference
//! speed) and/or the turning-circle trial figures (advance and transfer at
//! 90°, tactical diameter). A row with only the circle is fitted to the model
//! ([`crate::turn::fit_turning_circle`]); a row with both is cross-checked
//! (the model's advance and tactical diameter within 25 % of the table's).
//! Inside, every row is kept speed-free: 1/R = aω/V and the lag lengths T·V,
//! which Nomoto's non-dimensional constants make independent of speed.
//!
//! Braking: distance and time for the standard manoeuvres of seed 001
//! Table 1, from a stated initial speed.

use crate::turn::{TurnModel, fit_turning_circle, turning_circle};
use serde::{Deserialize, Serialize};
use std::fmt;
use usv_navmath::units::knots_to_mps;

/// Why a ship file was not accepted or cannot serve a request.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShipError {
    #[error("{file}: cannot read: {message}")]
    Read { file: String, message: String },
    /// Not YAML of the expected shape (unknown key, wrong type, missing key).
    #[error("{file}: {message}")]
    Format { file: String, message: String },
    /// A value that cannot be right; `field` is its path in the file.
    #[error("{file}: {field}: {reason}")]
    Invalid { file: String, field: String, reason: String },
}

/// Engine orders of seed 001 Table 1 (ПП full, ППм full manoeuvring, ПС half,
/// ПМ slow, ПСМ dead slow ahead; Стоп; ЗП/ЗС/ЗМ/ЗСМ astern).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum EngineOrder {
    FullAhead,
    ManoeuvringFullAhead,
    HalfAhead,
    SlowAhead,
    DeadSlowAhead,
    Stop,
    DeadSlowAstern,
    SlowAstern,
    HalfAstern,
    FullAstern,
}

impl EngineOrder {
    fn ahead_rank(self) -> Option<u8> {
        match self {
            EngineOrder::Stop => Some(0),
            EngineOrder::DeadSlowAhead => Some(1),
            EngineOrder::SlowAhead => Some(2),
            EngineOrder::HalfAhead => Some(3),
            EngineOrder::ManoeuvringFullAhead => Some(4),
            EngineOrder::FullAhead => Some(5),
            _ => None,
        }
    }

    fn is_astern(self) -> bool {
        matches!(self, Self::DeadSlowAstern | Self::SlowAstern | Self::HalfAstern | Self::FullAstern)
    }
}

impl fmt::Display for EngineOrder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            EngineOrder::FullAhead => "full_ahead",
            EngineOrder::ManoeuvringFullAhead => "manoeuvring_full_ahead",
            EngineOrder::HalfAhead => "half_ahead",
            EngineOrder::SlowAhead => "slow_ahead",
            EngineOrder::DeadSlowAhead => "dead_slow_ahead",
            EngineOrder::Stop => "stop",
            EngineOrder::DeadSlowAstern => "dead_slow_astern",
            EngineOrder::SlowAstern => "slow_astern",
            EngineOrder::HalfAstern => "half_astern",
            EngineOrder::FullAstern => "full_astern",
        };
        f.write_str(s)
    }
}

/// A speed manoeuvre "from → to" (e.g. slow ahead → half astern, ПМ – ЗС).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manoeuvre {
    pub from: EngineOrder,
    pub to: EngineOrder,
}

impl Manoeuvre {
    /// Seed 001's choice for the approach to the berth: ПМ – ЗС.
    pub const SLOW_AHEAD_TO_HALF_ASTERN: Manoeuvre =
        Manoeuvre { from: EngineOrder::SlowAhead, to: EngineOrder::HalfAstern };

    /// One of the 50 standard manoeuvres of seed 001 Table 1: from stop or an
    /// ahead order to any other ahead order or stop (30), or from an ahead
    /// order to an astern order (20).
    pub fn is_standard(&self) -> bool {
        match (self.from.ahead_rank(), self.to.ahead_rank()) {
            (Some(a), Some(b)) => a != b,
            (Some(a), None) => a > 0 && self.to.is_astern(),
            _ => false,
        }
    }

    /// The ship loses speed (the braking table's distance must then be less
    /// than the initial speed times the time).
    pub fn decelerates(&self) -> bool {
        match (self.from.ahead_rank(), self.to.ahead_rank()) {
            (Some(a), Some(b)) => b < a,
            (Some(_), None) => true,
            _ => false,
        }
    }
}

impl fmt::Display for Manoeuvre {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} → {}", self.from, self.to)
    }
}

/// The ship file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShipFile {
    pub name: String,
    /// Length between perpendiculars L \[m\].
    pub length_pp_m: f64,
    /// Moulded breadth B \[m\].
    pub beam_m: f64,
    pub rudder: RudderGeometry,
    /// Stern cut-up area f_k \[m²\]: bounded by the aft perpendicular, the keel
    /// line and the stern contour (seed 001 eq. 4).
    pub stern_cutup_area_m2: f64,
    /// Nominal (service) speed \[kn\]: V_nom of the route cost, and the planned
    /// speed where the route gives none.
    pub service_speed_kn: f64,
    pub loaded: LoadingCondition,
    pub ballast: LoadingCondition,
}

/// Rudder geometry for the speed loss on the arc (seed 001 eq. 3, 5, 6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RudderGeometry {
    /// Rudder blade area S_p \[m²\].
    pub area_m2: f64,
    /// Rudder height along the stock h \[m\].
    pub height_m: f64,
}

/// One loading condition (loaded or ballast).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadingCondition {
    /// Mean draught T \[m\].
    pub draught_m: f64,
    /// Block coefficient δ.
    pub block_coefficient: f64,
    /// Lateral windage area Q \[m²\] (for the leeway of methods.md §4).
    pub windage_area_m2: f64,
    pub turning: TurningTable,
    /// Braking table (seed 001 Table 1 manoeuvres; any subset).
    #[serde(default)]
    pub braking: Vec<BrakingEntry>,
}

/// Turning characteristics per rudder angle, at a reference speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurningTable {
    /// Approach speed of the trials the table comes from \[kn\].
    pub reference_speed_kn: f64,
    /// T2/T1 used to fit rows given only as turning circles (default 0.2,
    /// between seed 003's "Oxford", 0.18, and "Sheila Ann", 0.33).
    #[serde(default = "default_t2_over_t1")]
    pub t2_over_t1: f64,
    pub rudder: Vec<TurningEntry>,
}

fn default_t2_over_t1() -> f64 {
    0.2
}

/// Turning at one rudder angle: the seed 003 model, the trial circle, or both.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurningEntry {
    pub rudder_deg: f64,
    /// Steady rate of turn aω \[°/s\] at the reference speed.
    #[serde(default)]
    pub a_omega_deg_s: Option<f64>,
    /// Time constants \[s\] at the reference speed, T1 > T2.
    #[serde(default)]
    pub t1_s: Option<f64>,
    #[serde(default)]
    pub t2_s: Option<f64>,
    /// Turning circle: advance and transfer at 90°, tactical diameter \[m\].
    #[serde(default)]
    pub advance_m: Option<f64>,
    #[serde(default)]
    pub transfer_m: Option<f64>,
    #[serde(default)]
    pub tactical_diameter_m: Option<f64>,
}

/// Distance and time of one braking manoeuvre.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BrakingEntry {
    pub from: EngineOrder,
    pub to: EngineOrder,
    /// Speed when the order is given \[kn\].
    pub initial_speed_kn: f64,
    /// Track distance run from the order to the end of the manoeuvre \[m\].
    pub distance_m: f64,
    /// Time from the order to the end of the manoeuvre \[s\].
    pub time_s: f64,
}

/// A turning row without speed: curvature 1/R = aω/V and lag lengths T·V.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SpeedFreeTurning {
    rudder_rad: f64,
    curvature_per_m: f64,
    lag1_m: f64,
    lag2_m: f64,
}

impl SpeedFreeTurning {
    fn lerp(a: &Self, b: &Self, f: f64) -> Self {
        let l = |x: f64, y: f64| x + (y - x) * f;
        SpeedFreeTurning {
            rudder_rad: l(a.rudder_rad, b.rudder_rad),
            curvature_per_m: l(a.curvature_per_m, b.curvature_per_m),
            lag1_m: l(a.lag1_m, b.lag1_m),
            lag2_m: l(a.lag2_m, b.lag2_m),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Condition {
    draught_m: f64,
    block_coefficient: f64,
    windage_area_m2: f64,
    turning: Vec<SpeedFreeTurning>,
    braking: Vec<(Manoeuvre, Braking)>,
}

/// Braking figures in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Braking {
    pub manoeuvre: Manoeuvre,
    pub initial_speed_mps: f64,
    pub distance_m: f64,
    pub time_s: f64,
}

/// A validated ship file.
#[derive(Debug, Clone, PartialEq)]
pub struct Ship {
    pub file: String,
    pub raw: ShipFile,
    loaded: Condition,
    ballast: Condition,
}

impl Ship {
    /// Reads and validates a ship file.
    pub fn load(path: &std::path::Path) -> Result<Ship, ShipError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| ShipError::Read { file: file.clone(), message: e.to_string() })?;
        Ship::from_yaml(&text, &file)
    }

    /// Parses and validates YAML text; `file` names it in messages.
    pub fn from_yaml(text: &str, file: &str) -> Result<Ship, ShipError> {
        let raw: ShipFile = serde_yaml::from_str(text)
            .map_err(|e| ShipError::Format { file: file.to_owned(), message: e.to_string() })?;
        Ship::new(raw, file)
    }

    /// Validates an in-memory ship file.
    pub fn new(raw: ShipFile, file: &str) -> Result<Ship, ShipError> {
        let bad =
            |field: &str, reason: String| ShipError::Invalid { file: file.to_owned(), field: field.to_owned(), reason };
        let pos = |field: &str, v: f64| -> Result<(), ShipError> {
            if v.is_finite() && v > 0.0 { Ok(()) } else { Err(bad(field, format!("{v} must be a positive number"))) }
        };
        pos("length_pp_m", raw.length_pp_m)?;
        pos("beam_m", raw.beam_m)?;
        pos("rudder.area_m2", raw.rudder.area_m2)?;
        pos("rudder.height_m", raw.rudder.height_m)?;
        pos("service_speed_kn", raw.service_speed_kn)?;
        if !(raw.stern_cutup_area_m2.is_finite() && raw.stern_cutup_area_m2 >= 0.0) {
            return Err(bad("stern_cutup_area_m2", format!("{} must be zero or positive", raw.stern_cutup_area_m2)));
        }
        let lb = raw.length_pp_m / raw.beam_m;
        if !(2.0..=15.0).contains(&lb) {
            return Err(bad("beam_m", format!("L/B = {lb:.2}: no ship has a length-to-beam ratio outside 2..15")));
        }
        if raw.service_speed_kn > 60.0 {
            return Err(bad("service_speed_kn", format!("{} kn is not a ship's service speed", raw.service_speed_kn)));
        }
        let loaded = condition(&raw, &raw.loaded, "loaded", file)?;
        let ballast = condition(&raw, &raw.ballast, "ballast", file)?;
        if ballast.draught_m >= loaded.draught_m {
            return Err(bad(
                "ballast.draught_m",
                format!(
                    "ballast draught {} m must be less than the loaded draught {} m",
                    ballast.draught_m, loaded.draught_m
                ),
            ));
        }
        let lt_min = raw.length_pp_m * ballast.draught_m;
        if raw.stern_cutup_area_m2 >= lt_min {
            return Err(bad(
                "stern_cutup_area_m2",
                format!(
                    "{} m² is not less than L·T = {lt_min:.0} m² at the ballast draught (σk would be ≤ 0)",
                    raw.stern_cutup_area_m2
                ),
            ));
        }
        if raw.rudder.area_m2 > 0.1 * lt_min {
            return Err(bad(
                "rudder.area_m2",
                format!("{} m² is more than 10 % of L·T at the ballast draught: not a rudder", raw.rudder.area_m2),
            ));
        }
        Ok(Ship { file: file.to_owned(), raw, loaded, ballast })
    }

    pub fn name(&self) -> &str {
        &self.raw.name
    }

    /// The loaded and ballast draughts \[m\].
    pub fn draught_range_m(&self) -> (f64, f64) {
        (self.ballast.draught_m, self.loaded.draught_m)
    }

    /// The ship at `draught_m`, between the ballast and loaded draughts
    /// (a centimetre of slack either side; no extrapolation).
    pub fn at_draught(&self, draught_m: f64) -> Result<ShipAtDraught<'_>, ShipError> {
        let (tb, tl) = self.draught_range_m();
        if !(draught_m.is_finite() && draught_m >= tb - 0.01 && draught_m <= tl + 0.01) {
            return Err(ShipError::Invalid {
                file: self.file.clone(),
                field: "draught".into(),
                reason: format!(
                    "present draught {draught_m} m is outside the tables (ballast {tb} m … loaded {tl} m): \
                     extrapolating manoeuvring data is not safe"
                ),
            });
        }
        let f = ((draught_m - tb) / (tl - tb)).clamp(0.0, 1.0);
        Ok(ShipAtDraught { ship: self, draught_m, loaded_fraction: f })
    }
}

fn condition(ship: &ShipFile, c: &LoadingCondition, name: &str, file: &str) -> Result<Condition, ShipError> {
    let bad = |field: String, reason: String| ShipError::Invalid { file: file.to_owned(), field, reason };
    let f = |k: &str| format!("{name}.{k}");
    if !(c.draught_m.is_finite() && c.draught_m > 0.0 && c.draught_m < ship.beam_m) {
        return Err(bad(f("draught_m"), format!("{} m must be positive and less than the beam", c.draught_m)));
    }
    if !(c.block_coefficient.is_finite() && c.block_coefficient >= 0.3 && c.block_coefficient <= 1.0) {
        return Err(bad(f("block_coefficient"), format!("{} is outside 0.3..1.0", c.block_coefficient)));
    }
    if !(c.windage_area_m2.is_finite() && c.windage_area_m2 > 0.0) {
        return Err(bad(f("windage_area_m2"), format!("{} must be positive", c.windage_area_m2)));
    }
    let t = &c.turning;
    if !(t.reference_speed_kn.is_finite() && t.reference_speed_kn > 0.0 && t.reference_speed_kn <= 60.0) {
        return Err(bad(f("turning.reference_speed_kn"), format!("{} kn is not a trial speed", t.reference_speed_kn)));
    }
    if !(t.t2_over_t1.is_finite() && t.t2_over_t1 > 0.0 && t.t2_over_t1 < 1.0) {
        return Err(bad(f("turning.t2_over_t1"), format!("{} must be in (0, 1)", t.t2_over_t1)));
    }
    if t.rudder.is_empty() {
        return Err(bad(f("turning.rudder"), "no turning data".into()));
    }
    let v_ref = knots_to_mps(t.reference_speed_kn);
    let mut rows = Vec::with_capacity(t.rudder.len());
    for (i, e) in t.rudder.iter().enumerate() {
        let field = |k: &str| format!("{name}.turning.rudder[{i}].{k}");
        if !(e.rudder_deg.is_finite() && e.rudder_deg > 0.0 && e.rudder_deg <= 45.0) {
            return Err(bad(field("rudder_deg"), format!("{}° is not a rudder angle in (0, 45]", e.rudder_deg)));
        }
        let model = match (e.a_omega_deg_s, e.t1_s, e.t2_s) {
            (Some(a), Some(t1), Some(t2)) => {
                if !(a.is_finite() && a > 0.0 && a <= 10.0) {
                    return Err(bad(field("a_omega_deg_s"), format!("{a}°/s is not a steady rate of turn in (0, 10]")));
                }
                // Mariner's T1 is 118 s, a VLCC's a few hundred: beyond 1000 s
                // is a unit slip (milliseconds?), not a ship.
                if t1.is_finite() && t1 > 1000.0 {
                    return Err(bad(field("t1_s"), format!("{t1} s is not a ship's yaw time constant (≤ 1000 s)")));
                }
                Some(TurnModel::new(a.to_radians(), t1, t2).map_err(|e| bad(field("t1_s"), e.to_string()))?)
            }
            (None, None, None) => None,
            _ => {
                return Err(bad(
                    field("a_omega_deg_s"),
                    "give all three of a_omega_deg_s, t1_s, t2_s, or none of them".into(),
                ));
            }
        };
        let circle = match (e.advance_m, e.tactical_diameter_m) {
            (Some(a), Some(d)) => {
                for (k, v) in [("advance_m", a), ("tactical_diameter_m", d)] {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(bad(field(k), format!("{v} must be a positive length")));
                    }
                }
                if let Some(tr) = e.transfer_m {
                    if !(tr.is_finite() && tr > 0.0 && tr < d) {
                        return Err(bad(
                            field("transfer_m"),
                            format!("transfer {tr} m must be positive and less than the tactical diameter {d} m"),
                        ));
                    }
                    if a < tr {
                        return Err(bad(
                            field("advance_m"),
                            format!("advance {a} m shorter than transfer {tr} m: a ship cannot turn 90° that early"),
                        ));
                    }
                }
                Some((a, d))
            }
            (None, None) if e.transfer_m.is_none() => None,
            _ => {
                return Err(bad(field("advance_m"), "a turning circle needs advance_m and tactical_diameter_m".into()));
            }
        };
        let model = match (model, circle) {
            (Some(m), Some((a, d))) => {
                let c = turning_circle(&m, v_ref);
                for (k, given, got) in
                    [("advance_m", a, c.advance_m), ("tactical_diameter_m", d, c.tactical_diameter_m)]
                {
                    if (got - given).abs() > 0.25 * given {
                        return Err(bad(
                            field(k),
                            format!(
                                "{given} m, but aω/T1/T2 of the same row give {got:.0} m at {} kn (more than 25 % apart: \
                                 the two descriptions are of different ships or speeds)",
                                t.reference_speed_kn
                            ),
                        ));
                    }
                }
                m
            }
            (Some(m), None) => m,
            (None, Some((a, d))) => {
                fit_turning_circle(a, d, v_ref, t.t2_over_t1).map_err(|e| bad(field("advance_m"), e.to_string()))?
            }
            (None, None) => {
                return Err(bad(
                    field("a_omega_deg_s"),
                    "no turning data: give a_omega_deg_s/t1_s/t2_s or advance_m/tactical_diameter_m".into(),
                ));
            }
        };
        rows.push(SpeedFreeTurning {
            rudder_rad: e.rudder_deg.to_radians(),
            curvature_per_m: model.a_omega_rad_s / v_ref,
            lag1_m: model.t1_s * v_ref,
            lag2_m: model.t2_s * v_ref,
        });
    }
    for (i, w) in rows.windows(2).enumerate() {
        if w[1].rudder_rad <= w[0].rudder_rad {
            return Err(bad(
                format!("{name}.turning.rudder[{}].rudder_deg", i + 1),
                "rudder angles must be listed in increasing order, each once".into(),
            ));
        }
        if w[1].curvature_per_m <= w[0].curvature_per_m {
            return Err(bad(
                format!("{name}.turning.rudder[{}]", i + 1),
                format!(
                    "more rudder must turn tighter: steady radius {:.0} m at {:.1}° is not below {:.0} m at {:.1}°",
                    1.0 / w[1].curvature_per_m,
                    w[1].rudder_rad.to_degrees(),
                    1.0 / w[0].curvature_per_m,
                    w[0].rudder_rad.to_degrees()
                ),
            ));
        }
    }
    let mut braking: Vec<(Manoeuvre, Braking)> = Vec::new();
    for (i, b) in c.braking.iter().enumerate() {
        let field = |k: &str| format!("{name}.braking[{i}].{k}");
        let m = Manoeuvre { from: b.from, to: b.to };
        if !m.is_standard() {
            return Err(bad(field("to"), format!("{m} is not one of the 50 standard manoeuvres of seed 001 Table 1")));
        }
        if braking.iter().any(|(x, _)| *x == m) {
            return Err(bad(field("from"), format!("{m} listed twice")));
        }
        for (k, v) in [("initial_speed_kn", b.initial_speed_kn), ("distance_m", b.distance_m), ("time_s", b.time_s)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(field(k), format!("{v} must be positive")));
            }
        }
        let v0 = knots_to_mps(b.initial_speed_kn);
        if m.decelerates() && b.distance_m >= v0 * b.time_s {
            return Err(bad(
                field("distance_m"),
                format!(
                    "{} m in {} s from {} kn: a ship that slows down covers less than {:.0} m (its initial speed \
                     times the time)",
                    b.distance_m,
                    b.time_s,
                    b.initial_speed_kn,
                    v0 * b.time_s
                ),
            ));
        }
        braking.push((m, Braking { manoeuvre: m, initial_speed_mps: v0, distance_m: b.distance_m, time_s: b.time_s }));
    }
    Ok(Condition {
        draught_m: c.draught_m,
        block_coefficient: c.block_coefficient,
        windage_area_m2: c.windage_area_m2,
        turning: rows,
        braking,
    })
}

/// The ship at the present draught: every table interpolated between the
/// ballast (fraction 0) and loaded (fraction 1) conditions.
#[derive(Debug, Clone, Copy)]
pub struct ShipAtDraught<'a> {
    pub ship: &'a Ship,
    pub draught_m: f64,
    /// (T − T_ballast)/(T_loaded − T_ballast).
    pub loaded_fraction: f64,
}

impl ShipAtDraught<'_> {
    fn lerp(&self, ballast: f64, loaded: f64) -> f64 {
        ballast + (loaded - ballast) * self.loaded_fraction
    }

    fn err(&self, field: &str, reason: String) -> ShipError {
        ShipError::Invalid { file: self.ship.file.clone(), field: field.to_owned(), reason }
    }

    pub fn block_coefficient(&self) -> f64 {
        self.lerp(self.ship.ballast.block_coefficient, self.ship.loaded.block_coefficient)
    }

    pub fn windage_area_m2(&self) -> f64 {
        self.lerp(self.ship.ballast.windage_area_m2, self.ship.loaded.windage_area_m2)
    }

    pub fn service_speed_mps(&self) -> f64 {
        knots_to_mps(self.ship.raw.service_speed_kn)
    }

    /// The turning model for `rudder_rad` at `speed_mps`: interpolated over the
    /// rudder within each condition, then over the draught.
    pub fn turn_model(&self, rudder_rad: f64, speed_mps: f64) -> Result<TurnModel, ShipError> {
        let pick = |c: &Condition, name: &str| -> Result<SpeedFreeTurning, ShipError> {
            let r = rudder_rad.abs();
            let rows = &c.turning;
            if let Some(row) = rows.iter().find(|x| (x.rudder_rad - r).abs() < 1e-9) {
                return Ok(*row);
            }
            let hi = rows.iter().position(|x| x.rudder_rad > r);
            match hi {
                Some(h) if h > 0 => {
                    let (a, b) = (&rows[h - 1], &rows[h]);
                    Ok(SpeedFreeTurning::lerp(a, b, (r - a.rudder_rad) / (b.rudder_rad - a.rudder_rad)))
                }
                _ => {
                    let have: Vec<String> = rows.iter().map(|x| format!("{:.0}°", x.rudder_rad.to_degrees())).collect();
                    Err(self.err(
                        &format!("{name}.turning.rudder"),
                        format!(
                            "no data at or around {:.1}° rudder (the table has {}); the plan needs 5°, 10° and 15°",
                            r.to_degrees(),
                            have.join(", ")
                        ),
                    ))
                }
            }
        };
        let b = pick(&self.ship.ballast, "ballast")?;
        let l = pick(&self.ship.loaded, "loaded")?;
        let m = SpeedFreeTurning::lerp(&b, &l, self.loaded_fraction);
        TurnModel::new(m.curvature_per_m * speed_mps, m.lag1_m / speed_mps, m.lag2_m / speed_mps)
            .map_err(|e| self.err("turning", e.to_string()))
    }

    /// Seed 001 eq. 3–6, the hull-and-rudder factor
    /// Φ = (L/B)·σk²/√(S̄p + λp) with σk = 1 − f_k/(L·T), S̄p = S_p/(L·T),
    /// λp = h²/S_p at the present draught T.
    ///
    /// S̄p is taken as the fraction eq. 5 writes, not the percentage the
    /// seed's text around it says: with the percentage, KVLCC2 (MMG,
    /// Yasukawa & Yoshimura 2015) would keep 26 % of its speed at 35° rudder
    /// against the 43 % of simulation.md; with the fraction it keeps 44 %.
    pub fn hull_rudder_factor(&self) -> f64 {
        let r = &self.ship.raw;
        let lt = r.length_pp_m * self.draught_m;
        let sigma = 1.0 - r.stern_cutup_area_m2 / lt;
        let sp = r.rudder.area_m2 / lt;
        let lambda = r.rudder.height_m * r.rudder.height_m / r.rudder.area_m2;
        (r.length_pp_m / r.beam_m) * sigma * sigma / (sp + lambda).sqrt()
    }

    /// Steady relative speed on the circle V̄ = 1 − 0.056·δ°/Φ (seed 001 eq. 2),
    /// never below 0.1 (the formula is an empirical fit, not for hard-over
    /// turns of unusual hulls).
    pub fn steady_speed_ratio(&self, rudder_rad: f64) -> f64 {
        (1.0 - 0.056 * rudder_rad.abs().to_degrees() / self.hull_rudder_factor()).clamp(0.1, 1.0)
    }

    /// Braking figures for `m`, interpolated to the draught; the manoeuvre
    /// must be in both tables.
    pub fn braking(&self, m: Manoeuvre) -> Result<Braking, ShipError> {
        let find = |c: &Condition| c.braking.iter().find(|(x, _)| *x == m).map(|(_, b)| *b);
        match (find(&self.ship.ballast), find(&self.ship.loaded)) {
            (Some(b), Some(l)) => Ok(Braking {
                manoeuvre: m,
                initial_speed_mps: self.lerp(b.initial_speed_mps, l.initial_speed_mps),
                distance_m: self.lerp(b.distance_m, l.distance_m),
                time_s: self.lerp(b.time_s, l.time_s),
            }),
            (b, l) => Err(self.err(
                "braking",
                format!(
                    "manoeuvre {m} is {} the ballast table and {} the loaded table: interpolation to the draught \
                     needs both",
                    if b.is_some() { "in" } else { "not in" },
                    if l.is_some() { "in" } else { "not in" }
                ),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fifty_standard_manoeuvres() {
        use EngineOrder::*;
        let all = [
            FullAhead,
            ManoeuvringFullAhead,
            HalfAhead,
            SlowAhead,
            DeadSlowAhead,
            Stop,
            DeadSlowAstern,
            SlowAstern,
            HalfAstern,
            FullAstern,
        ];
        let n = all
            .iter()
            .flat_map(|&a| all.iter().map(move |&b| Manoeuvre { from: a, to: b }))
            .filter(|m| m.is_standard())
            .count();
        assert_eq!(n, 50);
        assert!(Manoeuvre::SLOW_AHEAD_TO_HALF_ASTERN.is_standard());
        assert!(!Manoeuvre { from: Stop, to: HalfAstern }.is_standard());
        assert!(!Manoeuvre { from: HalfAstern, to: Stop }.is_standard());
    }
}
