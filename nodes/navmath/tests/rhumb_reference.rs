//! Rhumb inverse and direct against GeographicLib's exact rhumb (pygeodesy
//! `RhumbAux(exact=True)`), from the committed fixtures in
//! `data/rhumb_wgs84.csv` (see `gen_rhumb_fixtures.py` for how they were made).

use usv_navmath::angle::angle_diff;
use usv_navmath::rhumb::{rhumb_direct, rhumb_inverse};
use usv_navmath::{Ellipsoid, GeoPoint};

struct Row {
    kind: String,
    from: GeoPoint,
    to: GeoPoint,
    azi_rad: f64,
    s_m: f64,
}

fn rows() -> Vec<Row> {
    let text = include_str!("data/rhumb_wgs84.csv");
    let mut lines = text.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    assert_eq!(lines.next(), Some("kind,lat1_deg,lon1_deg,lat2_deg,lon2_deg,azi12_deg,s12_m"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 7, "{l}");
            let n = |i: usize| -> f64 { f[i].parse().unwrap_or_else(|e| panic!("{l}: field {i}: {e}")) };
            Row {
                kind: f[0].to_owned(),
                from: GeoPoint::from_degrees(n(1), n(2), 0.0),
                to: GeoPoint::from_degrees(n(3), n(4), 0.0),
                azi_rad: n(5).to_radians(),
                s_m: n(6),
            }
        })
        .collect()
}

/// Distance and end-point tolerance [m] (the maxima reached are printed and
/// are ~1e-8 m).
const DISTANCE_TOL_M: f64 = 1e-3;

/// Course tolerance [rad]: 1e-9 rad, plus what the radian coordinates
/// themselves leave undefined. The fixtures are in degrees and pygeodesy
/// differences them in degrees; converting each end to radians rounds it by up
/// to ½ ulp (≈ 4e-16 rad ≈ 3 nm on the ground), which turns a 1 m leg by up
/// to ~3e-9 rad. So the bound is 1e-9 rad + 2e-8 m / s: for legs over 20 m it
/// is 2e-9 rad or less, and it never exceeds 2.2e-8 rad (the shortest legs).
fn course_tol_rad(s_m: f64) -> f64 {
    1e-9 + 2e-8 / s_m
}

#[test]
fn inverse_matches_geographiclib_exact_rhumb() {
    let w = Ellipsoid::WGS84;
    let rows = rows();
    assert!(rows.len() >= 300, "{} rows", rows.len());
    let (mut max_dc, mut max_dc_long, mut max_lateral, mut max_ds, mut max_rel) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for r in &rows {
        let leg = rhumb_inverse(&w, &r.from, &r.to);
        let dc = angle_diff(leg.course_rad, r.azi_rad).abs();
        let ds = (leg.distance_m - r.s_m).abs();
        assert!(dc < course_tol_rad(r.s_m), "{}: {:?} -> {:?}: course off by {dc:e} rad", r.kind, r.from, r.to);
        assert!(ds < DISTANCE_TOL_M, "{}: {:?} -> {:?}: distance off by {ds:e} m of {}", r.kind, r.from, r.to, r.s_m);
        max_dc = max_dc.max(dc);
        if r.s_m >= 100.0 {
            max_dc_long = max_dc_long.max(dc);
        }
        max_lateral = max_lateral.max(dc * r.s_m);
        max_ds = max_ds.max(ds);
        max_rel = max_rel.max(ds / r.s_m);
    }
    println!(
        "inverse, {} legs: max course error {max_dc:.2e} rad ({max_dc_long:.2e} rad on legs ≥ 100 m; \
         as a lateral offset at the far end {max_lateral:.2e} m), max distance error {max_ds:.2e} m (relative {max_rel:.2e})",
        rows.len()
    );
    assert!(max_dc_long < 1e-9);
}

#[test]
fn direct_matches_geographiclib_exact_rhumb() {
    let w = Ellipsoid::WGS84;
    let rows = rows();
    let mut max_err = 0.0f64;
    for r in &rows {
        let got = rhumb_direct(&w, &r.from, r.azi_rad, r.s_m);
        let Ok(p) = got else { panic!("{}: {:?}: {got:?}", r.kind, r.from) };
        // Position error in metres on the ground.
        let dn = (p.lat_rad - r.to.lat_rad) * w.meridian_radius(r.to.lat_rad);
        let de = angle_diff(p.lon_rad, r.to.lon_rad) * w.prime_vertical_radius(r.to.lat_rad) * r.to.lat_rad.cos();
        let err = dn.hypot(de);
        assert!(
            err < DISTANCE_TOL_M,
            "{}: {:?} C={} s={}: end point off by {err:e} m",
            r.kind,
            r.from,
            r.azi_rad,
            r.s_m
        );
        max_err = max_err.max(err);
    }
    println!("direct, {} legs: max end-point error {max_err:.2e} m", rows.len());
}
