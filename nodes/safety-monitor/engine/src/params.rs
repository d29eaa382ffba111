//! Parameters of the safety monitor. SI units throughout: metres, seconds,
//! metres per second, radians. Every field says its unit, its range and where
//! its default comes from; [`Params::validate`] checks every range.

use serde::{Deserialize, Serialize};
use usv_navmath::units::KNOT_MPS;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// Depth under the keel and grounding.
    pub depth: DepthParams,
    /// GNSS position integrity (radial error).
    pub position: PositionParams,
    /// The dead-reckoning position that the GNSS is checked against.
    pub dead_reckoning: DeadReckoningParams,
    /// The strip the hull sweeps, against the channel edges.
    pub swept_path: SweptPathParams,
    /// An active condition is sent again this often, so that the alert list
    /// can tell a silent source from a cleared one (as vessel-link and the
    /// traffic monitor) \[s\], [1, 60]. Default 5 s (the alert list's
    /// `condition_timeout_s` is 15 s).
    pub condition_refresh_s: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            depth: DepthParams::default(),
            position: PositionParams::default(),
            dead_reckoning: DeadReckoningParams::default(),
            swept_path: SweptPathParams::default(),
            condition_refresh_s: 5.0,
        }
    }
}

/// Depth under the keel from the echo sounder (`sensors/depth`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DepthParams {
    /// The safety depth: the least depth of water under the keel (the
    /// under-keel clearance) the ship may have \[m\], [0, 100]. Default 2 m,
    /// a common under-keel-clearance policy figure for a ship of 10 m draught
    /// in sheltered water (about 20 % of the draught); set it from the
    /// company's UKC policy for the area. (An RTZ leg's `safetyDepth` is
    /// below the surface; the plan on the wire does not carry it, see the
    /// README.)
    pub safety_depth_m: f64,
    /// Shallow water clears when the filtered depth under the keel is at
    /// least the safety depth + this \[m\], [0, 10]. Default 0.5 m: five
    /// steps of the 0.1 m DPT resolution, above the jitter of a sounder over
    /// a flat bottom.
    pub shallow_hysteresis_m: f64,
    /// Depth of the transducer below the waterline \[m\], [0, 30]; with
    /// `draught_m` it gives the depth under the keel when the sounder's
    /// sample has none (`below_keel_valid = false`). None: not known (the
    /// sensor bridge's `depth.transducer_depth_m` is the same figure).
    pub transducer_depth_m: Option<f64>,
    /// Draught \[m\], (0, 30]. None: the plan's (`Trajectory.draught_m`)
    /// when one is in force.
    pub draught_m: Option<f64>,
    /// The shallow-water test is made on the median of the last this many
    /// accepted soundings (no older than `depth_timeout_s`) \[count\], odd,
    /// [1, 15]. Default 5: a single spike (fish, wake, aeration) or even two
    /// in a row cannot raise it; at a sounder's 1–2 Hz it delays a real
    /// shoal by 1.5–3 s.
    pub median_samples: usize,
    /// The echo sounder is stale when no sounding has been accepted for this
    /// long \[s\], [1, 600]. Default 10 s: five to ten missed DPT (1–2 Hz).
    pub depth_timeout_s: f64,
    /// Soundings of the last this many seconds are fitted for the trend
    /// \[s\], [10, 600]. Default 60 s: 300 m of bottom at 10 kn.
    pub trend_window_s: f64,
    /// The trend warns when the fitted line reaches the safety depth within
    /// this time from now \[s\], (0, 3600]. Default 120 s: the time a ship
    /// of 200 m needs to stop or turn away at 10 kn is of that order.
    pub trend_horizon_s: f64,
    /// The trend warning clears when the time to the safety depth exceeds
    /// the horizon by this \[s\], [0, 600]. Default 20 s.
    pub trend_hysteresis_s: f64,
    /// At least this many inliers for a trend \[count\], [3, 1000]. Default 10.
    pub trend_min_samples: usize,
    /// ... spanning at least this long \[s\], (0, trend_window_s]. Default 15 s.
    pub trend_min_span_s: f64,
    /// Soundings off the robust line by more than this many robust standard
    /// deviations (1.4826 × the median absolute residual) are outliers and
    /// left out of the least-squares fit \[-\], [2, 10]. Default 3.5 (Iglewicz
    /// and Hoaglin's modified z-score limit).
    pub outlier_threshold: f64,
    /// The robust standard deviation is at least this \[m\], (0, 10]: a
    /// smooth series must not make every sample an outlier. Default 0.1 m,
    /// the DPT resolution.
    pub depth_noise_floor_m: f64,
    /// Deeper soundings are not an echo sounder's \[m\], (0, 12 000].
    /// Default 11 000 m (the Challenger Deep).
    pub max_depth_m: f64,
}

