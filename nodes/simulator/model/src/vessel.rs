//! The simulated vessel: `step(inputs, dt) -> state`.
//!
//! State integrated: heading ψ, rate of turn r, its derivative ṙ, surge
//! speed U (classic RK4), the rudder δ (closed form, [`crate::servo`]) and
//! the CG position on the WGS 84 ellipsoid. Each step is split into equal
//! sub-steps of at most [`MAX_SUBSTEP_S`]; within a sub-step RK4 also
//! integrates the north and east displacement of the CG, which then moves the
//! position along a rhumb line on the ellipsoid
//! ([`usv_navmath::rhumb::rhumb_direct`], exact for any length; over a
//! sub-step of ~1 m it is the geodesic to far below a millimetre).
//!
//! Ground velocity of the CG = water velocity + current:
//!
//! ```text
//! v_N = U·cos ψ − v·sin ψ + c_N        v = −cβ·L·r + U·tan α
//! v_E = U·sin ψ + v·cos ψ + c_E
//! ```
//!
//! v is the sway (positive to starboard): the turn drift and the wind
//! leeway α ([`crate::ship::LeewayParams`]). For the leeway the apparent wind
//! is taken relative to the water's track U·(cos ψ, sin ψ) + current, i.e.
//! without the sway itself (which it causes); the reported apparent wind
//! ([`VesselState::apparent_wind_angle_rad`]) is relative to the full ground
//! velocity of the CG.
//!
//! Waves ([`crate::waves`]) add a wave-frequency yaw to the reported state
//! ([`VesselState::wave_yaw_rad`]) that the instruments see; by the usual
//! superposition it does not enter the integration above (no wave-frequency
//! sway or surge either: the CG track is the low-frequency motion).
//!
//! Inputs are never trusted: a NaN or infinite rudder order, or a speed order
//! that is not a finite number ≥ 0, is ignored (the previous order holds) and
//! counted in [`Vessel::rejected_orders`]; a rudder order beyond hard over is
//! clamped to it. A step with `dt` not finite, ≤ 0 or longer than
//! [`MAX_STEP_S`] is refused with [`StepError::InvalidTimeStep`] and changes
//! nothing; so does a step during which the environment returns non-finite
//! values or the ship would pass a pole.

use crate::environment::{Environment, TrueWind};
use crate::ship::ShipParams;
use crate::{ParamError, StepError};
use usv_navmath::angle::wrap_2pi;
use usv_navmath::frames::course_speed_from_ne;
use usv_navmath::rhumb::rhumb_direct;
use usv_navmath::{Ellipsoid, GeoPoint};

/// Longest sub-step of the integrator \[s\]. RK4 at 0.1 s is stable for every
/// time constant the parameter validation admits (≥ 0.2 s) and reproduces the
/// closed-form Nomoto responses to ~1e-9 relative (tests/linear.rs).
pub const MAX_SUBSTEP_S: f64 = 0.1;
/// Longest step accepted \[s\].
pub const MAX_STEP_S: f64 = 3600.0;

/// Where and how the ship starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialState {
    pub time_s: f64,
    /// CG position.
    pub position: GeoPoint,
    /// Heading \[rad\], clockwise from true north.
    pub heading_rad: f64,
    /// Speed through the water along the hull \[m/s\], ≥ 0; also the first speed order.
    pub surge_mps: f64,
    /// Rate of turn \[rad/s\], + to starboard.
    pub yaw_rate_radps: f64,
    /// Rudder angle \[rad\], + to starboard; also the first rudder order.
    pub rudder_rad: f64,
}

impl InitialState {
    /// At `position`, heading `heading_rad`, going straight at `surge_mps`,
    /// rudder amidships, time 0.
    pub fn new(position: GeoPoint, heading_rad: f64, surge_mps: f64) -> InitialState {
        InitialState { time_s: 0.0, position, heading_rad, surge_mps, yaw_rate_radps: 0.0, rudder_rad: 0.0 }
    }
}

/// What the ship is ordered for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// Rudder order \[rad\], + to starboard. Clamped to hard over; NaN/inf ignored.
    pub rudder_order_rad: f64,
    /// Speed order \[m/s\] through the water; `None` keeps the last order.
    /// Not finite or negative: ignored.
    pub speed_order_mps: Option<f64>,
}

