//! Rudder servo (steering gear): ordered angle → actual angle.
//!
//! Sign convention: rudder angle δ positive to **starboard**, which turns the
//! bow to starboard (heading increases).
//!
//! The steering gear is modelled as
//!
//! ```text
//! δ̇ = clamp((δc − δ)/Tδ, −δ̇max, +δ̇max),   |δc| ≤ δmax
//! ```
//!
//! With `Tδ = 0` it is a pure rate limit (the rudder runs at δ̇max until it
//! reaches the order, the usual hydraulic gear: SOLAS II-1/29 asks for
//! 35° port to 30° starboard in 28 s, i.e. 2.32°/s); with `Tδ > 0` it is the
//! saturated first-order servo of Fossen's MSS `mariner.m` (`Tδ` = 1 s,
//! 5°/s). For an order held constant over a step the solution is closed form —
//! a ramp at the rate limit, then (for `Tδ > 0`) an exponential — so
//! [`RudderParams::advance`] is exact for any step length and the hull
//! integrator can sample δ and δ̇ anywhere inside the step.

use crate::ParamError;

/// Steering gear limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RudderParams {
    /// Hard-over angle δmax \[rad\], in (0, π/2). Orders beyond it are clamped.
    pub max_angle_rad: f64,
    /// Rate limit δ̇max \[rad/s\], > 0.
    pub max_rate_radps: f64,
    /// Servo time constant Tδ \[s\], ≥ 0; 0 = pure rate limit.
    pub time_constant_s: f64,
}

impl Default for RudderParams {
    /// 35° hard over, 2.33°/s (the SOLAS minimum, 65° in 28 s), pure rate limit.
    fn default() -> RudderParams {
        RudderParams { max_angle_rad: 35f64.to_radians(), max_rate_radps: 2.33f64.to_radians(), time_constant_s: 0.0 }
    }
}

impl RudderParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        let RudderParams { max_angle_rad: a, max_rate_radps: r, time_constant_s: t } = *self;
        ParamError::check("rudder.max_angle_rad", a, a > 0.0 && a < std::f64::consts::FRAC_PI_2, "(0, π/2)")?;
        ParamError::check("rudder.max_rate_radps", r, r > 0.0 && r.is_finite(), "> 0")?;
        ParamError::check("rudder.time_constant_s", t, (0.0..=60.0).contains(&t), "[0, 60]")
    }

    /// The order the gear will actually follow: clamped to ±δmax. `None` for a
    /// NaN or infinite order (the caller holds the previous one).
    pub fn limit_order(&self, order_rad: f64) -> Option<f64> {
        order_rad.is_finite().then(|| order_rad.clamp(-self.max_angle_rad, self.max_angle_rad))
    }

    /// Rudder angle and rate `(δ, δ̇)` a time `tau_s` ≥ 0 after the rudder
    /// stood at `from_rad` with the order `order_rad` (already limited) held
    /// constant. Exact solution of the servo equation in the module doc.
    pub fn advance(&self, from_rad: f64, order_rad: f64, tau_s: f64) -> (f64, f64) {
        let error = order_rad - from_rad;
        if error == 0.0 {
            return (order_rad, 0.0);
        }
        let sign = error.signum();
        let gap = error.abs();
        let rate = self.max_rate_radps;
        if self.time_constant_s <= 0.0 {
            return if rate * tau_s < gap { (from_rad + sign * rate * tau_s, sign * rate) } else { (order_rad, 0.0) };
        }
        let t = self.time_constant_s;
        // Rate-limited while the proportional demand gap/Tδ exceeds the limit,
        // i.e. until the gap has shrunk to rate·Tδ.
        let ramp_s = ((gap - rate * t) / rate).max(0.0);
        if tau_s < ramp_s {
            return (from_rad + sign * rate * tau_s, sign * rate);
        }
        let remaining = gap.min(rate * t) * (-(tau_s - ramp_s) / t).exp();
        (order_rad - sign * remaining, sign * remaining / t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: f64 = std::f64::consts::PI / 180.0;

    #[test]
    fn pure_rate_limit_ramps_then_holds() {
        let s = RudderParams::default();
        let (d, r) = s.advance(0.0, 35.0 * D, 10.0);
        assert!((d - 23.3 * D).abs() < 1e-12);
        assert!((r - 2.33 * D).abs() < 1e-15);
        let (d, r) = s.advance(0.0, 35.0 * D, 20.0);
        assert_eq!((d, r), (35.0 * D, 0.0));
        // Port order from starboard: runs at −rate.
        let (d, r) = s.advance(10.0 * D, -10.0 * D, 1.0);
        assert!((d - 7.67 * D).abs() < 1e-12);
        assert!(r < 0.0);
    }

    #[test]
    fn mss_servo_ramp_then_exponential() {
        // mariner.m: δ̇ = clamp(δc − δ, ±5°/s) with Tδ = 1 s.
        let s = RudderParams { max_angle_rad: 35.0 * D, max_rate_radps: 5.0 * D, time_constant_s: 1.0 };
        // 35° gap: ramp until the gap is 5° (6 s), then e^(−t).
        let (d, r) = s.advance(0.0, 35.0 * D, 6.0);
        assert!((d - 30.0 * D).abs() < 1e-12 && (r - 5.0 * D).abs() < 1e-12);
        let (d, r) = s.advance(0.0, 35.0 * D, 7.0);
        assert!((d - (35.0 - 5.0 * (-1f64).exp()) * D).abs() < 1e-12);
        assert!((r - 5.0 * (-1f64).exp() * D).abs() < 1e-12);
        // A small gap is exponential from the start.
        let (d, _) = s.advance(0.0, 2.0 * D, 1.0);
        assert!((d - 2.0 * (1.0 - (-1f64).exp()) * D).abs() < 1e-12);
        // Continuity at the corner and consistency of the rate with the angle.
        let (d_a, _) = s.advance(0.0, 35.0 * D, 6.0 - 1e-9);
        let (d_b, _) = s.advance(0.0, 35.0 * D, 6.0 + 1e-9);
        assert!((d_a - d_b).abs() < 1e-9);
        for tau in [0.5, 3.0, 6.5, 9.0] {
            let h = 1e-6;
            let (d1, _) = s.advance(0.0, 35.0 * D, tau - h);
            let (d2, _) = s.advance(0.0, 35.0 * D, tau + h);
            let (_, rate) = s.advance(0.0, 35.0 * D, tau);
            assert!(((d2 - d1) / (2.0 * h) - rate).abs() < 1e-6, "τ = {tau}");
        }
    }

    #[test]
    fn orders_are_limited_and_non_finite_rejected() {
        let s = RudderParams::default();
        assert_eq!(s.limit_order(1.0), Some(35.0 * D));
        assert_eq!(s.limit_order(-1.0), Some(-35.0 * D));
        assert_eq!(s.limit_order(0.1), Some(0.1));
        assert_eq!(s.limit_order(f64::NAN), None);
        assert_eq!(s.limit_order(f64::INFINITY), None);
        assert_eq!(s.limit_order(f64::NEG_INFINITY), None);
    }

    #[test]
    fn validation() {
        assert!(RudderParams::default().validate().is_ok());
        let bad = RudderParams { max_rate_radps: 0.0, ..RudderParams::default() };
        assert!(bad.validate().is_err());
        let bad = RudderParams { max_angle_rad: f64::NAN, ..RudderParams::default() };
        assert!(bad.validate().is_err());
        let bad = RudderParams { time_constant_s: -1.0, ..RudderParams::default() };
        assert!(bad.validate().is_err());
    }
}
