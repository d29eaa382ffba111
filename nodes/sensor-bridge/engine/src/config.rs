//! The bridge's parameters: one typed struct, every field with unit and range,
//! unknown keys rejected, checked by [`BridgeConfig::validate`] at start-up.
//!
//! The section and field names are the parameter names the `.msg` files refer
//! to (`gnss.frame_id`, `depth.frame_id`, `depth.transducer_depth_m`,
//! `vessel.draught_m`). Every section may be omitted (all its defaults apply);
//! every field within a section may be omitted too.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use thiserror::Error;

/// A parameter outside its documented range. `field` is the dotted name.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid parameter {field}: {problem}")]
pub struct ConfigError {
    pub field: String,
    pub problem: String,
}

/// All parameters of the sensor bridge engine.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BridgeConfig {
    pub framing: FramingConfig,
    pub gnss: GnssConfig,
    pub heading: HeadingConfig,
    pub water_speed: WaterSpeedConfig,
    pub depth: DepthConfig,
    pub vessel: VesselConfig,
    pub ais: AisConfig,
    pub limits: LimitsConfig,
    pub health: HealthConfig,
    pub log: LogConfig,
}

/// What to do with a `$` sentence that carries no `*hh` checksum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChecksumPolicy {
    /// Reject it (reason `missing_checksum`). The default: IEC 61162-1 makes
    /// the checksum mandatory for every sentence.
    #[default]
    Required,
    /// Accept a `$` sentence without checksum (some old talkers, NMEA 0183
    /// before 2.0). Lines with a TAG block, lines from a UdPbC datagram and all
    /// `!` (AIS) lines are still rejected without one, and a checksum that is
    /// present is always verified.
    Optional,
}

/// Line framing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FramingConfig {
    /// Longest accepted line \[bytes\], CR/LF excluded, TAG block and AIS receiver
    /// metadata included. Range 82..=4096. Default 256: the longest line of
    /// interest in the test corpus is 202 bytes (an over-long single-sentence
    /// AIS type 5 plus USCG receiver metadata); an IEC 61162-450 TAG block adds
    /// up to about 80 bytes to a 102-byte sentence. Longer lines in the corpus
    /// are proprietary (a 422-byte u-blox `$PUBX,03`) and not decoded anyway.
    pub max_line_length: usize,
    /// Longest accepted `$` sentence \[bytes\], from `$` to `*hh` inclusive.
    /// Range 82..=max_line_length. Default 102, gpsd's `NMEA_MAX`: the standard
    /// allows 82 with CR/LF, real receivers exceed it (Trimble BX-960 91-byte
    /// GGA, Skytraq 100-byte PSTI), and gpsd found that longer "sentences" are
    /// mostly garbage that still carries a valid checksum (Garmin GPS-10 merging
    /// two sentences into one). `!` AIS sentences are bounded by
    /// `max_line_length` only: their payload is checked by the AIS decoder.
    pub max_sentence_length: usize,
    /// Checksum policy for `$` sentences (see [`ChecksumPolicy`]).
    pub checksum: ChecksumPolicy,
}

impl Default for FramingConfig {
    fn default() -> Self {
        FramingConfig { max_line_length: 256, max_sentence_length: 102, checksum: ChecksumPolicy::Required }
    }
}

/// GNSS position and velocity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GnssConfig {
    /// frame_id of `sensors/gnss/fix` and `sensors/gnss/velocity` (the antenna).
    pub frame_id: String,
    /// User equivalent range error \[m\], 1σ, used for the APPROXIMATED
    /// covariance when no GST is fresh: σ_east = σ_north = HDOP × UERE,
    /// σ_up = 2 × HDOP × UERE. Range (0, 100]. Default 4.0 m (GPS SPS,
    /// the value nmea_navsat_driver uses for an autonomous fix).
    pub uere_m: f64,
    /// Oldest GST \[s\] (receive time, same input) whose σ are used for a fix's
    /// covariance. Range (0, 60]. Default 2.0 s (GST is sent once per epoch,
    /// often after the GGA of the same epoch).
    pub max_gst_age_s: f64,
    /// How long \[s\] a source counts as "sending" a better-ranked position
    /// (GGA > GNS > RMC > GLL) or velocity (RMC > VTG) sentence: while it does,
    /// lower-ranked sentences from the same source publish no fix / velocity.
    /// Range (0, 60]. Default 3.0 s.
    pub better_sentence_hold_s: f64,
}

impl Default for GnssConfig {
    fn default() -> Self {
        GnssConfig { frame_id: "gnss".into(), uere_m: 4.0, max_gst_age_s: 2.0, better_sentence_hold_s: 3.0 }
    }
}

