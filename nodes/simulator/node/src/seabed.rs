//! The sea bed under the simulated ship: a flat bottom at `default_m` with
//! round shoals on it, for the shallow-water and depth-trend alarms.
//!
//! A shoal is a plateau at `depth_m` out to `radius_m` from its centre, then
//! a slope rising linearly to the surrounding `default_m` over `slope_m`
//! (a cone frustum). Where shoals overlap the bottom is the shallowest of
//! them: the water depth at a point is the smallest of `default_m` and every
//! shoal's depth there. Distances are along the ellipsoid (WGS 84, rhumb
//! distance: the geodesic to far below a millimetre at these ranges).
//!
//! This is a chart for testing, not a survey: no tide, no squat, no
//! shallow-water effect on the ship's manoeuvring (the model has none).

use usv_navmath::rhumb::rhumb_inverse;
use usv_navmath::{Ellipsoid, GeoPoint};

/// A round shoal: plateau, then a linear slope up from the surrounding depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shoal {
    pub centre: GeoPoint,
    /// Radius of the plateau \[m\], ≥ 0.
    pub radius_m: f64,
    /// Water depth on the plateau \[m\], ≥ 0 and below the chart's default.
    pub depth_m: f64,
    /// Horizontal width of the slope from the plateau's edge to the default depth \[m\], ≥ 0 (0: a cliff).
    pub slope_m: f64,
}

impl Shoal {
    /// Water depth \[m\] at `distance_m` from the centre over a bottom of `default_m`.
    pub fn depth_at_distance(&self, distance_m: f64, default_m: f64) -> f64 {
        let beyond = distance_m - self.radius_m;
        if beyond <= 0.0 {
            self.depth_m
        } else if beyond >= self.slope_m {
            default_m
        } else {
            self.depth_m + (default_m - self.depth_m) * beyond / self.slope_m
        }
    }
}

/// A flat bottom with shoals.
#[derive(Debug, Clone, PartialEq)]
pub struct SeaBed {
    /// Water depth away from every shoal \[m\].
    pub default_m: f64,
    pub shoals: Vec<Shoal>,
}

impl SeaBed {
    /// Water depth \[m\] at `p` (heights ignored): the smallest of the default
    /// and every shoal's depth there.
    pub fn water_depth_m(&self, p: &GeoPoint) -> f64 {
        self.shoals.iter().fold(self.default_m, |depth, s| {
            let d = rhumb_inverse(&Ellipsoid::WGS84, &s.centre, p).distance_m;
            depth.min(s.depth_at_distance(d, self.default_m))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use usv_navmath::rhumb::rhumb_direct;

    #[test]
    fn a_shoal_is_a_plateau_then_a_linear_slope() {
        // 30 m bottom; plateau at 8 m out to 300 m, rising to 30 m over 500 m.
        let s =
            Shoal { centre: GeoPoint::from_degrees(46.0, 31.0, 0.0), radius_m: 300.0, depth_m: 8.0, slope_m: 500.0 };
        for (d, depth) in [
            (0.0, 8.0),
            (299.9, 8.0),
            (300.0, 8.0),
            (400.0, 8.0 + 22.0 * 0.2),
            (550.0, 19.0),
            (750.0, 8.0 + 22.0 * 0.9),
            (800.0, 30.0),
            (5000.0, 30.0),
        ] {
            assert!((s.depth_at_distance(d, 30.0) - depth).abs() < 1e-12, "{d} m: {}", s.depth_at_distance(d, 30.0));
        }
        let cliff = Shoal { slope_m: 0.0, ..s };
        assert_eq!(cliff.depth_at_distance(300.0, 30.0), 8.0);
        assert_eq!(cliff.depth_at_distance(300.001, 30.0), 30.0);
    }

    #[test]
    fn the_bottom_is_the_shallowest_of_overlapping_shoals() {
        let c = GeoPoint::from_degrees(46.0, 31.0, 0.0);
        let east = |m: f64| rhumb_direct(&Ellipsoid::WGS84, &c, std::f64::consts::FRAC_PI_2, m).unwrap_or(c);
        // A 10 m shoal at c and a 4 m pinnacle (no plateau, 200 m slope) 600 m east.
        let bed = SeaBed {
            default_m: 40.0,
            shoals: vec![
                Shoal { centre: c, radius_m: 200.0, depth_m: 10.0, slope_m: 600.0 },
                Shoal { centre: east(600.0), radius_m: 0.0, depth_m: 4.0, slope_m: 200.0 },
            ],
        };
        for (x, depth) in [
            (0.0, 10.0),
            (200.0, 10.0),
            // 350 m east: the first shoal's slope gives 10 + 30·150/600 = 17.5, the pinnacle's 4 + 36·250/200 > 40.
            (350.0, 17.5),
            // 500 m east: 10 + 30·300/600 = 25; the pinnacle 100 m away: 4 + 36·100/200 = 22.
            (500.0, 22.0),
            (600.0, 4.0),
            (900.0, 40.0),
            (-900.0, 40.0),
        ] {
            let got = bed.water_depth_m(&east(x));
            assert!((got - depth).abs() < 1e-6, "{x} m east: {got}");
        }
        assert_eq!(SeaBed { default_m: 25.0, shoals: vec![] }.water_depth_m(&c), 25.0);
    }
}
