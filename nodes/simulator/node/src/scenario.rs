//! The scenario file: what ship, where, in what water and weather, with
//! which instruments, which faults, for how long.
//!
//! YAML, read with serde, unknown keys refused. It is a file people write, so
//! it is at the human edge like the planner's ship file: degrees, knots and
//! seconds appear in it, named so (`heading_deg`, `drift_kn`, `at_s`), and are
//! converted to SI and radians once, here ([`Scenario`] has SI only). Paths
//! are relative to the scenario file. Every error names the file and the key
//! (`odesa-gulf.yaml: faults[1].jump_m: …`).
//!
//! `vessel-sim --print-example` prints [`EXAMPLE`], every key with a comment.

use crate::seabed::{SeaBed, Shoal};
use crate::ship::{FitError, from_planner_ship};
use crate::traffic::{AisClass, Change, Dimensions, Encounter, Motion, OwnStart, Side, Target};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use usv_navmath::GeoPoint;
use usv_navmath::units::{KNOT_MPS, knots_to_mps};
use vessel_sim_model::rng::SplitMix64;
use vessel_sim_model::{InitialState, NoiseSigmas, SensorConfig, SetDrift, ShipParams, TrueWind, WaveYawSpec};

/// The annotated example scenario (`vessel-sim --print-example`).
pub const EXAMPLE: &str = include_str!("example.yaml");

/// A scenario that cannot be run: the file, the key (dotted, with list
/// indices; `.` for the whole file) and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {}{reason}", if key == "." { String::new() } else { format!("{key}: ") })]
pub struct ScenarioError {
    pub file: String,
    pub key: String,
    pub reason: String,
}

// ---------------------------------------------------------------------------
// The file, as written.

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    ship_file: Option<PathBuf>,
    ship: Option<BuiltinShip>,
    draught_m: Option<f64>,
    route_file: Option<PathBuf>,
    #[serde(default)]
    start: StartFile,
    start_utc: Option<String>,
    current: Option<CurrentFile>,
    wind: Option<WindFile>,
    waves: Option<WavesFile>,
    #[serde(default)]
    noise: NoiseFile,
    #[serde(default)]
    antenna: AntennaFile,
    depth: Option<DepthFile>,
    #[serde(default)]
    targets: Vec<TargetFile>,
    #[serde(default)]
    faults: Vec<FaultFile>,
    #[serde(default)]
    steering: Steering,
    order_timeout_s: Option<f64>,
    #[serde(default)]
    autopilot: AutopilotFile,
    #[serde(default)]
    rates_hz: SentenceRates,
    duration_s: Option<f64>,
    #[serde(default = "default_seed")]
    seed: u64,
    output: Option<String>,
}

