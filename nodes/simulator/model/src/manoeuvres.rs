//! Standard manoeuvres run on the model: turning circle, zig-zag, and the
//! IMO MSC.137(76) manoeuvrability criteria.
//!
//! The ship starts on a straight course at its reference speed in still
//! water and calm air, noise-free; the rudder is ordered at
//! [`ManoeuvreOptions::execute_at_s`] (MSS's examples use 100 s for the
//! turning circle and 10 s for the zig-zag; the model starts in equilibrium,
//! so the approach time changes nothing). Definitions (IMO MSC/Circ.1053):
//! - **advance**: distance of the CG along the original course, from where
//!   the rudder was ordered to where the heading has changed by 90°;
//! - **transfer**: distance across the original course at that moment;
//! - **tactical diameter**: distance across the original course when the
//!   heading has changed by 180°;
//! - **steady turning radius**: speed through the water / rate of turn at the
//!   end of the run (MSS `turncircle.m`'s definition);
//! - zig-zag **overshoot**: how far the heading goes beyond the switching
//!   heading after each rudder reversal.
//!
//! Crossings of 90° and 180° are interpolated linearly between steps.
//! Results are magnitudes (the same for a port and a starboard manoeuvre of
//! this symmetric model).

use crate::environment::Environment;
use crate::ship::ShipParams;
use crate::vessel::{InitialState, Inputs, Vessel, VesselState};
use crate::{ParamError, StepError};
use nalgebra::Vector3;
use std::f64::consts::{FRAC_PI_2, PI};
use usv_navmath::geodetic::ned_between;
use usv_navmath::{Ellipsoid, GeoPoint};

/// Time step and timing of a manoeuvre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManoeuvreOptions {
    /// Integration step \[s\], in (0, 1].
    pub dt_s: f64,
    /// Time of the first rudder order \[s\], ≥ 0.
    pub execute_at_s: f64,
    /// Simulated time after the order \[s\], > 0.
    pub duration_s: f64,
}

impl ManoeuvreOptions {
    /// MSS ExTurnCircle.m: h = 0.1 s, rudder at 100 s, 700 s in all.
    pub const TURNING_CIRCLE: ManoeuvreOptions = ManoeuvreOptions { dt_s: 0.1, execute_at_s: 100.0, duration_s: 600.0 };
    /// MSS ExZigZag.m: h = 0.1 s, rudder at 10 s, 600 s in all.
    pub const ZIGZAG: ManoeuvreOptions = ManoeuvreOptions { dt_s: 0.1, execute_at_s: 10.0, duration_s: 590.0 };

    fn validate(&self) -> Result<(), ParamError> {
        ParamError::check("dt_s", self.dt_s, self.dt_s > 0.0 && self.dt_s <= 1.0, "(0, 1]")?;
        ParamError::check("execute_at_s", self.execute_at_s, (0.0..=1e5).contains(&self.execute_at_s), "[0, 1e5]")?;
        ParamError::check("duration_s", self.duration_s, self.duration_s > 0.0 && self.duration_s <= 1e5, "(0, 1e5]")
    }
}

impl Default for ManoeuvreOptions {
    fn default() -> ManoeuvreOptions {
        ManoeuvreOptions::TURNING_CIRCLE
    }
}

/// Why a manoeuvre could not be measured.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ManoeuvreError {
    #[error(transparent)]
    Params(#[from] ParamError),
    #[error(transparent)]
    Step(#[from] StepError),
    #[error("the manoeuvre did not reach {what} within the simulated time")]
    NotReached { what: &'static str },
}

/// Turning-circle indices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurningCircle {
    pub advance_m: f64,
    pub transfer_m: f64,
    pub tactical_diameter_m: f64,
    /// Speed through the water / rate of turn at the end of the run \[m\].
    pub steady_radius_m: f64,
    /// |r| at the end of the run \[rad/s\].
    pub steady_rate_radps: f64,
    /// Speed through the water at the end of the run \[m/s\].
    pub steady_speed_mps: f64,
    /// |drift angle| at the end of the run \[rad\].
    pub steady_drift_angle_rad: f64,
    /// Speed through the water when the heading has changed by 180° \[m/s\].
    pub speed_at_180_mps: f64,
    /// Time from the order to 90° of heading change \[s\].
    pub time_to_90_s: f64,
    /// Time from the order to 180° of heading change \[s\].
    pub time_to_180_s: f64,
}

/// Zig-zag indices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZigZag {
    /// Overshoot after the first rudder reversal \[rad\].
    pub first_overshoot_rad: f64,
    /// Overshoot after the second rudder reversal \[rad\].
    pub second_overshoot_rad: f64,
    /// Time from the first order to the first reversal \[s\].
    pub time_to_first_reversal_s: f64,
    /// Distance sailed (through the water) from the first order to the first
    /// reversal \[m\]: IMO's initial turning ability for the 10°/10° test.
    pub distance_to_first_reversal_m: f64,
}

