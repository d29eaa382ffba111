//! Parameters of the traffic monitor. SI units throughout: metres, seconds,
//! metres per second, radians.

use planner_engine::turn::TurnModel;
use serde::{Deserialize, Serialize};
use usv_navmath::units::{CABLE_M, KNOT_MPS, NMI_M};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    /// D_min: a target whose closest point of approach comes nearer than this
    /// is dangerous (seed 004's D_cpa against D_min) \[m\], (0, 37 040]
    /// (20 nm). Default 1852 m (1 nm).
    pub cpa_limit_m: f64,
    /// T_min: ... within this time from now \[s\], (0, 3600]. Default 720 s
    /// (12 min).
    pub tcpa_limit_s: f64,
    /// A dangerous target stays dangerous until its CPA exceeds
    /// D_min + this \[m\], [0, D_min]. Default 185.2 m (1 cable): AIS SOG and
    /// COG carry 0.1 kn / 0.1° steps and some jitter, and a CPA near D_min
    /// must not raise and clear the alarm at every report.
    pub cpa_hysteresis_m: f64,
    /// ... or its TCPA exceeds T_min + this, or falls below −this (passed
    /// and opening) \[s\], [0, 600]. Default 30 s.
    pub tcpa_hysteresis_s: f64,

    /// A target reporting at the fast rates (class A not at anchor or moored,
    /// or moving faster than 3 kn there: ITU-R M.1371-5 Annex 1 Table 1,
    /// every 2–10 s) that has not reported for this long is lost \[s\],
    /// [10, age_out_s). Default 60 s, IEC 62388's time for 0–14 kn (it has 36 s
    /// at 14–23 kn and 30 s above; one figure is kept here).
    pub lost_after_s: f64,
    /// ... a class B target moving faster than 2 kn (nominal report every
    /// 30 s for class B "CS", 5–30 s for "SO") \[s\], [30, age_out_slow_s).
    /// Default 180 s, IEC 62388's time for class B CS.
    pub lost_after_class_b_s: f64,
    /// ... a target reporting every 3 min (class A at anchor or moored and not
    /// faster than 3 kn, class B not faster than 2 kn) \[s\],
    /// [180, age_out_slow_s). Default 240 s: one nominal interval and a
    /// minute. (IEC 62388 waits 18 min for these; they are aged out at
    /// `age_out_slow_s` before that here, so this warns once in between.)
    pub lost_after_slow_s: f64,
    /// A class A target underway (navigation status other than at anchor
    /// or moored) is dropped from the table this long after its last
    /// report \[s\], (lost_after_s, 3600]. Default 180 s: at the 2–10 s
    /// reports of a class A ship underway that is 18 or more missed reports.
    pub age_out_s: f64,
    /// ... a class B target, and a class A target at anchor or moored (by
    /// its navigation status) \[s\], (lost_after_class_b_s, 3600]. Default
    /// 360 s: two of the 3-min reports of a ship at anchor or moored, or of
    /// a slow class B (ITU-R M.1371-5 Annex 1 Table 1).
    pub age_out_slow_s: f64,
    /// Lost-target filter (IMO MSC.192(79) 5.29.5: the alarm is for targets
    /// "of interest according to lost target filter criteria"): a lost target
    /// warns only within this range of the own ship \[m\], > 0. Default
    /// 11 112 m (6 nm); the far edge of VHF coverage comes and goes all the
    /// time and must not warn.
    pub lost_filter_range_m: f64,
    /// ... and only when it was moving at least this fast at its last report
    /// \[m/s\], ≥ 0 (0: every target). Default 0.5144 m/s (1 kn): a moored
    /// ship falling silent is no hazard.
    pub lost_filter_min_speed_mps: f64,
    /// Static and voyage data (types 5, 19, 24) of an MMSI that sends no
    /// position is kept this long \[s\], [60, 86 400]. Default 900 s
    /// (type 5 and 24 come every 6 min).
    pub static_keep_s: f64,
    /// At most this many targets (and as many static records); when a new
    /// MMSI comes with the table full, the target heard from longest ago is
    /// dropped \[count\], [1, 100 000]. Default 2000. A flood of made-up MMSIs
    /// must not grow memory without bound.
    pub max_targets: usize,
    /// The own ship's MMSI; AIS messages from it are not targets. 0: not
    /// configured (it is also learnt from !AIVDO, which carry it).
    pub own_mmsi: u32,
    /// The own ship's state (`nav/cg`, and the log for the fallback) is stale
    /// after this long: no CPA is computed, and the alert conditions keep
    /// their state until it comes back \[s\], [0.5, 60]. Default 5 s.
    pub own_ship_timeout_s: f64,
    /// An active condition is sent again this often, so that the alert list
    /// can tell a silent source from a cleared one (as vessel-link) \[s\],
    /// [1, 60]. Default 5 s (the alert list's `condition_timeout_s` is 15 s).
    pub condition_refresh_s: f64,
    /// The avoidance proposals.
    pub advice: AdviceParams,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            cpa_limit_m: NMI_M,
            tcpa_limit_s: 720.0,
            cpa_hysteresis_m: CABLE_M,
            tcpa_hysteresis_s: 30.0,
            lost_after_s: 60.0,
            lost_after_class_b_s: 180.0,
            lost_after_slow_s: 240.0,
            age_out_s: 180.0,
            age_out_slow_s: 360.0,
            lost_filter_range_m: 6.0 * NMI_M,
            lost_filter_min_speed_mps: KNOT_MPS,
            static_keep_s: 900.0,
            max_targets: 2000,
            own_mmsi: 0,
            own_ship_timeout_s: 5.0,
            condition_refresh_s: 5.0,
            advice: AdviceParams::default(),
        }
    }
}

