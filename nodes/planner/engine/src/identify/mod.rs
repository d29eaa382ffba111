//! Identifying the ship's turning model from recordings (`planner identify`):
//! seed 001 asks for manoeuvring characteristics of the ship's present
//! state; seed 003 got aω, T1, T2 of "Oxford" and "Sheila Ann" from observed
//! turns. This does the same from a record of rudder, heading, rate of turn,
//! speed (and positions, for the IMO figures).
//!
//! # Method
//!
//! 1. **Grid** ([`record`]): every series linearly resampled to one step
//!    (the heading's median interval, 0.2–1 s); the heading unwrapped first;
//!    gaps longer than `max_gap_s` split the record. Rate of turn: the
//!    gyro's ROT when at least 90 % of the heading samples carry one and it
//!    agrees with the heading's derivative (slope 0.75–1.33), else the
//!    heading differentiated over ±1 s.
//! 2. **Manoeuvres** ([`segment`]): rudder plateaus; a manoeuvre starts
//!    from a steady straight approach (rudder still for ≥ `approach_min_s`,
//!    rate of turn below `quiet_rate_radps` and not drifting) and ends when
//!    the rudder is back at the approach level. The approach is the last
//!    `approach_min_s` before the order, extended back (to `approach_max_s`)
//!    while the rate of turn stays settled. One rudder step: a turn; step
//!    and counter-rudder of the same size: seed 003's two-phase turn; three or
//!    more alternating steps of one size: a zig-zag.
//! 3. **Fit** ([`fit`]), per rudder angle (rounded to whole degrees; port
//!    and starboard together — the model is symmetric, an asymmetric ship
//!    shows as larger residuals and wider intervals): output error on the
//!    rate of turn, the model driven by the *recorded* rudder (so a servo's
//!    rate limit is in the input, not in T2) relative to the approach
//!    (δ − δ0, r − r0: the rudder trim and a gyro bias drop out), speed-
//!    scaled by the recorded speed. Second order (seed 003: aω = K·β, T1,
//!    T2) and first order (Nomoto K, T), Levenberg–Marquardt on log
//!    parameters from the best of a grid of starts. Per manoeuvre a rate
//!    offset (what the approach mean got wrong) and an initial rate (what is
//!    left of an earlier manoeuvre's decay) are fitted as nuisance
//!    parameters, so their uncertainty is in the intervals. The optimiser is
//!    our own (nalgebra): the `levenberg-marquardt` crate (a MINPACK port)
//!    would add a dependency for a few parameters and no feature used here.
//!    A rudder order is a step signal and is put on the grid as cell means,
//!    which keeps the step's time between grid points.
//! 4. **Intervals**: covariance σ²·f·(JᵀJ)⁻¹ at the optimum (the block of
//!    K, T1\[, T2\] of the full inverse), σ² = SSR/(N − p),
//!    f the residuals' integrated autocorrelation (see
//!    [`fit::correlation_factor`]), ±1.96 σ. Assumes the model structure is
//!    right, the rudder is known exactly (errors in the input are not
//!    modelled), the residuals stationary, and the estimate near enough the
//!    truth for the linearisation (it is not for a T2 that the data barely
//!    see — which is why such a T2 is refused, not reported).
//! 5. **Refusals**, always with the reason: no steady straight approach, a
//!    rudder step below `min_rudder_step_rad`, held shorter than
//!    `min_hold_s` or (turns) than `hold_over_lag`·(T1 + T2) — the steady
//!    rate was not reached —, the speed changing by more than
//!    `max_speed_change`, the ship too slow, fewer manoeuvres than asked, a
//!    rate of turn against the rudder, a steady rate below
//!    `min_signal_to_noise` times the residual noise, an interval wider
//!    than `max_relative_ci` of the value. T2 not separable from T1 (its
//!    interval too wide, T1 − T2 within its own interval, T2 at the sampling
//!    floor, or JᵀJ singular): the first-order fit is used and the table gets
//!    T1 + T2 = T split by `t2_over_t1` (the ship file's rule for rows given
//!    as circles), and the report says so.
//!
//! **Current and leeway**: a uniform current moves the ship without turning
//! it, so the rate of turn — the fitted quantity — does not see it. The
//! speed used for the speed scaling should be through the water (the log);
//! over the ground a current adds its along-heading component, which varies
//! through a turn (the report says which was used). Positions (the IMO
//! turning-circle figures) are corrected by the current estimated on the
//! approach (ground velocity from the positions minus the water velocity
//! from heading and log), assumed uniform and steady through the manoeuvre;
//! without a log they are not corrected, and the report says so. A steady
//! wind's yaw moment shows as rudder trim on the approach and is taken out
//! with it.
//!
//! Zig-zags give K, T (first order; second order where the data carry it)
//! and the IMO overshoots. They are not written to a ship file's turning
//! table: aω from a zig-zag would be the linear model's K·β, which
//! over-predicts a steady turn (simulation.md: the Mariner's K gives
//! 6.5°/s at 35° against 0.77°/s turned).