/// Heading corrections and ROT merging.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HeadingConfig {
    /// Gyro error \[rad\], named like the compass errors: positive = EAST, i.e.
    /// the gyro reads LOW; true heading = gyro reading + gyro_error_rad
    /// ("error east, compass least": add east errors, subtract west ones).
    /// Applied to HDT and THS. Range [-0.35, 0.35] (±20°: a larger value is
    /// almost certainly degrees typed as radians). Default 0.
    pub gyro_error_rad: f64,
    /// Magnetic variation \[rad\], positive EAST: true = magnetic + variation.
    /// Used for HDM, for HDG without variation fields, and for MWD / VDR that
    /// give only a magnetic direction. Range [-π, π]. Default 0.
    pub magnetic_variation_rad: f64,
    /// Magnetic deviation of the compass \[rad\], positive EAST: magnetic =
    /// compass + deviation. Used for HDG without deviation fields, and for HDM
    /// when `hdm_includes_deviation` is false. Range [-0.35, 0.35]. Default 0.
    pub magnetic_deviation_rad: f64,
    /// Whether HDM already has deviation applied. IEC 61162-1 defines HDM as
    /// "heading, magnetic" (deviation corrected), so the default is true;
    /// set false for compasses that send their raw sensor heading as HDM.
    pub hdm_includes_deviation: bool,
    /// Oldest ROT \[s\] merged into a Heading message. Range (0, 10]. Default 1.0.
    pub rot_max_age_s: f64,
}

impl Default for HeadingConfig {
    fn default() -> Self {
        HeadingConfig {
            gyro_error_rad: 0.0,
            magnetic_variation_rad: 0.0,
            magnetic_deviation_rad: 0.0,
            hdm_includes_deviation: true,
            rot_max_age_s: 1.0,
        }
    }
}

/// Speed through water.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WaterSpeedConfig {
    /// Oldest VLW \[s\] merged into a WaterSpeed message. Range (0, 3600].
    /// Default 10 s (logs send VLW at 1 Hz or slower).
    pub vlw_max_age_s: f64,
}

impl Default for WaterSpeedConfig {
    fn default() -> Self {
        WaterSpeedConfig { vlw_max_age_s: 10.0 }
    }
}

/// Echo sounder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DepthConfig {
    /// frame_id of `sensors/depth` (the transducer).
    pub frame_id: String,
    /// Depth of the transducer below the waterline \[m\], used when the sounder
    /// sends no DPT offset (DBT, or DPT offset empty or 0). Range [0, 30].
    /// Default unset: below-surface depth is then invalid.
    pub transducer_depth_m: Option<f64>,
}

impl Default for DepthConfig {
    fn default() -> Self {
        DepthConfig { frame_id: "echo_sounder".into(), transducer_depth_m: None }
    }
}

/// The vessel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VesselConfig {
    /// frame_id of hull-fixed messages (heading, water speed, wind, rudder).
    pub base_frame_id: String,
    /// Draught: waterline to the lowest point of the keel \[m\]. Used for the
    /// below-keel depth when the sounder gives a below-surface value. Range
    /// [0, 30]. Default unset: below-keel depth is then invalid unless DPT
    /// sends a negative (keel) offset.
    pub draught_m: Option<f64>,
}

impl Default for VesselConfig {
    fn default() -> Self {
        VesselConfig { base_frame_id: "base_link".into(), draught_m: None }
    }
}

/// AIS reassembly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AisConfig {
    /// Oldest first fragment \[s\] a later fragment may complete. Range (0, 300].
    /// Default 10 s (fragments of one message arrive within one slot, but
    /// receivers interleave channels A and B).
    pub fragment_timeout_s: f64,
    /// Oldest type-24 part \[s\] the other part of the same MMSI is merged with.
    /// Range (0, 3600]. Default 360 s (Class B sends part A and part B once
    /// per 6 minutes, B within a minute of A).
    pub type24_pair_max_age_s: f64,
    /// Most type-24 halves and multi-part assemblies kept per input (the
    /// oldest are dropped). Range 1..=100000. Default 4096.
    pub max_pending: usize,
}

impl Default for AisConfig {
    fn default() -> Self {
        AisConfig { fragment_timeout_s: 10.0, type24_pair_max_age_s: 360.0, max_pending: 4096 }
    }
}

