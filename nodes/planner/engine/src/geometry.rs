//! Legs on the ellipsoid: rhumb lines (loxodromes, through `usv-navmath`) and
//! geodesics (orthodromes, through GeographicLib's algorithm in
//! `geographiclib-rs`), behind one interface: length, course at either end,
//! and the point and course at a distance along the leg.

use geographiclib_rs::{DirectGeodesic, Geodesic, InverseGeodesic};
use usv_navmath::angle::wrap_2pi;
use usv_navmath::rhumb::{rhumb_direct, rhumb_inverse};
use usv_navmath::{Ellipsoid, GeoPoint};

/// How a leg runs between its two waypoints (RTZ `geometryType`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LegGeometry {
    /// Rhumb line, constant course (RTZ "Loxodrome", the RTZ default).
    #[default]
    Loxodrome,
    /// Geodesic, the shortest way on the ellipsoid (RTZ "Orthodrome").
    Orthodrome,
}

/// The Earth model of a plan: the ellipsoid, and the geodesic solver built
/// for it once (its series coefficients are not free to compute).
pub struct Earth {
    pub ellipsoid: Ellipsoid,
    geodesic: Geodesic,
}

impl std::fmt::Debug for Earth {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Earth").field("ellipsoid", &self.ellipsoid).finish()
    }
}

impl Earth {
    pub fn new(ellipsoid: Ellipsoid) -> Earth {
        Earth { ellipsoid, geodesic: Geodesic::new(ellipsoid.a_m, ellipsoid.f) }
    }

    /// WGS 84, the datum of RTZ.
    pub fn wgs84() -> Earth {
        Earth::new(Ellipsoid::WGS84)
    }

    /// The leg from `from` to `to`.
    pub fn leg(&self, from: GeoPoint, to: GeoPoint, geometry: LegGeometry) -> LegPath {
        match geometry {
            LegGeometry::Loxodrome => {
                let r = rhumb_inverse(&self.ellipsoid, &from, &to);
                LegPath {
                    geometry,
                    from,
                    to,
                    length_m: r.distance_m,
                    course_start_rad: r.course_rad,
                    course_end_rad: r.course_rad,
                }
            }
            LegGeometry::Orthodrome => {
                let (s12, azi1, azi2, _a12): (f64, f64, f64, f64) = self.geodesic.inverse(
                    from.lat_rad.to_degrees(),
                    from.lon_rad.to_degrees(),
                    to.lat_rad.to_degrees(),
                    to.lon_rad.to_degrees(),
                );
                LegPath {
                    geometry,
                    from,
                    to,
                    length_m: s12,
                    course_start_rad: wrap_2pi(azi1.to_radians()),
                    course_end_rad: wrap_2pi(azi2.to_radians()),
                }
            }
        }
    }

    /// Point and course at `s_m` along `leg` (0 ≤ s ≤ length; the ends give
    /// the waypoints themselves, not a recomputed approximation of them).
    pub fn point_at(&self, leg: &LegPath, s_m: f64) -> (GeoPoint, f64) {
        if s_m <= 0.0 {
            return (leg.from, leg.course_start_rad);
        }
        if s_m >= leg.length_m {
            return (leg.to, leg.course_end_rad);
        }
        match leg.geometry {
            LegGeometry::Loxodrome => {
                // The leg was computed from two valid points, so the rhumb
                // line between them reaches neither pole; the only error of
                // rhumb_direct cannot occur for 0 < s < length.
                let p = rhumb_direct(&self.ellipsoid, &leg.from, leg.course_start_rad, s_m).unwrap_or(leg.to);
                (p, leg.course_start_rad)
            }
            LegGeometry::Orthodrome => {
                let (lat, lon, azi): (f64, f64, f64) = self.geodesic.direct(
                    leg.from.lat_rad.to_degrees(),
                    leg.from.lon_rad.to_degrees(),
                    leg.course_start_rad.to_degrees(),
                    s_m,
                );
                (
                    GeoPoint::new(lat.to_radians(), usv_navmath::angle::wrap_pi(lon.to_radians()), 0.0),
                    wrap_2pi(azi.to_radians()),
                )
            }
        }
    }
}

/// One leg between two waypoints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegPath {
    pub geometry: LegGeometry,
    pub from: GeoPoint,
    pub to: GeoPoint,
    /// Length along the ellipsoid \[m\].
    pub length_m: f64,
    /// Course leaving `from` \[rad\], clockwise from true north.
    pub course_start_rad: f64,
    /// Course arriving at `to` \[rad\] (equal to the start for a rhumb line).
    pub course_end_rad: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn rhumb_and_geodesic_agree_on_a_meridian() {
        let e = Earth::wgs84();
        let a = GeoPoint::from_degrees(10.0, 20.0, 0.0);
        let b = GeoPoint::from_degrees(11.0, 20.0, 0.0);
        let r = e.leg(a, b, LegGeometry::Loxodrome);
        let g = e.leg(a, b, LegGeometry::Orthodrome);
        assert_abs_diff_eq!(r.length_m, g.length_m, epsilon = 1e-6);
        assert_abs_diff_eq!(g.course_start_rad, 0.0, epsilon = 1e-12);
        let (mid, c) = e.point_at(&g, g.length_m / 2.0);
        assert_abs_diff_eq!(c, 0.0, epsilon = 1e-12);
        let (mid_r, _) = e.point_at(&r, r.length_m / 2.0);
        assert_abs_diff_eq!(mid.lat_rad, mid_r.lat_rad, epsilon = 1e-12);
    }

    #[test]
    fn great_circle_is_shorter_than_the_rhumb_line_and_its_course_changes() {
        let e = Earth::wgs84();
        let a = GeoPoint::from_degrees(47.5666666667, -52.6916666667, 0.0);
        let b = GeoPoint::from_degrees(51.2383333333, -9.7716666667, 0.0);
        let r = e.leg(a, b, LegGeometry::Loxodrome);
        let g = e.leg(a, b, LegGeometry::Orthodrome);
        assert!(g.length_m < r.length_m);
        assert!(g.course_start_rad < r.course_start_rad && g.course_end_rad > r.course_start_rad);
    }
}
