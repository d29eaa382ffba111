//! Units and angles at the NMEA edge.
//!
//! Angles and the knot / nautical-mile constants come from `usv-navmath`
//! (`angle`, `units`), the stack's one place for them; this module adds the
//! few NMEA-only units (km/h, statute mph, feet, fathoms, °/min) and makes
//! the wrappers total: a non-finite input gives 0 instead of NaN (the bridge
//! never feeds them one — every number is checked where it is parsed — but
//! nothing NaN can leave this crate even if that changed).

use usv_navmath::angle;

/// One international knot \[m/s\] (1852 m per hour).
pub const KNOT_MPS: f64 = usv_navmath::units::KNOT_MPS;
/// One international nautical mile \[m\].
pub const NAUTICAL_MILE_M: f64 = usv_navmath::units::NMI_M;
/// One kilometre per hour \[m/s\].
pub const KMH_MPS: f64 = 1000.0 / 3600.0;
/// One statute mile per hour \[m/s\] (1609.344 m per hour).
pub const MPH_MPS: f64 = 1609.344 / 3600.0;
/// One international foot \[m\].
pub const FOOT_M: f64 = 0.3048;
/// One fathom (6 ft) \[m\].
pub const FATHOM_M: f64 = 1.8288;

/// Degrees to radians.
pub fn deg_to_rad(deg: f64) -> f64 {
    usv_navmath::units::deg_to_rad(deg)
}

/// Wraps an angle into [0, 2π) \[rad\]. Non-finite input gives 0 (never NaN out).
pub fn wrap_2pi(a: f64) -> f64 {
    if a.is_finite() { angle::wrap_2pi(a) } else { 0.0 }
}

/// Smallest signed angle: wraps into (-π, π] \[rad\]. Non-finite input gives 0.
pub fn wrap_pi(a: f64) -> f64 {
    if a.is_finite() { angle::wrap_pi(a) } else { 0.0 }
}

/// Rate of turn: degrees per minute to radians per second.
pub fn deg_per_min_to_radps(r: f64) -> f64 {
    r.to_radians() / 60.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    #[test]
    fn wrap_tables() {
        let cases_2pi = [(0.0, 0.0), (TAU, 0.0), (-0.5 * PI, 1.5 * PI), (3.0 * PI, PI), (-1e-18, 0.0), (f64::NAN, 0.0)];
        for (a, want) in cases_2pi {
            let got = wrap_2pi(a);
            assert!((got - want).abs() < 1e-12, "wrap_2pi({a}) = {got}, want {want}");
            assert!((0.0..TAU).contains(&got));
        }
        let cases_pi =
            [(PI, PI), (-PI, PI), (1.5 * PI, -0.5 * PI), (359f64.to_radians() - 1f64.to_radians(), -2f64.to_radians())];
        for (a, want) in cases_pi {
            let got = wrap_pi(a);
            assert!((got - want).abs() < 1e-12, "wrap_pi({a}) = {got}, want {want}");
        }
    }

    #[test]
    fn unit_constants() {
        assert!((KNOT_MPS - 0.514_444_444).abs() < 1e-9);
        assert!((10.0 * KMH_MPS - 2.777_777_78).abs() < 1e-8);
        assert!((deg_per_min_to_radps(60.0) - 1f64.to_radians()).abs() < 1e-15);
    }
}