fn default_seed() -> u64 {
    1
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum BuiltinShip {
    Mariner,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct StartFile {
    lat_deg: Option<f64>,
    lon_deg: Option<f64>,
    heading_deg: Option<f64>,
    speed_kn: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct CurrentFile {
    set_deg: f64,
    drift_kn: f64,
    #[serde(default)]
    changes: Vec<CurrentChange>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct CurrentChange {
    at_s: f64,
    set_deg: f64,
    drift_kn: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct WindFile {
    from_deg: f64,
    speed_kn: f64,
    #[serde(default)]
    changes: Vec<WindChange>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct WindChange {
    at_s: f64,
    from_deg: f64,
    speed_kn: f64,
}

/// Wave-induced yaw: RMS of the yaw (not the significant amplitude, which
/// is twice it), the peak encounter period, the spectrum's damping λ.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct WavesFile {
    yaw_rms_deg: f64,
    period_s: f64,
    #[serde(default = "default_wave_damping")]
    damping: f64,
}

fn default_wave_damping() -> f64 {
    0.1
}

/// Noise σ in the file's units; the defaults are ordinary ship's equipment.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct NoiseFile {
    gnss_horizontal_m: f64,
    gnss_vertical_m: f64,
    gnss_correlation_s: f64,
    gnss_velocity_kn: f64,
    heading_deg: f64,
    rate_of_turn_deg_s: f64,
    water_speed_kn: f64,
    wind_angle_deg: f64,
    wind_speed_kn: f64,
    rudder_deg: f64,
    depth_m: f64,
    depth_false_echo_m: f64,
    depth_false_echo_every_min: f64,
}

impl Default for NoiseFile {
    /// Single-frequency GNSS (1 m, 2 m vertical, slowly wandering: 60 s
    /// correlation; 0.1 kn), a gyro (0.1°, 0.01°/s), a speed log (0.05 kn),
    /// an ultrasonic anemometer (2°, 0.6 kn), a rudder indicator (0.2°), a
    /// sounder (0.1 m, no false echoes).
    fn default() -> Self {
        NoiseFile {
            gnss_horizontal_m: 1.0,
            gnss_vertical_m: 2.0,
            gnss_correlation_s: 60.0,
            gnss_velocity_kn: 0.1,
            heading_deg: 0.1,
            rate_of_turn_deg_s: 0.01,
            water_speed_kn: 0.05,
            wind_angle_deg: 2.0,
            wind_speed_kn: 0.6,
            rudder_deg: 0.2,
            depth_m: 0.1,
            depth_false_echo_m: 0.0,
            depth_false_echo_every_min: 10.0,
        }
    }
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct AntennaFile {
    forward_m: f64,
    starboard_m: f64,
    up_m: f64,
}

/// The sounder: the old constant form `{below_transducer_m, offset_m}`, or a
/// chart `{default_m, transducer_depth_m, offset_m, shoals}`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct DepthFile {
    below_transducer_m: Option<f64>,
    default_m: Option<f64>,
    transducer_depth_m: Option<f64>,
    #[serde(default)]
    offset_m: f64,
    #[serde(default)]
    shoals: Vec<ShoalFile>,
    transducer_forward_m: Option<f64>,
    transducer_starboard_m: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShoalFile {
    lat_deg: f64,
    lon_deg: f64,
    radius_m: f64,
    depth_m: f64,
    #[serde(default)]
    slope_m: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetFile {
    mmsi: u32,
    name: String,
    call_sign: Option<String>,
    #[serde(default)]
    class: ClassName,
    ship_type: Option<u8>,
    dimensions: Option<DimensionsFile>,
    start: Option<TargetStartFile>,
    encounter: Option<EncounterFile>,
    #[serde(default)]
    changes: Vec<TargetChangeFile>,
    turn_rate_deg_min: Option<f64>,
    speed_change_kn_min: Option<f64>,
    silent_from_s: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
enum ClassName {
    #[default]
    A,
    B,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct DimensionsFile {
    to_bow_m: u16,
    to_stern_m: u16,
    to_port_m: u8,
    to_starboard_m: u8,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetStartFile {
    lat_deg: f64,
    lon_deg: f64,
    course_deg: f64,
    speed_kn: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct EncounterFile {
    tcpa_s: f64,
    cpa_m: f64,
    cpa_side: Option<SideName>,
    course_deg: f64,
    speed_kn: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum SideName {
    Port,
    Starboard,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetChangeFile {
    at_s: f64,
    course_deg: Option<f64>,
    speed_kn: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct FaultFile {
    at_s: f64,
    duration_s: f64,
    kind: FaultKindName,
    jump_m: Option<f64>,
    sensor: Option<SensorGroup>,
    lines_per_s: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum FaultKindName {
    GnssDropout,
    PositionJump,
    FrozenHeading,
    Silent,
    Garbage,
    BottomLost,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct AutopilotFile {
    natural_frequency_rad_s: f64,
    damping_ratio: f64,
}

impl Default for AutopilotFile {
    fn default() -> Self {
        let d = AutopilotParams::default();
        AutopilotFile { natural_frequency_rad_s: d.natural_frequency_radps, damping_ratio: d.damping_ratio }
    }
}

// ---------------------------------------------------------------------------
// The scenario, resolved: SI and radians.

/// The instruments, by what the faults can silence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorGroup {
    /// GNSS receiver: GGA, RMC, VTG, GST, ZDA.
    Gnss,
    /// Gyro compass and rate-of-turn indicator: HDT, ROT.
    Gyro,
    /// Speed log: VHW, VBW.
    Log,
    /// Anemometer: MWV.
    Wind,
    /// Rudder angle indicator: RSA.
    Rudder,
    /// Echo sounder: DPT.
    Depth,
    /// The own ship's AIS receiver: the targets' VDM.
    Ais,
}

impl SensorGroup {
    pub fn name(self) -> &'static str {
        match self {
            SensorGroup::Gnss => "gnss",
            SensorGroup::Gyro => "gyro",
            SensorGroup::Log => "log",
            SensorGroup::Wind => "wind",
            SensorGroup::Rudder => "rudder",
            SensorGroup::Depth => "depth",
            SensorGroup::Ais => "ais",
        }
    }
}

/// What a fault does while it is active.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultKind {
    /// No GGA, RMC, VTG, GST (ZDA goes on: the receiver's clock still runs).
    GnssDropout,
    /// GGA and RMC positions moved `jump_m` to the north (negative: south).
    PositionJump { jump_m: f64 },
    /// HDT (and VHW's heading) keep the heading of the fault's first epoch; ROT reads 0.
    FrozenHeading,
    /// That instrument's sentences stop.
    Silent(SensorGroup),
    /// Lines that are not NMEA or have a bad checksum, `lines_per_s` of them.
    Garbage { lines_per_s: f64 },
    /// The sounder loses the bottom: DPT goes on with an empty depth field.
    BottomLost,
}

/// A fault, active for `at_s ≤ t < at_s + duration_s` (simulation time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fault {
    pub at_s: f64,
    pub duration_s: f64,
    pub kind: FaultKind,
}

impl Fault {
    pub fn active(&self, t_s: f64) -> bool {
        t_s >= self.at_s && t_s < self.at_s + self.duration_s
    }

    /// For logs and /diagnostics: `gnss_dropout`, `silent(gyro)`, `position_jump(50 m)`, …
    pub fn label(&self) -> String {
        match self.kind {
            FaultKind::GnssDropout => "gnss_dropout".into(),
            FaultKind::PositionJump { jump_m } => format!("position_jump({jump_m} m)"),
            FaultKind::FrozenHeading => "frozen_heading".into(),
            FaultKind::Silent(s) => format!("silent({})", s.name()),
            FaultKind::Garbage { lines_per_s } => format!("garbage({lines_per_s}/s)"),
            FaultKind::BottomLost => "bottom_lost".into(),
        }
    }
}

/// Which order the ship obeys.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Steering {
    /// control/rudder_order goes to the steering gear (a ship without an autopilot).
    #[default]
    RudderOrder,
    /// control/heading_order goes to the built-in autopilot (PID on heading).
    HeadingOrder,
}

impl Steering {
    pub fn name(self) -> &'static str {
        match self {
            Steering::RudderOrder => "rudder_order",
            Steering::HeadingOrder => "heading_order",
        }
    }
}

/// The built-in autopilot's heading loop: PID placed on the ship's own
/// first-order Nomoto K, T (T = T1 + T2 − T3), scaled to the present speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutopilotParams {
    /// ωn \[rad/s\] of the closed heading loop, (0, 1].
    pub natural_frequency_radps: f64,
    /// ζ, (0, 5].
    pub damping_ratio: f64,
}

impl Default for AutopilotParams {
    /// ωn = 0.08 rad/s, ζ = 0.9 (the track controller's defaults for the demo ship).
    fn default() -> Self {
        AutopilotParams { natural_frequency_radps: 0.08, damping_ratio: 0.9 }
    }
}

/// Sentences per second of every sentence type; 0 = not sent.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SentenceRates {
    pub gga: f64,
    pub rmc: f64,
    pub vtg: f64,
    pub zda: f64,
    pub gst: f64,
    pub hdt: f64,
    pub rot: f64,
    pub vhw: f64,
    pub vbw: f64,
    pub mwv: f64,
    pub rsa: f64,
    pub dpt: f64,
}

impl Default for SentenceRates {
    /// GGA/RMC/VTG 5 Hz, ZDA/GST 1 Hz, HDT/ROT 10 Hz, VHW/VBW/MWV/RSA 2 Hz,
    /// DPT 1 Hz (sent only when the scenario has a `depth`).
    fn default() -> Self {
        SentenceRates {
            gga: 5.0,
            rmc: 5.0,
            vtg: 5.0,
            zda: 1.0,
            gst: 1.0,
            hdt: 10.0,
            rot: 10.0,
            vhw: 2.0,
            vbw: 2.0,
            mwv: 2.0,
            rsa: 2.0,
            dpt: 1.0,
        }
    }
}

impl SentenceRates {
    /// (key, rate) of every sentence.
    pub fn all(&self) -> [(&'static str, f64); 12] {
        [
            ("gga", self.gga),
            ("rmc", self.rmc),
            ("vtg", self.vtg),
            ("zda", self.zda),
            ("gst", self.gst),
            ("hdt", self.hdt),
            ("rot", self.rot),
            ("vhw", self.vhw),
            ("vbw", self.vbw),
            ("mwv", self.mwv),
            ("rsa", self.rsa),
            ("dpt", self.dpt),
        ]
    }
}

/// Where the sentences go: `udp://HOST:PORT`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputTarget {
    pub host: String,
    pub port: u16,
}

impl OutputTarget {
    /// Default output: the bridge's default input port on this machine.
    pub const DEFAULT: &'static str = "udp://127.0.0.1:10110";

    /// Parses `udp://HOST:PORT` (HOST a name, an IPv4 address or `[IPv6]`).
    pub fn parse(uri: &str) -> Result<OutputTarget, String> {
        let rest = uri.strip_prefix("udp://").ok_or_else(|| format!("{uri:?} is not udp://HOST:PORT"))?;
        let (host, port) = rest.rsplit_once(':').ok_or_else(|| format!("{uri:?} has no :PORT"))?;
        let host = host.strip_prefix('[').and_then(|h| h.strip_suffix(']')).unwrap_or(host);
        let port: u16 = port.parse().map_err(|_| format!("{uri:?}: port {port:?} is not a number in 1..65535"))?;
        if host.is_empty() || port == 0 {
            return Err(format!("{uri:?} needs a host and a port in 1..65535"));
        }
        Ok(OutputTarget { host: host.to_owned(), port })
    }
}

impl std::fmt::Display for OutputTarget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.host.contains(':') {
            write!(f, "udp://[{}]:{}", self.host, self.port)
        } else {
            write!(f, "udp://{}:{}", self.host, self.port)
        }
    }
}

/// What lies under the echo sounder.
#[derive(Debug, Clone, PartialEq)]
pub enum Bottom {
    /// A constant depth below the transducer \[m\] (`depth: {below_transducer_m}`).
    BelowTransducer(f64),
    /// A chart: the sounder sees the water depth at the transducer less the
    /// transducer's own depth below the surface \[m\].
    Chart { sea_bed: SeaBed, transducer_depth_m: f64 },
}

/// A false echo: at a random moment of every `every_s` window one reading is
/// `shallower_m` shallower than the bottom (fish, aeration, a thermocline).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FalseEcho {
    pub shallower_m: f64,
    pub every_s: f64,
}

/// The echo sounder (DPT).
#[derive(Debug, Clone, PartialEq)]
pub struct Sounder {
    pub bottom: Bottom,
    /// DPT's offset field \[m\] (+ transducer to waterline, − to keel).
    pub offset_m: f64,
    /// Where the chart is read: the transducer forward of and to starboard of the CG \[m\].
    pub transducer_forward_m: f64,
    pub transducer_starboard_m: f64,
    pub false_echo: Option<FalseEcho>,
}

impl Sounder {
    /// True depth below the transducer \[m\] with the CG at `cg` on heading
    /// `heading_rad`; 0 where the chart is shallower than the transducer (aground).
    pub fn below_transducer_m(&self, cg: &GeoPoint, heading_rad: f64) -> f64 {
        match &self.bottom {
            Bottom::BelowTransducer(d) => *d,
            Bottom::Chart { sea_bed, transducer_depth_m } => {
                let arm = nalgebra::Vector3::new(self.transducer_forward_m, self.transducer_starboard_m, 0.0);
                let at = usv_navmath::geodetic::offset_ned(
                    &usv_navmath::Ellipsoid::WGS84,
                    cg,
                    &usv_navmath::frames::lever_arm_ned(heading_rad, &arm),
                );
                (sea_bed.water_depth_m(&at) - transducer_depth_m).max(0.0)
            }
        }
    }
}

/// The scenario in SI units, ready to run.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file it came from (for messages).
    pub file: String,
    pub ship: ShipParams,
    /// Start of the CG; its speed is also the speed order, held throughout.
    pub start: InitialState,
    /// UTC of simulation time 0 \[s since the Unix epoch\]; `None`: the
    /// caller's clock at start (the binary's wall clock).
    pub start_utc_unix_s: Option<f64>,
    /// Current (set TOWARDS, drift) from each time on, the first at 0, times increasing.
    pub current: Vec<(f64, SetDrift)>,
    /// True wind (FROM, speed) from each time on, the first at 0, times increasing.
    pub wind: Vec<(f64, TrueWind)>,
    /// Wave-induced yaw seen by the gyro, the rate-of-turn indicator, the
    /// built-in autopilot and the GNSS antenna's lever arm; `None`: calm.
    pub waves: Option<WaveYawSpec>,
    /// Lever arm, noise, seed (the sounder's depth is `sounder`'s, not the model's constant).
    pub sensors: SensorConfig,
    /// The echo sounder and the sea bed; `None`: no sounder, no DPT.
    pub sounder: Option<Sounder>,
    /// Other ships, their starts placed against the own ship's.
    pub targets: Vec<Target>,
    pub faults: Vec<Fault>,
    pub steering: Steering,
    /// An order older than this \[s\] is held and reported stale.
    pub order_timeout_s: f64,
    pub autopilot: AutopilotParams,
    pub rates_hz: SentenceRates,
    /// Stop after this much simulation time \[s\]; `None`: run until stopped.
    pub duration_s: Option<f64>,
    pub seed: u64,
    pub output: OutputTarget,
}

impl Scenario {
    /// Reads and resolves `path` (relative paths in it are relative to its directory).
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            file: path.display().to_string(),
            key: ".".into(),
            reason: format!("cannot read: {e}"),
        })?;
        Scenario::from_yaml(&text, path)
    }

    /// Resolves scenario `text` as if read from `path`.
    pub fn from_yaml(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        let file_name = path.display().to_string();
        let err = |key: &str, reason: String| ScenarioError { file: file_name.clone(), key: key.to_owned(), reason };
        let de = serde_yaml::Deserializer::from_str(text);
        let f: File = serde_path_to_error::deserialize(de).map_err(|e| {
            let key = e.path().to_string();
            err(&key, e.into_inner().to_string())
        })?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        resolve(f, &base, &file_name, &err)
    }
}