impl Inputs {
    /// A rudder order, speed order unchanged.
    pub fn rudder(rudder_order_rad: f64) -> Inputs {
        Inputs { rudder_order_rad, speed_order_mps: None }
    }
}

/// The vessel's state after a step. All directions clockwise from true north
/// in `[0, 2π)`; angles relative to the ship clockwise from the bow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VesselState {
    pub time_s: f64,
    /// CG position (height carried over from the start).
    pub position: GeoPoint,
    /// Heading ψ \[rad\], `[0, 2π)`.
    pub heading_rad: f64,
    /// Heading without wrapping \[rad\]: the start heading plus the total turn
    /// (for manoeuvre measurements).
    pub heading_unwrapped_rad: f64,
    /// Rate of turn r \[rad/s\], + = heading increasing (to starboard).
    pub yaw_rate_radps: f64,
    /// ṙ \[rad/s²\].
    pub yaw_accel_radps2: f64,
    /// Actual rudder angle δ \[rad\], + to starboard.
    pub rudder_rad: f64,
    /// δ̇ \[rad/s\] at the end of the step.
    pub rudder_rate_radps: f64,
    /// The rudder order being followed (after clamping) \[rad\].
    pub rudder_order_rad: f64,
    /// Speed through the water along the hull U \[m/s\].
    pub surge_mps: f64,
    /// The speed order being followed \[m/s\].
    pub speed_order_mps: f64,
    /// Speed through the water across the hull v \[m/s\], + to starboard
    /// (turn drift + leeway).
    pub sway_mps: f64,
    /// Leeway angle α \[rad\], + = set to starboard.
    pub leeway_rad: f64,
    /// Current at the CG \[m/s\], north and east components (the water's
    /// velocity over the ground).
    pub current_north_mps: f64,
    pub current_east_mps: f64,
    /// Velocity of the CG over the ground \[m/s\].
    pub ground_north_mps: f64,
    pub ground_east_mps: f64,
    /// True wind at the CG.
    pub wind: TrueWind,
    /// Apparent wind FROM direction relative to the bow \[rad\], `[0, 2π)`
    /// (NMEA MWV "R"); 0 when there is no apparent wind.
    pub apparent_wind_angle_rad: f64,
    /// Apparent wind speed \[m/s\].
    pub apparent_wind_speed_mps: f64,
    /// Wave-frequency yaw ψ_w \[rad\] and its rate \[rad/s\] ([`crate::waves`]),
    /// on top of `heading_rad` and `yaw_rate_radps`, which are the
    /// low-frequency motion only; 0 in calm water.
    pub wave_yaw_rad: f64,
    pub wave_yaw_rate_radps: f64,
}

impl VesselState {
    /// The heading the hull has, low-frequency plus wave yaw \[rad\],
    /// `[0, 2π)`: what a gyro sees.
    pub fn total_heading_rad(&self) -> f64 {
        wrap_2pi(self.heading_rad + self.wave_yaw_rad)
    }

    /// The rate of turn the hull has, low-frequency plus wave yaw rate \[rad/s\]:
    /// what a rate-of-turn indicator sees.
    pub fn total_yaw_rate_radps(&self) -> f64 {
        self.yaw_rate_radps + self.wave_yaw_rate_radps
    }

    /// CG course over the ground \[rad\], `[0, 2π)` (0 when not moving).
    pub fn course_over_ground_rad(&self) -> f64 {
        course_speed_from_ne(self.ground_north_mps, self.ground_east_mps).0
    }

    /// CG speed over the ground \[m/s\].
    pub fn speed_over_ground_mps(&self) -> f64 {
        self.ground_north_mps.hypot(self.ground_east_mps)
    }

    /// Speed through the water \[m/s\]: hypot(U, v).
    pub fn water_speed_mps(&self) -> f64 {
        self.surge_mps.hypot(self.sway_mps)
    }

