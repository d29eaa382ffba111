//! Geodetic positions, Earth-centred Earth-fixed (ECEF) coordinates and the
//! local NED frame.
//!
//! Offsets are exact through ECEF: the point is moved along the straight
//! vector in space. [`offset_ned_mn`] is the seeds' small-offset method (divide
//! by the radii of curvature) done right, kept to measure against: its error
//! grows as d²·tan φ/(2N) (0.2 mm·tan φ at 50 m, 78 mm·tan φ at 1 km), from
//! treating the east axis as the parallel when it is a great circle.

use crate::ellipsoid::Ellipsoid;
use nalgebra::{Matrix3, Rotation3, Vector3};
use std::f64::consts::FRAC_PI_2;

/// A geodetic position: latitude and longitude \[rad\] (positive north and
/// east) and height above the ellipsoid \[m\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GeoPoint {
    pub lat_rad: f64,
    pub lon_rad: f64,
    pub alt_m: f64,
}

impl GeoPoint {
    pub fn new(lat_rad: f64, lon_rad: f64, alt_m: f64) -> GeoPoint {
        GeoPoint { lat_rad, lon_rad, alt_m }
    }

    /// From degrees, for the human edge and `NavSatFix` (whose latitude and
    /// longitude are degrees by the ROS standard).
    pub fn from_degrees(lat_deg: f64, lon_deg: f64, alt_m: f64) -> GeoPoint {
        GeoPoint { lat_rad: lat_deg.to_radians(), lon_rad: lon_deg.to_radians(), alt_m }
    }

    /// All three coordinates finite.
    pub fn is_finite(&self) -> bool {
        self.lat_rad.is_finite() && self.lon_rad.is_finite() && self.alt_m.is_finite()
    }

    /// Finite, |latitude| ≤ π/2 and |longitude| ≤ π (any height).
    pub fn is_valid(&self) -> bool {
        self.is_finite() && self.lat_rad.abs() <= FRAC_PI_2 && self.lon_rad.abs() <= std::f64::consts::PI
    }
}

/// Geodetic to ECEF \[m\].
pub fn geodetic_to_ecef(ell: &Ellipsoid, p: &GeoPoint) -> Vector3<f64> {
    let (sphi, cphi) = p.lat_rad.sin_cos();
    let (slam, clam) = p.lon_rad.sin_cos();
    let n = ell.prime_vertical_radius(p.lat_rad);
    let r = (n + p.alt_m) * cphi;
    Vector3::new(r * clam, r * slam, (n * (1.0 - ell.e2()) + p.alt_m) * sphi)
}

/// ECEF \[m\] to geodetic. Bowring's parametric-latitude iteration run to
/// convergence (|Δβ| < 1e-15 rad, 2–3 steps near the surface), then the height
/// from the form h = p·cos φ + z·sin φ − a·√(1 − e² sin²φ), which has no 1/cos φ
/// and so holds at the poles. Unique and exact outside the evolute of the
/// meridian ellipse (everything farther than ~43 km from the Earth's centre);
/// the centre itself returns latitude 0 and height −a.
pub fn ecef_to_geodetic(ell: &Ellipsoid, ecef: &Vector3<f64>) -> GeoPoint {
    let (x, y, z) = (ecef.x, ecef.y, ecef.z);
    let p = x.hypot(y);
    let lon = y.atan2(x);
    if p == 0.0 && z == 0.0 {
        return GeoPoint::new(0.0, lon, -ell.a_m);
    }
    let a = ell.a_m;
    let b = ell.b_m();
    let e2 = ell.e2();
    let ep2 = ell.ep2();
    let one_f = 1.0 - ell.f;
    let mut beta = z.atan2(one_f * p);
    let mut phi = beta;
    for _ in 0..10 {
        let (sb, cb) = beta.sin_cos();
        phi = (z + ep2 * b * sb * sb * sb).atan2(p - e2 * a * cb * cb * cb);
        let next = (one_f * phi.sin()).atan2(phi.cos());
        let done = (next - beta).abs() < 1e-15;
        beta = next;
        if done {
            break;
        }
    }
    let (sphi, cphi) = phi.sin_cos();
    let h = p * cphi + z * sphi - a * (1.0 - e2 * sphi * sphi).sqrt();
    GeoPoint::new(phi, lon, h)
}

