//! What stands between control/rudder_order (or control/heading_order) and
//! the rudder: the order gate of a steering gear and a simple autopilot.
//!
//! **Order gate** ([`OrderGate`]): the last valid order is followed; an
//! order that is NaN, infinite or beyond hard over (rudder) or not a heading
//! (autopilot) is ignored and counted; when no order has arrived for longer
//! than the timeout the last order is *held* (a steering gear does not
//! centre the rudder by itself) and the gate reports it stale. Before the
//! first order the rudder is amidships / the autopilot holds the start heading.
//!
//! **Autopilot** ([`Autopilot`]): PID on heading placed on the ship's own
//! first-order Nomoto model, K·s and T/s at the speed ratio s = U/U0 with
//! T = T1 + T2 − T3 (Fossen 2011 §15.3.1):
//!
//! ```text
//! δ = Kp·e + Kd·(r_d − r) + Ki·∫e + r_d/K,   e = ψ_d − ψ (wrapped to ±π)
//! Kp = ωn²·T/K,  Kd = (2ζωn·T − 1)/K (≥ 0),  Ki = ωn·Kp/10
//! ```
//!
//! The rate r_d of the heading order (the planned rate on an arc) is the
//! derivative's reference and a feed-forward r_d/K; δ is limited to the
//! order's `rudder_limit_rad` and hard over; the integral stops while the
//! rudder is saturated (anti-windup). The autopilot reads the true heading
//! and rate of turn of the hull (its own gyro, not the noisy one on the NMEA
//! output), wave yaw included: it has no wave filter, as a simple pilot has not.

use crate::scenario::AutopilotParams;
use usv_navmath::angle::ssa;
use vessel_sim_model::{ShipParams, VesselState};

/// The latest order and its freshness.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderGate<T> {
    timeout_s: f64,
    last: Option<(T, f64)>,
    accepted: u64,
    rejected: u64,
}

/// Freshness of the order being followed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrderState {
    /// No valid order yet: amidships / start heading.
    None,
    Fresh,
    /// Older than the timeout: held.
    Stale,
}

impl OrderState {
    pub fn name(self) -> &'static str {
        match self {
            OrderState::None => "none",
            OrderState::Fresh => "fresh",
            OrderState::Stale => "stale (held)",
        }
    }
}

impl<T: Copy> OrderGate<T> {
    pub fn new(timeout_s: f64) -> OrderGate<T> {
        OrderGate { timeout_s, last: None, accepted: 0, rejected: 0 }
    }

    /// An order received at `now_s`: `Some` valid, `None` refused.
    pub fn offer(&mut self, order: Option<T>, now_s: f64) {
        match order {
            Some(o) => {
                self.last = Some((o, now_s));
                self.accepted += 1;
            }
            None => self.rejected += 1,
        }
    }

    pub fn order(&self) -> Option<T> {
        self.last.map(|(o, _)| o)
    }

    /// Seconds since the last valid order.
    pub fn age_s(&self, now_s: f64) -> Option<f64> {
        self.last.map(|(_, t)| now_s - t)
    }

    pub fn state(&self, now_s: f64) -> OrderState {
        match self.age_s(now_s) {
            None => OrderState::None,
            Some(a) if a > self.timeout_s => OrderState::Stale,
            Some(_) => OrderState::Fresh,
        }
    }

    pub fn accepted(&self) -> u64 {
        self.accepted
    }

    pub fn rejected(&self) -> u64 {
        self.rejected
    }
}

/// A heading order the autopilot follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingTarget {
    /// \[rad\], `[0, 2π)`.
    pub heading_rad: f64,
    /// \[rad/s\], + starboard.
    pub rate_of_turn_radps: f64,
    /// \[rad\], > 0.
    pub rudder_limit_rad: f64,
}

/// The rudder order for `order_rad` if a steering gear would take it:
/// finite and within hard over.
pub fn valid_rudder_order(order_rad: f64, ship: &ShipParams) -> Option<f64> {
    (order_rad.is_finite() && order_rad.abs() <= ship.rudder.max_angle_rad + 1e-9)
        .then(|| order_rad.clamp(-ship.rudder.max_angle_rad, ship.rudder.max_angle_rad))
}

/// The autopilot's target for a control/heading_order, if it is one: `valid`
/// set, heading finite in [0, 2π] (2π read as 0), rate finite and below
/// 1 rad/s, rudder limit finite and > 0 (capped at hard over).
pub fn valid_heading_order(o: &usv_msgs::usv::HeadingOrder, ship: &ShipParams) -> Option<HeadingTarget> {
    let ok = o.valid
        && o.heading_rad.is_finite()
        && (0.0..=std::f64::consts::TAU).contains(&o.heading_rad)
        && o.rate_of_turn_radps.is_finite()
        && o.rate_of_turn_radps.abs() < 1.0
        && o.rudder_limit_rad.is_finite()
        && o.rudder_limit_rad > 0.0;
    ok.then(|| HeadingTarget {
        heading_rad: usv_navmath::angle::wrap_2pi(o.heading_rad),
        rate_of_turn_radps: o.rate_of_turn_radps,
        rudder_limit_rad: o.rudder_limit_rad.min(ship.rudder.max_angle_rad),
    })
}