    /// Drift angle through the water atan2(v, U) \[rad\], + = moving to
    /// starboard of the heading.
    pub fn drift_angle_rad(&self) -> f64 {
        self.sway_mps.atan2(self.surge_mps)
    }
}

/// The continuous state inside a step.
#[derive(Debug, Clone, Copy)]
struct Core {
    time_s: f64,
    position: GeoPoint,
    psi: f64,
    r: f64,
    r_dot: f64,
    u: f64,
    delta: f64,
    delta_dot: f64,
}

/// Orders held over a step.
#[derive(Debug, Clone, Copy)]
struct Orders {
    rudder_rad: f64,
    speed_mps: f64,
}

/// The simulated ship in its environment.
#[derive(Debug, Clone)]
pub struct Vessel {
    params: ShipParams,
    environment: Environment,
    state: VesselState,
    rejected_orders: u64,
}

const ELL: Ellipsoid = Ellipsoid::WGS84;

impl Vessel {
    /// A ship with validated `params` at `initial` in `environment`.
    pub fn new(params: ShipParams, initial: InitialState, environment: Environment) -> Result<Vessel, ParamError> {
        params.validate()?;
        let i = initial;
        ParamError::check("initial.time_s", i.time_s, i.time_s.is_finite(), "finite")?;
        ParamError::check("initial.position.lat_rad", i.position.lat_rad, i.position.is_valid(), "a valid position")?;
        ParamError::check("initial.heading_rad", i.heading_rad, i.heading_rad.is_finite(), "finite")?;
        ParamError::check("initial.surge_mps", i.surge_mps, i.surge_mps >= 0.0 && i.surge_mps <= 50.0, "[0, 50]")?;
        ParamError::check("initial.yaw_rate_radps", i.yaw_rate_radps, i.yaw_rate_radps.abs() <= 1.0, "[-1, 1]")?;
        let max = params.rudder.max_angle_rad;
        ParamError::check("initial.rudder_rad", i.rudder_rad, i.rudder_rad.abs() <= max, "within hard over")?;
        let core = Core {
            time_s: i.time_s,
            position: i.position,
            psi: i.heading_rad,
            r: i.yaw_rate_radps,
            r_dot: 0.0,
            u: i.surge_mps,
            delta: i.rudder_rad,
            delta_dot: 0.0,
        };
        let orders = Orders { rudder_rad: i.rudder_rad, speed_mps: i.surge_mps };
        let mut vessel = Vessel { params, environment, state: blank_state(), rejected_orders: 0 };
        let state = vessel.outputs(&core, orders).ok_or(ParamError::NonFiniteEnvironment)?;
        vessel.state = state;
        Ok(vessel)
    }

    pub fn state(&self) -> &VesselState {
        &self.state
    }

    pub fn params(&self) -> &ShipParams {
        &self.params
    }

    pub fn environment(&self) -> &Environment {
        &self.environment
    }

    /// Change the current or wind between steps (the next step uses it).
    pub fn environment_mut(&mut self) -> &mut Environment {
        &mut self.environment
    }

    /// Orders ignored so far (non-finite rudder, invalid speed).
    pub fn rejected_orders(&self) -> u64 {
        self.rejected_orders
    }

    /// Advance by `dt_s` under `inputs`. On error nothing changes (except the
    /// count of rejected orders).
    pub fn step(&mut self, inputs: &Inputs, dt_s: f64) -> Result<VesselState, StepError> {
        if !(dt_s.is_finite() && dt_s > 0.0 && dt_s <= MAX_STEP_S) {
            return Err(StepError::InvalidTimeStep { dt_s });
        }
        let mut orders = Orders { rudder_rad: self.state.rudder_order_rad, speed_mps: self.state.speed_order_mps };
        match self.params.rudder.limit_order(inputs.rudder_order_rad) {
            Some(o) => orders.rudder_rad = o,
            None => self.rejected_orders += 1,
        }
        match inputs.speed_order_mps {
            Some(u) if u.is_finite() && u >= 0.0 => orders.speed_mps = u,
            Some(_) => self.rejected_orders += 1,
            None => {}
        }
        let s = &self.state;
        let mut core = Core {
            time_s: s.time_s,
            position: s.position,
            psi: s.heading_unwrapped_rad,
            r: s.yaw_rate_radps,
            r_dot: s.yaw_accel_radps2,
            u: s.surge_mps,
            delta: s.rudder_rad,
            delta_dot: s.rudder_rate_radps,
        };
        let end_s = core.time_s + dt_s;
        let n = (dt_s / MAX_SUBSTEP_S).ceil().max(1.0) as u64;
        let h = dt_s / n as f64;
        for _ in 0..n {
            core = self.substep(&core, orders, h)?;
        }
        core.time_s = end_s;
        let state = self.outputs(&core, orders).ok_or(StepError::NonFiniteEnvironment { time_s: end_s })?;
        let finite = [state.heading_rad, state.yaw_rate_radps, state.yaw_accel_radps2, state.surge_mps, state.sway_mps]
            .iter()
            .all(|x| x.is_finite())
            && state.position.is_valid();
        if !finite {
            return Err(StepError::Diverged { time_s: end_s });
        }
        self.state = state;
        Ok(state)
    }

