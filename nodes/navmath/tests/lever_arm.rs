//! Lever-arm reduction (methods.md §1) against hand values: an antenna 60 m
//! aft of the CG and 4 m to starboard, at the four cardinal headings, in both
//! hemispheres.

use nalgebra::Vector3;
use usv_navmath::frames::lever_arm_ned;
use usv_navmath::geodetic::{ned_between, offset_ned, offset_ned_mn};
use usv_navmath::rhumb::rhumb_inverse;
use usv_navmath::{Ellipsoid, GeoPoint};

/// Antenna relative to the CG in the body frame (x forward, y starboard, z down).
const ANTENNA_BODY_M: [f64; 3] = [-60.0, 4.0, 0.0];

/// (heading °, CG north of the antenna m, CG east of the antenna m), by hand:
/// the CG is 60 m ahead of the antenna and 4 m to port of it.
const TABLE: [(f64, f64, f64); 4] = [
    (0.0, 60.0, -4.0),    // ahead is north, port is west
    (90.0, 4.0, 60.0),    // ahead is east, port is north
    (180.0, -60.0, 4.0),  // ahead is south, port is east
    (270.0, -4.0, -60.0), // ahead is west, port is south
];

#[test]
fn cg_from_antenna_at_cardinal_headings_both_hemispheres() {
    let w = Ellipsoid::WGS84;
    let antennas = [
        GeoPoint::new(46.3155f64.to_radians(), 30.693f64.to_radians(), 25.0), // Chornomorsk
        GeoPoint::new(f64::to_radians(-33.9), 18.43f64.to_radians(), 25.0),   // Cape Town
        GeoPoint::new(f64::to_radians(-20.2433), f64::to_radians(-5.3783), 0.0),
        GeoPoint::new(0.0, 179.9999f64.to_radians(), 0.0),
    ];
    let cg_from_antenna_body = -Vector3::from(ANTENNA_BODY_M);
    for (heading_deg, north, east) in TABLE {
        let h = heading_deg.to_radians();
        let ned = lever_arm_ned(h, &cg_from_antenna_body);
        assert!((ned - Vector3::new(north, east, 0.0)).norm() < 1e-12, "{heading_deg}: {ned:?}");
        // methods.md §1 with ℓx = 60 (antenna behind), ℓy = 4 (antenna to starboard).
        let (lx, ly) = (60.0, 4.0);
        assert!((ned.x - (lx * h.cos() + ly * h.sin())).abs() < 1e-12);
        assert!((ned.y - (lx * h.sin() - ly * h.cos())).abs() < 1e-12);
        for antenna in &antennas {
            let cg = offset_ned(&w, antenna, &ned);
            let back = ned_between(&w, antenna, &cg);
            assert!((back - ned).norm() < 1e-8, "{heading_deg} {antenna:?}: {back:?}");
            // On the ground: 60.133 m, and the M/N method agrees to < 1 mm.
            let leg = rhumb_inverse(&w, antenna, &cg);
            assert!((leg.distance_m - 60.0f64.hypot(4.0)).abs() < 1e-3, "{}", leg.distance_m);
            let mn = offset_ned_mn(&w, antenna, &ned);
            assert!(ned_between(&w, &cg, &mn).norm() < 1e-3);
            // Signs of the geodetic differences, the way a chart shows them.
            let dlat = cg.lat_rad - antenna.lat_rad;
            let dlon = usv_navmath::angle::angle_diff(cg.lon_rad, antenna.lon_rad);
            assert_eq!(dlat > 0.0, north > 0.0, "{heading_deg} {antenna:?}");
            assert_eq!(dlon > 0.0, east > 0.0, "{heading_deg} {antenna:?}");
            // The curvature drops a 60 m level offset by 0.28 mm: the height is exact.
            assert!((cg.alt_m - antenna.alt_m - 60.133f64.powi(2) / (2.0 * 6.37e6)).abs() < 1e-4, "{}", cg.alt_m);
        }
    }
}

#[test]
fn vertical_lever_arm_changes_height_only_when_level() {
    let w = Ellipsoid::WGS84;
    let antenna = GeoPoint::new(0.8, 0.5, 30.0);
    // Antenna 20 m above the CG (z down, so −20): the CG is 20 m lower.
    let cg_from_antenna_body = -Vector3::new(0.0, 0.0, -20.0);
    let cg = offset_ned(&w, &antenna, &lever_arm_ned(1.0, &cg_from_antenna_body));
    assert!((cg.alt_m - 10.0).abs() < 1e-9);
    assert!((cg.lat_rad - antenna.lat_rad).abs() < 1e-15);
    assert!((cg.lon_rad - antenna.lon_rad).abs() < 1e-15);
}
