//! The engine: state, `step`, pairing, reduction, health.

use crate::buffer::{Inserted, StampedBuffer};
use crate::config::{CgReducerConfig, InvalidConfig};
use nalgebra::Vector3;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::diagnostic_msgs::{DiagnosticStatus, KeyValue};
use usv_msgs::sensor_msgs::NavSatFix;
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{CgState, GnssVelocity, Heading, HullPoint};
use usv_navmath::GeoPoint;
use usv_navmath::angle::{interpolate_angle, wrap_2pi, wrap_pi};
use usv_navmath::frames::{course_speed_from_ne, lever_arm_ned, ne_from_course_speed};
use usv_navmath::geodetic::offset_ned;

/// `header.frame_id` of both outputs.
pub const CG_FRAME_ID: &str = "cg";

/// Shortest history kept of headings and velocities \[s\]; at least twice the
/// age limit, so that a fix can always find its bracketing pair.
pub const MIN_HISTORY_S: f64 = 5.0;

/// Most samples kept per buffer, whatever their stamps: a burst of
/// distinct stamps cannot grow memory without bound.
pub const MAX_BUFFERED_SAMPLES: usize = 4096;

/// Rates of turn above this \[rad/s\] (57°/s) are not a ship's: such a sample's
/// rate is treated as invalid (the heading itself is kept).
pub const MAX_RATE_OF_TURN_RADPS: f64 = 1.0;

/// Velocities above this \[m/s\] (≈ 194 kn) are rejected.
pub const MAX_SPEED_MPS: f64 = 100.0;

/// Fixes beyond this height \[m\] above or below the ellipsoid are rejected
/// (the bridge's own limits are far tighter).
pub const MAX_ABS_ALTITUDE_M: f64 = 1.0e6;

/// A fix or a publication older than this \[s\] makes the health STALE (no
/// fixes arriving) or ERROR (fixes arriving, none published).
pub const LIVENESS_S: f64 = 3.0;

/// One input message.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// An antenna fix (`sensors/gnss/fix`).
    Fix(NavSatFix),
    /// A true heading with rate of turn (`sensors/heading`).
    Heading(Heading),
    /// The antenna's velocity over ground (`sensors/gnss/velocity`).
    Velocity(GnssVelocity),
}

/// One message to publish.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// `nav/cg`.
    Cg(CgState),
    /// `nav/cg/fix`: the CG as a `NavSatFix` for map tools (same status,
    /// covariance with the lever-arm term, frame "cg").
    CgFix(NavSatFix),
}

/// Why a fix produced no output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FixRejection {
    /// Status NO_FIX (or UNKNOWN).
    NoFix,
    /// A NaN or infinite latitude, longitude, altitude or covariance element.
    NonFinite,
    /// |latitude| > 90°, |longitude| > 180° or |altitude| > 1000 km.
    OutOfRange,
    /// No heading within `max_heading_age_s` of the fix's stamp.
    NoFreshHeading,
}

impl FixRejection {
    /// The key used in counters and diagnostics.
    pub fn as_str(self) -> &'static str {
        match self {
            FixRejection::NoFix => "no_fix",
            FixRejection::NonFinite => "non_finite",
            FixRejection::OutOfRange => "out_of_range",
            FixRejection::NoFreshHeading => "no_fresh_heading",
        }
    }
}

/// Counters since start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counters {
    pub fixes_in: u64,
    /// Fixes reduced and published (one `Cg` and one `CgFix` each).
    pub published: u64,
    pub rejected_no_fix: u64,
    pub rejected_non_finite: u64,
    pub rejected_out_of_range: u64,
    pub dropped_no_fresh_heading: u64,
    /// Published with `velocity_valid = false` (no velocity within its age).
    pub published_without_velocity: u64,
    /// Published with a velocity but no valid rate of turn: the velocity is
    /// the antenna's, uncorrected for the lever arm's rotation.
    pub published_without_rate_of_turn: u64,
    pub headings_in: u64,
    /// Non-finite heading.
    pub headings_rejected: u64,
    /// Same stamp as a buffered heading; the newer message replaced it.
    pub headings_duplicate: u64,
    pub velocities_in: u64,
    /// Non-finite or faster than `MAX_SPEED_MPS`.
    pub velocities_rejected: u64,
    pub velocities_duplicate: u64,
}