fn start(ship: &ShipParams) -> Result<Vessel, ParamError> {
    let initial = InitialState::new(GeoPoint::from_degrees(45.0, 10.0, 0.0), 0.0, ship.reference_speed_mps);
    Vessel::new(ship.clone(), initial, Environment::default())
}

fn run_until(vessel: &mut Vessel, until_s: f64, dt_s: f64) -> Result<(), StepError> {
    while vessel.state().time_s < until_s - 1e-9 {
        vessel.step(&Inputs::rudder(0.0), dt_s.min(until_s - vessel.state().time_s))?;
    }
    Ok(())
}

/// A quantity recorded where the heading change crosses a mark.
#[derive(Debug, Clone, Copy)]
struct Crossing {
    along_m: f64,
    across_m: f64,
    time_s: f64,
    speed_mps: f64,
}

/// Runs a turning circle with the rudder `rudder_rad` (+ starboard).
pub fn turning_circle(
    ship: &ShipParams,
    rudder_rad: f64,
    options: &ManoeuvreOptions,
) -> Result<TurningCircle, ManoeuvreError> {
    options.validate()?;
    ParamError::check("rudder_rad", rudder_rad, rudder_rad.is_finite() && rudder_rad != 0.0, "finite, not 0")?;
    let mut vessel = start(ship)?;
    run_until(&mut vessel, options.execute_at_s, options.dt_s)?;
    let origin = *vessel.state();
    let (sin0, cos0) = origin.heading_rad.sin_cos();
    // Along and across the original course from the execute point [m].
    let local = |s: &VesselState| -> (f64, f64) {
        let d: Vector3<f64> = ned_between(&Ellipsoid::WGS84, &origin.position, &s.position);
        (d.x * cos0 + d.y * sin0, -d.x * sin0 + d.y * cos0)
    };
    let turned = |s: &VesselState| (s.heading_unwrapped_rad - origin.heading_unwrapped_rad).abs();
    let crossing = |a: &VesselState, b: &VesselState, mark: f64| -> Crossing {
        let f = (mark - turned(a)) / (turned(b) - turned(a));
        let lerp = |x: f64, y: f64| x + f * (y - x);
        let ((a0, c0), (a1, c1)) = (local(a), local(b));
        Crossing {
            along_m: lerp(a0, a1),
            across_m: lerp(c0, c1).abs(),
            time_s: lerp(a.time_s, b.time_s) - origin.time_s,
            speed_mps: lerp(a.water_speed_mps(), b.water_speed_mps()),
        }
    };
    let (mut at90, mut at180) = (None, None);
    let mut prev = origin;
    let steps = (options.duration_s / options.dt_s).round() as u64;
    for _ in 0..steps {
        let s = vessel.step(&Inputs::rudder(rudder_rad), options.dt_s)?;
        if at90.is_none() && turned(&s) >= FRAC_PI_2 {
            at90 = Some(crossing(&prev, &s, FRAC_PI_2));
        }
        if at180.is_none() && turned(&s) >= PI {
            at180 = Some(crossing(&prev, &s, PI));
        }
        prev = s;
    }
    let at90 = at90.ok_or(ManoeuvreError::NotReached { what: "90° of heading change" })?;
    let at180 = at180.ok_or(ManoeuvreError::NotReached { what: "180° of heading change" })?;
    let end = vessel.state();
    let rate = end.yaw_rate_radps.abs();
    Ok(TurningCircle {
        advance_m: at90.along_m,
        transfer_m: at90.across_m,
        tactical_diameter_m: at180.across_m,
        steady_radius_m: if rate > 0.0 { end.water_speed_mps() / rate } else { f64::INFINITY },
        steady_rate_radps: rate,
        steady_speed_mps: end.water_speed_mps(),
        steady_drift_angle_rad: end.drift_angle_rad().abs(),
        speed_at_180_mps: at180.speed_mps,
        time_to_90_s: at90.time_s,
        time_to_180_s: at180.time_s,
    })
}