mod fit;
pub mod msc;
mod record;
pub mod report;
mod segment;
pub mod ship_edit;

use crate::turn::TurnModel;
use fit::{Estimate, FitData, FitFailure};
use segment::Indices;
use usv_navmath::GeoPoint;

pub use msc::{Criterion, MscReport, TurningCircleResult, ZigZagResult};

/// One heading sample; the rate of turn where the gyro gave one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingSample {
    pub t_s: f64,
    /// True heading \[rad\], clockwise from north.
    pub heading_rad: f64,
    /// Rate of turn \[rad/s\], + to starboard.
    pub rate_of_turn_radps: Option<f64>,
}

/// One CG position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionSample {
    pub t_s: f64,
    pub position: GeoPoint,
}

/// Where the rudder series comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RudderSource {
    /// The rudder ordered (control/rudder_order): what the planner's model
    /// is driven by, so the steering gear's lag is part of the fitted model.
    Order,
    /// The rudder angle indicator (sensors/rudder): the model is then of the
    /// hull alone, and the planner's step assumption adds the gear's lag.
    Feedback,
}

/// Where the speed series comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedSource {
    ThroughWater,
    OverGround,
}

/// Where the rate of turn came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RateSource {
    Gyro,
    DifferentiatedHeading,
}

/// The recording, in SI, times in seconds on any one clock.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub heading: Vec<HeadingSample>,
    /// (t_s, rudder_rad), + starboard.
    pub rudder: Vec<(f64, f64)>,
    pub rudder_source: RudderSource,
    /// (t_s, speed_mps).
    pub speed: Vec<(f64, f64)>,
    pub speed_source: SpeedSource,
    /// (t_s, transverse speed through the water \[m/s\], + starboard), from a
    /// dual-axis log; may be empty.
    pub transverse_speed: Vec<(f64, f64)>,
    /// CG positions; may be empty (no IMO turning-circle figures then).
    pub positions: Vec<PositionSample>,
}

/// Thresholds of the segmentation and the refusals (all SI).
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifySettings {
    /// Grid step \[s\]; `None`: the heading's median interval in 0.2–1 s.
    pub sample_interval_s: Option<f64>,
    /// Longer gaps between samples split the record \[s\].
    pub max_gap_s: f64,
    /// Smallest rudder step that counts as a manoeuvre \[rad\] (3°).
    pub min_rudder_step_rad: f64,
    /// Rudder "held" within this \[rad\] (0.75°).
    pub rudder_tolerance_rad: f64,
    /// Least steady straight approach before the order \[s\] (15 s).
    pub approach_min_s: f64,
    /// Longest approach used (trim, bias, speed, current) \[s\] (120 s).
    pub approach_max_s: f64,
    /// Rate of turn on a "straight" approach below this \[rad/s\] (0.1°/s).
    pub quiet_rate_radps: f64,
    /// Least hold of the first rudder step \[s\] (10 s).
    pub min_hold_s: f64,
    /// A turn's rudder must be held ≥ this × (T1 + T2) (first order: × T) (3).
    pub hold_over_lag: f64,
    /// Largest |U/U_approach − 1| during a manoeuvre (0.35).
    pub max_speed_change: f64,
    /// Least approach speed \[m/s\] (0.5).
    pub min_speed_mps: f64,
    /// Response after the last rudder step included in the fit \[s\] (120 s).
    pub tail_max_s: f64,
    /// Largest 95 % half-width as a fraction of the value (0.5).
    pub max_relative_ci: f64,
    /// Least aω (zig-zags: K·β) over the residual RMS (3).
    pub min_signal_to_noise: f64,
    /// Least manoeuvres per rudder angle (1).
    pub min_manoeuvres: usize,
    /// Ship's length \[m\], for the IMO criteria (none: figures without limits).
    pub length_m: Option<f64>,
    /// T2/T1 for a first-order row written to a two-constant table (0.2).
    pub t2_over_t1: f64,
}