impl Default for DepthParams {
    fn default() -> Self {
        DepthParams {
            safety_depth_m: 2.0,
            shallow_hysteresis_m: 0.5,
            transducer_depth_m: None,
            draught_m: None,
            median_samples: 5,
            depth_timeout_s: 10.0,
            trend_window_s: 60.0,
            trend_horizon_s: 120.0,
            trend_hysteresis_s: 20.0,
            trend_min_samples: 10,
            trend_min_span_s: 15.0,
            outlier_threshold: 3.5,
            depth_noise_floor_m: 0.1,
            max_depth_m: 11_000.0,
        }
    }
}

/// Integrity of the GNSS position (`sensors/gnss/fix` or `nav/cg/fix`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PositionParams {
    /// Alarm when the 95 % horizontal radial error exceeds this \[m\],
    /// (0, 10 000]. Default 10 m: IMO A.1046(27)'s accuracy for harbour
    /// entrances, harbour approaches and coastal waters (100 m in ocean
    /// waters).
    pub radial_error_limit_m: f64,
    /// The alarm clears when the radial error is back at or below the limit
    /// − this \[m\], [0, limit). Default 1 m.
    pub radial_error_hysteresis_m: f64,
    /// No usable fix for this long raises the integrity alarm \[s\],
    /// [0.5, 60]. Default 5 s (the deviation alarm's `position_stale_s`).
    pub fix_timeout_s: f64,
}

impl Default for PositionParams {
    fn default() -> Self {
        PositionParams { radial_error_limit_m: 10.0, radial_error_hysteresis_m: 1.0, fix_timeout_s: 5.0 }
    }
}

/// Dead reckoning from the log and the gyro, the second position source of
/// IMO MSC.74(69) Annex 2 (track control: the position is to be checked
/// against an independent source).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DeadReckoningParams {
    /// Where the fixes given to the engine are, relative to the CG, in the
    /// body frame (x forward, y starboard, z down) \[m\], each within ±500 m.
    /// Default 0: the fixes are the CG's (`nav/cg/fix`); the GNSS antenna's
    /// lever arm when they are `sensors/gnss/fix`.
    pub fix_point_body_m: [f64; 3],
    /// The log's factor K_L (true speed through the water = K_L × log
    /// speed), as the drift estimator's `log_factor` \[-\], [0.5, 1.5].
    /// Default 1.
    pub log_factor: f64,
    /// Speed error of the log as a fraction of the speed \[-\], [0, 0.5] ...
    pub log_error_fraction: f64,
    /// ... or at least this \[m/s\], [0, 5]. Defaults 2 % and 0.2 kn, the
    /// limits of IMO MSC.96(72) (speed and distance measuring equipment,
    /// 5.3.1: 2 % of the speed or 0.2 kn, whichever is greater).
    pub log_error_min_mps: f64,
    /// Heading error \[rad\], [0, 10°]. Default 1°: IMO A.424(XI) allows a
    /// gyro a settle-point error of 0.75° × sec φ (1.06° at 45°); a GNSS
    /// compass is better than 0.2°.
    pub heading_error_rad: f64,
    /// Add the current of `nav/drift` (`CurrentEstimate`) to the velocity
    /// through the water.
    pub use_current_estimate: bool,
    /// The current estimate is used when no older than this \[s\], [1, 120].
    /// Default 10 s (the estimator publishes once a second).
    pub current_timeout_s: f64,
    /// The speed of the current the dead reckoning does not know of, when it
    /// has no current estimate \[m/s\], [0, 5]. Default 1 m/s (about 2 kn).
    pub unknown_current_mps: f64,
    /// The limit at the restart: the 95 % radius of the fix restarted from
    /// and of the fix compared are added to this \[m\], [0, 1000]. Default
    /// 20 m: CG reduction, latency (0.5 s at 20 kn is 5 m) and the log's
    /// lever arm in turns.
    pub base_m: f64,
    /// The dead reckoning is restarted from a usable fix that agrees once it
    /// has run this long \[s\], [10, 3600]. Default 300 s: at 12 kn with the
    /// default errors the limit is then about 130 m, under the 200 m jump
    /// it must catch.
    pub restart_interval_s: f64,
    /// The dead reckoning stops (and restarts from the next usable fix)
    /// when the heading or the log has been silent for this long \[s\],
    /// [0.5, 60]. Default 5 s.
    pub input_timeout_s: f64,
    /// The disagreement alarm clears when the distance is back below the
    /// limit − this \[m\], [0, 1000]. Default 10 m.
    pub hysteresis_m: f64,
}

