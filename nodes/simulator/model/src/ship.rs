//! Ship parameters: heading dynamics (Nomoto + Norrbin), surge, sway, rudder,
//! leeway; the reference ships.
//!
//! # Heading
//!
//! Second-order Nomoto with Norrbin's cubic manoeuvring term (Fossen 2011,
//! §7.2; Norrbin 1963):
//!
//! ```text
//! T1·T2·r̈ + (T1 + T2)·ṙ + r + α·r³ = K·(δ + T3·δ̇)        ψ̇ = r
//! ```
//!
//! r is the rate of turn \[rad/s\] (positive clockwise seen from above, so
//! heading increases), δ the actual rudder angle \[rad\] (positive to
//! starboard) and δ̇ its rate from the servo. `T2 = 0` leaves the first-order
//! model `T1·ṙ + r + α·r³ = K·(δ + T3·δ̇)`; `α = 0, T3 = 0` is the planner's
//! two-pole turn model (seed 003).
//!
//! **Speed scaling** (on for the reference ships, [`ShipParams::speed_scaling`]):
//! K, T and α are given at the reference speed U0 and scale as the
//! non-dimensional Nomoto model demands (K = K'·U/L, T = T'·L/U, and the
//! Norrbin term α'·r'³ with r' = r·L/U): with s = U/U0,
//!
//! ```text
//! K(U) = K0·s,  Ti(U) = Ti0/s,  α(U) = α0/s²
//! ```
//!
//! so the steady turn has the same radius at every speed — what full-scale
//! trials show — and a ship slowed down in a turn turns more slowly, as the
//! MSS Mariner does (0.77°/s at U0 but 0.60°/s at the 6.04 m/s it keeps in
//! the 35° turn). s is floored at [`MIN_SPEED_RATIO`] so that a stopped ship
//! has finite (very slow) yaw dynamics instead of infinite time constants.
//!
//! # Surge
//!
//! ```text
//! U̇ = (Uc − U)/Tu − c·L·r²
//! ```
//!
//! U is the speed through the water along the hull \[m/s\], Uc the ordered
//! speed, Tu the surge time constant and c the turn speed-loss coefficient
//! \[-\]. The loss term is the centrifugal/drift drag of a turn: in the MSS
//! Mariner it comes mostly from the X'rv·r'·v' (= m·v·r) and X'vv·v'² terms,
//! and with v ∝ r·L in a turn both are ∝ L·r² (dimensional). In a steady
//! speed-scaled turn r = U/R, which gives U_ss from a quadratic with one
//! positive root — no runaway to zero speed. U is kept ≥ 0 (no astern).
//!
//! # Sway
//!
//! The CG slips outwards in a turn (the bow points into the turn, the drift
//! angle β): `v_turn = −cβ·L·r` \[m/s\], positive to starboard, so the
//! steady drift angle is atan(cβ·r·L/U). Leeway adds `U·tan α` (see
//! [`LeewayParams`]). Both are algebraic (no sway lag): a first-order sway
//! lag of 5 s to 20 s, tried on this model, changed its turning indices by
//! less than 2 %, so the extra state was left out.

use crate::ParamError;
use crate::servo::RudderParams;

/// Floor of the speed ratio U/U0 used in speed scaling.
pub const MIN_SPEED_RATIO: f64 = 0.1;

/// Nomoto–Norrbin heading model at the reference speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NomotoParams {
    /// Gain K \[1/s\], > 0: steady rate of turn per radian of rudder (linear part).
    pub k_per_s: f64,
    /// Dominant time constant T1 \[s\], > 0 (directionally unstable ships, T1 < 0, are not modelled).
    pub t1_s: f64,
    /// Second time constant T2 \[s\], ≥ 0; 0 = first-order model.
    pub t2_s: f64,
    /// Rudder lead T3 \[s\], ≥ 0.
    pub t3_s: f64,
    /// Norrbin's cubic coefficient α \[s²\], ≥ 0: H(r) = r + α·r³. 0 = linear.
    pub norrbin_alpha_s2: f64,
}

