//! Units of the human edge and their conversions to SI.
//!
//! Navigators speak nautical miles, cables, knots and degrees; the stack
//! computes in metres, m/s and radians. These are the only conversions.

/// One international nautical mile \[m\] (exact, by definition since 1929).
pub const NMI_M: f64 = 1852.0;
/// One cable \[m\]: a tenth of a nautical mile (the seeds' "кбт").
pub const CABLE_M: f64 = 185.2;
/// One knot \[m/s\] (exact: 1852 m per 3600 s).
pub const KNOT_MPS: f64 = 1852.0 / 3600.0;

/// Degrees to radians.
pub fn deg_to_rad(deg: f64) -> f64 {
    deg.to_radians()
}

/// Radians to degrees.
pub fn rad_to_deg(rad: f64) -> f64 {
    rad.to_degrees()
}

/// Knots to m/s.
pub fn knots_to_mps(knots: f64) -> f64 {
    knots * KNOT_MPS
}

/// m/s to knots.
pub fn mps_to_knots(mps: f64) -> f64 {
    mps / KNOT_MPS
}

/// Cables to metres.
pub fn cables_to_m(cables: f64) -> f64 {
    cables * CABLE_M
}

/// Metres to cables.
pub fn m_to_cables(m: f64) -> f64 {
    m / CABLE_M
}

/// Nautical miles to metres.
pub fn nmi_to_m(nmi: f64) -> f64 {
    nmi * NMI_M
}

/// Metres to nautical miles.
pub fn m_to_nmi(m: f64) -> f64 {
    m / NMI_M
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn conversion_table() {
        // (knots, m/s): 1 kn is exactly 1852/3600 m/s.
        for (kn, mps) in [(0.0, 0.0), (1.0, 0.514_444_444_444_444_4), (10.0, 5.144_444_444_444_445), (-3.6, -1.852)] {
            assert_relative_eq!(knots_to_mps(kn), mps, max_relative = 1e-15);
            assert_relative_eq!(mps_to_knots(mps), kn, max_relative = 1e-15);
        }
        for (cab, m) in [(0.2, 37.04), (1.0, 185.2), (10.0, 1852.0)] {
            assert_relative_eq!(cables_to_m(cab), m, max_relative = 1e-15);
            assert_relative_eq!(m_to_cables(m), cab, max_relative = 1e-15);
        }
        assert_relative_eq!(nmi_to_m(m_to_nmi(12_345.6)), 12_345.6, max_relative = 1e-15);
        assert_relative_eq!(cables_to_m(10.0), nmi_to_m(1.0), max_relative = 1e-15);
        for (deg, rad) in [
            (0.0, 0.0),
            (90.0, std::f64::consts::FRAC_PI_2),
            (180.0, std::f64::consts::PI),
            (-45.0, -std::f64::consts::FRAC_PI_4),
        ] {
            assert_relative_eq!(deg_to_rad(deg), rad, max_relative = 1e-15);
            assert_relative_eq!(rad_to_deg(rad), deg, max_relative = 1e-15);
        }
    }
}