impl Default for DeadReckoningParams {
    fn default() -> Self {
        DeadReckoningParams {
            fix_point_body_m: [0.0; 3],
            log_factor: 1.0,
            log_error_fraction: 0.02,
            log_error_min_mps: 0.2 * KNOT_MPS,
            heading_error_rad: 1f64.to_radians(),
            use_current_estimate: true,
            current_timeout_s: 10.0,
            unknown_current_mps: 1.0,
            base_m: 20.0,
            restart_interval_s: 300.0,
            input_timeout_s: 5.0,
            hysteresis_m: 10.0,
        }
    }
}

/// The strip the hull sweeps and its margin to the channel edges (seed 004:
/// the channel width B_k and the least distance d_min from the ship's side
/// to the edge).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SweptPathParams {
    /// d_min: warn when the margin between the swept strip and the channel
    /// edge on either side is below this \[m\], [0, 1000]. Default 10 m, a
    /// third of the example ship's beam, the order of the bank clearances
    /// of channel design guides (a fraction of the beam to about one beam).
    pub min_edge_distance_m: f64,
    /// The warning clears when both margins are at least d_min + this \[m\],
    /// [0, 100]. Default 5 m.
    pub hysteresis_m: f64,
    /// The hull, when `nav/cg` brings no hull points (and its beam always:
    /// see [`HullParams`]).
    pub hull: HullParams,
    /// The next turn of the plan is predicted when its wheel-over point is
    /// no more than this ahead in plan time of the point abeam the ship
    /// \[s\], [0, 7200]. Default 600 s (10 min).
    pub turn_lookahead_s: f64,
    /// Plan points within ± this of the present plan time are searched for
    /// the track abeam the CG \[s\], > 0. Default 600 s (the deviation
    /// alarm's `track_search_window_s`).
    pub track_search_window_s: f64,
    /// The planned arc of the next turn is evaluated at its plan points and
    /// between them at most this far apart \[m\], [1, 200]. Default 10 m:
    /// the point where the CG's track crosses a channel edge is found to
    /// within a few metres.
    pub arc_step_m: f64,
    /// A path of larger radius counts as straight \[m\], [100, 1e6]. Default
    /// 20 000 m: there the hull's curvature term L²/(8R) is 0.25 m for 200 m.
    pub straight_radius_m: f64,
    /// Below this speed over ground the drift angle is taken as 0 (the
    /// course over ground of a ship nearly stopped is noise) \[m/s\],
    /// [0, 5]. Default 0.5 m/s (1 kn).
    pub min_speed_for_drift_mps: f64,
    /// The CG state is stale after this long: no live check, the condition
    /// keeps its state \[s\], [0.5, 60]. Default 5 s.
    pub cg_timeout_s: f64,
}