impl NomotoParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        let NomotoParams { k_per_s: k, t1_s, t2_s, t3_s, norrbin_alpha_s2: a } = *self;
        ParamError::check("nomoto.k_per_s", k, k > 0.0 && k < 10.0, "(0, 10)")?;
        ParamError::check("nomoto.t1_s", t1_s, (0.2..=10_000.0).contains(&t1_s), "[0.2, 10000]")?;
        ParamError::check("nomoto.t2_s", t2_s, t2_s == 0.0 || (0.2..=10_000.0).contains(&t2_s), "0 or [0.2, 10000]")?;
        ParamError::check("nomoto.t3_s", t3_s, (0.0..=10_000.0).contains(&t3_s), "[0, 10000]")?;
        ParamError::check("nomoto.norrbin_alpha_s2", a, (0.0..1e9).contains(&a), "[0, 1e9)")
    }

    /// Norrbin's α that makes the steady rate of turn `rate_radps` under the
    /// constant rudder `rudder_rad` (both at the reference speed):
    /// α = (K·δ − r)/r³. Needs 0 < r ≤ K·δ (the cubic can only slow the turn).
    pub fn norrbin_alpha_for_steady_rate(k_per_s: f64, rudder_rad: f64, rate_radps: f64) -> Result<f64, ParamError> {
        let linear = k_per_s * rudder_rad.abs();
        let r = rate_radps.abs();
        ParamError::check("steady rate of turn", rate_radps, r > 0.0 && r <= linear, "(0, K·|δ|]")?;
        Ok((linear - r) / (r * r * r))
    }

    /// Steady rate of turn \[rad/s\] under the constant rudder `rudder_rad` at
    /// the reference speed: the real root of α·r³ + r = K·δ.
    pub fn steady_rate_radps(&self, rudder_rad: f64) -> f64 {
        let target = self.k_per_s * rudder_rad;
        if self.norrbin_alpha_s2 == 0.0 {
            return target;
        }
        // Cardano for the depressed cubic r³ + p·r − q = 0 with p = 1/α > 0 (one real root).
        let p = 1.0 / self.norrbin_alpha_s2;
        let q = target / self.norrbin_alpha_s2;
        let d = (q * q / 4.0 + p * p * p / 27.0).sqrt();
        (q / 2.0 + d).cbrt() + (q / 2.0 - d).cbrt()
    }
}

/// Surge: first-order response to the speed order, loss in turns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurgeParams {
    /// Surge time constant Tu \[s\], > 0.
    pub time_constant_s: f64,
    /// Turn speed-loss coefficient c \[-\], ≥ 0: U̇ has the term −c·L·r².
    pub turn_loss: f64,
}

/// Wind leeway by Matusevich (seed 000 eq. 1, as in `drift-estimator-engine`):
///
/// ```text
/// α = −Kw·(Va/U)²·sin q      (radians; the seed writes α° = Kw°·(Va/V)²·sin q)
/// ```
///
/// Va is the apparent wind speed, U the speed through the water and q the
/// direction the apparent wind comes FROM, clockwise from the bow. Sign: α is
/// positive when the ship is set to **starboard**, so wind from port
/// (sin q < 0) gives α > 0. The leeway is a sway velocity `U·tan α` across
/// the hull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeewayParams {
    /// Kw \[rad\], ≥ 0: |α| at a beam wind as strong as the ship's speed. 0 = no leeway.
    pub coefficient_rad: f64,
    /// |α| is clamped to this \[rad\], in [0, 0.5]: the formula grows as
    /// (Va/U)² and means nothing when the ship barely moves.
    pub max_rad: f64,
    /// Below this speed through water \[m/s\] (> 0) there is no leeway.
    pub min_speed_mps: f64,
}

impl Default for LeewayParams {
    /// No leeway (Kw = 0); limits 0.26 rad (15°) and 0.5 m/s.
    fn default() -> LeewayParams {
        LeewayParams { coefficient_rad: 0.0, max_rad: 15f64.to_radians(), min_speed_mps: 0.5 }
    }
}

impl LeewayParams {
    /// Leeway angle α \[rad\] (+ = set to starboard) for the apparent wind
    /// `apparent_from_rel_rad` (FROM, clockwise from the bow) of speed
    /// `apparent_speed_mps` on a ship making `water_speed_mps` through the water.
    pub fn leeway_rad(&self, apparent_from_rel_rad: f64, apparent_speed_mps: f64, water_speed_mps: f64) -> f64 {
        if self.coefficient_rad == 0.0 || water_speed_mps < self.min_speed_mps {
            return 0.0;
        }
        let ratio = apparent_speed_mps / water_speed_mps;
        (-self.coefficient_rad * ratio * ratio * apparent_from_rel_rad.sin()).clamp(-self.max_rad, self.max_rad)
    }
}