/// What `/diagnostics` reports about the reducer.
#[derive(Debug, Clone, PartialEq)]
pub struct Health {
    pub counters: Counters,
    /// `now` − stamp of the newest heading \[s\]; `None` before the first.
    pub last_heading_age_s: Option<f64>,
    /// `now` − stamp of the newest velocity \[s\].
    pub last_velocity_age_s: Option<f64>,
    /// `now` − the time the last fix arrived (any outcome) \[s\].
    pub last_fix_age_s: Option<f64>,
    /// `now` − the time of the last publication \[s\].
    pub last_published_age_s: Option<f64>,
    /// The newest heading is within `max_heading_age_s` of `now`.
    pub heading_fresh: bool,
    /// Why the last fix that produced no output did not.
    pub last_rejection: Option<FixRejection>,
    /// The last publication had a velocity / a valid rate of turn.
    pub last_had_velocity: bool,
    pub last_had_rate_of_turn: bool,
}

impl Health {
    /// Diagnostic level: STALE when no fix arrived within `LIVENESS_S`, ERROR
    /// when fixes arrive but none was published within it, WARN when the last
    /// publication lacked velocity or rate of turn or the heading is stale,
    /// else OK.
    pub fn level(&self) -> u8 {
        let recent = |age: Option<f64>| age.is_some_and(|a| a <= LIVENESS_S);
        if !recent(self.last_fix_age_s) {
            DiagnosticStatus::STALE
        } else if !recent(self.last_published_age_s) {
            DiagnosticStatus::ERROR
        } else if !self.heading_fresh || !self.last_had_velocity || !self.last_had_rate_of_turn {
            DiagnosticStatus::WARN
        } else {
            DiagnosticStatus::OK
        }
    }

    /// One line for people.
    pub fn message(&self) -> String {
        match self.level() {
            DiagnosticStatus::STALE => "no antenna fixes".to_owned(),
            DiagnosticStatus::ERROR => format!(
                "fixes arriving but none reduced (last: {})",
                self.last_rejection.map_or("unknown", FixRejection::as_str)
            ),
            DiagnosticStatus::WARN if !self.heading_fresh => "heading stale".to_owned(),
            DiagnosticStatus::WARN if !self.last_had_velocity => "no fresh antenna velocity".to_owned(),
            DiagnosticStatus::WARN => "no rate of turn: CG velocity not corrected for the lever arm".to_owned(),
            _ => "ok".to_owned(),
        }
    }

    /// Counters and ages as diagnostic key–values (ages empty when unknown).
    pub fn key_values(&self) -> Vec<KeyValue> {
        let c = &self.counters;
        let age = |a: Option<f64>| a.map_or(String::new(), |a| format!("{a:.3}"));
        vec![
            KeyValue::new("fixes_in", c.fixes_in),
            KeyValue::new("published", c.published),
            KeyValue::new("rejected_no_fix", c.rejected_no_fix),
            KeyValue::new("rejected_non_finite", c.rejected_non_finite),
            KeyValue::new("rejected_out_of_range", c.rejected_out_of_range),
            KeyValue::new("dropped_no_fresh_heading", c.dropped_no_fresh_heading),
            KeyValue::new("published_without_velocity", c.published_without_velocity),
            KeyValue::new("published_without_rate_of_turn", c.published_without_rate_of_turn),
            KeyValue::new("headings_in", c.headings_in),
            KeyValue::new("headings_rejected", c.headings_rejected),
            KeyValue::new("headings_duplicate", c.headings_duplicate),
            KeyValue::new("velocities_in", c.velocities_in),
            KeyValue::new("velocities_rejected", c.velocities_rejected),
            KeyValue::new("velocities_duplicate", c.velocities_duplicate),
            KeyValue::new("last_heading_age_s", age(self.last_heading_age_s)),
            KeyValue::new("last_velocity_age_s", age(self.last_velocity_age_s)),
            KeyValue::new("last_fix_age_s", age(self.last_fix_age_s)),
            KeyValue::new("last_published_age_s", age(self.last_published_age_s)),
            KeyValue::new("last_rejection", self.last_rejection.map_or("", FixRejection::as_str)),
        ]
    }

