//! Building area files for the tests: rings given in metres (north, east)
//! around an origin, written as GeoJSON degrees.
#![allow(dead_code)]

use usv_fairway::plane::{LocalPlane, PlanePoint};
use usv_navmath::GeoPoint;

/// Off Chornomorsk, where the route of seed 001 Table 3 runs.
pub fn origin() -> GeoPoint {
    GeoPoint::from_degrees(46.32, 30.66, 0.0)
}

pub fn plane() -> LocalPlane {
    LocalPlane::new(origin())
}

pub fn at(north_m: f64, east_m: f64) -> GeoPoint {
    plane().unproject(&PlanePoint::new(north_m, east_m))
}

/// A closed ring of (north, east) metres as GeoJSON positions. The sides
/// are straight in the plane: RFC 7946 draws a side straight in longitude
/// and latitude, so each is laid as positions every 50 m at most (the two
/// straight lines part by 0.05 mm over 50 m).
pub fn ring(corners: &[(f64, f64)]) -> String {
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for (i, a) in corners.iter().enumerate() {
        let b = corners[(i + 1) % corners.len()];
        let n = ((b.0 - a.0).hypot(b.1 - a.1) / 50.0).ceil().max(1.0) as usize;
        for k in 0..n {
            let f = k as f64 / n as f64;
            pts.push((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)));
        }
    }
    pts.push(corners[0]);
    let pos: Vec<String> = pts
        .iter()
        .map(|(n, e)| {
            let p = at(*n, *e);
            format!("[{:.12}, {:.12}]", p.lon_rad.to_degrees(), p.lat_rad.to_degrees())
        })
        .collect();
    format!("[{}]", pos.join(", "))
}

pub fn feature(kind: &str, name: &str, rings: &[String]) -> String {
    format!(
        r#"{{"type": "Feature", "properties": {{"usv:area": "{kind}", "name": "{name}"}}, "geometry": {{"type": "Polygon", "coordinates": [{}]}}}}"#,
        rings.join(", ")
    )
}

pub fn collection(features: &[String]) -> String {
    format!(r#"{{"type": "FeatureCollection", "features": [{}]}}"#, features.join(", "))
}

/// A rectangle: north from `n0` to `n1`, east from `e0` to `e1` \[m\].
pub fn rect(n0: f64, n1: f64, e0: f64, e1: f64) -> Vec<(f64, f64)> {
    vec![(n0, e0), (n0, e1), (n1, e1), (n1, e0)]
}
