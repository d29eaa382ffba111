//! The inner loops: heading PID to a rudder order, and the rudder order's
//! angle and rate limits. Both keep their state so that a change of who
//! commands the rudder (mode, arc/leg) does not make the rudder jump.

use usv_navmath::angle::ssa;

use crate::params::HeadingGains;

/// PID on heading (MSC.64(67) heading control): rudder =
/// Kp·e + Ki·∫e − Kd·(r − r_d), e = ssa(ψ_d − ψ). The derivative acts on the
/// measured rate of turn, not on the error, so a step in the heading order
/// does not kick the rudder.
#[derive(Debug, Clone)]
pub struct HeadingPid {
    gains: HeadingGains,
    /// Ki·∫e [rad of rudder].
    integral_rad: f64,
}

impl HeadingPid {
    pub fn new(gains: HeadingGains) -> HeadingPid {
        HeadingPid { gains, integral_rad: 0.0 }
    }

    /// The rudder the loop asks for (before limits), and the integral update
    /// applied only when the rudder is not held at its limit by it (anti-windup).
    pub fn update(&mut self, e: HeadingError, dt_s: f64, limit_rad: f64) -> f64 {
        let g = self.gains;
        let pd = g.kp * e.error_rad - g.kd * e.rate_error_radps;
        let candidate = self.integral_rad + g.ki * e.error_rad * dt_s;
        let unsaturated = (pd + candidate).abs() < limit_rad;
        let unwinding = candidate.abs() < self.integral_rad.abs();
        if unsaturated || unwinding {
            self.integral_rad = candidate.clamp(-limit_rad, limit_rad);
        }
        pd + self.integral_rad
    }

    /// Sets the integral so that the loop's output right now is
    /// `rudder_rad`: the hand-over from manual rudder or an arc is bumpless.
    pub fn align(&mut self, e: HeadingError, rudder_rad: f64, limit_rad: f64) {
        let g = self.gains;
        let pd = g.kp * e.error_rad - g.kd * e.rate_error_radps;
        self.integral_rad = (rudder_rad - pd).clamp(-limit_rad, limit_rad);
    }

    pub fn integral_rad(&self) -> f64 {
        self.integral_rad
    }
}

/// Heading error and rate-of-turn error for the PID.
#[derive(Debug, Clone, Copy)]
pub struct HeadingError {
    /// ssa(ψ_d − ψ) [rad].
    pub error_rad: f64,
    /// r − r_d [rad/s].
    pub rate_error_radps: f64,
}

impl HeadingError {
    pub fn new(order_rad: f64, heading_rad: f64, rate_radps: f64, order_rate_radps: f64) -> HeadingError {
        HeadingError { error_rad: ssa(order_rad - heading_rad), rate_error_radps: rate_radps - order_rate_radps }
    }
}

/// Rudder order limiter: angle, then rate from the last order.
#[derive(Debug, Clone)]
pub struct RudderLimiter {
    last_rad: f64,
    rate_limit_radps: f64,
}

impl RudderLimiter {
    pub fn new(rate_limit_radps: f64) -> RudderLimiter {
        RudderLimiter { last_rad: 0.0, rate_limit_radps }
    }

    /// The next order towards `target_rad`; a non-finite target holds the last order.
    pub fn apply(&mut self, target_rad: f64, limit_rad: f64, dt_s: f64) -> f64 {
        if !target_rad.is_finite() {
            return self.last_rad;
        }
        let step = self.rate_limit_radps * dt_s.max(0.0);
        let wanted = target_rad.clamp(-limit_rad, limit_rad);
        self.last_rad = (self.last_rad + (wanted - self.last_rad).clamp(-step, step)).clamp(-limit_rad, limit_rad);
        self.last_rad
    }

    pub fn last_rad(&self) -> f64 {
        self.last_rad
    }

    /// Starts from the rudder the ship has (feedback), not from the last order.
    pub fn reset_to(&mut self, rudder_rad: f64) {
        if rudder_rad.is_finite() {
            self.last_rad = rudder_rad;
        }
    }
}

/// Moves a heading order towards a target at a limited rate, the short way round.
pub fn slew_heading(order_rad: f64, target_rad: f64, rate_radps: f64, dt_s: f64) -> (f64, f64) {
    let step = rate_radps * dt_s.max(0.0);
    let d = ssa(target_rad - order_rad).clamp(-step, step);
    let rate = if dt_s > 0.0 { d / dt_s } else { 0.0 };
    (usv_navmath::angle::wrap_2pi(order_rad + d), rate)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn gains() -> HeadingGains {
        HeadingGains { kp: 1.5, ki: 0.01, kd: 40.0 }
    }

    #[test]
    fn limiter_keeps_angle_and_rate() {
        let mut l = RudderLimiter::new(0.04);
        assert_abs_diff_eq!(l.apply(0.5, 0.35, 1.0), 0.04, epsilon = 1e-12);
        for _ in 0..20 {
            l.apply(0.5, 0.35, 1.0);
        }
        assert_abs_diff_eq!(l.last_rad(), 0.35, epsilon = 1e-12);
        assert_abs_diff_eq!(l.apply(f64::NAN, 0.35, 1.0), 0.35, epsilon = 1e-12);
        assert_abs_diff_eq!(l.apply(-0.35, 0.35, 1.0), 0.31, epsilon = 1e-12);
    }

    #[test]
    fn align_makes_the_output_continuous() {
        let mut pid = HeadingPid::new(gains());
        let e = HeadingError::new(1.0, 0.9, 0.001, 0.0);
        pid.align(e, 0.12, 0.35);
        let out = pid.update(e, 0.0, 0.35);
        assert_abs_diff_eq!(out, 0.12, epsilon = 1e-12);
    }

    #[test]
    fn integral_does_not_wind_up_at_the_limit() {
        let mut pid = HeadingPid::new(gains());
        let e = HeadingError::new(1.0, 0.0, 0.0, 0.0);
        for _ in 0..10_000 {
            pid.update(e, 0.2, 0.35);
        }
        assert!(pid.integral_rad().abs() <= 0.35);
        let back = HeadingError::new(0.0, 0.01, 0.0, 0.0);
        let first = pid.update(back, 0.2, 0.35);
        assert!(first < 0.35 + 1e-12);
    }

    #[test]
    fn slewing_takes_the_short_way() {
        let (h, r) = slew_heading(6.2, 0.1, 0.01, 1.0);
        assert!(r > 0.0);
        assert_abs_diff_eq!(h, 6.21, epsilon = 1e-12);
    }
}