/// One row of a turning table at the reference speed: the steady rate of
/// turn under a constant rudder and the two Nomoto time constants (seed 003's
/// aω, T1, T2; the planner's `TurnModel`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurningRow {
    /// Rudder angle \[rad\], > 0.
    pub rudder_rad: f64,
    /// Steady rate of turn aω \[rad/s\], > 0.
    pub steady_rate_radps: f64,
    /// T1 \[s\], > 0.
    pub t1_s: f64,
    /// T2 \[s\], ≥ 0.
    pub t2_s: f64,
}

/// A steady turn: rudder angle \[rad\] and steady rate of turn \[rad/s\] at
/// the reference speed, both > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyTurn {
    pub rudder_rad: f64,
    pub steady_rate_radps: f64,
}

/// The speed kept in a steady turn: at `rudder_rad`, turning at
/// `steady_rate_radps`, the ship keeps `speed_ratio` (in (0, 1]) of its
/// speed (seed 001 eq. 2 in the planner).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnSpeedLoss {
    pub rudder_rad: f64,
    pub steady_rate_radps: f64,
    pub speed_ratio: f64,
}

/// Everything that makes one simulated ship.
#[derive(Debug, Clone, PartialEq)]
pub struct ShipParams {
    /// For reports.
    pub name: String,
    /// Length between perpendiculars L \[m\], > 0 (scales sway and speed loss).
    pub length_m: f64,
    /// Reference speed U0 \[m/s\], > 0, at which [`ShipParams::nomoto`] holds.
    pub reference_speed_mps: f64,
    pub nomoto: NomotoParams,
    /// Scale K, T and α with U/U0 (module doc). Off: they hold at every speed.
    pub speed_scaling: bool,
    pub rudder: RudderParams,
    pub surge: SurgeParams,
    /// Turn drift coefficient cβ \[-\], ≥ 0: sway v = −cβ·L·r.
    pub turn_drift: f64,
    pub leeway: LeewayParams,
}

impl Default for ShipParams {
    /// The Mariner ([`ShipParams::mariner`]).
    fn default() -> ShipParams {
        ShipParams::mariner()
    }
}

/// Figures of Fossen's MSS Mariner (`VESSELS/mariner.m`, Chislett and
/// Strøm-Tejsen 1965) and its manoeuvres, used to build and to check
/// [`ShipParams::mariner`].
pub mod mariner {
    /// L = 160.93 m (mariner.m).
    pub const LENGTH_M: f64 = 160.93;
    /// U0 = 15 kn = 7.7175 m/s (mariner.m).
    pub const SPEED_MPS: f64 = 7.7175;
    /// Nomoto K \[1/s\] (Fossen 2011, Table 7.2 after Åström and Källström:
    /// K' = 3.86 → K = K'·U0/L).
    pub const K_PER_S: f64 = 0.185;
    /// Nomoto T1 \[s\] (T1' = 5.66).
    pub const T1_S: f64 = 118.0;
    /// Nomoto T2 \[s\] (T2' = 0.38).
    pub const T2_S: f64 = 7.8;
    /// Nomoto T3 \[s\] (T3' = 0.89).
    pub const T3_S: f64 = 18.5;
    /// Steady rate of turn under 35° rudder at U0 \[deg/s\]: U0/R with the
    /// MSS steady radius R = 576 m (7.7175/576 = 0.768°/s). The nonlinear MSS
    /// Mariner actually turns at 0.60°/s because it has slowed to 6.04 m/s;
    /// with speed scaling both are the same radius.
    pub const STEADY_RATE_35_AT_U0_DEG_S: f64 = 0.77;
    /// Rudder rate of mariner.m (`Ddelta_max = 5` deg/s).
    pub const RUDDER_RATE_DEG_S: f64 = 5.0;
    /// Servo time constant of mariner.m (`delta_dot = delta_c − delta`, i.e. 1 s).
    pub const RUDDER_TIME_CONSTANT_S: f64 = 1.0;
    /// Surge time constant \[s\]: m'11/|X'u|·L/U0 of mariner.m, with
    /// m'11 = m' − X'u̇ = (798 + 42)·10⁻⁵ and X'u = −184·10⁻⁵ (95.2 s).
    pub const SURGE_TIME_CONSTANT_S: f64 = (798.0 + 42.0) / 184.0 * LENGTH_M / SPEED_MPS;
    /// Steady speed through the water in the 35° turn \[m/s\] of the MSS
    /// Mariner (`turncircle('mariner', …)` of ExTurnCircle.m, the end value of
    /// its U plot; 0.78·U0).
    pub const STEADY_SPEED_35_MPS: f64 = 6.04;
    /// Steady drift angle in the 35° turn \[deg\] of the same run (atan(v/u)).
    pub const STEADY_DRIFT_35_DEG: f64 = 6.86;
    /// Leeway coefficient Kw \[rad\]: ASSUMED (mariner.m has no wind model).
    /// Matusevich's formula for a loaded general cargo ship of this size
    /// (δ = 0.6, d/L = 0.05, Q/(L·d) ≈ 1.2) gives (0.06 − 0.025)·√1.2 = 0.038.
    pub const LEEWAY_KW_RAD: f64 = 0.04;