impl Default for IdentifySettings {
    fn default() -> IdentifySettings {
        IdentifySettings {
            sample_interval_s: None,
            max_gap_s: 3.0,
            min_rudder_step_rad: 3f64.to_radians(),
            rudder_tolerance_rad: 0.75f64.to_radians(),
            approach_min_s: 15.0,
            approach_max_s: 120.0,
            quiet_rate_radps: 0.1f64.to_radians(),
            min_hold_s: 10.0,
            hold_over_lag: 3.0,
            max_speed_change: 0.35,
            min_speed_mps: 0.5,
            tail_max_s: 120.0,
            max_relative_ci: 0.5,
            min_signal_to_noise: 3.0,
            min_manoeuvres: 1,
            length_m: None,
            t2_over_t1: 0.2,
        }
    }
}

/// What the segmentation calls a manoeuvre.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ManoeuvreKind {
    /// One rudder step held (a turning circle when held long enough).
    Turn,
    /// Rudder β, then counter-rudder −β (seed 003's two-phase turn).
    TwoPhaseTurn,
    /// Three or more alternating rudder steps of one size.
    ZigZag,
}

impl ManoeuvreKind {
    pub fn name(self) -> &'static str {
        match self {
            ManoeuvreKind::Turn => "turn",
            ManoeuvreKind::TwoPhaseTurn => "turn with counter-rudder",
            ManoeuvreKind::ZigZag => "zig-zag",
        }
    }
}

/// A manoeuvre found in the record.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedManoeuvre {
    pub kind: ManoeuvreKind,
    pub approach_start_s: f64,
    /// The rudder order (the rudder leaving the approach level).
    pub execute_s: f64,
    pub end_s: f64,
    /// First rudder step from the approach level \[rad\], signed.
    pub rudder_rad: f64,
    /// Every rudder level used, from the approach level \[rad\].
    pub levels_rad: Vec<f64>,
    /// Ends of the rudder holds (reversals of a zig-zag) \[s\].
    pub reversals_s: Vec<f64>,
    /// Duration of the first hold \[s\].
    pub hold_s: f64,
    pub approach_trim_rad: f64,
    pub approach_speed_mps: f64,
    pub approach_heading_rad: f64,
    /// Largest |U/U_approach − 1| from the order to the end.
    pub max_speed_change: f64,
    /// Why it is not used in a fit, if it is not.
    pub skipped: Option<String>,
    pub notes: Vec<String>,
    pub(crate) index: Indices,
}

/// A value with its 95 % half-width (normal approximation), if the
/// covariance exists.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimated {
    pub value: f64,
    pub half_width_95: Option<f64>,
}

impl Estimated {
    /// Half-width over |value|; infinite without an interval.
    pub fn relative(&self) -> f64 {
        match self.half_width_95 {
            Some(h) if self.value != 0.0 => h / self.value.abs(),
            _ => f64::INFINITY,
        }
    }
}

/// The first-order fit T·ṙ + r = K·δ at the reference speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrderFit {
    pub k_per_s: Estimated,
    pub t_s: Estimated,
    pub rms_radps: f64,
    pub fit_fraction: f64,
    /// How much the residuals' correlation widened the intervals (variance factor ≥ 1).
    pub correlation_factor: f64,
    /// Samples fitted.
    pub samples: usize,
}

/// The second-order fit (seed 003) at the reference speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SecondOrderFit {
    pub k_per_s: Estimated,
    /// aω = K·β at the nominal rudder angle.
    pub a_omega_rad_s: Estimated,
    pub t1_s: Estimated,
    pub t2_s: Estimated,
    pub rms_radps: f64,
    pub fit_fraction: f64,
    /// How much the residuals' correlation widened the intervals (variance factor ≥ 1).
    pub correlation_factor: f64,
}

/// Which model a rudder angle's result is.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelOrder {
    Second,
    /// The first-order fit, because T2 could not be separated (why).
    First {
        why: String,
    },
}

/// From which manoeuvres a rudder angle was fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitSource {
    Turns,
    ZigZags,
}

/// The result for one rudder angle.
#[derive(Debug, Clone, PartialEq)]
pub struct RudderFit {
    pub source: FitSource,
    /// Nominal rudder angle (whole degrees) \[rad\].
    pub rudder_rad: f64,
    /// Mean |first step| of the manoeuvres \[rad\].
    pub mean_rudder_rad: f64,
    /// Manoeuvres used (port and starboard).
    pub manoeuvres: usize,
    /// Mean approach speed: the speed the parameters are given at \[m/s\].
    pub reference_speed_mps: f64,
    pub longest_hold_s: f64,
    pub second: Option<SecondOrderFit>,
    pub first: Option<FirstOrderFit>,
    pub order: Option<ModelOrder>,
    /// What a ship file's table gets (turns only), at the reference speed.
    pub model: Option<TurnModel>,
    /// Why nothing is reported for this angle.
    pub refused: Option<String>,
    pub notes: Vec<String>,
}