/// PID heading autopilot (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct Autopilot {
    params: AutopilotParams,
    integral_rad_s: f64,
}

impl Autopilot {
    pub fn new(params: AutopilotParams) -> Autopilot {
        Autopilot { params, integral_rad_s: 0.0 }
    }

    /// (Kp, Kd \[s\], Ki \[1/s\]) for `ship` at surge speed `surge_mps`.
    pub fn gains(&self, ship: &ShipParams, surge_mps: f64) -> (f64, f64, f64) {
        let s = ship.speed_ratio(surge_mps);
        let k = ship.nomoto.k_per_s * s;
        let t = ((ship.nomoto.t1_s + ship.nomoto.t2_s - ship.nomoto.t3_s) / s).max(1.0);
        let (w, z) = (self.params.natural_frequency_radps, self.params.damping_ratio);
        let kp = w * w * t / k;
        let kd = ((2.0 * z * w * t - 1.0) / k).max(0.0);
        (kp, kd, w * kp / 10.0)
    }

    /// Rudder order \[rad\] for `target` from the ship's `state`, integrating over `dt_s`.
    pub fn rudder(&mut self, target: &HeadingTarget, state: &VesselState, ship: &ShipParams, dt_s: f64) -> f64 {
        let (kp, kd, ki) = self.gains(ship, state.surge_mps);
        let k = ship.nomoto.k_per_s * ship.speed_ratio(state.surge_mps);
        let e = ssa(target.heading_rad - state.total_heading_rad());
        let unlimited = kp * e
            + kd * (target.rate_of_turn_radps - state.total_yaw_rate_radps())
            + ki * self.integral_rad_s
            + target.rate_of_turn_radps / k;
        let limit = target.rudder_limit_rad;
        if unlimited.abs() < limit && dt_s.is_finite() && dt_s > 0.0 {
            self.integral_rad_s += e * dt_s;
        }
        unlimited.clamp(-limit, limit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use usv_msgs::usv::HeadingOrder;

    #[test]
    fn the_gate_follows_holds_and_goes_stale() {
        let mut g: OrderGate<f64> = OrderGate::new(2.0);
        assert_eq!((g.order(), g.state(0.0)), (None, OrderState::None));
        g.offer(Some(0.1), 1.0);
        assert_eq!((g.order(), g.state(2.9)), (Some(0.1), OrderState::Fresh));
        g.offer(None, 3.0);
        assert_eq!((g.order(), g.state(3.1)), (Some(0.1), OrderState::Stale));
        assert_eq!((g.accepted(), g.rejected()), (1, 1));
        g.offer(Some(-0.2), 4.0);
        assert_eq!((g.order(), g.state(4.0), g.age_s(5.5)), (Some(-0.2), OrderState::Fresh, Some(1.5)));
    }

    #[test]
    fn orders_a_gear_or_an_autopilot_would_not_take_are_refused() {
        let ship = ShipParams::mariner();
        let hard = ship.rudder.max_angle_rad;
        assert_eq!(valid_rudder_order(0.1, &ship), Some(0.1));
        assert_eq!(valid_rudder_order(-hard, &ship), Some(-hard));
        for bad in [f64::NAN, f64::INFINITY, hard + 0.01, -1.0] {
            assert_eq!(valid_rudder_order(bad, &ship), None, "{bad}");
        }
        let good = HeadingOrder { valid: true, heading_rad: 1.0, rudder_limit_rad: 1.0, ..HeadingOrder::default() };
        assert_eq!(valid_heading_order(&good, &ship).map(|t| t.rudder_limit_rad), Some(hard));
        for bad in [
            HeadingOrder { valid: false, ..good.clone() },
            HeadingOrder { heading_rad: f64::NAN, ..good.clone() },
            HeadingOrder { heading_rad: 7.0, ..good.clone() },
            HeadingOrder { rate_of_turn_radps: f64::INFINITY, ..good.clone() },
            HeadingOrder { rudder_limit_rad: 0.0, ..good.clone() },
        ] {
            assert!(valid_heading_order(&bad, &ship).is_none(), "{bad:?}");
        }
    }

    #[test]
    fn gains_are_those_of_the_track_controller_for_the_same_ship() {
        // The closed-loop tests of the track controller print kp = 4.853,
        // kd = 73.89 for K = 0.0743, T = 36.0 s at ωn = 0.1, ζ = 0.9.
        let mut ship = ShipParams::from_nomoto(183.0, 8.18, 0.074_3, 30.04, 6.01, 0.0);
        ship.speed_scaling = false;
        let ap = Autopilot::new(AutopilotParams { natural_frequency_radps: 0.1, damping_ratio: 0.9 });
        let (kp, kd, ki) = ap.gains(&ship, 8.18);
        assert!((kp - 4.852).abs() < 0.01 && (kd - 73.88).abs() < 0.05, "{kp} {kd}");
        assert!((ki - kp * 0.01).abs() < 1e-12);
    }
}