    /// Current (north, east) and true wind at `time_s` at `position`, or
    /// `None` when the environment gives non-finite numbers.
    fn environment_at(&self, time_s: f64, position: &GeoPoint) -> Option<((f64, f64), TrueWind)> {
        let c = self.environment.current.north_east(time_s, position);
        let w = self.environment.wind.at(time_s, position);
        let ok = c.0.is_finite() && c.1.is_finite() && w.from_rad.is_finite() && w.speed_mps.is_finite();
        ok.then_some((c, w))
    }

    /// Leeway α for heading `psi`, surge `u`, current `c` and wind `w`.
    fn leeway(&self, psi: f64, u: f64, c: (f64, f64), w: &TrueWind) -> f64 {
        if self.params.leeway.coefficient_rad == 0.0 || w.speed_mps == 0.0 {
            return 0.0;
        }
        let (sp, cp) = psi.sin_cos();
        let (air_n, air_e) = w.north_east();
        let (rel_n, rel_e) = (air_n - (u * cp + c.0), air_e - (u * sp + c.1));
        let (toward, speed) = course_speed_from_ne(rel_n, rel_e);
        self.params.leeway.leeway_rad(toward + std::f64::consts::PI - psi, speed, u)
    }

    /// Sway v \[m/s\] (+ starboard) and leeway α.
    fn sway(&self, psi: f64, r: f64, u: f64, c: (f64, f64), w: &TrueWind) -> (f64, f64) {
        let alpha = self.leeway(psi, u, c, w);
        (-self.params.turn_drift * self.params.length_m * r + u * alpha.tan(), alpha)
    }

    /// Time derivative of y = [ψ, r, ṙ, U, N, E] a time `tau` into the sub-step.
    fn derivative(&self, y: &[f64; 6], tau: f64, start: &Core, orders: Orders) -> Result<[f64; 6], StepError> {
        let p = &self.params;
        let (delta, delta_dot) = p.rudder.advance(start.delta, orders.rudder_rad, tau);
        let t = start.time_s + tau;
        let (c, w) = self.environment_at(t, &start.position).ok_or(StepError::NonFiniteEnvironment { time_s: t })?;
        let (psi, r, r_dot) = (y[0], y[1], y[2]);
        let u = y[3].max(0.0);
        let yaw = p.yaw_derivative(r, r_dot, delta, delta_dot, u);
        let (dr, dr_dot) = if p.nomoto.t2_s == 0.0 { (yaw, 0.0) } else { (r_dot, yaw) };
        let mut du = (orders.speed_mps - u) / p.surge.time_constant_s - p.surge.turn_loss * p.length_m * r * r;
        if y[3] <= 0.0 && du < 0.0 {
            du = 0.0;
        }
        let (v, _) = self.sway(psi, r, u, c, &w);
        let (sp, cp) = psi.sin_cos();
        Ok([r, dr, dr_dot, du, u * cp - v * sp + c.0, u * sp + v * cp + c.1])
    }