type Err<'a> = &'a dyn Fn(&str, String) -> ScenarioError;

fn check(err: Err<'_>, key: &str, value: f64, ok: bool, range: &str) -> Result<f64, ScenarioError> {
    if ok && value.is_finite() { Ok(value) } else { Err(err(key, format!("{value} is outside {range}"))) }
}

fn in_closed(err: Err<'_>, key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<f64, ScenarioError> {
    check(err, key, v, (lo..=hi).contains(&v), &format!("[{lo}, {hi}] {unit}"))
}

fn direction_rad(err: Err<'_>, key: &str, deg: f64) -> Result<f64, ScenarioError> {
    in_closed(err, key, deg, 0.0, 360.0, "degrees").map(|d| usv_navmath::angle::wrap_2pi(d.to_radians()))
}

/// `YYYY-MM-DDTHH:MM:SS[.fff]Z` to seconds since the Unix epoch.
pub fn parse_utc(text: &str) -> Option<f64> {
    let t = text.strip_suffix('Z')?;
    let (date, time) = t.split_once('T')?;
    let mut d = date.split('-');
    let (y, mo, da) = (d.next()?, d.next()?, d.next()?);
    if d.next().is_some() || y.len() != 4 || mo.len() != 2 || da.len() != 2 {
        return None;
    }
    let num = |s: &str| if s.bytes().all(|b| b.is_ascii_digit()) { s.parse::<u32>().ok() } else { None };
    let (y, mo, da) = (num(y)?, num(mo)?, num(da)?);
    let mut hms = time.split(':');
    let (h, mi, s) = (hms.next()?, hms.next()?, hms.next()?);
    if hms.next().is_some() || h.len() != 2 || mi.len() != 2 {
        return None;
    }
    let (h, mi) = (num(h)?, num(mi)?);
    let (s_int, s_frac) = s.split_once('.').unwrap_or((s, ""));
    if s_int.len() != 2 || !s_frac.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let secs = f64::from(num(s_int)?) + if s_frac.is_empty() { 0.0 } else { format!("0.{s_frac}").parse().ok()? };
    let days_in_month = match mo {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if (y % 4 == 0 && y % 100 != 0) || y % 400 == 0 => 29,
        2 => 28,
        _ => return None,
    };
    if !(1970..=9999).contains(&y) || da == 0 || da > days_in_month || h > 23 || mi > 59 || secs >= 60.0 {
        return None;
    }
    let days = crate::nmea_out::days_from_civil(i64::from(y), mo, da);
    Some(days as f64 * 86_400.0 + f64::from(h * 3600 + mi * 60) + secs)
}