/// Everything `planner identify` found.
#[derive(Debug, Clone, PartialEq)]
pub struct Identification {
    pub rate_source: RateSource,
    pub rudder_source: RudderSource,
    pub speed_source: SpeedSource,
    pub sample_interval_s: f64,
    pub span_s: (f64, f64),
    pub manoeuvres: Vec<RecordedManoeuvre>,
    /// Rudder activity that is not a manoeuvre: (time, why).
    pub not_manoeuvres: Vec<(f64, String)>,
    pub turns: Vec<RudderFit>,
    pub zigzags: Vec<RudderFit>,
    pub msc: MscReport,
    pub notes: Vec<String>,
}

/// Why nothing could be identified.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentifyError {
    #[error("the record cannot be used: {0}")]
    BadRecord(String),
    #[error("no manoeuvre to identify from:{}", .reasons.iter().map(|r| format!("\n  - {r}")).collect::<String>())]
    NoManoeuvre { reasons: Vec<String> },
}

/// Identifies the turning model from `record` (module doc).
pub fn identify(record: &Record, settings: &IdentifySettings) -> Result<Identification, IdentifyError> {
    let grid = record::build(record, settings).map_err(IdentifyError::BadRecord)?;
    let seg = segment::segment(&grid, settings);
    let mut notes = grid.notes.clone();
    if record.speed_source == SpeedSource::OverGround {
        notes.push(
            "speed over ground used for the speed scaling: a current's along-heading component is in it \
             (speed through the water is right for Nomoto's model)"
                .into(),
        );
    }
    if seg.manoeuvres.is_empty() {
        let mut reasons: Vec<String> =
            seg.not_manoeuvres.iter().map(|(t, why)| format!("t = {t:.1} s: {why}")).collect();
        if reasons.is_empty() {
            reasons.push(format!(
                "the rudder never left its level by more than {:.2}° for 2 s or more",
                settings.rudder_tolerance_rad.to_degrees()
            ));
        }
        return Err(IdentifyError::NoManoeuvre { reasons });
    }
    let usable = |kind_turn: bool| {
        let mut groups: Vec<(i64, Vec<&RecordedManoeuvre>)> = Vec::new();
        for m in seg.manoeuvres.iter().filter(|m| m.skipped.is_none()) {
            if (m.kind == ManoeuvreKind::ZigZag) == kind_turn {
                continue;
            }
            let key = m.rudder_rad.abs().to_degrees().round() as i64;
            match groups.iter_mut().find(|g| g.0 == key) {
                Some(g) => g.1.push(m),
                None => groups.push((key, vec![m])),
            }
        }
        groups.sort_by_key(|g| g.0);
        groups
    };
    let turns = usable(true)
        .into_iter()
        .map(|(deg, ms)| fit_group(&grid, &ms, deg, FitSource::Turns, settings))
        .collect::<Vec<_>>();
    let zigzags = usable(false)
        .into_iter()
        .map(|(deg, ms)| fit_group(&grid, &ms, deg, FitSource::ZigZags, settings))
        .collect::<Vec<_>>();
    let msc = msc::evaluate(&grid, &seg.manoeuvres, record.speed_source, settings);
    Ok(Identification {
        rate_source: grid.rate_source,
        rudder_source: record.rudder_source,
        speed_source: record.speed_source,
        sample_interval_s: grid.dt_s,
        span_s: (grid.t_s[0], grid.t_s[grid.t_s.len() - 1]),
        manoeuvres: seg.manoeuvres,
        not_manoeuvres: seg.not_manoeuvres,
        turns,
        zigzags,
        msc,
        notes,
    })
}