    fn substep(&self, start: &Core, orders: Orders, h: f64) -> Result<Core, StepError> {
        let y0 = [start.psi, start.r, start.r_dot, start.u, 0.0, 0.0];
        let add = |y: &[f64; 6], k: &[f64; 6], f: f64| -> [f64; 6] { std::array::from_fn(|i| y[i] + f * k[i]) };
        let k1 = self.derivative(&y0, 0.0, start, orders)?;
        let k2 = self.derivative(&add(&y0, &k1, h / 2.0), h / 2.0, start, orders)?;
        let k3 = self.derivative(&add(&y0, &k2, h / 2.0), h / 2.0, start, orders)?;
        let k4 = self.derivative(&add(&y0, &k3, h), h, start, orders)?;
        let y: [f64; 6] = std::array::from_fn(|i| y0[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        let (course, distance) = course_speed_from_ne(y[4], y[5]);
        let position = rhumb_direct(&ELL, &start.position, course, distance).map_err(StepError::Geodesy)?;
        let (delta, delta_dot) = self.params.rudder.advance(start.delta, orders.rudder_rad, h);
        let mut next = Core {
            time_s: start.time_s + h,
            position,
            psi: y[0],
            r: y[1],
            r_dot: y[2],
            u: y[3].max(0.0),
            delta,
            delta_dot,
        };
        if self.params.nomoto.t2_s == 0.0 {
            next.r_dot = self.params.yaw_derivative(next.r, 0.0, delta, delta_dot, next.u);
        }
        Ok(next)
    }

    /// The reported state for `core`; `None` when the environment there is not finite.
    fn outputs(&self, core: &Core, orders: Orders) -> Option<VesselState> {
        let (c, w) = self.environment_at(core.time_s, &core.position)?;
        let (v, alpha) = self.sway(core.psi, core.r, core.u, c, &w);
        let (sp, cp) = core.psi.sin_cos();
        let ground_n = core.u * cp - v * sp + c.0;
        let ground_e = core.u * sp + v * cp + c.1;
        let (air_n, air_e) = w.north_east();
        let (toward, apparent) = course_speed_from_ne(air_n - ground_n, air_e - ground_e);
        let apparent_angle = if apparent > 0.0 { wrap_2pi(toward + std::f64::consts::PI - core.psi) } else { 0.0 };
        let (wave_yaw_rad, wave_yaw_rate_radps) =
            self.environment.waves.as_ref().map_or((0.0, 0.0), |w| w.at(core.time_s));
        Some(VesselState {
            time_s: core.time_s,
            position: core.position,
            heading_rad: wrap_2pi(core.psi),
            heading_unwrapped_rad: core.psi,
            yaw_rate_radps: core.r,
            yaw_accel_radps2: core.r_dot,
            rudder_rad: core.delta,
            rudder_rate_radps: core.delta_dot,
            rudder_order_rad: orders.rudder_rad,
            surge_mps: core.u,
            speed_order_mps: orders.speed_mps,
            sway_mps: v,
            leeway_rad: alpha,
            current_north_mps: c.0,
            current_east_mps: c.1,
            ground_north_mps: ground_n,
            ground_east_mps: ground_e,
            wind: w,
            apparent_wind_angle_rad: apparent_angle,
            apparent_wind_speed_mps: apparent,
            wave_yaw_rad,
            wave_yaw_rate_radps,
        })
    }
}

fn blank_state() -> VesselState {
    VesselState {
        time_s: 0.0,
        position: GeoPoint::default(),
        heading_rad: 0.0,
        heading_unwrapped_rad: 0.0,
        yaw_rate_radps: 0.0,
        yaw_accel_radps2: 0.0,
        rudder_rad: 0.0,
        rudder_rate_radps: 0.0,
        rudder_order_rad: 0.0,
        surge_mps: 0.0,
        speed_order_mps: 0.0,
        sway_mps: 0.0,
        leeway_rad: 0.0,
        current_north_mps: 0.0,
        current_east_mps: 0.0,
        ground_north_mps: 0.0,
        ground_east_mps: 0.0,
        wind: TrueWind::default(),
        apparent_wind_angle_rad: 0.0,
        apparent_wind_speed_mps: 0.0,
        wave_yaw_rad: 0.0,
        wave_yaw_rate_radps: 0.0,
    }
}
