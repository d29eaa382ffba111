//! Plane geometry of rings and segments (metres in the local plane).

use crate::plane::PlanePoint;

/// A closed ring: `pts[0] == pts[last]`, at least 4 points.
#[derive(Debug, Clone)]
pub struct Ring {
    pub pts: Vec<PlanePoint>,
    pub min: PlanePoint,
    pub max: PlanePoint,
}

impl Ring {
    pub fn new(pts: Vec<PlanePoint>) -> Ring {
        let mut min = PlanePoint::new(f64::INFINITY, f64::INFINITY);
        let mut max = PlanePoint::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for p in &pts {
            min = min.inf(p);
            max = max.sup(p);
        }
        Ring { pts, min, max }
    }

    pub fn edges(&self) -> impl Iterator<Item = (PlanePoint, PlanePoint)> + '_ {
        self.pts.windows(2).map(|w| (w[0], w[1]))
    }

    /// Twice the signed area (shoelace) \[m²\].
    #[cfg(test)]
    pub fn twice_area(&self) -> f64 {
        self.pts.windows(2).map(|w| w[0].x * w[1].y - w[1].x * w[0].y).sum()
    }

    /// Even-odd crossing test; a point exactly on the ring may fall either way.
    pub fn contains(&self, q: &PlanePoint) -> bool {
        if q.x < self.min.x || q.x > self.max.x || q.y < self.min.y || q.y > self.max.y {
            return false;
        }
        let mut inside = false;
        for (a, b) in self.edges() {
            // Half-open in x, so a vertex on the test ray counts once.
            if (a.x > q.x) != (b.x > q.x) {
                let y_at = a.y + (q.x - a.x) / (b.x - a.x) * (b.y - a.y);
                if y_at > q.y {
                    inside = !inside;
                }
            }
        }
        inside
    }
}

/// A polygon: the exterior ring and its holes.
#[derive(Debug, Clone)]
pub struct Polygon {
    pub exterior: Ring,
    pub holes: Vec<Ring>,
}

impl Polygon {
    pub fn contains(&self, q: &PlanePoint) -> bool {
        self.exterior.contains(q) && !self.holes.iter().any(|h| h.contains(q))
    }

    pub fn rings(&self) -> impl Iterator<Item = &Ring> {
        std::iter::once(&self.exterior).chain(self.holes.iter())
    }
}