impl Identification {
    /// The rows a ship file's turning table gets: every turn angle with a
    /// model, with the measured turning circle at that angle (the mean of
    /// those that reached 180° under the rudder) where there is one.
    pub fn table_rows(&self) -> Vec<ship_edit::IdentifiedRow> {
        self.turns
            .iter()
            .filter_map(|f| {
                let model = f.model?;
                let circles: Vec<&TurningCircleResult> = self
                    .msc
                    .turning_circles
                    .iter()
                    .filter(|c| (c.rudder_rad.abs() - f.rudder_rad).abs() < 0.6f64.to_radians())
                    .filter(|c| c.tactical_diameter_m.is_some())
                    .collect();
                let circle_m = (!circles.is_empty()).then(|| {
                    let k = circles.len() as f64;
                    (
                        circles.iter().map(|c| c.advance_m).sum::<f64>() / k,
                        circles.iter().map(|c| c.transfer_m).sum::<f64>() / k,
                        circles.iter().map(|c| c.tactical_diameter_m.unwrap_or(0.0)).sum::<f64>() / k,
                    )
                });
                Some(ship_edit::IdentifiedRow {
                    rudder_rad: f.rudder_rad,
                    model,
                    speed_mps: f.reference_speed_mps,
                    circle_m,
                    how: match f.order {
                        Some(ModelOrder::Second) => "second-order fit",
                        _ => "first-order fit, T split by t2_over_t1",
                    },
                })
            })
            .collect()
    }
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 }
}

fn fit_data(g: &record::Grid, m: &RecordedManoeuvre, reference_speed_mps: f64) -> FitData {
    let Indices { approach_start: a, exec, end } = m.index;
    let d0 = mean(&g.rudder_rad[a..=exec]);
    let r0 = mean(&g.rate_radps[a..=exec]);
    FitData {
        dt_s: g.dt_s,
        input_rad: g.rudder_rad[a..=end].iter().map(|d| d - d0).collect(),
        rate_radps: g.rate_radps[a..=end].iter().map(|r| r - r0).collect(),
        speed_ratio: g.speed_mps[a..=end].iter().map(|u| u / reference_speed_mps).collect(),
    }
}

fn estimated(e: &Estimate, i: usize, value: f64) -> Estimated {
    Estimated { value, half_width_95: e.half_width(i) }
}

/// Why the second-order estimate cannot stand on its own, if it cannot.
fn not_separable(e: &Estimate, floor_s: f64, max_rel: f64) -> Option<String> {
    let (t1, t2) = (e.coefficients.t1_s, e.coefficients.t2_s.unwrap_or(0.0));
    let Some(c) = e.covariance.as_ref() else {
        return Some(format!(
            "T2 not separable from T1: the fit's JᵀJ is singular (T1 {t1:.2} s, T2 {t2:.2} s at the optimum)"
        ));
    };
    if t2 <= floor_s * 1.01 {
        return Some(format!(
            "T2 went to the sampling floor {floor_s:.2} s: the data do not see a second time constant"
        ));
    }
    let h2 = 1.96 * c[(2, 2)].max(0.0).sqrt();
    if h2 > max_rel * t2 {
        return Some(format!(
            "T2 not separable from T1: T2 = {t2:.2} ± {h2:.2} s (±{:.0} %, limit {:.0} %)",
            100.0 * h2 / t2,
            100.0 * max_rel
        ));
    }
    let hd = 1.96 * (c[(1, 1)] + c[(2, 2)] - 2.0 * c[(1, 2)]).max(0.0).sqrt();
    if t1 - t2 <= hd {
        return Some(format!("T1 = {t1:.2} s and T2 = {t2:.2} s are not distinguishable (T1 − T2 within ±{hd:.2} s)"));
    }
    None
}