fn resolve(f: File, base: &Path, file_name: &str, err: Err<'_>) -> Result<Scenario, ScenarioError> {
    // Route first: it can give the start, and the start speed is the ship's reference speed.
    let route = match &f.route_file {
        None => None,
        Some(p) => {
            let path = base.join(p);
            let r = planner_engine::load_route(&path).map_err(|e| err("route_file", e.to_string()))?;
            if r.waypoints.len() < 2 {
                return Err(err("route_file", format!("{}: a route needs two waypoints", path.display())));
            }
            Some(r)
        }
    };

    let planner_ship = match (&f.ship_file, f.ship) {
        (Some(_), Some(_)) => return Err(err("ship", "give ship_file or ship, not both".into())),
        (None, None) => {
            return Err(err("ship_file", "no ship: give ship_file (a planner ship file) or ship: mariner".into()));
        }
        (Some(p), None) => {
            let path = base.join(p);
            Some(planner_engine::Ship::load(&path).map_err(|e| err("ship_file", e.to_string()))?)
        }
        (None, Some(BuiltinShip::Mariner)) => {
            if f.draught_m.is_some() {
                return Err(err("draught_m", "only with a ship_file (the Mariner has one condition)".into()));
            }
            None
        }
    };

    // Start speed: the file's, else the route's first leg's, else the ship's service speed.
    let start_speed_mps = match f.start.speed_kn {
        Some(kn) => knots_to_mps(in_closed(err, "start.speed_kn", kn, 0.0, 40.0, "kn")?),
        None => route
            .as_ref()
            .and_then(|r| r.waypoints[1].leg.planned_speed_mps)
            .or_else(|| planner_ship.as_ref().map(|s| knots_to_mps(s.raw.service_speed_kn)))
            .unwrap_or(vessel_sim_model::ship::mariner::SPEED_MPS),
    };

    let ship = match &planner_ship {
        None => ShipParams::mariner(),
        Some(s) => {
            let draught = f.draught_m.ok_or_else(|| err("draught_m", "needed with a ship_file".into()))?;
            // The fit needs a moving ship; a scenario starting stopped is fitted at the service speed.
            let fit_speed = if start_speed_mps > 0.1 { start_speed_mps } else { knots_to_mps(s.raw.service_speed_kn) };
            from_planner_ship(s, draught, fit_speed).map_err(|e| match e {
                FitError::Ship(e) => err("draught_m", e.to_string()),
                e => err("ship_file", e.to_string()),
            })?
        }
    };

    let first_leg = route.as_ref().map(|r| {
        let (a, b) = (&r.waypoints[0], &r.waypoints[1]);
        let leg = planner_engine::geometry::Earth::wgs84().leg(a.position, b.position, b.leg.geometry);
        (a.position, leg.course_start_rad)
    });
    let lat = match (f.start.lat_deg, first_leg) {
        (Some(v), _) => in_closed(err, "start.lat_deg", v, -89.0, 89.0, "degrees")?.to_radians(),
        (None, Some((p, _))) => p.lat_rad,
        (None, None) => return Err(err("start.lat_deg", "needed when there is no route_file".into())),
    };
    let lon = match (f.start.lon_deg, first_leg) {
        (Some(v), _) => in_closed(err, "start.lon_deg", v, -180.0, 180.0, "degrees")?.to_radians(),
        (None, Some((p, _))) => p.lon_rad,
        (None, None) => return Err(err("start.lon_deg", "needed when there is no route_file".into())),
    };
    let heading = match (f.start.heading_deg, first_leg) {
        (Some(v), _) => direction_rad(err, "start.heading_deg", v)?,
        (None, Some((_, c))) => c,
        (None, None) => 0.0,
    };
    let start = InitialState::new(GeoPoint::new(lat, lon, 0.0), heading, start_speed_mps);

    let start_utc_unix_s = match &f.start_utc {
        None => None,
        Some(t) => Some(
            parse_utc(t)
                .ok_or_else(|| err("start_utc", format!("{t:?} is not a UTC time YYYY-MM-DDTHH:MM:SS[.fff]Z")))?,
        ),
    };

    let current = match &f.current {
        None => vec![(0.0, SetDrift::default())],
        Some(c) => {
            let mut list = vec![(
                0.0,
                SetDrift {
                    set_rad: direction_rad(err, "current.set_deg", c.set_deg)?,
                    drift_mps: knots_to_mps(in_closed(err, "current.drift_kn", c.drift_kn, 0.0, 10.0, "kn")?),
                },
            )];
            for (i, ch) in c.changes.iter().enumerate() {
                let k = |n: &str| format!("current.changes[{i}].{n}");
                let at = change_time(err, &k("at_s"), ch.at_s, list.last().map_or(0.0, |l| l.0))?;
                let set_rad = direction_rad(err, &k("set_deg"), ch.set_deg)?;
                let drift_mps = knots_to_mps(in_closed(err, &k("drift_kn"), ch.drift_kn, 0.0, 10.0, "kn")?);
                list.push((at, SetDrift { set_rad, drift_mps }));
            }
            list
        }
    };
    let wind = match &f.wind {
        None => vec![(0.0, TrueWind::default())],
        Some(w) => {
            let mut list = vec![(
                0.0,
                TrueWind {
                    from_rad: direction_rad(err, "wind.from_deg", w.from_deg)?,
                    speed_mps: knots_to_mps(in_closed(err, "wind.speed_kn", w.speed_kn, 0.0, 150.0, "kn")?),
                },
            )];
            for (i, ch) in w.changes.iter().enumerate() {
                let k = |n: &str| format!("wind.changes[{i}].{n}");
                let at = change_time(err, &k("at_s"), ch.at_s, list.last().map_or(0.0, |l| l.0))?;
                let from_rad = direction_rad(err, &k("from_deg"), ch.from_deg)?;
                let speed_mps = knots_to_mps(in_closed(err, &k("speed_kn"), ch.speed_kn, 0.0, 150.0, "kn")?);
                list.push((at, TrueWind { from_rad, speed_mps }));
            }
            list
        }
    };

    let waves = match &f.waves {
        None => None,
        Some(w) => Some(WaveYawSpec {
            rms_rad: in_closed(err, "waves.yaw_rms_deg", w.yaw_rms_deg, 0.0, 20.0, "°")?.to_radians(),
            peak_period_s: in_closed(err, "waves.period_s", w.period_s, 2.0, 60.0, "s")?,
            damping: in_closed(err, "waves.damping", w.damping, 0.02, 0.5, "")?,
            // Stream 300 of the seed: apart from the sensors', the faults' and the echoes'.
            seed: SplitMix64::derive(f.seed, 300).next_u64(),
        }),
    };

    let n = &f.noise;
    let sigma = |key: &str, v: f64, hi: f64, unit: &str| in_closed(err, &format!("noise.{key}"), v, 0.0, hi, unit);
    let noise = NoiseSigmas {
        gnss_horizontal_m: sigma("gnss_horizontal_m", n.gnss_horizontal_m, 1000.0, "m")?,
        gnss_vertical_m: sigma("gnss_vertical_m", n.gnss_vertical_m, 1000.0, "m")?,
        gnss_velocity_mps: sigma("gnss_velocity_kn", n.gnss_velocity_kn, 10.0, "kn")? * KNOT_MPS,
        heading_rad: sigma("heading_deg", n.heading_deg, 10.0, "degrees")?.to_radians(),
        rate_of_turn_radps: sigma("rate_of_turn_deg_s", n.rate_of_turn_deg_s, 10.0, "°/s")?.to_radians(),
        water_speed_mps: sigma("water_speed_kn", n.water_speed_kn, 10.0, "kn")? * KNOT_MPS,
        wind_angle_rad: sigma("wind_angle_deg", n.wind_angle_deg, 90.0, "degrees")?.to_radians(),
        wind_speed_mps: sigma("wind_speed_kn", n.wind_speed_kn, 50.0, "kn")? * KNOT_MPS,
        rudder_rad: sigma("rudder_deg", n.rudder_deg, 10.0, "degrees")?.to_radians(),
        depth_m: sigma("depth_m", n.depth_m, 100.0, "m")?,
    };
    let correlation = sigma("gnss_correlation_s", n.gnss_correlation_s, 86_400.0, "s")?;
    let a = &f.antenna;
    let arm = |key: &str, v: f64| in_closed(err, &format!("antenna.{key}"), v, -500.0, 500.0, "m");
    let false_echo = if n.depth_false_echo_m == 0.0 {
        None
    } else {
        Some(FalseEcho {
            shallower_m: sigma("depth_false_echo_m", n.depth_false_echo_m, 1000.0, "m")?,
            every_s: check(
                err,
                "noise.depth_false_echo_every_min",
                n.depth_false_echo_every_min,
                n.depth_false_echo_every_min > 0.0 && n.depth_false_echo_every_min <= 1440.0,
                "(0, 1440] min",
            )? * 60.0,
        })
    };
    let sounder = match &f.depth {
        None => None,
        Some(d) => Some(sounder(err, d, false_echo)?),
    };
    let sensors = SensorConfig {
        antenna_forward_m: arm("forward_m", a.forward_m)?,
        antenna_starboard_m: arm("starboard_m", a.starboard_m)?,
        antenna_up_m: arm("up_m", a.up_m)?,
        depth_m: None,
        noise,
        gnss_position_correlation_s: correlation,
        seed: f.seed,
    };

    let mut faults = Vec::with_capacity(f.faults.len());
    for (i, x) in f.faults.iter().enumerate() {
        let k = |n: &str| format!("faults[{i}].{n}");
        let at_s = in_closed(err, &k("at_s"), x.at_s, 0.0, 1e7, "s")?;
        let duration_s =
            check(err, &k("duration_s"), x.duration_s, x.duration_s > 0.0 && x.duration_s <= 1e7, "(0, 1e7] s")?;
        let not_for = |name: &str, given: bool| -> Result<(), ScenarioError> {
            if given { Err(err(&k(name), format!("not a parameter of {:?} faults", x.kind))) } else { Ok(()) }
        };
        let kind = match x.kind {
            FaultKindName::PositionJump => {
                not_for("sensor", x.sensor.is_some())?;
                not_for("lines_per_s", x.lines_per_s.is_some())?;
                let j = x.jump_m.ok_or_else(|| err(&k("jump_m"), "position_jump needs jump_m".into()))?;
                FaultKind::PositionJump { jump_m: in_closed(err, &k("jump_m"), j, -100_000.0, 100_000.0, "m")? }
            }
            FaultKindName::Silent => {
                not_for("jump_m", x.jump_m.is_some())?;
                not_for("lines_per_s", x.lines_per_s.is_some())?;
                FaultKind::Silent(x.sensor.ok_or_else(|| {
                    err(&k("sensor"), "silent needs sensor: gnss, gyro, log, wind, rudder, depth or ais".into())
                })?)
            }
            FaultKindName::BottomLost if f.depth.is_none() => {
                return Err(err(&k("kind"), "bottom_lost needs a sounder: give depth".into()));
            }
            FaultKindName::Garbage => {
                not_for("jump_m", x.jump_m.is_some())?;
                not_for("sensor", x.sensor.is_some())?;
                let r = x.lines_per_s.ok_or_else(|| err(&k("lines_per_s"), "garbage needs lines_per_s".into()))?;
                FaultKind::Garbage {
                    lines_per_s: check(err, &k("lines_per_s"), r, r > 0.0 && r <= 1000.0, "(0, 1000]")?,
                }
            }
            kind @ (FaultKindName::GnssDropout | FaultKindName::FrozenHeading | FaultKindName::BottomLost) => {
                not_for("jump_m", x.jump_m.is_some())?;
                not_for("sensor", x.sensor.is_some())?;
                not_for("lines_per_s", x.lines_per_s.is_some())?;
                match kind {
                    FaultKindName::GnssDropout => FaultKind::GnssDropout,
                    FaultKindName::FrozenHeading => FaultKind::FrozenHeading,
                    _ => FaultKind::BottomLost,
                }
            }
        };
        faults.push(Fault { at_s, duration_s, kind });
    }

    let order_timeout_s = in_closed(err, "order_timeout_s", f.order_timeout_s.unwrap_or(2.0), 0.1, 60.0, "s")?;
    let autopilot = AutopilotParams {
        natural_frequency_radps: check(
            err,
            "autopilot.natural_frequency_rad_s",
            f.autopilot.natural_frequency_rad_s,
            f.autopilot.natural_frequency_rad_s > 0.0 && f.autopilot.natural_frequency_rad_s <= 1.0,
            "(0, 1] rad/s",
        )?,
        damping_ratio: check(
            err,
            "autopilot.damping_ratio",
            f.autopilot.damping_ratio,
            f.autopilot.damping_ratio > 0.0 && f.autopilot.damping_ratio <= 5.0,
            "(0, 5]",
        )?,
    };
    for (key, rate) in f.rates_hz.all() {
        in_closed(err, &format!("rates_hz.{key}"), rate, 0.0, 20.0, "Hz")?;
    }
    let duration_s = match f.duration_s {
        None => None,
        Some(d) => Some(check(err, "duration_s", d, d > 0.0 && d <= 1e7, "(0, 1e7] s")?),
    };
    let output =
        OutputTarget::parse(f.output.as_deref().unwrap_or(OutputTarget::DEFAULT)).map_err(|e| err("output", e))?;

    let targets = if f.targets.is_empty() {
        Vec::new()
    } else {
        let ground = crate::sim::start_ground_velocity(&ship, &start, &current, &wind)
            .map_err(|e| err("targets", format!("the own ship's start cannot be computed: {e}")))?;
        let own = OwnStart {
            position: start.position,
            heading_rad: start.heading_rad,
            ground_north_mps: ground.0,
            ground_east_mps: ground.1,
        };
        let mut targets: Vec<Target> = Vec::with_capacity(f.targets.len());
        for (i, t) in f.targets.iter().enumerate() {
            let target = target(err, i, t, &own)?;
            if targets.iter().any(|o| o.mmsi == target.mmsi) {
                return Err(err(&format!("targets[{i}].mmsi"), format!("{} is already another target's", target.mmsi)));
            }
            targets.push(target);
        }
        targets
    };

    Ok(Scenario {
        file: file_name.to_owned(),
        ship,
        start,
        start_utc_unix_s,
        current,
        wind,
        waves,
        sensors,
        sounder,
        targets,
        faults,
        steering: f.steering,
        order_timeout_s,
        autopilot,
        rates_hz: f.rates_hz,
        duration_s,
        seed: f.seed,
        output,
    })
}