/// The decision support for a dangerous target (seed 001: automatic
/// monitoring of the approach to other ships with a choice of manoeuvre).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AdviceParams {
    /// Compute proposals at all.
    pub enabled: bool,
    /// The largest course alteration searched, each side \[rad\], [1°, 150°].
    /// Default 90°.
    pub max_alteration_rad: f64,
    /// The proposals open the CPA to D_min + this \[m\], [0, D_min]. Default 0
    /// (exactly "to D_min", as asked). Set it to `cpa_hysteresis_m` to have
    /// the alarm clear as soon as the proposed manoeuvre is under way.
    pub margin_m: f64,
    /// Time constant of the first-order speed change used for the speed
    /// proposal: v(t) = v1 + (v0 − v1)·e^(−t/T) \[s\], [0, 1800]; 0 is an
    /// instant change. Default 180 s: the example container ship (about
    /// 35 000 t with added mass, resistance ≈ 1 MN at 20 kn, so
    /// T ≈ m·V/(2R) ≈ 180 s); the 42 m patrol vessel's file gives ≈ 60 s.
    pub speed_time_constant_s: f64,
    /// The own ship's turn.
    pub turning: TurningParams,
}

impl Default for AdviceParams {
    fn default() -> Self {
        AdviceParams {
            enabled: true,
            max_alteration_rad: 90f64.to_radians(),
            margin_m: 0.0,
            speed_time_constant_s: 180.0,
            turning: TurningParams::default(),
        }
    }
}

/// Seed 003's turning model of the own ship for the rudder an avoidance turn
/// is made with: aω, T1, T2 at a reference speed (scaled to the own ship's
/// speed as the planner does: aω ∝ V, T ∝ 1/V). The node may fill it from
/// the ship file ([`TurningParams::from_model`] with
/// `ShipAtDraught::turn_model(rudder, speed)`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TurningParams {
    /// The rudder angle the model is for (reported with the proposal) \[rad\],
    /// (0, 45°].
    pub rudder_rad: f64,
    /// Speed at which aω, T1, T2 hold \[m/s\], (0, 30].
    pub reference_speed_mps: f64,
    /// Steady rate of turn at that speed \[rad/s\], (0, 0.5].
    pub a_omega_rad_s: f64,
    /// Time constants \[s\], T1 > T2 > 0.
    pub t1_s: f64,
    pub t2_s: f64,
}

impl Default for TurningParams {
    /// The example container ship (planner `ships/example_container_2100teu.yaml`),
    /// loaded, 10° rudder: aω = 0.6435°/s, T1 = 30.81 s, T2 = 6.162 s at 15.9 kn.
    fn default() -> Self {
        TurningParams {
            rudder_rad: 10f64.to_radians(),
            reference_speed_mps: 15.9 * KNOT_MPS,
            a_omega_rad_s: 0.6435f64.to_radians(),
            t1_s: 30.81,
            t2_s: 6.162,
        }
    }
}

impl TurningParams {
    /// From a turning model at `speed_mps` (e.g. `ShipAtDraught::turn_model`).
    pub fn from_model(model: &TurnModel, rudder_rad: f64, speed_mps: f64) -> TurningParams {
        TurningParams {
            rudder_rad,
            reference_speed_mps: speed_mps,
            a_omega_rad_s: model.a_omega_rad_s,
            t1_s: model.t1_s,
            t2_s: model.t2_s,
        }
    }

