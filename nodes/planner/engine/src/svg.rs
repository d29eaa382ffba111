//! `planner plan --svg plan.svg`: the route, the planned legs and arcs, the
//! wheel-over points and the braking point on a Mercator chart with a scale
//! bar. Plain string building; the projection is the ellipsoid's (isometric
//! latitude), so rhumb lines are straight on it as on a paper chart.

use crate::plan::{Plan, PointKind, SegmentKind};
use crate::route::Route;
use std::fmt::Write as _;
use usv_navmath::Ellipsoid;
use usv_navmath::angle::wrap_pi;
use usv_navmath::units::NMI_M;

/// Drawing options.
#[derive(Debug, Clone, PartialEq)]
pub struct SvgOptions {
    /// Width of the drawing \[px\]; the height follows from the projection.
    pub width_px: f64,
    /// Label the waypoints with their ids.
    pub label_waypoints: bool,
}

impl Default for SvgOptions {
    fn default() -> Self {
        SvgOptions { width_px: 1000.0, label_waypoints: true }
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Draws `plan` over `route` as an SVG document.
pub fn plan_svg(plan: &Plan, route: &Route, opts: &SvgOptions) -> String {
    let ell = Ellipsoid::WGS84;
    let lon0 = route.waypoints.first().map_or(0.0, |w| w.position.lon_rad);
    // Longitudes unwrapped around the first waypoint (routes across 180°).
    let mx = |lon: f64| wrap_pi(lon - lon0);
    let my = |lat: f64| ell.isometric_latitude(lat);
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for w in &route.waypoints {
        xs.push(mx(w.position.lon_rad));
        ys.push(my(w.position.lat_rad));
    }
    for p in plan.points() {
        xs.push(mx(p.lon_rad));
        ys.push(my(p.lat_rad));
    }
    let fold = |v: &[f64], f: fn(f64, f64) -> f64, init: f64| v.iter().copied().fold(init, f);
    let (x0, x1) = (fold(&xs, f64::min, f64::INFINITY), fold(&xs, f64::max, f64::NEG_INFINITY));
    let (y0, y1) = (fold(&ys, f64::min, f64::INFINITY), fold(&ys, f64::max, f64::NEG_INFINITY));
    let margin = 60.0;
    let w = opts.width_px.max(200.0);
    let span_x = (x1 - x0).max(1e-9);
    let span_y = (y1 - y0).max(1e-9);
    // Same scale on both axes (conformal chart); height from the aspect.
    let k = ((w - 2.0 * margin) / span_x).min((w - 2.0 * margin) / span_y);
    let h = (span_y * k + 2.0 * margin + 40.0).max(240.0);
    let px = |lon: f64| margin + (mx(lon) - x0) * k;
    let py = |lat: f64| h - margin - (my(lat) - y0) * k;

    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#f4f8fb"/>"##);
    let _ = writeln!(s, r#"<text x="{margin}" y="22" font-size="15">{}</text>"#, esc(&plan.route_name));
    let _ = writeln!(
        s,
        r#"<text x="{margin}" y="40" font-size="11">{} at draught {:.2} m — passage {:.0} s, cost {:.0} m</text>"#,
        esc(&plan.ship_name),
        plan.draught_m,
        plan.passage_time_s,
        plan.cost_m
    );
    // The route as the chart shows it: waypoint to waypoint.
    let route_pts: Vec<String> = route
        .waypoints
        .iter()
        .map(|w| format!("{:.2},{:.2}", px(w.position.lon_rad), py(w.position.lat_rad)))
        .collect();
    let _ = writeln!(
        s,
        r##"<polyline points="{}" fill="none" stroke="#8a99a6" stroke-width="1" stroke-dasharray="6 4"/>"##,
        route_pts.join(" ")
    );
    // The planned track: legs blue, arcs red, each segment joined to the last.
    let mut prev: Option<(f64, f64)> = None;
    for seg in &plan.segments {
        let mut pts: Vec<String> = Vec::with_capacity(seg.len() + 1);
        if let Some((a, b)) = prev {
            pts.push(format!("{a:.2},{b:.2}"));
        }
        for p in seg.points() {
            let q = (px(p.lon_rad), py(p.lat_rad));
            pts.push(format!("{:.2},{:.2}", q.0, q.1));
            prev = Some(q);
        }
        let (colour, width) = match seg.kind {
            SegmentKind::Leg { .. } => ("#1f5fbf", 1.6),
            SegmentKind::Arc { .. } => ("#d0342c", 2.4),
        };
        if pts.len() > 1 {
            let _ = writeln!(
                s,
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="{width}"/>"#,
                pts.join(" ")
            );
        }
    }
    for wp in &route.waypoints {
        let (x, y) = (px(wp.position.lon_rad), py(wp.position.lat_rad));
        let _ = writeln!(s, r##"<circle cx="{x:.2}" cy="{y:.2}" r="4" fill="none" stroke="#333"/>"##);
        if opts.label_waypoints {
            let _ = writeln!(s, r#"<text x="{:.2}" y="{:.2}">WP {}</text>"#, x + 6.0, y - 6.0, esc(&wp.id));
        }
    }
    for p in plan.points() {
        let (x, y) = (px(p.lon_rad), py(p.lat_rad));
        match p.kind {
            PointKind::WheelOver => {
                let _ = writeln!(
                    s,
                    r##"<path d="M {:.2} {:.2} l 5 9 l -10 0 z" fill="#f08c00"><title>wheel-over t={:.0} s</title></path>"##,
                    x,
                    y - 6.0,
                    p.t_s
                );
            }
            PointKind::EndOfTurn => {
                let _ = writeln!(
                    s,
                    r##"<circle cx="{x:.2}" cy="{y:.2}" r="3.5" fill="#2b8a3e"><title>end of turn t={:.0} s</title></circle>"##,
                    p.t_s
                );
            }
            PointKind::BrakingStart => {
                let _ = writeln!(
                    s,
                    r##"<rect x="{:.2}" y="{:.2}" width="9" height="9" fill="#7048e8"><title>braking start t={:.0} s</title></rect><text x="{:.2}" y="{:.2}" fill="#7048e8">braking</text>"##,
                    x - 4.5,
                    y - 4.5,
                    p.t_s,
                    x + 7.0,
                    y + 14.0
                );
            }
            PointKind::Stop => {
                let _ = writeln!(
                    s,
                    r##"<path d="M {:.2} {:.2} l 8 8 m 0 -8 l -8 8" stroke="#000" stroke-width="2"><title>stop t={:.0} s</title></path>"##,
                    x - 4.0,
                    y - 4.0,
                    p.t_s
                );
            }
            _ => {}
        }
    }
    // Scale bar at the middle latitude: metres per pixel of the chart there.
    let mid_lat = ell.isometric_latitude_inverse(0.5 * (y0 + y1));
    let m_per_px = ell.prime_vertical_radius(mid_lat) * mid_lat.cos() / k;
    let target = 0.2 * (w - 2.0 * margin) * m_per_px;
    let nice = [0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0];
    let nmi = nice.iter().copied().rfind(|n| n * NMI_M <= target).unwrap_or(nice[0]);
    let bar_px = nmi * NMI_M / m_per_px;
    let label =
        if nmi < 1.0 { format!("{:.0} cables ({:.0} m)", nmi * 10.0, nmi * NMI_M) } else { format!("{nmi} nmi") };
    let (bx, by) = (margin, h - 24.0);
    let _ = writeln!(
        s,
        r##"<g stroke="#000" stroke-width="2"><line x1="{bx:.2}" y1="{by:.2}" x2="{:.2}" y2="{by:.2}"/><line x1="{bx:.2}" y1="{:.2}" x2="{bx:.2}" y2="{:.2}"/><line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}"/></g><text x="{bx:.2}" y="{:.2}">{label} (scale at {:.3}°)</text>"##,
        bx + bar_px,
        by - 5.0,
        by + 5.0,
        bx + bar_px,
        by - 5.0,
        bx + bar_px,
        by + 5.0,
        by - 9.0,
        mid_lat.to_degrees()
    );
    // North arrow and legend.
    let nx = w - 30.0;
    let _ = writeln!(
        s,
        r##"<path d="M {nx:.2} 40 l 7 20 l -7 -6 l -7 6 z" fill="#000"/><text x="{:.2}" y="36">N</text>"##,
        nx - 4.0
    );
    let lx = w - 210.0;
    let _ = writeln!(
        s,
        r##"<g font-size="11"><line x1="{lx}" y1="80" x2="{}" y2="80" stroke="#1f5fbf" stroke-width="2"/><text x="{}" y="84">leg</text><line x1="{lx}" y1="96" x2="{}" y2="96" stroke="#d0342c" stroke-width="3"/><text x="{}" y="100">arc</text><path d="M {} 106 l 5 9 l -10 0 z" fill="#f08c00"/><text x="{}" y="116">wheel-over</text><circle cx="{}" cy="128" r="3.5" fill="#2b8a3e"/><text x="{}" y="132">end of turn</text><rect x="{}" y="140" width="9" height="9" fill="#7048e8"/><text x="{}" y="148">braking start</text><line x1="{lx}" y1="160" x2="{}" y2="160" stroke="#8a99a6" stroke-dasharray="6 4"/><text x="{}" y="164">route</text></g>"##,
        lx + 24.0,
        lx + 30.0,
        lx + 24.0,
        lx + 30.0,
        lx + 12.0,
        lx + 30.0,
        lx + 12.0,
        lx + 30.0,
        lx + 7.5,
        lx + 30.0,
        lx + 24.0,
        lx + 30.0
    );
    s.push_str("</svg>\n");
    s
}