fn sounder(err: Err<'_>, d: &DepthFile, false_echo: Option<FalseEcho>) -> Result<Sounder, ScenarioError> {
    let offset_m = in_closed(err, "depth.offset_m", d.offset_m, -100.0, 100.0, "m")?;
    let arm = |key: &str, v: Option<f64>| in_closed(err, &format!("depth.{key}"), v.unwrap_or(0.0), -500.0, 500.0, "m");
    let transducer_forward_m = arm("transducer_forward_m", d.transducer_forward_m)?;
    let transducer_starboard_m = arm("transducer_starboard_m", d.transducer_starboard_m)?;
    let bottom = match (d.below_transducer_m, d.default_m) {
        (Some(_), Some(_)) => {
            return Err(err(
                "depth.default_m",
                "give below_transducer_m (a constant depth) or default_m (a chart), not both".into(),
            ));
        }
        (None, None) => {
            return Err(err(
                "depth.default_m",
                "give default_m (a chart: water depth, transducer_depth_m, shoals) or below_transducer_m (a constant depth below the transducer)".into(),
            ));
        }
        (Some(b), None) => {
            let constant_only = |key: &str, given: bool| -> Result<(), ScenarioError> {
                if given {
                    Err(err(
                        &format!("depth.{key}"),
                        "only with default_m (a chart), not with below_transducer_m".into(),
                    ))
                } else {
                    Ok(())
                }
            };
            constant_only("transducer_depth_m", d.transducer_depth_m.is_some())?;
            constant_only("shoals", !d.shoals.is_empty())?;
            Bottom::BelowTransducer(in_closed(err, "depth.below_transducer_m", b, 0.0, 10_000.0, "m")?)
        }
        (None, Some(default)) => {
            let default_m = in_closed(err, "depth.default_m", default, 0.0, 11_000.0, "m")?;
            let transducer = d.transducer_depth_m.ok_or_else(|| {
                err("depth.transducer_depth_m", "needed with default_m: the transducer below the surface".into())
            })?;
            let transducer_depth_m = in_closed(err, "depth.transducer_depth_m", transducer, 0.0, 50.0, "m")?;
            let mut shoals = Vec::with_capacity(d.shoals.len());
            for (i, s) in d.shoals.iter().enumerate() {
                let k = |n: &str| format!("depth.shoals[{i}].{n}");
                let lat = in_closed(err, &k("lat_deg"), s.lat_deg, -89.0, 89.0, "degrees")?;
                let lon = in_closed(err, &k("lon_deg"), s.lon_deg, -180.0, 180.0, "degrees")?;
                let depth_m = in_closed(err, &k("depth_m"), s.depth_m, 0.0, 11_000.0, "m")?;
                if depth_m >= default_m {
                    return Err(err(
                        &k("depth_m"),
                        format!("{depth_m} m is not shallower than default_m {default_m} m"),
                    ));
                }
                shoals.push(Shoal {
                    centre: GeoPoint::from_degrees(lat, lon, 0.0),
                    radius_m: in_closed(err, &k("radius_m"), s.radius_m, 0.0, 100_000.0, "m")?,
                    depth_m,
                    slope_m: in_closed(err, &k("slope_m"), s.slope_m, 0.0, 100_000.0, "m")?,
                });
            }
            Bottom::Chart { sea_bed: SeaBed { default_m, shoals }, transducer_depth_m }
        }
    };
    Ok(Sounder { bottom, offset_m, transducer_forward_m, transducer_starboard_m, false_echo })
}

