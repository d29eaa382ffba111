//! The local plane the areas are worked in: the horizontal part of the NED
//! frame at an origin near the middle of the areas (an orthographic
//! projection onto the tangent plane, through ECEF: `usv_navmath::geodetic`).
//!
//! Why this projection: it is a linear map of ECEF, so a straight line in
//! space (a short chord of a track) stays straight in the plane; it has no
//! singularity at the antimeridian or the poles; and its error is small and
//! easy to state. The radial scale at a distance ρ from the origin is
//! cos(ρ/R), the tangential scale 1: a length measured in the plane near a
//! point ρ from the origin is short by at most 1 − cos(ρ/R) ≈ ρ²/(2R²) of
//! itself — 1.2·10⁻⁶ (1.2 mm per km) at ρ = 10 km, 1.2·10⁻⁴ at the 100 km
//! limit of [`crate::MAX_RADIUS_M`]. [`LocalPlane::scale_error_bound`] gives
//! the figure for an area.

use nalgebra::{Rotation3, Vector2, Vector3};
use usv_navmath::geodetic::{geodetic_to_ecef, ned_to_ecef_rotation};
use usv_navmath::{Ellipsoid, GeoPoint};

/// A point of the local plane \[m\]: x north, y east of the origin (NED).
pub type PlanePoint = Vector2<f64>;

#[derive(Debug, Clone)]
pub struct LocalPlane {
    origin: GeoPoint,
    origin_ecef: Vector3<f64>,
    ecef_to_ned: Rotation3<f64>,
    /// Gaussian mean radius of curvature at the origin, √(M·N) \[m\].
    radius_m: f64,
    /// The meridian radius of curvature M at the origin, the smaller of the
    /// two principal radii (the surface tilts fastest going north or south).
    meridian_radius_m: f64,
}

impl LocalPlane {
    /// The plane tangent to WGS 84 at `origin` (its height is ignored).
    pub fn new(origin: GeoPoint) -> LocalPlane {
        let origin = GeoPoint::new(origin.lat_rad, origin.lon_rad, 0.0);
        let ell = Ellipsoid::WGS84;
        LocalPlane {
            origin,
            origin_ecef: geodetic_to_ecef(&ell, &origin),
            ecef_to_ned: ned_to_ecef_rotation(&origin).inverse(),
            radius_m: (ell.meridian_radius(origin.lat_rad) * ell.prime_vertical_radius(origin.lat_rad)).sqrt(),
            meridian_radius_m: ell.meridian_radius(origin.lat_rad),
        }
    }

    /// The origin of the plane, on the ellipsoid.
    pub fn origin(&self) -> GeoPoint {
        self.origin
    }

    /// The point's position in the plane; its height is taken as 0 (the
    /// sea surface on the ellipsoid, as every position of the plan is).
    pub fn project(&self, p: &GeoPoint) -> PlanePoint {
        let ned = self.ned_of(p);
        PlanePoint::new(ned.x, ned.y)
    }

    /// NED of `p` (at height 0) at the origin \[m\]; z is the depth below the
    /// tangent plane, ≈ ρ²/(2R).
    pub fn ned_of(&self, p: &GeoPoint) -> Vector3<f64> {
        let on_surface = GeoPoint::new(p.lat_rad, p.lon_rad, 0.0);
        self.ecef_to_ned * (geodetic_to_ecef(&Ellipsoid::WGS84, &on_surface) - self.origin_ecef)
    }

    /// The point on the ellipsoid whose projection is `q` (within a
    /// nanometre after the two corrections; `q` within a few hundred km).
    pub fn unproject(&self, q: &PlanePoint) -> GeoPoint {
        let ell = Ellipsoid::WGS84;
        let mut aim = *q;
        let mut p = self.origin;
        for _ in 0..3 {
            let depth = aim.norm_squared() / (2.0 * self.radius_m);
            let ned = Vector3::new(aim.x, aim.y, depth);
            p = usv_navmath::geodetic::offset_ned(&ell, &self.origin, &ned);
            p.alt_m = 0.0;
            aim += q - self.project(&p);
        }
        p
    }

    /// The unit vector in the plane of the course `course_rad` (clockwise
    /// from true north) sailed at `p`: true north at `p` is turned by the
    /// convergence of the meridians against the origin's north (≈ Δλ·sin φ).
    pub fn direction(&self, p: &GeoPoint, course_rad: f64) -> PlanePoint {
        let (s, c) = course_rad.sin_cos();
        let at_p = GeoPoint::new(p.lat_rad, p.lon_rad, 0.0);
        let in_origin_ned = self.ecef_to_ned * (ned_to_ecef_rotation(&at_p) * Vector3::new(c, s, 0.0));
        let v = PlanePoint::new(in_origin_ned.x, in_origin_ned.y);
        let n = v.norm();
        if n > 0.0 { v / n } else { PlanePoint::new(c, s) }
    }

    /// The largest relative error of a length measured in the plane within
    /// `radius_m` of the origin: 1 − cos(ρ/M), the surface's tilt against
    /// the plane after ρ at the tighter radius of curvature M.
    pub fn scale_error_bound(&self, radius_m: f64) -> f64 {
        1.0 - (radius_m / self.meridian_radius_m).cos()
    }

    /// Straight-line distance in space from the origin to `p` (at height 0)
    /// \[m\]: a lower bound of the distance on the ellipsoid.
    pub fn chord_from_origin_m(&self, p: &GeoPoint) -> f64 {
        self.ned_of(p).norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn project_and_unproject_round_trip_and_axes_point_the_right_way() {
        let plane = LocalPlane::new(GeoPoint::from_degrees(46.32, 30.66, 12.0));
        let north = plane.project(&GeoPoint::from_degrees(46.33, 30.66, 0.0));
        assert!(north.x > 1100.0 && north.y.abs() < 1e-6, "{north:?}");
        let east = plane.project(&GeoPoint::from_degrees(46.32, 30.67, 0.0));
        assert!(east.y > 700.0 && east.x.abs() < 1.0, "{east:?}");
        for q in [PlanePoint::new(0.0, 0.0), PlanePoint::new(-5000.0, 3000.0), PlanePoint::new(60_000.0, -80_000.0)] {
            let back = plane.project(&plane.unproject(&q));
            assert_abs_diff_eq!(back, q, epsilon = 1e-6);
        }
    }

    #[test]
    fn across_the_antimeridian_the_plane_is_continuous() {
        let plane = LocalPlane::new(GeoPoint::from_degrees(-16.0, 180.0, 0.0));
        let west = plane.project(&GeoPoint::from_degrees(-16.0, 179.99, 0.0));
        let east = plane.project(&GeoPoint::from_degrees(-16.0, -179.99, 0.0));
        assert_abs_diff_eq!(
            east.y - west.y,
            2.0 * 0.01f64.to_radians() * 6_378_137.0 * 16f64.to_radians().cos(),
            epsilon = 5.0
        );
    }
}