    /// The model at the reference speed.
    pub fn model(&self) -> Result<TurnModel, String> {
        TurnModel::new(self.a_omega_rad_s, self.t1_s, self.t2_s).map_err(|e| e.to_string())
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid parameters: {}", .0.join("; "))]
pub struct ParamsError(pub Vec<String>);

impl Params {
    pub fn validate(&self) -> Result<(), ParamsError> {
        let mut problems = Vec::new();
        let mut range = |name: &str, v: f64, lo: f64, lo_open: bool, hi: f64, unit: &str| {
            let above = if lo_open { v > lo } else { v >= lo };
            if !(v.is_finite() && above && v <= hi) {
                let l = if lo_open { '(' } else { '[' };
                problems.push(format!("{name} = {v} {unit}: must be in {l}{lo}, {hi}] {unit}"));
            }
        };
        range("cpa_limit_m", self.cpa_limit_m, 0.0, true, 20.0 * NMI_M, "m");
        range("tcpa_limit_s", self.tcpa_limit_s, 0.0, true, 3600.0, "s");
        range("cpa_hysteresis_m", self.cpa_hysteresis_m, 0.0, false, self.cpa_limit_m.max(0.0), "m");
        range("tcpa_hysteresis_s", self.tcpa_hysteresis_s, 0.0, false, 600.0, "s");
        range("age_out_s", self.age_out_s, 10.0, true, 3600.0, "s");
        range("age_out_slow_s", self.age_out_slow_s, 30.0, true, 3600.0, "s");
        range("lost_filter_range_m", self.lost_filter_range_m, 0.0, true, 1e7, "m");
        range("lost_filter_min_speed_mps", self.lost_filter_min_speed_mps, 0.0, false, 60.0, "m/s");
        range("static_keep_s", self.static_keep_s, 60.0, false, 86_400.0, "s");
        range("own_ship_timeout_s", self.own_ship_timeout_s, 0.5, false, 60.0, "s");
        range("condition_refresh_s", self.condition_refresh_s, 1.0, false, 60.0, "s");
        let a = &self.advice;
        range("advice.max_alteration_rad", a.max_alteration_rad, 1f64.to_radians(), false, 150f64.to_radians(), "rad");
        range("advice.margin_m", a.margin_m, 0.0, false, self.cpa_limit_m.max(0.0), "m");
        range("advice.speed_time_constant_s", a.speed_time_constant_s, 0.0, false, 1800.0, "s");
        let t = &a.turning;
        range("advice.turning.rudder_rad", t.rudder_rad, 0.0, true, 45f64.to_radians(), "rad");
        range("advice.turning.reference_speed_mps", t.reference_speed_mps, 0.0, true, 30.0, "m/s");
        range("advice.turning.a_omega_rad_s", t.a_omega_rad_s, 0.0, true, 0.5, "rad/s");
        // Each lost time must be below the age-out of the same targets, or
        // they would never be lost before they are dropped.
        let mut below = |lost: &str, lv: f64, lo: f64, out: &str, ov: f64| {
            if !(lv.is_finite() && lv >= lo && lv < ov) {
                problems.push(format!("{lost} = {lv} s: must be at least {lo} s and below {out} = {ov} s"));
            }
        };
        below("lost_after_s", self.lost_after_s, 10.0, "age_out_s", self.age_out_s);
        below("lost_after_s", self.lost_after_s, 10.0, "age_out_slow_s", self.age_out_slow_s);
        below("lost_after_class_b_s", self.lost_after_class_b_s, 30.0, "age_out_slow_s", self.age_out_slow_s);
        below("lost_after_slow_s", self.lost_after_slow_s, 180.0, "age_out_slow_s", self.age_out_slow_s);
        if !(1..=100_000).contains(&self.max_targets) {
            problems.push(format!("max_targets = {}: must be in [1, 100000]", self.max_targets));
        }
        if self.own_mmsi > 999_999_999 {
            problems.push(format!("own_mmsi = {}: an MMSI has at most 9 digits (0: none)", self.own_mmsi));
        }
        if let Err(e) = t.model() {
            problems.push(format!("advice.turning: {e}"));
        }
        if problems.is_empty() { Ok(()) } else { Err(ParamsError(problems)) }
    }
}