/// Plausibility limits: a value beyond one rejects the whole sentence
/// (reason `out_of_range`). They catch garbage, not bad seamanship.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LimitsConfig {
    /// Highest speed over ground / through water / current drift \[m/s\].
    /// Range (0, 1000]. Default 52.6 m/s = 102.2 kn, the AIS SOG ceiling.
    pub max_speed_mps: f64,
    /// Highest wind speed \[m/s\]. Range (0, 500]. Default 120 m/s.
    pub max_wind_speed_mps: f64,
    /// Deepest depth \[m\]. Range (0, 20000]. Default 12000 m.
    pub max_depth_m: f64,
    /// Largest |rate of turn| \[rad/s\]. Range (0, 100]. Default 1.0472 rad/s
    /// (3600 °/min, one turn in 6 s).
    pub max_rate_of_turn_radps: f64,
    /// Largest |rudder angle| \[rad\]. Range (0, π]. Default π/2.
    pub max_rudder_angle_rad: f64,
    /// Lowest GNSS altitude \[m\] (MSL or ellipsoidal). Range [-20000, 0].
    /// Default -1000 m.
    pub min_altitude_m: f64,
    /// Highest GNSS altitude \[m\]. Range (0, 1e6]. Default 20000 m.
    pub max_altitude_m: f64,
}

impl Default for LimitsConfig {
    fn default() -> Self {
        LimitsConfig {
            max_speed_mps: 102.2 * crate::units::KNOT_MPS,
            max_wind_speed_mps: 120.0,
            max_depth_m: 12_000.0,
            max_rate_of_turn_radps: 3600f64.to_radians() / 60.0,
            max_rudder_angle_rad: PI / 2.0,
            min_altitude_m: -1000.0,
            max_altitude_m: 20_000.0,
        }
    }
}

/// Staleness reported in `sensors/health`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HealthConfig {
    /// Default stale time \[s\] of every input and stream. Range (0, 86400].
    /// Default 5 s.
    pub stale_time_s: f64,
    /// Stale time \[s\] per input name (as given to `add_source`), each (0, 86400].
    pub inputs: BTreeMap<String, f64>,
    /// Stale time \[s\] per published topic (`sensors/heading`, ...), each
    /// (0, 86400]. Default: `sensors/ais` 60 s (a quiet sea is not a failed
    /// receiver). A map given in the configuration replaces this default
    /// map as a whole (add `sensors/ais` to it if you want to keep it).
    pub streams: BTreeMap<String, f64>,
}

impl Default for HealthConfig {
    fn default() -> Self {
        HealthConfig {
            stale_time_s: 5.0,
            inputs: BTreeMap::new(),
            streams: BTreeMap::from([("sensors/ais".to_owned(), 60.0)]),
        }
    }
}

/// Rate limit for the node's log of bad input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LogConfig {
    /// At most one log line per input and reason per this interval \[s\].
    /// Range [0, 86400] (0 = log everything). Default 10 s.
    pub interval_s: f64,
}

impl Default for LogConfig {
    fn default() -> Self {
        LogConfig { interval_s: 10.0 }
    }
}

/// The topics whose freshness `sensors/health` reports, in report order.
pub const HEALTH_STREAMS: [&str; 9] = [
    usv_msgs::topics::SENSORS_GNSS_FIX.name,
    usv_msgs::topics::SENSORS_GNSS_VELOCITY.name,
    usv_msgs::topics::SENSORS_HEADING.name,
    usv_msgs::topics::SENSORS_WATER_SPEED.name,
    usv_msgs::topics::SENSORS_WIND.name,
    usv_msgs::topics::SENSORS_DEPTH.name,
    usv_msgs::topics::SENSORS_RUDDER.name,
    usv_msgs::topics::SENSORS_CURRENT.name,
    usv_msgs::topics::SENSORS_AIS.name,
];

fn check(field: &str, value: f64, ok: bool, range: &str) -> Result<(), ConfigError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(ConfigError { field: field.to_owned(), problem: format!("{value} is outside {range}") })
    }
}

fn in_open_closed(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), ConfigError> {
    check(field, v, v > lo && v <= hi, &format!("({lo}, {hi}]"))
}

fn in_closed(field: &str, v: f64, lo: f64, hi: f64) -> Result<(), ConfigError> {
    check(field, v, v >= lo && v <= hi, &format!("[{lo}, {hi}]"))
}

fn frame_id(field: &str, v: &str) -> Result<(), ConfigError> {
    if v.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '/') {
        Ok(())
    } else {
        Err(ConfigError { field: field.into(), problem: format!("{v:?} is not a valid frame id") })
    }
}