impl Default for SweptPathParams {
    fn default() -> Self {
        SweptPathParams {
            min_edge_distance_m: 10.0,
            hysteresis_m: 5.0,
            hull: HullParams::default(),
            turn_lookahead_s: 600.0,
            track_search_window_s: 600.0,
            arc_step_m: 10.0,
            straight_radius_m: 20_000.0,
            min_speed_for_drift_mps: 0.5,
            cg_timeout_s: 5.0,
        }
    }
}

/// The hull as a rectangle in the body frame (x forward, y starboard, from
/// the CG). Defaults: the example container ship of the planner
/// (`ships/example_container_2100teu.yaml`: 195.5 m overall, 32.2 m beam),
/// CG at mid-length.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HullParams {
    /// Length overall \[m\], (0, 500].
    pub length_m: f64,
    /// Beam \[m\], (0, 100].
    pub beam_m: f64,
    /// The stem forward of the CG \[m\], (0, length_m].
    pub bow_forward_of_cg_m: f64,
    /// The pivot point of the ship turning ahead forward of the CG \[m\],
    /// within the hull. None: a hull point named `pivot_point` (or
    /// `pivot point`) of `nav/cg`, else a third of the length from the stem
    /// (as the cg_reducer parameter files put it).
    pub pivot_point_forward_of_cg_m: Option<f64>,
}

impl Default for HullParams {
    fn default() -> Self {
        HullParams { length_m: 195.5, beam_m: 32.2, bow_forward_of_cg_m: 97.75, pivot_point_forward_of_cg_m: None }
    }
}