    /// MSS `turncircle('mariner', …)` as printed by ExTurnCircle.m (35°
    /// rudder ordered at t = 100 s, Euler, h = 0.1 s): steady turning radius \[m\].
    pub const MSS_STEADY_RADIUS_M: f64 = 576.0;
    /// … advance at 90° \[m\].
    pub const MSS_ADVANCE_M: f64 = 679.0;
    /// … transfer at 90° \[m\].
    pub const MSS_TRANSFER_M: f64 = 389.0;
    /// … tactical diameter (transfer at 180°) \[m\].
    pub const MSS_TACTICAL_DIAMETER_M: f64 = 1027.0;
    /// MSS `zigzag('mariner', …)`, 10°/10°: first overshoot \[deg\].
    pub const MSS_ZIGZAG_10_FIRST_DEG: f64 = 5.0;
    /// … 10°/10°: second overshoot \[deg\].
    pub const MSS_ZIGZAG_10_SECOND_DEG: f64 = 4.5;
    /// … 20°/20°: first overshoot \[deg\].
    pub const MSS_ZIGZAG_20_FIRST_DEG: f64 = 7.9;
    /// … 20°/20°: second overshoot \[deg\].
    pub const MSS_ZIGZAG_20_SECOND_DEG: f64 = 6.4;
}

impl ShipParams {
    /// Fossen's MSS Mariner class cargo ship (L = 160.93 m, 15 kn):
    /// - Nomoto K = 0.185 1/s, T1 = 118 s, T2 = 7.8 s, T3 = 18.5 s (Fossen
    ///   2011, Table 7.2), speed-scaled;
    /// - Norrbin α from the steady 35° turn, 0.77°/s at U0 (α ≈ 4.1·10⁴ s²;
    ///   a linear K would give 6.5°/s);
    /// - rudder 35° hard over, 5°/s, 1 s servo lag (mariner.m);
    /// - surge Tu = 95.2 s (mariner.m's X'u), speed loss c so that the
    ///   steady 35° turn keeps 6.04 m/s, turn drift cβ so that its drift
    ///   angle is 6.86° (both from the MSS run);
    /// - leeway Kw = 0.04 rad, assumed.
    pub fn mariner() -> ShipParams {
        use mariner::*;
        let d35 = 35f64.to_radians();
        let r0 = STEADY_RATE_35_AT_U0_DEG_S.to_radians();
        // The constants are consistent (0 < r0 < K·δ); a failure would be a
        // programming error, so fall back to linear rather than panic.
        let alpha = NomotoParams::norrbin_alpha_for_steady_rate(K_PER_S, d35, r0).unwrap_or(0.0);
        let beta = STEADY_DRIFT_35_DEG.to_radians();
        // Steady turn of the speed-scaled model: surge u = U·cos β, rate
        // r = (u/U0)·r0. The drift and loss coefficients that reproduce MSS's
        // steady speed and drift angle there:
        let u_ss = STEADY_SPEED_35_MPS * beta.cos();
        let r_ss = u_ss / SPEED_MPS * r0;
        let turn_drift = beta.tan() * u_ss / (LENGTH_M * r_ss);
        let turn_loss = (SPEED_MPS - u_ss) / (SURGE_TIME_CONSTANT_S * LENGTH_M * r_ss * r_ss);
        ShipParams {
            name: "MSS Mariner".to_owned(),
            length_m: LENGTH_M,
            reference_speed_mps: SPEED_MPS,
            nomoto: NomotoParams { k_per_s: K_PER_S, t1_s: T1_S, t2_s: T2_S, t3_s: T3_S, norrbin_alpha_s2: alpha },
            speed_scaling: true,
            rudder: RudderParams {
                max_angle_rad: d35,
                max_rate_radps: RUDDER_RATE_DEG_S.to_radians(),
                time_constant_s: RUDDER_TIME_CONSTANT_S,
            },
            surge: SurgeParams { time_constant_s: SURGE_TIME_CONSTANT_S, turn_loss },
            turn_drift,
            leeway: LeewayParams { coefficient_rad: LEEWAY_KW_RAD, ..LeewayParams::default() },
        }
    }