fn fit_group(
    g: &record::Grid,
    ms: &[&RecordedManoeuvre],
    deg: i64,
    source: FitSource,
    s: &IdentifySettings,
) -> RudderFit {
    let beta = (deg as f64).to_radians();
    let u_ref = mean(&ms.iter().map(|m| m.approach_speed_mps).collect::<Vec<_>>());
    let mut out = RudderFit {
        source,
        rudder_rad: beta,
        mean_rudder_rad: mean(&ms.iter().map(|m| m.rudder_rad.abs()).collect::<Vec<_>>()),
        manoeuvres: ms.len(),
        reference_speed_mps: u_ref,
        longest_hold_s: ms.iter().map(|m| m.hold_s).fold(0.0, f64::max),
        second: None,
        first: None,
        order: None,
        model: None,
        refused: None,
        notes: Vec::new(),
    };
    if ms.len() < s.min_manoeuvres {
        out.refused = Some(format!("{} manoeuvre(s) at {deg}°, fewer than the {} asked", ms.len(), s.min_manoeuvres));
        return out;
    }
    let data: Vec<FitData> = ms.iter().map(|m| fit_data(g, m, u_ref)).collect();
    let floor = fit::t_floor(g.dt_s);
    let first = match fit::fit(&data, false) {
        Ok(e) => e,
        Err(FitFailure::WrongSign) => {
            out.refused = Some(
                "the rate of turn goes against the rudder (is the rudder or the rate of turn signed the other way? \
                 both must be + to starboard)"
                    .into(),
            );
            return out;
        }
        Err(FitFailure::NoModel(why) | FitFailure::NotDetermined(why)) => {
            out.refused = Some(why);
            return out;
        }
    };
    let c1 = first.coefficients;
    out.first = Some(FirstOrderFit {
        k_per_s: estimated(&first, 0, c1.k_per_s),
        t_s: estimated(&first, 1, c1.t1_s),
        rms_radps: first.rms_radps,
        fit_fraction: first.fit_fraction,
        correlation_factor: first.correlation_factor,
        samples: first.samples,
    });
    let second = fit::fit(&data, true).ok();
    if let Some(e) = &second {
        let c = e.coefficients;
        let ka = estimated(e, 0, c.k_per_s);
        out.second = Some(SecondOrderFit {
            k_per_s: ka,
            a_omega_rad_s: Estimated { value: ka.value * beta, half_width_95: ka.half_width_95.map(|h| h * beta) },
            t1_s: estimated(e, 1, c.t1_s),
            t2_s: estimated(e, 2, c.t2_s.unwrap_or(0.0)),
            rms_radps: e.rms_radps,
            fit_fraction: e.fit_fraction,
            correlation_factor: e.correlation_factor,
        });
    }
    let why_first = match &second {
        None => Some("the second-order fit failed".to_owned()),
        Some(e) => not_separable(e, floor, s.max_relative_ci),
    };
    // The model the rest of the checks and the table use.
    let (k, lag, rms, k_rel, model_t) = match (&why_first, &second) {
        (None, Some(e)) => {
            out.order = Some(ModelOrder::Second);
            let c = e.coefficients;
            let t2 = c.t2_s.unwrap_or(0.0);
            (c.k_per_s, c.t1_s + t2, e.rms_radps, estimated(e, 0, c.k_per_s).relative(), (c.t1_s, t2))
        }
        _ => {
            let why = why_first.clone().unwrap_or_default();
            out.order = Some(ModelOrder::First { why: why.clone() });
            let t = c1.t1_s;
            let r = s.t2_over_t1;
            (
                c1.k_per_s,
                t,
                first.rms_radps,
                estimated(&first, 0, c1.k_per_s).relative(),
                (t / (1.0 + r), r * t / (1.0 + r)),
            )
        }
    };
    let steady = k * beta;
    if let Some(f) = &out.first
        && source == FitSource::ZigZags
        && f.t_s.relative() > s.max_relative_ci
    {
        out.refused = Some(format!(
            "T = {:.1} s is not determined (95 % interval ±{:.0} %, limit {:.0} %): the zig-zags excite too little",
            f.t_s.value,
            100.0 * f.t_s.relative(),
            100.0 * s.max_relative_ci
        ));
        return out;
    }
    if k_rel > s.max_relative_ci {
        out.refused = Some(format!(
            "the gain is not determined (95 % interval ±{:.0} % of K, limit {:.0} %)",
            100.0 * k_rel,
            100.0 * s.max_relative_ci
        ));
        return out;
    }
    if steady < s.min_signal_to_noise * rms {
        out.refused = Some(format!(
            "the steady rate of turn {:.3}°/s is only {:.1} times the residual noise {:.3}°/s (at least {:.0} asked)",
            steady.to_degrees(),
            steady / rms,
            rms.to_degrees(),
            s.min_signal_to_noise
        ));
        return out;
    }
    if source == FitSource::Turns {
        if out.longest_hold_s < s.hold_over_lag * lag {
            out.refused = Some(format!(
                "rudder held {:.0} s at most, less than {:.0} × the lag {:.1} s = {:.0} s: the steady rate of turn \
                 was not reached, aω would be an extrapolation",
                out.longest_hold_s,
                s.hold_over_lag,
                lag,
                s.hold_over_lag * lag
            ));
            return out;
        }
        match TurnModel::new(steady, model_t.0, model_t.1) {
            Ok(m) => out.model = Some(m),
            Err(e) => out.refused = Some(format!("no valid turning model: {e}")),
        }
    }
    if !first.converged || second.as_ref().is_some_and(|e| !e.converged) {
        out.notes.push("the optimiser stopped at its iteration limit".into());
    }
    out
}