/// AIS 6-bit text of at most `max` characters at `key`.
fn ais_text(err: Err<'_>, key: &str, text: &str, max: usize) -> Result<String, ScenarioError> {
    if text.chars().count() > max || !crate::ais_out::is_ais_text(text) {
        return Err(err(
            key,
            format!(
                "{text:?} is not AIS text: at most {max} characters of A-Z, 0-9, space and !\"#$%&'()*+,-./:;<=>?[\\]^_ (upper case, no @)"
            ),
        ));
    }
    Ok(text.to_owned())
}

fn target(err: Err<'_>, i: usize, t: &TargetFile, own: &OwnStart) -> Result<Target, ScenarioError> {
    let k = |n: &str| format!("targets[{i}].{n}");
    if !(100_000_000..=999_999_999).contains(&t.mmsi) {
        return Err(err(&k("mmsi"), format!("{} is not a 9-digit MMSI", t.mmsi)));
    }
    let name = ais_text(err, &k("name"), &t.name, 20)?;
    let call_sign = ais_text(err, &k("call_sign"), t.call_sign.as_deref().unwrap_or(""), 7)?;
    let ship_type = t.ship_type.unwrap_or(70);
    if ship_type > 99 {
        return Err(err(&k("ship_type"), format!("{ship_type} is not an ITU-R M.1371 ship type (0–99)")));
    }
    let dimensions = match &t.dimensions {
        None => Dimensions::default(),
        Some(d) => {
            let bits = |key: &str, v: u16, max: u16| -> Result<(), ScenarioError> {
                if v > max {
                    Err(err(
                        &k(&format!("dimensions.{key}")),
                        format!("{v} is outside [0, {max}] m (the message's field)"),
                    ))
                } else {
                    Ok(())
                }
            };
            bits("to_bow_m", d.to_bow_m, 511)?;
            bits("to_stern_m", d.to_stern_m, 511)?;
            bits("to_port_m", d.to_port_m.into(), 63)?;
            bits("to_starboard_m", d.to_starboard_m.into(), 63)?;
            Dimensions {
                to_bow_m: d.to_bow_m,
                to_stern_m: d.to_stern_m,
                to_port_m: d.to_port_m,
                to_starboard_m: d.to_starboard_m,
            }
        }
    };
    let speed = |key: &str, kn: f64| in_closed(err, &k(key), kn, 0.0, 102.0, "kn").map(knots_to_mps);
    let (start, encounter) = match (&t.start, &t.encounter) {
        (Some(_), Some(_)) => return Err(err(&k("encounter"), "give start or encounter, not both".into())),
        (None, None) => {
            return Err(err(
                &k("start"),
                "give start {lat_deg, lon_deg, course_deg, speed_kn} or encounter {tcpa_s, cpa_m, cpa_side, course_deg, speed_kn}".into(),
            ));
        }
        (Some(s), None) => {
            let lat = in_closed(err, &k("start.lat_deg"), s.lat_deg, -89.0, 89.0, "degrees")?;
            let lon = in_closed(err, &k("start.lon_deg"), s.lon_deg, -180.0, 180.0, "degrees")?;
            let course_rad = direction_rad(err, &k("start.course_deg"), s.course_deg)?;
            let speed_mps = speed("start.speed_kn", s.speed_kn)?;
            (Motion { position: GeoPoint::from_degrees(lat, lon, 0.0), course_rad, speed_mps }, None)
        }
        (None, Some(e)) => {
            let cpa_m = in_closed(err, &k("encounter.cpa_m"), e.cpa_m, 0.0, 100_000.0, "m")?;
            let side = match e.cpa_side {
                Some(SideName::Port) => Some(Side::Port),
                Some(SideName::Starboard) => Some(Side::Starboard),
                None if cpa_m == 0.0 => None,
                None => {
                    return Err(err(
                        &k("encounter.cpa_side"),
                        "needed when cpa_m > 0: port or starboard, the own ship's side the target is on at the CPA"
                            .into(),
                    ));
                }
            };
            let encounter = Encounter {
                tcpa_s: in_closed(err, &k("encounter.tcpa_s"), e.tcpa_s, 0.0, 86_400.0, "s")?,
                cpa_m,
                side,
                course_rad: direction_rad(err, &k("encounter.course_deg"), e.course_deg)?,
                speed_mps: speed("encounter.speed_kn", e.speed_kn)?,
            };
            let start = crate::traffic::place(own, &encounter).map_err(|e| err(&k("encounter"), e.to_string()))?;
            (start, Some(encounter))
        }
    };
    let mut changes = Vec::with_capacity(t.changes.len());
    for (j, c) in t.changes.iter().enumerate() {
        let key = |n: &str| k(&format!("changes[{j}].{n}"));
        let previous = changes.last().map_or(-1e-9, |c: &Change| c.at_s);
        let at_s = check(
            err,
            &key("at_s"),
            c.at_s,
            c.at_s > previous && c.at_s <= 1e7,
            "(previous change, 1e7] s: changes in time order",
        )?;
        if c.course_deg.is_none() && c.speed_kn.is_none() {
            return Err(err(&key("course_deg"), "a change needs course_deg, speed_kn or both".into()));
        }
        let course_rad = c.course_deg.map(|d| direction_rad(err, &key("course_deg"), d)).transpose()?;
        let speed_mps = c.speed_kn.map(|v| speed(&format!("changes[{j}].speed_kn"), v)).transpose()?;
        changes.push(Change { at_s, course_rad, speed_mps });
    }
    let turn = t.turn_rate_deg_min.unwrap_or(30.0);
    let turn_rate_radps = in_closed(err, &k("turn_rate_deg_min"), turn, 1.0, 720.0, "°/min")?.to_radians() / 60.0;
    let accel = t.speed_change_kn_min.unwrap_or(1.0);
    let speed_change_mps2 =
        check(err, &k("speed_change_kn_min"), accel, accel > 0.0 && accel <= 600.0, "(0, 600] kn/min")? * KNOT_MPS
            / 60.0;
    let silent_from_s = t.silent_from_s.map(|s| in_closed(err, &k("silent_from_s"), s, 0.0, 1e7, "s")).transpose()?;
    let target = Target {
        mmsi: t.mmsi,
        name,
        call_sign,
        class: match t.class {
            ClassName::A => AisClass::A,
            ClassName::B => AisClass::B,
        },
        ship_type,
        dimensions,
        start,
        encounter,
        changes,
        turn_rate_radps,
        speed_change_mps2,
        silent_from_s,
    };
    crate::traffic::Track::new(&target).map_err(|e| err(&k("changes"), format!("the track cannot be sailed: {e}")))?;
    Ok(target)
}