    /// Any ship from plain Nomoto parameters at the speed `speed_mps`:
    /// linear (α = 0), speed-scaled, default rudder (35°, 2.33°/s, pure rate
    /// limit), surge time constant 4.6·L/U (the Mariner's non-dimensional
    /// m'11/|X'u|, typical of displacement hulls), no speed loss, no drift,
    /// no leeway. Change fields or use the `with_` methods for more;
    /// [`crate::Vessel::new`] validates.
    pub fn from_nomoto(length_m: f64, speed_mps: f64, k_per_s: f64, t1_s: f64, t2_s: f64, t3_s: f64) -> ShipParams {
        ShipParams {
            name: "Nomoto ship".to_owned(),
            length_m,
            reference_speed_mps: speed_mps,
            nomoto: NomotoParams { k_per_s, t1_s, t2_s, t3_s, norrbin_alpha_s2: 0.0 },
            speed_scaling: true,
            rudder: RudderParams::default(),
            surge: SurgeParams { time_constant_s: 4.6 * length_m / speed_mps, turn_loss: 0.0 },
            turn_drift: 0.0,
            leeway: LeewayParams::default(),
        }
    }

    /// A ship fitted to two rows of a turning table and the speed kept in a
    /// steady turn — what a manoeuvring booklet or the planner's ship file
    /// gives (`vessel-sim` builds its ship from a planner ship file this way,
    /// and the track controller's closed-loop tests use the same fit):
    ///
    /// - K and Norrbin's α from the two steady rates: r + α·r³ = K·δ at both
    ///   rows, so α = (r_b·δ_a − r_a·δ_b)/(r_a³·δ_b − r_b³·δ_a) and
    ///   K = (r_a + α·r_a³)/δ_a. A table that is linear or convex in δ (α ≤ 0)
    ///   gives α = 0 and K from the small row: the cubic can only flatten
    ///   the r–δ curve;
    /// - T1, T2 from the small row, T3 = 0 (the planner's two-pole model);
    /// - the turn speed loss c so that a steady turn at `speed.steady_rate_radps`
    ///   keeps `speed.speed_ratio`·U0 (c = (U0 − U_ss)/(Tu·L·r²), with the rate
    ///   of the table's row, not the fitted model's);
    /// - the rest as [`ShipParams::from_nomoto`]: speed-scaled, default
    ///   rudder (35°, 2.33°/s), Tu = 4.6·L/U0, no turn drift, no leeway.
    ///
    /// All rates and time constants are at the reference speed `speed_mps`.
    /// Refused (naming the value) when a rate, angle or time constant is not
    /// positive and finite, the large row is not at more rudder than the
    /// small one, or the speed ratio is not in (0, 1]; the result is
    /// validated as [`crate::Vessel::new`] would.
    pub fn from_turning_rows(
        length_m: f64,
        speed_mps: f64,
        small: TurningRow,
        large: SteadyTurn,
        speed: TurnSpeedLoss,
    ) -> Result<ShipParams, ParamError> {
        let positive = |name: &'static str, v: f64| ParamError::check(name, v, v.is_finite() && v > 0.0, "> 0");
        positive("small row rudder_rad", small.rudder_rad)?;
        positive("small row steady_rate_radps", small.steady_rate_radps)?;
        positive("small row t1_s", small.t1_s)?;
        ParamError::check("small row t2_s", small.t2_s, small.t2_s.is_finite() && small.t2_s >= 0.0, "≥ 0")?;
        ParamError::check(
            "large row rudder_rad",
            large.rudder_rad,
            large.rudder_rad.is_finite() && large.rudder_rad > small.rudder_rad,
            "> the small row's rudder",
        )?;
        positive("large row steady_rate_radps", large.steady_rate_radps)?;
        positive("speed loss rudder_rad", speed.rudder_rad)?;
        positive("speed loss steady_rate_radps", speed.steady_rate_radps)?;
        ParamError::check(
            "speed loss speed_ratio",
            speed.speed_ratio,
            speed.speed_ratio > 0.0 && speed.speed_ratio <= 1.0,
            "(0, 1]",
        )?;
        let (da, ra) = (small.rudder_rad, small.steady_rate_radps);
        let (db, rb) = (large.rudder_rad, large.steady_rate_radps);
        // r + α·r³ = K·δ at both rows; multiplied out by δa·δb.
        let alpha = ((rb * da - ra * db) / (ra.powi(3) * db - rb.powi(3) * da)).max(0.0);
        let alpha = if alpha.is_finite() { alpha } else { 0.0 };
        let k = (ra + alpha * ra.powi(3)) / da;
        let mut p = ShipParams::from_nomoto(length_m, speed_mps, k, small.t1_s, small.t2_s, 0.0);
        p.nomoto.norrbin_alpha_s2 = alpha;
        let u_ss = speed_mps * speed.speed_ratio;
        p.surge.turn_loss = p.turn_loss_for(speed_mps, u_ss, speed.steady_rate_radps);
        p.name = "Nomoto ship fitted to turning rows".to_owned();
        p.validate()?;
        Ok(p)
    }

