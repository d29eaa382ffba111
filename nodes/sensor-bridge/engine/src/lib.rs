//! # sensor-bridge-engine
//!
//! The engine of the sensor bridge: bytes from NMEA 0183 / IEC 61162-1 and
//! IEC 61162-450 inputs in, `usv_msgs` messages out. No DDS, no async, no
//! sockets, no clock: the node reads its inputs on threads and calls
//! [`SensorBridge::step`] with each chunk and the receive time; `step`
//! returns what to publish ([`Output::topic`] names the topic).
//!
//! ```
//! use sensor_bridge_engine::{BridgeConfig, Input, Output, SensorBridge};
//! use usv_msgs::builtin_interfaces::Time;
//!
//! let mut bridge = SensorBridge::new(BridgeConfig::default()).unwrap();
//! let gyro = bridge.add_source("serial:/dev/ttyUSB0");
//! let now = Time { sec: 1_765_000_000, nanosec: 0 };
//! let out = bridge.step(Input::Stream { source: gyro, bytes: b"$HEHDT,274.07,T*19\r\n" }, now);
//! assert!(matches!(&out[0], Output::Nmea(n) if n.reason.is_empty()));
//! assert!(matches!(&out[1], Output::Heading(h) if (h.heading_rad - 274.07f64.to_radians()).abs() < 1e-12));
//! ```
//!
//! ## What is whose
//!
//! - **Framing** (ours, `framing.rs`): lines per input, CR/LF, length caps,
//!   non-ASCII rejection, resync on `$`/`!`, TAG blocks (checksum verified,
//!   fields parsed), `UdPbC` datagrams, checksum policy, AIS receiver
//!   metadata after `*hh` stripped.
//! - **Sentence dispatch and AIS decoding**: nmea-0183-rs (`parse_frame`,
//!   `NmeaSentence::parse`, `AisParser`).
//! - **Conversion and validation** (ours, `nmea.rs`, `fields.rs`, `ais.rs`):
//!   strict numbers, ddmm → degrees with range checks, status letters, units,
//!   signs, corrections, AIS reassembly with timeouts, AIS "not available" →
//!   `*_valid = false`, type-24 A/B merging.
//! - **State** (ours, `bridge.rs`): GST → fix covariance, GGA/RMC epoch
//!   de-duplication, ROT → heading, VLW → water speed, per-topic `seq`,
//!   health, counters, log rate limit.
//!
//! ## Sentences and where they go
//!
//! | sentence (any talker) | output | notes |
//! |---|---|---|
//! | GGA, GNS, RMC, GLL | `sensors/gnss/fix` (NavSatFix, degrees) | one fix per epoch and input, see below |
//! | RMC, VTG | `sensors/gnss/velocity` | RMC preferred; VTG when the input sends no RMC |
//! | GST | covariance of later fixes of the same input | within `gnss.max_gst_age_s` |
//! | ZDA | nothing (validated; `LogClock` uses it) | msgs has no GNSS time message |
//! | HDT, THS | `sensors/heading`, true | + `heading.gyro_error_rad` |
//! | HDG, HDM | `sensors/heading`, magnetic | + deviation + variation |
//! | ROT | rate of turn of later headings | within `heading.rot_max_age_s` |
//! | VHW, VBW | `sensors/water_speed` | VBW adds the transverse speed |
//! | VLW | distances of later water speeds | within `water_speed.vlw_max_age_s` |
//! | MWV | `sensors/wind` apparent (R) / theoretical (T) | |
//! | MWD | `sensors/wind` true north | |
//! | DPT, DBT | `sensors/depth` | DPT offset sign: + waterline, − keel |
//! | RSA | `sensors/rudder` | |
//! | VDR | `sensors/current` | |
//! | !AIVDM / !AIVDO types 1–3, 5, 18, 19, 24 | `sensors/ais` | 24: published when both parts are known |
//! | every framed line | `sensors/nmea` | disposition + reason |
//!
//! ## One fix per epoch
//!
//! A receiver typically sends GGA and RMC (and GLL, GNS) for the same epoch.
//! Per input, position sentences are ranked GGA > GNS > RMC > GLL (GGA carries
//! quality, HDOP and altitude). A sentence publishes a fix only if (a) no
//! better-ranked sentence was decoded from the same input within
//! `gnss.better_sentence_hold_s`, and (b) its UTC time differs from that of
//! the last fix published for the input. So a GGA+RMC receiver publishes from
//! GGA only (RMC still gives the velocity); an RMC-only receiver from RMC; if
//! GGA stops, RMC takes over after the hold time. At start-up the very first
//! epoch may come from RMC when it precedes GGA (nothing is published twice).
//! Lines that lose are `ignored` with reason `superseded`.
//!
//! ## Heading corrections (applied once, here)
//!
//! - HDT, THS: true = reading + `heading.gyro_error_rad` (error EAST positive:
//!   "error east, compass least").
//! - HDG: true = sensor + deviation + variation, each from the sentence when
//!   it has the field, else from the parameters (east positive).
//! - HDM: true = magnetic + variation (+ deviation when
//!   `heading.hdm_includes_deviation` is false).
//!
//! ## Never
//!
//! `step` never panics on any input, and every f64 it outputs is finite: the
//! property test `tests/fuzz.rs` checks both.

mod ais;
mod bridge;
mod config;
mod fields;
mod framing;
mod logclock;
mod nmea;
mod reason;
pub mod units;

pub use bridge::{
    Counters, Input, InputCounters, LogDecision, Output, SensorBridge, SourceId, UNKNOWN_ALTITUDE_VARIANCE_M2,
};
pub use config::{
    AisConfig, BridgeConfig, ChecksumPolicy, ConfigError, DepthConfig, FramingConfig, GnssConfig, HEALTH_STREAMS,
    HeadingConfig, HealthConfig, LimitsConfig, LogConfig, VesselConfig, WaterSpeedConfig,
};
pub use fields::Date;
pub use framing::TagBlock;
pub use logclock::LogClock;
pub use reason::{Disposition, Reason};

/// Parses the TAG block at the start of `line` (`\s:..,c:..*hh\...`), if any,
/// verifying its checksum. `None` when the line has no TAG block; `Some(Err)`
/// when it has a bad one.
pub fn tag_block(line: &str) -> Option<Result<TagBlock, Reason>> {
    let after = line.strip_prefix('\\')?;
    Some(match after.split_once('\\') {
        Some((content, _)) => framing::parse_tag_block(content),
        None => Err(Reason::BadTagBlock),
    })
}