    pub fn to_diagnostic_status(&self, name: &str, hardware_id: &str) -> DiagnosticStatus {
        DiagnosticStatus {
            level: self.level(),
            name: name.to_owned(),
            message: self.message(),
            hardware_id: hardware_id.to_owned(),
            values: self.key_values(),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct HeadingSample {
    heading_rad: f64,
    rate_of_turn_radps: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct VelocitySample {
    north_mps: f64,
    east_mps: f64,
}

/// The heading paired with a fix.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PairedHeading {
    heading_rad: f64,
    /// |fix time − nearest sample time| \[s\].
    age_s: f64,
    rate_of_turn_radps: Option<f64>,
}

fn secs_to_ns(s: f64) -> i64 {
    // Config ages are validated to (0, 60] s, far inside i64 nanoseconds.
    (s * 1e9).round() as i64
}

fn ns_to_secs(ns: i64) -> f64 {
    ns as f64 * 1e-9
}

/// The reducer.
#[derive(Debug, Clone)]
pub struct CgReducer {
    config: CgReducerConfig,
    antenna_body: Vector3<f64>,
    history_ns: i64,
    headings: StampedBuffer<HeadingSample>,
    velocities: StampedBuffer<VelocitySample>,
    seq: u32,
    counters: Counters,
    last_fix_received_ns: Option<i64>,
    last_published_ns: Option<i64>,
    last_rejection: Option<FixRejection>,
    last_had_velocity: bool,
    last_had_rate_of_turn: bool,
}

impl CgReducer {
    /// A reducer for a validated configuration.
    pub fn new(config: CgReducerConfig) -> Result<CgReducer, InvalidConfig> {
        config.validate()?;
        let history_s = MIN_HISTORY_S.max(2.0 * config.max_heading_age_s).max(2.0 * config.max_velocity_age_s);
        Ok(CgReducer {
            antenna_body: Vector3::from(config.antenna_position_m),
            history_ns: secs_to_ns(history_s),
            config,
            headings: StampedBuffer::new(MAX_BUFFERED_SAMPLES),
            velocities: StampedBuffer::new(MAX_BUFFERED_SAMPLES),
            seq: 0,
            counters: Counters::default(),
            last_fix_received_ns: None,
            last_published_ns: None,
            last_rejection: None,
            last_had_velocity: false,
            last_had_rate_of_turn: false,
        })
    }

    pub fn config(&self) -> &CgReducerConfig {
        &self.config
    }

    /// Takes one input at time `now` (the node's clock, the same clock that
    /// stamps the inputs) and returns what to publish: for an accepted fix a
    /// `Cg` and a `CgFix`, otherwise nothing.
    pub fn step(&mut self, input: Input, now: Time) -> Vec<Output> {
        let now_ns = now.to_nanos();
        let oldest = now_ns.saturating_sub(self.history_ns);
        self.headings.prune_before(oldest);
        self.velocities.prune_before(oldest);
        match input {
            Input::Heading(h) => {
                self.on_heading(&h);
                Vec::new()
            }
            Input::Velocity(v) => {
                self.on_velocity(&v);
                Vec::new()
            }
            Input::Fix(f) => self.on_fix(&f, now_ns),
        }
    }

    /// Counters and ages at `now`.
    pub fn health(&self, now: Time) -> Health {
        let now_ns = now.to_nanos();
        let age = |t: Option<i64>| t.map(|t| ns_to_secs(now_ns.saturating_sub(t)));
        let last_heading_age_s = age(self.headings.newest().map(|s| s.t_ns));
        Health {
            counters: self.counters,
            last_heading_age_s,
            last_velocity_age_s: age(self.velocities.newest().map(|s| s.t_ns)),
            last_fix_age_s: age(self.last_fix_received_ns),
            last_published_age_s: age(self.last_published_ns),
            heading_fresh: last_heading_age_s.is_some_and(|a| a <= self.config.max_heading_age_s),
            last_rejection: self.last_rejection,
            last_had_velocity: self.last_had_velocity,
            last_had_rate_of_turn: self.last_had_rate_of_turn,
        }
    }

    fn on_heading(&mut self, h: &Heading) {
        self.counters.headings_in += 1;
        if !h.heading_rad.is_finite() {
            self.counters.headings_rejected += 1;
            return;
        }
        let rot = h.rate_of_turn_radps;
        let rate_of_turn_radps =
            (h.rate_of_turn_valid && rot.is_finite() && rot.abs() <= MAX_RATE_OF_TURN_RADPS).then_some(rot);
        let sample = HeadingSample { heading_rad: wrap_2pi(h.heading_rad), rate_of_turn_radps };
        if self.headings.insert(h.header.stamp.to_nanos(), sample) == Inserted::ReplacedDuplicate {
            self.counters.headings_duplicate += 1;
        }
    }

    fn on_velocity(&mut self, v: &GnssVelocity) {
        self.counters.velocities_in += 1;
        let (north_mps, east_mps) = if v.velocity_north_mps.is_finite() && v.velocity_east_mps.is_finite() {
            (v.velocity_north_mps, v.velocity_east_mps)
        } else if v.course_over_ground_rad.is_finite() && v.speed_over_ground_mps.is_finite() {
            ne_from_course_speed(v.course_over_ground_rad, v.speed_over_ground_mps)
        } else {
            (f64::NAN, f64::NAN)
        };
        let speed = north_mps.hypot(east_mps);
        if speed.is_nan() || speed > MAX_SPEED_MPS {
            self.counters.velocities_rejected += 1;
            return;
        }
        if self.velocities.insert(v.header.stamp.to_nanos(), VelocitySample { north_mps, east_mps })
            == Inserted::ReplacedDuplicate
        {
            self.counters.velocities_duplicate += 1;
        }
    }

    fn on_fix(&mut self, fix: &NavSatFix, now_ns: i64) -> Vec<Output> {
        self.counters.fixes_in += 1;
        self.last_fix_received_ns = Some(now_ns);
        match self.reduce(fix) {
            Ok((cg, cg_fix)) => {
                self.counters.published += 1;
                self.last_published_ns = Some(now_ns);
                self.seq = self.seq.wrapping_add(1);
                vec![Output::Cg(cg), Output::CgFix(cg_fix)]
            }
            Err(reason) => {
                let c = &mut self.counters;
                match reason {
                    FixRejection::NoFix => c.rejected_no_fix += 1,
                    FixRejection::NonFinite => c.rejected_non_finite += 1,
                    FixRejection::OutOfRange => c.rejected_out_of_range += 1,
                    FixRejection::NoFreshHeading => c.dropped_no_fresh_heading += 1,
                }
                self.last_rejection = Some(reason);
                Vec::new()
            }
        }
    }

    /// The heading at `t_ns`, by the pairing rule of the crate docs.
    fn heading_at(&self, t_ns: i64) -> Option<PairedHeading> {
        let max_ns = secs_to_ns(self.config.max_heading_age_s);
        let (before, after) = self.headings.neighbours(t_ns);
        if let (Some(b), Some(a)) = (before, after) {
            let (db, da) = (t_ns - b.t_ns, a.t_ns - t_ns);
            if db <= max_ns && da <= max_ns {
                let frac = db as f64 / (a.t_ns - b.t_ns) as f64;
                let (bv, av) = (b.value, a.value);
                let nearest = if db <= da { bv } else { av };
                let rate_of_turn_radps = match (bv.rate_of_turn_radps, av.rate_of_turn_radps) {
                    (Some(x), Some(y)) => Some(x + frac * (y - x)),
                    _ => nearest.rate_of_turn_radps,
                };
                return Some(PairedHeading {
                    heading_rad: interpolate_angle(bv.heading_rad, av.heading_rad, frac),
                    age_s: ns_to_secs(db.min(da)),
                    rate_of_turn_radps,
                });
            }
        }
        let s = self.headings.nearest(t_ns)?;
        let dt_ns = t_ns.saturating_sub(s.t_ns);
        if dt_ns.unsigned_abs() > max_ns.unsigned_abs() {
            return None;
        }
        let dt = ns_to_secs(dt_ns);
        let heading_rad = match s.value.rate_of_turn_radps {
            Some(w) => wrap_2pi(s.value.heading_rad + w * dt),
            None => s.value.heading_rad,
        };
        Some(PairedHeading { heading_rad, age_s: dt.abs(), rate_of_turn_radps: s.value.rate_of_turn_radps })
    }

    fn reduce(&mut self, fix: &NavSatFix) -> Result<(CgState, NavSatFix), FixRejection> {
        if !fix.status.has_fix() {
            return Err(FixRejection::NoFix);
        }
        let finite = fix.latitude.is_finite()
            && fix.longitude.is_finite()
            && fix.altitude.is_finite()
            && fix.position_covariance.iter().all(|v| v.is_finite());
        if !finite {
            return Err(FixRejection::NonFinite);
        }
        if fix.latitude.abs() > 90.0 || fix.longitude.abs() > 180.0 || fix.altitude.abs() > MAX_ABS_ALTITUDE_M {
            return Err(FixRejection::OutOfRange);
        }
        let t_ns = fix.header.stamp.to_nanos();
        let paired = self.heading_at(t_ns).ok_or(FixRejection::NoFreshHeading)?;
        let heading = paired.heading_rad;
        let ell = self.config.ellipsoid;

        let antenna = GeoPoint::from_degrees(fix.latitude, fix.longitude, fix.altitude);
        // The antenna relative to the CG, in NED at this heading.
        let antenna_ned = lever_arm_ned(heading, &self.antenna_body);
        let cg = offset_ned(&ell, &antenna, &(-antenna_ned));

        let hull_points = self
            .config
            .hull_points
            .iter()
            .map(|p| {
                let body = Vector3::from(p.position_m);
                let at = offset_ned(&ell, &cg, &lever_arm_ned(heading, &body));
                HullPoint {
                    name: p.name.clone(),
                    offset_body_m: p.position_m,
                    latitude_rad: at.lat_rad,
                    longitude_rad: at.lon_rad,
                    altitude_m: at.alt_m,
                }
            })
            .collect();

        let max_vel_ns = secs_to_ns(self.config.max_velocity_age_s);
        let velocity = self
            .velocities
            .nearest(t_ns)
            .filter(|s| t_ns.saturating_sub(s.t_ns).unsigned_abs() <= max_vel_ns.unsigned_abs());
        let (cog, sog, drift, velocity_valid) = match velocity {
            Some(v) => {
                let (mut vn, mut ve) = (v.value.north_mps, v.value.east_mps);
                // v_ant = v_cg + ω × r_ant with ω = (0, 0, rot) in NED, so
                // v_cg = v_ant − (−rot·r_e, rot·r_n, 0).
                if let Some(w) = paired.rate_of_turn_radps {
                    vn += w * antenna_ned.y;
                    ve -= w * antenna_ned.x;
                } else {
                    self.counters.published_without_rate_of_turn += 1;
                }
                let (cog, sog) = course_speed_from_ne(vn, ve);
                (cog, sog, wrap_pi(cog - heading), true)
            }
            None => {
                self.counters.published_without_velocity += 1;
                (0.0, 0.0, 0.0, false)
            }
        };
        self.last_had_velocity = velocity_valid;
        self.last_had_rate_of_turn = paired.rate_of_turn_radps.is_some();

        let (covariance, covariance_type) = propagate_covariance(
            &fix.position_covariance,
            fix.position_covariance_type,
            &(-antenna_ned),
            self.config.heading_sigma_rad,
        );
        let header = Header::new(fix.header.stamp, CG_FRAME_ID);
        let state = CgState {
            header: header.clone(),
            seq: self.seq,
            latitude_rad: cg.lat_rad,
            longitude_rad: cg.lon_rad,
            altitude_m: cg.alt_m,
            position_covariance: covariance,
            position_covariance_type: covariance_type,
            fix_status: fix.status.status,
            heading_rad: heading,
            heading_age_s: paired.age_s,
            rate_of_turn_radps: paired.rate_of_turn_radps.unwrap_or(0.0),
            rate_of_turn_valid: paired.rate_of_turn_radps.is_some(),
            course_over_ground_rad: cog,
            speed_over_ground_mps: sog,
            velocity_valid,
            drift_angle_rad: drift,
            hull_points,
        };
        let cg_fix = NavSatFix {
            header,
            status: fix.status,
            latitude: cg.lat_rad.to_degrees(),
            longitude: cg.lon_rad.to_degrees(),
            altitude: cg.alt_m,
            position_covariance: covariance,
            position_covariance_type: covariance_type,
        };
        Ok((state, cg_fix))
    }
}

/// The CG's covariance \[m², ENU, row-major\]: the antenna's plus σ_h²·j·jᵀ,
/// where j = ∂p_cg/∂heading = (l_n, −l_e, 0) in ENU for the lever arm
/// l = CG − antenna in NED (turning the ship swings the CG about the antenna).
/// An unknown covariance stays unknown; a diagonal one becomes a full one
/// when the term has off-diagonal elements. Type codes outside the four of
/// `NavSatFix` are taken as unknown.
fn propagate_covariance(
    cov: &[f64; 9],
    cov_type: u8,
    cg_from_antenna_ned: &Vector3<f64>,
    sigma_rad: f64,
) -> ([f64; 9], u8) {
    match cov_type {
        NavSatFix::COVARIANCE_TYPE_APPROXIMATED
        | NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN
        | NavSatFix::COVARIANCE_TYPE_KNOWN => {}
        _ => return (*cov, NavSatFix::COVARIANCE_TYPE_UNKNOWN),
    }
    let j = [cg_from_antenna_ned.x, -cg_from_antenna_ned.y, 0.0];
    let s2 = sigma_rad * sigma_rad;
    let mut out = *cov;
    for r in 0..3 {
        for c in 0..3 {
            out[3 * r + c] += s2 * j[r] * j[c];
        }
    }
    let new_type = if cov_type == NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN && s2 * j[0] * j[1] != 0.0 {
        NavSatFix::COVARIANCE_TYPE_KNOWN
    } else {
        cov_type
    };
    (out, new_type)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn covariance_term_is_across_the_arm() {
        // CG 60 m north of the antenna: a heading error moves it east–west.
        let (c, t) = propagate_covariance(
            &[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 4.0],
            NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN,
            &Vector3::new(60.0, 0.0, 0.0),
            0.01,
        );
        assert_eq!(t, NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN);
        assert!((c[0] - (1.0 + 0.36)).abs() < 1e-12, "east variance {}", c[0]);
        assert_eq!(c[4], 1.0);
        assert_eq!(c[8], 4.0);
        // Diagonal arm: the term correlates east and north.
        let (c, t) = propagate_covariance(
            &[0.0; 9],
            NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN,
            &Vector3::new(3.0, 4.0, 0.0),
            0.1,
        );
        assert_eq!(t, NavSatFix::COVARIANCE_TYPE_KNOWN);
        assert!(
            (c[0] - 0.09).abs() < 1e-12 && (c[4] - 0.16).abs() < 1e-12 && (c[1] + 0.12).abs() < 1e-12 && c[1] == c[3]
        );
        let (c, t) =
            propagate_covariance(&[7.0; 9], NavSatFix::COVARIANCE_TYPE_UNKNOWN, &Vector3::new(3.0, 4.0, 0.0), 0.1);
        assert_eq!((c, t), ([7.0; 9], NavSatFix::COVARIANCE_TYPE_UNKNOWN));
        let (_, t) = propagate_covariance(&[0.0; 9], 9, &Vector3::new(3.0, 4.0, 0.0), 0.1);
        assert_eq!(t, NavSatFix::COVARIANCE_TYPE_UNKNOWN);
    }
}