    /// Sets Norrbin's α so that `rudder_rad` gives the steady rate of turn
    /// `rate_radps` at the reference speed (e.g. from a turning circle:
    /// rate = U0/R).
    pub fn with_steady_turn(mut self, rudder_rad: f64, rate_radps: f64) -> Result<ShipParams, ParamError> {
        self.nomoto.norrbin_alpha_s2 =
            NomotoParams::norrbin_alpha_for_steady_rate(self.nomoto.k_per_s, rudder_rad, rate_radps)?;
        Ok(self)
    }

    pub fn with_rudder(mut self, rudder: RudderParams) -> ShipParams {
        self.rudder = rudder;
        self
    }

    pub fn with_speed_scaling(mut self, on: bool) -> ShipParams {
        self.speed_scaling = on;
        self
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        let l = self.length_m;
        ParamError::check("length_m", l, (1.0..=500.0).contains(&l), "[1, 500]")?;
        let u = self.reference_speed_mps;
        ParamError::check("reference_speed_mps", u, u > 0.0 && u <= 30.0, "(0, 30]")?;
        self.nomoto.validate()?;
        self.rudder.validate()?;
        let s = self.surge;
        ParamError::check(
            "surge.time_constant_s",
            s.time_constant_s,
            (1.0..=10_000.0).contains(&s.time_constant_s),
            "[1, 10000]",
        )?;
        ParamError::check("surge.turn_loss", s.turn_loss, (0.0..=100.0).contains(&s.turn_loss), "[0, 100]")?;
        ParamError::check("turn_drift", self.turn_drift, (0.0..=10.0).contains(&self.turn_drift), "[0, 10]")?;
        let w = self.leeway;
        ParamError::check(
            "leeway.coefficient_rad",
            w.coefficient_rad,
            (0.0..=1.0).contains(&w.coefficient_rad),
            "[0, 1]",
        )?;
        ParamError::check("leeway.max_rad", w.max_rad, (0.0..=0.5).contains(&w.max_rad), "[0, 0.5]")?;
        ParamError::check(
            "leeway.min_speed_mps",
            w.min_speed_mps,
            w.min_speed_mps > 0.0 && w.min_speed_mps.is_finite(),
            "> 0",
        )
    }

    /// U/U0 used to scale K, T and α: 1 without speed scaling, else floored at
    /// [`MIN_SPEED_RATIO`].
    pub fn speed_ratio(&self, surge_mps: f64) -> f64 {
        if self.speed_scaling { (surge_mps / self.reference_speed_mps).max(MIN_SPEED_RATIO) } else { 1.0 }
    }

    /// Yaw acceleration r̈ (second order) or ṙ (first order, T2 = 0) of the
    /// Nomoto–Norrbin equation at surge speed `surge_mps`.
    pub(crate) fn yaw_derivative(&self, r: f64, r_dot: f64, delta: f64, delta_dot: f64, surge_mps: f64) -> f64 {
        let s = self.speed_ratio(surge_mps);
        let n = &self.nomoto;
        let k = n.k_per_s * s;
        let (t1, t2, t3) = (n.t1_s / s, n.t2_s / s, n.t3_s / s);
        let alpha = n.norrbin_alpha_s2 / (s * s);
        let forcing = k * (delta + t3 * delta_dot) - r - alpha * r * r * r;
        if n.t2_s == 0.0 { forcing / t1 } else { (forcing - (t1 + t2) * r_dot) / (t1 * t2) }
    }

    /// Steady turning radius \[m\] under the rudder `rudder_rad` as the
    /// Nomoto–Norrbin steady state gives it: U0 over the steady rate at U0
    /// (with speed scaling the same at every speed; the turn drift adds
    /// 1/cos β to the radius the manoeuvre harness measures). For reports.
    pub fn steady_radius_m(&self, rudder_rad: f64) -> f64 {
        self.reference_speed_mps / self.nomoto.steady_rate_radps(rudder_rad).abs()
    }