/// The rotation from the local NED frame at `p` to ECEF: its columns are the
/// north, east and down unit vectors in ECEF. Transpose it for ECEF → NED.
pub fn ned_to_ecef_rotation(p: &GeoPoint) -> Rotation3<f64> {
    let (sphi, cphi) = p.lat_rad.sin_cos();
    let (slam, clam) = p.lon_rad.sin_cos();
    let north = Vector3::new(-sphi * clam, -sphi * slam, cphi);
    let east = Vector3::new(-slam, clam, 0.0);
    let down = Vector3::new(-cphi * clam, -cphi * slam, -sphi);
    Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[north, east, down]))
}

/// The point reached from `p` by the straight offset `ned` \[m\] in the NED
/// frame at `p`. Exact for any length (through ECEF); the result's height
/// includes the Earth's curvature (50 m level gives +0.2 mm).
pub fn offset_ned(ell: &Ellipsoid, p: &GeoPoint, ned: &Vector3<f64>) -> GeoPoint {
    let ecef = geodetic_to_ecef(ell, p) + ned_to_ecef_rotation(p) * ned;
    ecef_to_geodetic(ell, &ecef)
}

/// The straight vector from `a` to `b` in the NED frame at `a` \[m\]. Exact;
/// the inverse of [`offset_ned`].
pub fn ned_between(ell: &Ellipsoid, a: &GeoPoint, b: &GeoPoint) -> Vector3<f64> {
    let d = geodetic_to_ecef(ell, b) - geodetic_to_ecef(ell, a);
    ned_to_ecef_rotation(a).inverse() * d
}

/// The seeds' small-offset method (001, eq. 9–13) done right: φ += dN/(M + h),
/// λ += dE/((N + h)·cos φ), h −= dD. The original adds the east offset to the
/// longitude without 1/cos φ and uses one radius for both axes. For comparison
/// and quick estimates only; error ≈ d²·tan φ/(2N), and it diverges at the poles.
pub fn offset_ned_mn(ell: &Ellipsoid, p: &GeoPoint, ned: &Vector3<f64>) -> GeoPoint {
    let m = ell.meridian_radius(p.lat_rad) + p.alt_m;
    let n = ell.prime_vertical_radius(p.lat_rad) + p.alt_m;
    GeoPoint::new(
        p.lat_rad + ned.x / m,
        crate::angle::wrap_pi(p.lon_rad + ned.y / (n * p.lat_rad.cos())),
        p.alt_m - ned.z,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn ecef_reference_points() {
        let w = Ellipsoid::WGS84;
        let v = geodetic_to_ecef(&w, &GeoPoint::new(0.0, 0.0, 0.0));
        assert_abs_diff_eq!(v, Vector3::new(w.a_m, 0.0, 0.0), epsilon = 1e-9);
        let v = geodetic_to_ecef(&w, &GeoPoint::new(FRAC_PI_2, 0.0, 10.0));
        assert_abs_diff_eq!(v.z, w.b_m() + 10.0, epsilon = 1e-9);
        assert_abs_diff_eq!(v.x, 0.0, epsilon = 1e-9);
        let back = ecef_to_geodetic(&w, &Vector3::new(0.0, 0.0, -w.b_m() - 5.0));
        assert_abs_diff_eq!(back.lat_rad, -FRAC_PI_2, epsilon = 1e-15);
        assert_abs_diff_eq!(back.alt_m, 5.0, epsilon = 1e-9);
        let centre = ecef_to_geodetic(&w, &Vector3::zeros());
        assert!(centre.is_finite());
    }

    #[test]
    fn ned_rotation_is_orthonormal_and_points_the_right_way() {
        let p = GeoPoint::from_degrees(0.0, 90.0, 0.0);
        let r = ned_to_ecef_rotation(&p);
        // At (0°, 90°E): north is +z, east is −x, down is −y.
        assert_abs_diff_eq!(r * Vector3::x(), Vector3::z(), epsilon = 1e-15);
        assert_abs_diff_eq!(r * Vector3::y(), -Vector3::x(), epsilon = 1e-15);
        assert_abs_diff_eq!(r * Vector3::z(), -Vector3::y(), epsilon = 1e-15);
        let q = GeoPoint::from_degrees(-37.0, 144.0, 0.0);
        let m = ned_to_ecef_rotation(&q);
        assert_abs_diff_eq!(m.matrix() * m.matrix().transpose(), Matrix3::identity(), epsilon = 1e-15);
        assert_abs_diff_eq!(m.matrix().determinant(), 1.0, epsilon = 1e-15);
    }
}