/// Runs a zig-zag: rudder `rudder_rad` (its sign gives the first side), and
/// reversed each time the heading has changed by `switch_heading_rad` (> 0)
/// from the original heading towards the side the rudder turns the ship —
/// the switching logic of MSS `zigzag.m` and of the IMO test.
pub fn zigzag(
    ship: &ShipParams,
    rudder_rad: f64,
    switch_heading_rad: f64,
    options: &ManoeuvreOptions,
) -> Result<ZigZag, ManoeuvreError> {
    options.validate()?;
    ParamError::check("rudder_rad", rudder_rad, rudder_rad.is_finite() && rudder_rad != 0.0, "finite, not 0")?;
    let a = switch_heading_rad;
    ParamError::check("switch_heading_rad", a, a > 0.0 && a < PI, "(0, π)")?;
    let mut vessel = start(ship)?;
    run_until(&mut vessel, options.execute_at_s, options.dt_s)?;
    let origin = *vessel.state();
    // Work on the side of the first order: σ·Δψ goes positive first.
    let side = rudder_rad.signum();
    let rudder = rudder_rad.abs();
    let mut order = rudder;
    let mut reversals: Vec<(f64, f64)> = Vec::new(); // (time after order, distance)
    let mut extremes = [0.0f64; 2]; // furthest beyond the switching heading after reversals 1 and 2
    let mut distance = 0.0;
    let steps = (options.duration_s / options.dt_s).round() as u64;
    for _ in 0..steps {
        let s = vessel.step(&Inputs::rudder(side * order), options.dt_s)?;
        distance += s.water_speed_mps() * options.dt_s;
        let psi = side * (s.heading_unwrapped_rad - origin.heading_unwrapped_rad);
        let r = side * s.yaw_rate_radps;
        match reversals.len() {
            1 => extremes[0] = extremes[0].max(psi - a),
            2 => extremes[1] = extremes[1].max(-psi - a),
            _ => {}
        }
        let reverse = (order > 0.0 && psi >= a && r > 0.0) || (order < 0.0 && psi <= -a && r < 0.0);
        if reverse {
            order = -order;
            reversals.push((s.time_s - origin.time_s, distance));
            if reversals.len() == 3 {
                break;
            }
        }
    }
    if reversals.len() < 3 {
        return Err(ManoeuvreError::NotReached { what: "the third rudder reversal" });
    }
    Ok(ZigZag {
        first_overshoot_rad: extremes[0],
        second_overshoot_rad: extremes[1],
        time_to_first_reversal_s: reversals[0].0,
        distance_to_first_reversal_m: reversals[0].1,
    })
}

/// One IMO criterion: the measured value, its limit, and whether it passes
/// (value ≤ limit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImoCriterion {
    pub name: &'static str,
    pub value: f64,
    pub limit: f64,
    pub pass: bool,
}

impl ImoCriterion {
    fn new(name: &'static str, value: f64, limit: f64) -> ImoCriterion {
        ImoCriterion { name, value, limit, pass: value <= limit }
    }
}

/// IMO MSC.137(76) "Standards for ship manoeuvrability", §5.3, for a ship of
/// length `length_m` at the test speed `speed_mps` (lengths in metres, angles
/// in radians):
/// - 5.3.1 turning ability: advance ≤ 4.5·L, tactical diameter ≤ 5·L;
/// - 5.3.2 initial turning ability: with 10° rudder the heading has changed
///   by 10° within 2.5·L of track;
/// - 5.3.3 yaw checking: 10°/10° first overshoot ≤ 10° if L/V < 10 s, ≤ 20°
///   if L/V ≥ 30 s, 5° + ½·(L/V)° between; second overshoot ≤ 25°, 40°,
///   17.5° + 0.75·(L/V)° respectively; 20°/20° first overshoot ≤ 25°.
pub fn imo_msc137(
    length_m: f64,
    speed_mps: f64,
    turning_35: &TurningCircle,
    zigzag_10: &ZigZag,
    zigzag_20: &ZigZag,
) -> [ImoCriterion; 6] {
    let l = length_m;
    let lv = length_m / speed_mps;
    let (first10_deg, second10_deg) = if lv < 10.0 {
        (10.0, 25.0)
    } else if lv >= 30.0 {
        (20.0, 40.0)
    } else {
        (5.0 + 0.5 * lv, 17.5 + 0.75 * lv)
    };
    [
        ImoCriterion::new("advance [m]", turning_35.advance_m, 4.5 * l),
        ImoCriterion::new("tactical diameter [m]", turning_35.tactical_diameter_m, 5.0 * l),
        ImoCriterion::new("initial turning, track to 10° [m]", zigzag_10.distance_to_first_reversal_m, 2.5 * l),
        ImoCriterion::new("10/10 first overshoot [rad]", zigzag_10.first_overshoot_rad, first10_deg.to_radians()),
        ImoCriterion::new("10/10 second overshoot [rad]", zigzag_10.second_overshoot_rad, second10_deg.to_radians()),
        ImoCriterion::new("20/20 first overshoot [rad]", zigzag_20.first_overshoot_rad, 25f64.to_radians()),
    ]
}