/// Distance from `q` to the segment a–b, and the fraction along a→b of the
/// nearest point.
pub fn point_segment(q: &PlanePoint, a: &PlanePoint, b: &PlanePoint) -> (f64, f64) {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 { ((q - a).dot(&ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    ((a + ab * t - q).norm(), t)
}

/// Where the segments a–b and c–d meet: the fractions (t along a→b, u along
/// c→d) of one common point, or `None`. Collinear overlaps give the overlap
/// end nearest to a.
pub fn intersect(a: &PlanePoint, b: &PlanePoint, c: &PlanePoint, d: &PlanePoint) -> Option<(f64, f64)> {
    let r = b - a;
    let s = d - c;
    let denom = r.x * s.y - r.y * s.x;
    let qp = c - a;
    let scale = r.norm() * s.norm();
    if scale == 0.0 {
        return None;
    }
    if denom.abs() > 1e-12 * scale {
        let t = (qp.x * s.y - qp.y * s.x) / denom;
        let u = (qp.x * r.y - qp.y * r.x) / denom;
        let tol = 1e-12;
        if (-tol..=1.0 + tol).contains(&t) && (-tol..=1.0 + tol).contains(&u) {
            return Some((t.clamp(0.0, 1.0), u.clamp(0.0, 1.0)));
        }
        return None;
    }
    // Parallel: meet only when collinear and overlapping.
    if (qp.x * r.y - qp.y * r.x).abs() > 1e-9 * r.norm().max(1.0) * qp.norm().max(1.0) {
        return None;
    }
    let rr = r.norm_squared();
    let t0 = qp.dot(&r) / rr;
    let t1 = (d - a).dot(&r) / rr;
    let (lo, hi) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
    if hi < 0.0 || lo > 1.0 {
        return None;
    }
    let t = lo.max(0.0);
    let p = a + r * t;
    let u = (p - c).dot(&s) / s.norm_squared();
    Some((t, u.clamp(0.0, 1.0)))
}

/// The fractions along a→b at which c–d touches it: a crossing point, or
/// both ends of a collinear overlap.
pub fn split_params(a: &PlanePoint, b: &PlanePoint, c: &PlanePoint, d: &PlanePoint, out: &mut Vec<f64>) {
    let r = b - a;
    let s = d - c;
    let denom = r.x * s.y - r.y * s.x;
    let scale = r.norm() * s.norm();
    if scale == 0.0 {
        return;
    }
    if denom.abs() > 1e-12 * scale {
        if let Some((t, _)) = intersect(a, b, c, d) {
            out.push(t);
        }
        return;
    }
    let qp = c - a;
    if (qp.x * r.y - qp.y * r.x).abs() > 1e-9 * r.norm().max(1.0) * qp.norm().max(1.0) {
        return;
    }
    let rr = r.norm_squared();
    for t in [qp.dot(&r) / rr, (d - a).dot(&r) / rr] {
        if (0.0..=1.0).contains(&t) {
            out.push(t);
        }
    }
}

/// Least distance between the segments a–b and c–d, and the fraction along
/// a→b where it is attained.
pub fn segment_segment(a: &PlanePoint, b: &PlanePoint, c: &PlanePoint, d: &PlanePoint) -> (f64, f64) {
    if let Some((t, _)) = intersect(a, b, c, d) {
        return (0.0, t);
    }
    let mut best = {
        let (dist, _) = point_segment(a, c, d);
        (dist, 0.0)
    };
    let (dist, _) = point_segment(b, c, d);
    if dist < best.0 {
        best = (dist, 1.0);
    }
    for q in [c, d] {
        let (dist, t) = point_segment(q, a, b);
        if dist < best.0 {
            best = (dist, t);
        }
    }
    best
}

/// First hit of the ray `p + s·u` (s > 0, `u` a unit vector) on the segment
/// c–d: the distance s.
pub fn ray_segment(p: &PlanePoint, u: &PlanePoint, c: &PlanePoint, d: &PlanePoint) -> Option<f64> {
    let s = d - c;
    let denom = u.x * s.y - u.y * s.x;
    let qp = c - p;
    if denom.abs() <= 1e-12 * s.norm() {
        // Parallel: a collinear edge ahead is hit at its nearer end.
        if (qp.x * u.y - qp.y * u.x).abs() > 1e-9 * qp.norm().max(1.0) {
            return None;
        }
        let s0 = qp.dot(u);
        let s1 = (d - p).dot(u);
        let hit = match (s0 > 0.0, s1 > 0.0) {
            (true, true) => s0.min(s1),
            (true, false) | (false, true) => 0.0,
            (false, false) => return None,
        };
        return Some(hit);
    }
    let dist = (qp.x * s.y - qp.y * s.x) / denom;
    let v = (qp.x * u.y - qp.y * u.x) / denom;
    ((-1e-12..=1.0 + 1e-12).contains(&v) && dist > 0.0).then_some(dist)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn p(x: f64, y: f64) -> PlanePoint {
        PlanePoint::new(x, y)
    }

    #[test]
    fn ring_contains_by_even_odd_either_winding() {
        let square = [p(0.0, 0.0), p(0.0, 10.0), p(10.0, 10.0), p(10.0, 0.0), p(0.0, 0.0)];
        for pts in [square.to_vec(), square.iter().rev().copied().collect()] {
            let r = Ring::new(pts);
            assert!(r.contains(&p(5.0, 5.0)));
            assert!(!r.contains(&p(-1.0, 5.0)));
            assert!(!r.contains(&p(5.0, 10.5)));
            assert_abs_diff_eq!(r.twice_area().abs(), 200.0);
        }
    }

    #[test]
    fn segment_cases() {
        // (a, b, c, d, meets at t)
        let cases = [
            (p(0.0, 0.0), p(10.0, 0.0), p(5.0, -1.0), p(5.0, 1.0), Some(0.5)),
            (p(0.0, 0.0), p(10.0, 0.0), p(5.0, 1.0), p(5.0, 2.0), None),
            (p(0.0, 0.0), p(10.0, 0.0), p(10.0, 0.0), p(12.0, 3.0), Some(1.0)),
            (p(0.0, 0.0), p(10.0, 0.0), p(4.0, 0.0), p(14.0, 0.0), Some(0.4)),
            (p(0.0, 0.0), p(10.0, 0.0), p(11.0, 0.0), p(14.0, 0.0), None),
        ];
        for (a, b, c, d, want) in cases {
            assert_eq!(intersect(&a, &b, &c, &d).map(|x| (x.0 * 1e9).round() / 1e9), want, "{a:?}{b:?}{c:?}{d:?}");
        }
        let (dist, t) = segment_segment(&p(0.0, 0.0), &p(10.0, 0.0), &p(3.0, 2.0), &p(7.0, 5.0));
        assert_abs_diff_eq!(dist, 2.0);
        assert_abs_diff_eq!(t, 0.3);
        assert_abs_diff_eq!(ray_segment(&p(0.0, 0.0), &p(0.0, 1.0), &p(-5.0, 7.0), &p(5.0, 7.0)).unwrap_or(-1.0), 7.0);
        assert_eq!(ray_segment(&p(0.0, 0.0), &p(0.0, -1.0), &p(-5.0, 7.0), &p(5.0, 7.0)), None);
    }
}