fn in_range(problems: &mut Vec<String>, name: &str, v: f64, lo: f64, lo_open: bool, hi: f64, unit: &str) {
    let above = if lo_open { v > lo } else { v >= lo };
    if !(v.is_finite() && above && v <= hi) {
        let l = if lo_open { '(' } else { '[' };
        problems.push(format!("{name} = {v} {unit}: must be in {l}{lo}, {hi}] {unit}"));
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid parameters: {}", .0.join("; "))]
pub struct ParamsError(pub Vec<String>);

impl Params {
    pub fn validate(&self) -> Result<(), ParamsError> {
        let mut problems = Vec::new();
        let mut other = Vec::new();
        let mut range = |name: &str, v: f64, lo: f64, lo_open: bool, hi: f64, unit: &str| {
            in_range(&mut problems, name, v, lo, lo_open, hi, unit)
        };
        let d = &self.depth;
        range("depth.safety_depth_m", d.safety_depth_m, 0.0, false, 100.0, "m");
        range("depth.shallow_hysteresis_m", d.shallow_hysteresis_m, 0.0, false, 10.0, "m");
        if let Some(t) = d.transducer_depth_m {
            range("depth.transducer_depth_m", t, 0.0, false, 30.0, "m");
        }
        if let Some(t) = d.draught_m {
            range("depth.draught_m", t, 0.0, true, 30.0, "m");
        }
        range("depth.depth_timeout_s", d.depth_timeout_s, 1.0, false, 600.0, "s");
        range("depth.trend_window_s", d.trend_window_s, 10.0, false, 600.0, "s");
        range("depth.trend_horizon_s", d.trend_horizon_s, 0.0, true, 3600.0, "s");
        range("depth.trend_hysteresis_s", d.trend_hysteresis_s, 0.0, false, 600.0, "s");
        range("depth.trend_min_span_s", d.trend_min_span_s, 0.0, true, d.trend_window_s.max(0.0), "s");
        range("depth.outlier_threshold", d.outlier_threshold, 2.0, false, 10.0, "");
        range("depth.depth_noise_floor_m", d.depth_noise_floor_m, 0.0, true, 10.0, "m");
        range("depth.max_depth_m", d.max_depth_m, 0.0, true, 12_000.0, "m");
        let p = &self.position;
        range("position.radial_error_limit_m", p.radial_error_limit_m, 0.0, true, 10_000.0, "m");
        if !(p.radial_error_hysteresis_m.is_finite()
            && p.radial_error_hysteresis_m >= 0.0
            && p.radial_error_hysteresis_m < p.radial_error_limit_m)
        {
            other.push(format!(
                "position.radial_error_hysteresis_m = {} m: must be in [0, radial_error_limit_m = {} m)",
                p.radial_error_hysteresis_m, p.radial_error_limit_m
            ));
        }
        range("position.fix_timeout_s", p.fix_timeout_s, 0.5, false, 60.0, "s");
        let r = &self.dead_reckoning;
        for (i, v) in r.fix_point_body_m.iter().enumerate() {
            range(&format!("dead_reckoning.fix_point_body_m[{i}]"), v.abs(), 0.0, false, 500.0, "m");
        }
        range("dead_reckoning.log_factor", r.log_factor, 0.5, false, 1.5, "");
        range("dead_reckoning.log_error_fraction", r.log_error_fraction, 0.0, false, 0.5, "");
        range("dead_reckoning.log_error_min_mps", r.log_error_min_mps, 0.0, false, 5.0, "m/s");
        range("dead_reckoning.heading_error_rad", r.heading_error_rad, 0.0, false, 10f64.to_radians(), "rad");
        range("dead_reckoning.current_timeout_s", r.current_timeout_s, 1.0, false, 120.0, "s");
        range("dead_reckoning.unknown_current_mps", r.unknown_current_mps, 0.0, false, 5.0, "m/s");
        range("dead_reckoning.base_m", r.base_m, 0.0, false, 1000.0, "m");
        range("dead_reckoning.restart_interval_s", r.restart_interval_s, 10.0, false, 3600.0, "s");
        range("dead_reckoning.input_timeout_s", r.input_timeout_s, 0.5, false, 60.0, "s");
        range("dead_reckoning.hysteresis_m", r.hysteresis_m, 0.0, false, 1000.0, "m");
        let s = &self.swept_path;
        range("swept_path.min_edge_distance_m", s.min_edge_distance_m, 0.0, false, 1000.0, "m");
        range("swept_path.hysteresis_m", s.hysteresis_m, 0.0, false, 100.0, "m");
        range("swept_path.turn_lookahead_s", s.turn_lookahead_s, 0.0, false, 7200.0, "s");
        range("swept_path.track_search_window_s", s.track_search_window_s, 0.0, true, 86_400.0, "s");
        range("swept_path.arc_step_m", s.arc_step_m, 1.0, false, 200.0, "m");
        range("swept_path.straight_radius_m", s.straight_radius_m, 100.0, false, 1e6, "m");
        range("swept_path.min_speed_for_drift_mps", s.min_speed_for_drift_mps, 0.0, false, 5.0, "m/s");
        range("swept_path.cg_timeout_s", s.cg_timeout_s, 0.5, false, 60.0, "s");
        let h = &s.hull;
        range("swept_path.hull.length_m", h.length_m, 0.0, true, 500.0, "m");
        range("swept_path.hull.beam_m", h.beam_m, 0.0, true, 100.0, "m");
        range("swept_path.hull.bow_forward_of_cg_m", h.bow_forward_of_cg_m, 0.0, true, h.length_m.max(0.0), "m");
        if let Some(x) = h.pivot_point_forward_of_cg_m {
            let stern = h.bow_forward_of_cg_m - h.length_m;
            if !(x.is_finite() && x >= stern && x <= h.bow_forward_of_cg_m) {
                other.push(format!(
                    "swept_path.hull.pivot_point_forward_of_cg_m = {x} m: must lie within the hull, [{stern}, {}] m",
                    h.bow_forward_of_cg_m
                ));
            }
        }
        range("condition_refresh_s", self.condition_refresh_s, 1.0, false, 60.0, "s");
        problems.append(&mut other);
        let mut count = |name: &str, v: usize, lo: usize, hi: usize| {
            if !(lo..=hi).contains(&v) {
                problems.push(format!("{name} = {v}: must be in [{lo}, {hi}]"));
            }
        };
        count("depth.median_samples", d.median_samples, 1, 15);
        count("depth.trend_min_samples", d.trend_min_samples, 3, 1000);
        if d.median_samples.is_multiple_of(2) {
            problems.push(format!("depth.median_samples = {}: must be odd (a median of samples)", d.median_samples));
        }
        if problems.is_empty() { Ok(()) } else { Err(ParamsError(problems)) }
    }
}