impl BridgeConfig {
    /// Checks every field against its documented range; the error names the
    /// first bad field by its dotted name.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let f = &self.framing;
        if !(82..=4096).contains(&f.max_line_length) {
            return Err(ConfigError {
                field: "framing.max_line_length".into(),
                problem: format!("{} is outside 82..=4096", f.max_line_length),
            });
        }
        if !(82..=f.max_line_length).contains(&f.max_sentence_length) {
            return Err(ConfigError {
                field: "framing.max_sentence_length".into(),
                problem: format!(
                    "{} is outside 82..=framing.max_line_length ({})",
                    f.max_sentence_length, f.max_line_length
                ),
            });
        }
        frame_id("gnss.frame_id", &self.gnss.frame_id)?;
        in_open_closed("gnss.uere_m", self.gnss.uere_m, 0.0, 100.0)?;
        in_open_closed("gnss.max_gst_age_s", self.gnss.max_gst_age_s, 0.0, 60.0)?;
        in_open_closed("gnss.better_sentence_hold_s", self.gnss.better_sentence_hold_s, 0.0, 60.0)?;
        in_closed("heading.gyro_error_rad", self.heading.gyro_error_rad, -0.35, 0.35)?;
        in_closed("heading.magnetic_variation_rad", self.heading.magnetic_variation_rad, -PI, PI)?;
        in_closed("heading.magnetic_deviation_rad", self.heading.magnetic_deviation_rad, -0.35, 0.35)?;
        in_open_closed("heading.rot_max_age_s", self.heading.rot_max_age_s, 0.0, 10.0)?;
        in_open_closed("water_speed.vlw_max_age_s", self.water_speed.vlw_max_age_s, 0.0, 3600.0)?;
        frame_id("depth.frame_id", &self.depth.frame_id)?;
        if let Some(v) = self.depth.transducer_depth_m {
            in_closed("depth.transducer_depth_m", v, 0.0, 30.0)?;
        }
        frame_id("vessel.base_frame_id", &self.vessel.base_frame_id)?;
        if let Some(v) = self.vessel.draught_m {
            in_closed("vessel.draught_m", v, 0.0, 30.0)?;
        }
        in_open_closed("ais.fragment_timeout_s", self.ais.fragment_timeout_s, 0.0, 300.0)?;
        in_open_closed("ais.type24_pair_max_age_s", self.ais.type24_pair_max_age_s, 0.0, 3600.0)?;
        if !(1..=100_000).contains(&self.ais.max_pending) {
            return Err(ConfigError {
                field: "ais.max_pending".into(),
                problem: format!("{} is outside 1..=100000", self.ais.max_pending),
            });
        }
        let l = &self.limits;
        in_open_closed("limits.max_speed_mps", l.max_speed_mps, 0.0, 1000.0)?;
        in_open_closed("limits.max_wind_speed_mps", l.max_wind_speed_mps, 0.0, 500.0)?;
        in_open_closed("limits.max_depth_m", l.max_depth_m, 0.0, 20_000.0)?;
        in_open_closed("limits.max_rate_of_turn_radps", l.max_rate_of_turn_radps, 0.0, 100.0)?;
        in_open_closed("limits.max_rudder_angle_rad", l.max_rudder_angle_rad, 0.0, PI)?;
        in_closed("limits.min_altitude_m", l.min_altitude_m, -20_000.0, 0.0)?;
        in_open_closed("limits.max_altitude_m", l.max_altitude_m, 0.0, 1e6)?;
        in_open_closed("health.stale_time_s", self.health.stale_time_s, 0.0, 86_400.0)?;
        for (name, v) in &self.health.inputs {
            in_open_closed(&format!("health.inputs.{name}"), *v, 0.0, 86_400.0)?;
        }
        for (name, v) in &self.health.streams {
            if !HEALTH_STREAMS.contains(&name.as_str()) {
                return Err(ConfigError {
                    field: format!("health.streams.{name}"),
                    problem: format!("not a stream of this bridge (one of {HEALTH_STREAMS:?})"),
                });
            }
            in_open_closed(&format!("health.streams.{name}"), *v, 0.0, 86_400.0)?;
        }
        in_closed("log.interval_s", self.log.interval_s, 0.0, 86_400.0)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid() {
        BridgeConfig::default().validate().unwrap();
    }

    #[test]
    fn bad_field_is_named() {
        let mut c = BridgeConfig::default();
        c.heading.gyro_error_rad = 2.0; // degrees typed as radians
        assert_eq!(c.validate().unwrap_err().field, "heading.gyro_error_rad");
        let mut c = BridgeConfig::default();
        c.health.streams.insert("sensors/nope".into(), 3.0);
        assert_eq!(c.validate().unwrap_err().field, "health.streams.sensors/nope");
        let mut c = BridgeConfig::default();
        c.gnss.uere_m = f64::NAN;
        assert_eq!(c.validate().unwrap_err().field, "gnss.uere_m");
    }
}