fn change_time(err: Err<'_>, key: &str, at_s: f64, previous_s: f64) -> Result<f64, ScenarioError> {
    check(err, key, at_s, at_s > previous_s && at_s <= 1e7, &format!("({previous_s}, 1e7] s: changes in time order"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(text: &str) -> Result<Scenario, ScenarioError> {
        Scenario::from_yaml(text, Path::new("/tmp/test-scenario.yaml"))
    }

    fn repo() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../..")
    }

    #[test]
    fn the_example_parses_with_every_key() {
        let s = Scenario::from_yaml(EXAMPLE, Path::new("example.yaml")).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.ship.name, "MSS Mariner");
        assert_eq!(s.faults.len(), 7);
        assert_eq!(s.current.len(), 2);
        assert_eq!(s.wind.len(), 2);
        assert!(
            s.sounder
                .as_ref()
                .is_some_and(|d| matches!(&d.bottom, Bottom::Chart { sea_bed, .. } if sea_bed.shoals.len() == 1))
        );
        assert_eq!(s.targets.len(), 2);
        assert!(s.targets.iter().any(|t| t.encounter.is_some()) && s.targets.iter().any(|t| t.class == AisClass::B));
        assert_eq!(s.output, OutputTarget { host: "127.0.0.1".into(), port: 10110 });
        let w = s.waves.expect("waves");
        assert!((w.rms_rad.to_degrees() - 1.0).abs() < 1e-12 && w.peak_period_s == 8.0 && w.damping == 0.1);
    }

    #[test]
    fn the_shipped_scenarios_load() {
        let dir = repo().join("launch-scripts/scenarios");
        let odesa = Scenario::load(&dir.join("odesa-gulf.yaml")).unwrap_or_else(|e| panic!("{e}"));
        // First waypoint of odesa-gulf.csv, 46°25.00′N 31°05.00′E, at 12 kn on the first leg's course.
        assert!((odesa.start.position.lat_rad.to_degrees() - (46.0 + 25.0 / 60.0)).abs() < 1e-9);
        assert!((odesa.start.position.lon_rad.to_degrees() - (31.0 + 5.0 / 60.0)).abs() < 1e-9);
        assert!((odesa.start.surge_mps - 12.0 * KNOT_MPS).abs() < 1e-12);
        let c = odesa.start.heading_rad.to_degrees();
        assert!(c > 180.0 && c < 270.0, "first leg runs south-west: {c}");
        assert!((odesa.current[0].1.set_rad.to_degrees() - 150.0).abs() < 1e-9);
        assert!((odesa.current[0].1.drift_mps - 0.8 * KNOT_MPS).abs() < 1e-12);
        assert!((odesa.wind[0].1.from_rad.to_degrees() - 45.0).abs() < 1e-9);
        assert!((odesa.wind[0].1.speed_mps - 20.0 * KNOT_MPS).abs() < 1e-12);
        assert_eq!(odesa.ship.length_m, 183.0);
        let calm = Scenario::load(&dir.join("calm.yaml")).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(calm.current[0].1.drift_mps, 0.0);
        assert_eq!(calm.wind[0].1.speed_mps, 0.0);
        assert!(calm.waves.is_none(), "no waves unless asked for");
        let waves = Scenario::load(&repo().join("tests/scenarios/waves.yaml")).unwrap_or_else(|e| panic!("{e}"));
        let w = waves.waves.expect("waves");
        assert!((w.rms_rad.to_degrees() - 1.5).abs() < 1e-12 && w.peak_period_s == 8.0);
    }

    #[test]
    fn errors_name_the_file_and_the_key() {
        let base = "ship: mariner\nstart: {lat_deg: 46, lon_deg: 31, speed_kn: 0}\n";
        let start = "{lat_deg: 46.01, lon_deg: 31.01, course_deg: 90, speed_kn: 10}";
        let enc = "{tcpa_s: 600, cpa_m: 500, cpa_side: port, course_deg: 90, speed_kn: 10}";
        let cases = [
            ("shipp: mariner\n", "shipp"),
            ("ship: titanic\nstart: {lat_deg: 46, lon_deg: 31}\n", "ship"),
            (&format!("{base}current: {{set_deg: 400, drift_kn: 1}}\n"), "current.set_deg"),
            (&format!("{base}waves: {{yaw_rms_deg: 1, period_s: 1}}\n"), "waves.period_s"),
            (&format!("{base}waves: {{yaw_rms_deg: -1, period_s: 8}}\n"), "waves.yaw_rms_deg"),
            (&format!("{base}waves: {{yaw_rms_deg: 1, period_s: 8, damping: 0}}\n"), "waves.damping"),
            (&format!("{base}waves: {{yaw_amplitude_deg: 1, period_s: 8}}\n"), "waves"),
            (
                &format!(
                    "{base}wind: {{from_deg: 10, speed_kn: 5, changes: [{{at_s: 5, from_deg: 1, speed_kn: -1}}]}}\n"
                ),
                "wind.changes[0].speed_kn",
            ),
            (
                &format!(
                    "{base}current: {{set_deg: 1, drift_kn: 1, changes: [{{at_s: 5, set_deg: 1, drift_kn: 1}}, {{at_s: 4, set_deg: 1, drift_kn: 1}}]}}\n"
                ),
                "current.changes[1].at_s",
            ),
            (&format!("{base}faults: [{{at_s: 1, duration_s: 2, kind: position_jump}}]\n"), "faults[0].jump_m"),
            (&format!("{base}faults: [{{at_s: 1, duration_s: 2, kind: silent, sensor: radar}}]\n"), "faults[0].sensor"),
            (&format!("{base}faults: [{{at_s: 1, duration_s: 0, kind: gnss_dropout}}]\n"), "faults[0].duration_s"),
            (
                &format!("{base}faults: [{{at_s: 1, duration_s: 1, kind: gnss_dropout, jump_m: 3}}]\n"),
                "faults[0].jump_m",
            ),
            (&format!("{base}noise: {{heading_deg: -1}}\n"), "noise.heading_deg"),
            (&format!("{base}noise: {{heading_rad: 0.1}}\n"), "noise"),
            (&format!("{base}rates_hz: {{gga: 100}}\n"), "rates_hz.gga"),
            (&format!("{base}output: tcp://x:1\n"), "output"),
            (&format!("{base}start_utc: 2025-02-30T00:00:00Z\n"), "start_utc"),
            (&format!("{base}draught_m: 9\n"), "draught_m"),
            ("ship: mariner\n", "start.lat_deg"),
            ("ship_file: nowhere.yaml\nship: mariner\n", "ship"),
            ("ship_file: nowhere.yaml\ndraught_m: 9\n", "ship_file"),
            // The sounder and the chart.
            (&format!("{base}depth: {{offset_m: 1}}\n"), "depth.default_m"),
            (&format!("{base}depth: {{below_transducer_m: 20, default_m: 30}}\n"), "depth.default_m"),
            (&format!("{base}depth: {{default_m: 30}}\n"), "depth.transducer_depth_m"),
            (&format!("{base}depth: {{below_transducer_m: 20, transducer_depth_m: 5}}\n"), "depth.transducer_depth_m"),
            (
                &format!(
                    "{base}depth: {{default_m: 30, transducer_depth_m: 5, shoals: [{{lat_deg: 46, lon_deg: 31, radius_m: 100, depth_m: 35}}]}}\n"
                ),
                "depth.shoals[0].depth_m",
            ),
            (
                &format!(
                    "{base}depth: {{default_m: 30, transducer_depth_m: 5, shoals: [{{lat_deg: 46, lon_deg: 31, radius_m: -1, depth_m: 5}}]}}\n"
                ),
                "depth.shoals[0].radius_m",
            ),
            (&format!("{base}noise: {{depth_false_echo_m: -0.5}}\n"), "noise.depth_false_echo_m"),
            (
                &format!("{base}noise: {{depth_false_echo_m: 0.5, depth_false_echo_every_min: 0}}\n"),
                "noise.depth_false_echo_every_min",
            ),
            (&format!("{base}faults: [{{at_s: 1, duration_s: 2, kind: bottom_lost}}]\n"), "faults[0].kind"),
            // Targets.
            (&format!("{base}targets: [{{mmsi: 27210000, name: A, start: {start}}}]\n"), "targets[0].mmsi"),
            (&format!("{base}targets: [{{mmsi: 2721000001, name: A, start: {start}}}]\n"), "targets[0].mmsi"),
            (&format!("{base}targets: [{{mmsi: 272100001, name: Dnipro, start: {start}}}]\n"), "targets[0].name"),
            (
                &format!("{base}targets: [{{mmsi: 272100001, name: 'A VERY LONG NAME OF A SHIP', start: {start}}}]\n"),
                "targets[0].name",
            ),
            (
                &format!("{base}targets: [{{mmsi: 272100001, name: A, call_sign: TOOLONG1, start: {start}}}]\n"),
                "targets[0].call_sign",
            ),
            (&format!("{base}targets: [{{mmsi: 272100001, name: A, class: C, start: {start}}}]\n"), "targets[0].class"),
            (
                &format!("{base}targets: [{{mmsi: 272100001, name: A, ship_type: 120, start: {start}}}]\n"),
                "targets[0].ship_type",
            ),
            (
                &format!(
                    "{base}targets: [{{mmsi: 272100001, name: A, start: {start}, dimensions: {{to_bow_m: 600, to_stern_m: 1, to_port_m: 1, to_starboard_m: 1}}}}]\n"
                ),
                "targets[0].dimensions.to_bow_m",
            ),
            (
                &format!(
                    "{base}targets: [{{mmsi: 272100001, name: A, start: {start}, dimensions: {{to_bow_m: 6, to_stern_m: 1, to_port_m: 64, to_starboard_m: 1}}}}]\n"
                ),
                "targets[0].dimensions.to_port_m",
            ),
            (&format!("{base}targets: [{{mmsi: 272100001, name: A}}]\n"), "targets[0].start"),
            (
                &format!("{base}targets: [{{mmsi: 272100001, name: A, start: {start}, encounter: {enc}}}]\n"),
                "targets[0].encounter",
            ),
            (
                &format!(
                    "{base}targets: [{{mmsi: 272100001, name: A, encounter: {{tcpa_s: 600, cpa_m: 500, course_deg: 90, speed_kn: 10}}}}]\n"
                ),
                "targets[0].encounter.cpa_side",
            ),
            (
                &format!(
                    "{base}targets: [{{mmsi: 272100001, name: A, encounter: {{tcpa_s: 600, cpa_m: 500, cpa_side: aft, course_deg: 90, speed_kn: 10}}}}]\n"
                ),
                "targets[0].encounter.cpa_side",
            ),
            // The own ship starts at 0 kn on 000: a target stopped too has no relative motion.
            (
                &format!(
                    "{base}targets: [{{mmsi: 272100001, name: A, encounter: {{tcpa_s: 600, cpa_m: 500, cpa_side: port, course_deg: 90, speed_kn: 0}}}}]\n"
                ),
                "targets[0].encounter",
            ),
            (
                &format!("{base}targets: [{{mmsi: 272100001, name: A, start: {start}, changes: [{{at_s: 10}}]}}]\n"),
                "targets[0].changes[0].course_deg",
            ),
            (
                &format!(
                    "{base}targets: [{{mmsi: 272100001, name: A, start: {start}, changes: [{{at_s: 10, speed_kn: 5}}, {{at_s: 10, speed_kn: 6}}]}}]\n"
                ),
                "targets[0].changes[1].at_s",
            ),
            (
                &format!("{base}targets: [{{mmsi: 272100001, name: A, start: {start}, turn_rate_deg_min: 0}}]\n"),
                "targets[0].turn_rate_deg_min",
            ),
            (
                &format!("{base}targets: [{{mmsi: 272100001, name: A, start: {start}, silent_from_s: -1}}]\n"),
                "targets[0].silent_from_s",
            ),
            (
                &format!(
                    "{base}targets: [{{mmsi: 272100001, name: A, start: {start}}}, {{mmsi: 272100001, name: B, start: {start}}}]\n"
                ),
                "targets[1].mmsi",
            ),
            (&format!("{base}targets: [{{mmsi: 272100001, name: A, start: {start}, colour: red}}]\n"), "targets[0]"),
            (&format!("{base}faults: [{{at_s: 1, duration_s: 2, kind: silent, sensor: radar}}]\n"), "faults[0].sensor"),
        ];
        for (text, key) in cases {
            let e = load(text).err().unwrap_or_else(|| panic!("accepted: {text}"));
            assert_eq!(e.file, "/tmp/test-scenario.yaml");
            assert!(e.key.starts_with(key), "{text}: key {:?}, expected {key}: {e}", e.key);
            assert!(e.to_string().starts_with("/tmp/test-scenario.yaml: "), "{e}");
        }
    }

    #[test]
    fn a_target_resolves_to_si_and_the_old_depth_form_still_works() {
        let text = "ship: mariner\nstart: {lat_deg: 46.3, lon_deg: 30.9, heading_deg: 0, speed_kn: 12}\n\
                    depth: {below_transducer_m: 18.5, offset_m: -1.5}\n\
                    targets: [{mmsi: 272100001, name: 'SEA FOX', call_sign: SF12, class: B, ship_type: 37,\n\
                    dimensions: {to_bow_m: 8, to_stern_m: 4, to_port_m: 2, to_starboard_m: 3},\n\
                    start: {lat_deg: 46.31, lon_deg: 30.91, course_deg: 45, speed_kn: 6},\n\
                    changes: [{at_s: 60, course_deg: 90}, {at_s: 120, speed_kn: 8}], turn_rate_deg_min: 60,\n\
                    speed_change_kn_min: 2, silent_from_s: 600},\n\
                    {mmsi: 272100002, name: X, encounter: {tcpa_s: 600, cpa_m: 0, course_deg: 270, speed_kn: 10}}]\n";
        let s = load(text).unwrap_or_else(|e| panic!("{e}"));
        let d = s.sounder.unwrap_or_else(|| panic!("a sounder"));
        assert_eq!((d.bottom, d.offset_m, d.false_echo), (Bottom::BelowTransducer(18.5), -1.5, None));
        let t = &s.targets[0];
        assert_eq!(
            (t.mmsi, t.name.as_str(), t.call_sign.as_str(), t.class, t.ship_type),
            (272_100_001, "SEA FOX", "SF12", AisClass::B, 37)
        );
        assert_eq!(t.dimensions, Dimensions { to_bow_m: 8, to_stern_m: 4, to_port_m: 2, to_starboard_m: 3 });
        assert!(
            (t.start.course_rad.to_degrees() - 45.0).abs() < 1e-12
                && (t.start.speed_mps - 6.0 * KNOT_MPS).abs() < 1e-12
        );
        assert!((t.turn_rate_radps.to_degrees() - 1.0).abs() < 1e-12, "60°/min = 1°/s");
        assert!((t.speed_change_mps2 - 2.0 * KNOT_MPS / 60.0).abs() < 1e-15);
        assert_eq!(t.changes.len(), 2);
        assert_eq!(t.changes[1].speed_mps, Some(8.0 * KNOT_MPS));
        assert_eq!(t.silent_from_s, Some(600.0));
        // Defaults: class A, cargo, no call sign, no dimensions, 30°/min, 1 kn/min; a collision course needs no side.
        let x = &s.targets[1];
        assert_eq!(
            (x.class, x.ship_type, x.call_sign.as_str(), x.dimensions),
            (AisClass::A, 70, "", Dimensions::default())
        );
        assert!((x.turn_rate_radps.to_degrees() * 60.0 - 30.0).abs() < 1e-12);
        assert_eq!(x.encounter.map(|e| (e.cpa_m, e.side)), Some((0.0, None)));
    }

    #[test]
    fn utc_times_parse_exactly() {
        assert_eq!(parse_utc("1970-01-01T00:00:00Z"), Some(0.0));
        assert_eq!(parse_utc("2024-02-29T12:30:15.25Z"), Some(1_709_209_815.25));
        for bad in ["2024-02-29 12:30:15Z", "2023-02-29T00:00:00Z", "2024-01-01T24:00:00Z", "2024-01-01T00:00:00", ""] {
            assert_eq!(parse_utc(bad), None, "{bad}");
        }
    }

    #[test]
    fn a_planner_ship_file_and_route_resolve_relative_to_the_scenario() {
        let dir = repo().join("launch-scripts/scenarios");
        let text = "ship_file: ../../nodes/planner/engine/ships/example_container_2100teu.yaml\ndraught_m: 10\n\
                    route_file: ../params/default/routes/odesa-gulf.csv\n";
        let s = Scenario::from_yaml(text, &dir.join("x.yaml")).unwrap_or_else(|e| panic!("{e}"));
        // Speed from the route's first leg (12 kn), heading its course.
        assert!((s.start.surge_mps - 12.0 * KNOT_MPS).abs() < 1e-9);
        assert!((s.ship.reference_speed_mps - 12.0 * KNOT_MPS).abs() < 1e-9);
        let e = Scenario::from_yaml(&text.replace("draught_m: 10", "draught_m: 30"), &dir.join("x.yaml"))
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("draught_m") && e.contains("outside the tables"), "{e}");
    }
}