    /// The steady speed-loss coefficient c that makes a steady turn at rate
    /// `rate_radps` end at `steady_speed_mps` with order `order_mps`:
    /// c = (Uc − U)/(Tu·L·r²).
    pub fn turn_loss_for(&self, order_mps: f64, steady_speed_mps: f64, rate_radps: f64) -> f64 {
        (order_mps - steady_speed_mps) / (self.surge.time_constant_s * self.length_m * rate_radps * rate_radps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mariner_is_valid_and_its_derived_figures_are_as_documented() {
        let m = ShipParams::mariner();
        assert!(m.validate().is_ok());
        let d35 = 35f64.to_radians();
        // Linear K at 35°: 6.5°/s; with Norrbin 0.77°/s.
        assert!((m.nomoto.k_per_s * d35).to_degrees() > 6.4);
        assert!((m.nomoto.steady_rate_radps(d35).to_degrees() - 0.77).abs() < 1e-9);
        assert!((m.nomoto.norrbin_alpha_s2 - 4.1e4).abs() < 0.1e4, "α = {}", m.nomoto.norrbin_alpha_s2);
        assert!((m.surge.time_constant_s - 95.2).abs() < 0.05);
        assert!((m.turn_drift - 0.43).abs() < 0.01, "cβ = {}", m.turn_drift);
        assert!(m.surge.turn_loss > 0.5 && m.surge.turn_loss < 1.5, "c = {}", m.surge.turn_loss);
        assert!((m.steady_radius_m(d35) - 574.3).abs() < 0.5);
        let beta = mariner::STEADY_DRIFT_35_DEG.to_radians();
        let u_ss = mariner::STEADY_SPEED_35_MPS * beta.cos();
        let r_ss = u_ss / mariner::SPEED_MPS * mariner::STEADY_RATE_35_AT_U0_DEG_S.to_radians();
        assert!((m.turn_loss_for(mariner::SPEED_MPS, u_ss, r_ss) - m.surge.turn_loss).abs() < 1e-12);
    }

    #[test]
    fn norrbin_alpha_round_trip_and_limits() {
        let a = NomotoParams::norrbin_alpha_for_steady_rate(0.1, 0.3, 0.01);
        assert!(a.is_ok());
        let n = NomotoParams { k_per_s: 0.1, t1_s: 50.0, t2_s: 0.0, t3_s: 0.0, norrbin_alpha_s2: a.unwrap_or(0.0) };
        assert!((n.steady_rate_radps(0.3) - 0.01).abs() < 1e-15);
        assert!((n.steady_rate_radps(-0.3) + 0.01).abs() < 1e-15);
        // Faster than linear is impossible with α ≥ 0.
        assert!(NomotoParams::norrbin_alpha_for_steady_rate(0.1, 0.3, 0.031).is_err());
        assert!(NomotoParams::norrbin_alpha_for_steady_rate(0.1, 0.3, 0.0).is_err());
        assert!(NomotoParams::norrbin_alpha_for_steady_rate(0.1, 0.3, f64::NAN).is_err());
    }

    #[test]
    fn speed_scaling_keeps_the_steady_radius() {
        // At any constant speed ratio s the steady state of the scaled
        // equation is r = s·r0, so U/r = U0/r0.
        let m = ShipParams::mariner();
        let d = 20f64.to_radians();
        let r0 = m.nomoto.steady_rate_radps(d);
        for s in [0.3, 0.7, 1.0, 1.3] {
            let u = s * m.reference_speed_mps;
            let r = s * r0;
            assert!(m.yaw_derivative(r, 0.0, d, 0.0, u).abs() < 1e-15, "s = {s}");
        }
        let off = ShipParams::mariner().with_speed_scaling(false);
        assert!(off.yaw_derivative(r0, 0.0, d, 0.0, 0.5 * m.reference_speed_mps).abs() < 1e-15);
    }

    #[test]
    fn leeway_sign_and_limits() {
        let l = LeewayParams { coefficient_rad: 0.04, ..LeewayParams::default() };
        let port = 270f64.to_radians();
        let stbd = 90f64.to_radians();
        assert!((l.leeway_rad(port, 10.0, 5.0) - 0.16).abs() < 1e-12);
        assert!((l.leeway_rad(stbd, 10.0, 5.0) + 0.16).abs() < 1e-12);
        assert_eq!(l.leeway_rad(0.0, 10.0, 5.0), 0.0);
        assert_eq!(l.leeway_rad(port, 10.0, 0.1), 0.0);
        assert_eq!(l.leeway_rad(port, 100.0, 5.0), l.max_rad);
    }

    #[test]
    fn turning_rows_fit_reproduces_both_rows_and_the_speed_loss() {
        let (d5, d15, d10) = (5f64.to_radians(), 15f64.to_radians(), 10f64.to_radians());
        let (r5, r15, r10) = (0.357f64.to_radians(), 0.9082f64.to_radians(), 0.6435f64.to_radians());
        let u0 = 8.18;
        let p = ShipParams::from_turning_rows(
            183.0,
            u0,
            TurningRow { rudder_rad: d5, steady_rate_radps: r5, t1_s: 30.8, t2_s: 6.2 },
            SteadyTurn { rudder_rad: d15, steady_rate_radps: r15 },
            TurnSpeedLoss { rudder_rad: d10, steady_rate_radps: r10, speed_ratio: 0.8 },
        );
        let p = match p {
            Ok(p) => p,
            Err(e) => panic!("{e}"),
        };
        assert!((p.nomoto.steady_rate_radps(d5) - r5).abs() < 1e-12);
        assert!((p.nomoto.steady_rate_radps(d15) - r15).abs() < 1e-12);
        assert!(p.nomoto.norrbin_alpha_s2 > 0.0);
        assert_eq!((p.nomoto.t1_s, p.nomoto.t2_s, p.nomoto.t3_s), (30.8, 6.2, 0.0));
        // Steady surge balance at the loss row: (U0 − U)/Tu = c·L·r².
        let u = 0.8 * u0;
        let balance = (u0 - u) / p.surge.time_constant_s - p.surge.turn_loss * p.length_m * r10 * r10;
        assert!(balance.abs() < 1e-12);
        // A linear table gives α = 0 and K = r/δ.
        let lin = ShipParams::from_turning_rows(
            100.0,
            5.0,
            TurningRow { rudder_rad: d5, steady_rate_radps: 0.01, t1_s: 20.0, t2_s: 0.0 },
            SteadyTurn { rudder_rad: d15, steady_rate_radps: 0.03 },
            TurnSpeedLoss { rudder_rad: d10, steady_rate_radps: 0.02, speed_ratio: 1.0 },
        );
        let lin = lin.unwrap_or_else(|e| panic!("{e}"));
        assert!(lin.nomoto.norrbin_alpha_s2.abs() < 1e-9, "{}", lin.nomoto.norrbin_alpha_s2);
        assert!((lin.nomoto.k_per_s - 0.01 / d5).abs() < 1e-9);
        assert_eq!(lin.surge.turn_loss, 0.0);
        // Nonsense is refused.
        let bad = ShipParams::from_turning_rows(
            100.0,
            5.0,
            TurningRow { rudder_rad: d15, steady_rate_radps: 0.01, t1_s: 20.0, t2_s: 0.0 },
            SteadyTurn { rudder_rad: d5, steady_rate_radps: 0.03 },
            TurnSpeedLoss { rudder_rad: d10, steady_rate_radps: 0.02, speed_ratio: 1.0 },
        );
        assert!(bad.is_err());
        let bad = ShipParams::from_turning_rows(
            100.0,
            5.0,
            TurningRow { rudder_rad: d5, steady_rate_radps: f64::NAN, t1_s: 20.0, t2_s: 0.0 },
            SteadyTurn { rudder_rad: d15, steady_rate_radps: 0.03 },
            TurnSpeedLoss { rudder_rad: d10, steady_rate_radps: 0.02, speed_ratio: 1.0 },
        );
        assert!(bad.is_err());
    }

    #[test]
    fn validation_rejects_nonsense() {
        assert!(ShipParams::from_nomoto(50.0, 5.0, 0.1, 30.0, 3.0, 5.0).validate().is_ok());
        assert!(ShipParams::from_nomoto(50.0, 5.0, 0.1, 30.0, 0.0, 0.0).validate().is_ok());
        for bad in [
            ShipParams::from_nomoto(f64::NAN, 5.0, 0.1, 30.0, 3.0, 5.0),
            ShipParams::from_nomoto(50.0, 0.0, 0.1, 30.0, 3.0, 5.0),
            ShipParams::from_nomoto(50.0, 5.0, -0.1, 30.0, 3.0, 5.0),
            ShipParams::from_nomoto(50.0, 5.0, 0.1, -30.0, 3.0, 5.0),
            ShipParams::from_nomoto(50.0, 5.0, 0.1, 30.0, 0.01, 5.0),
            ShipParams::from_nomoto(50.0, 5.0, 0.1, 30.0, 3.0, f64::INFINITY),
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
        let mut m = ShipParams::mariner();
        m.leeway.max_rad = 1.0;
        assert!(m.validate().is_err());
    }
}
