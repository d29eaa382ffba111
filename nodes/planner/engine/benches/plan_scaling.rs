//! Plans zig-zag routes of 10, 100, 1 000 and 10 000 waypoints with the
//! example ship and prints the time per trajectory point for each size,
//! against a straightforward reference implementation of the same method run
//! in the same process (ratios, not absolute times: machines differ).
//!
//!     cargo bench -p planner-engine --bench plan_scaling
//!
//! The reference is the method as a first implementation would write it
//! from the seeds: Δt1 and Δt2 by plain bisection, the arc-point times by
//! stepping the clock in 10 ms increments, and every arc point's position
//! by Simpson's rule from the wheel-over again (O(k²) per arc). It lays the
//! same legs and arcs; the bench prints how far its points are from the
//! engine's as a check that both plan the same thing.

use planner_engine::plan::{ArcStep, PlanSettings, rudder_for_turn};
use planner_engine::route::{LegSpec, Route, Waypoint};
use planner_engine::ship::ShipAtDraught;
use planner_engine::{Ship, plan};
use std::time::Instant;
use usv_navmath::angle::angle_diff;
use usv_navmath::geodetic::offset_ned;
use usv_navmath::rhumb::{rhumb_direct, rhumb_inverse};
use usv_navmath::units::knots_to_mps;
use usv_navmath::{Ellipsoid, GeoPoint};

fn zigzag(n: usize) -> Route {
    let ell = Ellipsoid::WGS84;
    // Courses cycle so the turns are 20°–100° either way (all three rudders)
    // and the route makes no net northing (10 000 legs would reach the pole).
    let courses = [60.0f64, 120.0, 40.0, 140.0, 80.0, 100.0];
    let mut p = GeoPoint::from_degrees(40.0, 10.0, 0.0);
    let mut wps = Vec::with_capacity(n);
    for i in 0..n {
        if i > 0 {
            let c = courses[(i - 1) % courses.len()].to_radians();
            p = rhumb_direct(&ell, &p, c, 4_000.0).unwrap_or(p);
        }
        wps.push(Waypoint {
            id: i.to_string(),
            name: None,
            position: p,
            turn_radius_m: None,
            leg: LegSpec { planned_speed_mps: Some(knots_to_mps(7.0)), ..LegSpec::default() },
            line: None,
        });
    }
    Route { name: format!("zigzag{n}"), source: "bench".into(), waypoints: wps, warnings: vec![] }
}

#[derive(Clone, Copy)]
struct RefPoint {
    p: GeoPoint,
    t: f64,
}

/// The straightforward planner (rhumb legs, no braking).
fn reference_plan(route: &Route, at: &ShipAtDraught, spacing: f64) -> Vec<RefPoint> {
    let ell = Ellipsoid::WGS84;
    let w = &route.waypoints;
    let n = w.len();
    let legs: Vec<_> = (1..n).map(|i| rhumb_inverse(&ell, &w[i - 1].position, &w[i].position)).collect();
    let v: Vec<f64> = w[1..].iter().map(|x| x.leg.planned_speed_mps.unwrap_or(3.0)).collect();
    let mut out = Vec::new();
    let mut t = 0.0;
    let mut start_s = 0.0;
    // Speed at the last point (after a turn: the end-of-turn speed).
    let mut v_last = v[0];
    for j in 1..n {
        let leg = legs[j - 1];
        let vj = v[j - 1];
        if j == 1 {
            out.push(RefPoint { p: w[0].position, t: 0.0 });
        }
        let mut end_s = leg.distance_m;
        let mut turn = None;
        if j < n - 1 {
            let theta = angle_diff(legs[j].course_rad, leg.course_rad);
            let rudder = rudder_for_turn(theta.abs());
            let Ok(m) = at.turn_model(rudder, vj) else { return out };
            let (a, t1, t2) = (m.a_omega_rad_s, m.t1_s, m.t2_s);
            let k = |t: f64| {
                if t <= 0.0 {
                    0.0
                } else {
                    a * (t - (t1 * t1 * (1.0 - (-t / t1).exp()) - t2 * t2 * (1.0 - (-t / t2).exp())) / (t1 - t2))
                }
            };
            let w1 = |t: f64| {
                if t <= 0.0 { 0.0 } else { a * (1.0 - (t1 * (-t / t1).exp() - t2 * (-t / t2).exp()) / (t1 - t2)) }
            };
            let dt2_of = |dt1: f64| {
                let (mut lo, mut hi) = (0.0, 10.0 * t1);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if w1(dt1 + mid) - 2.0 * w1(mid) > 0.0 { lo = mid } else { hi = mid }
                }
                0.5 * (lo + hi)
            };
            let (mut lo, mut hi) = (0.0, 4.0 * theta.abs() / a + 10.0 * t1);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                let d2 = dt2_of(mid);
                if k(mid + d2) - 2.0 * k(d2) < theta.abs() { lo = mid } else { hi = mid }
            }
            let dt1 = 0.5 * (lo + hi);
            let dt2 = dt2_of(dt1);
            let tau = dt1 + dt2;
            let psi = |t: f64| k(t) - 2.0 * k(t - dt1);
            let ratio = at.steady_speed_ratio(rudder);
            let speed = |t: f64| vj * (1.0 - (1.0 - ratio) * (psi(t) / std::f64::consts::PI).min(1.0));
            // Simpson from 0 to t, h ≤ 1 s, every time it is asked.
            let pos = |tt: f64| {
                let n = (((tt / 1.0).ceil() as usize).max(2) + 1) & !1;
                let h = tt / n as f64;
                let (mut x, mut y) = (0.0, 0.0);
                for i in 0..=n {
                    let wgt = if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    let s = i as f64 * h;
                    x += wgt * speed(s) * psi(s).cos();
                    y += wgt * speed(s) * psi(s).sin();
                }
                (x * h / 3.0, y * h / 3.0 * theta.signum())
            };
            // Arc-point times by stepping the clock.
            let step = ArcStep::Auto.step_rad(theta.abs());
            let mut times = vec![0.0];
            let mut next = step;
            let mut tt = 0.0;
            while tt < tau {
                tt += 0.01;
                if psi(tt) >= next && next < theta.abs() - 1e-6 {
                    times.push(tt);
                    next += step;
                }
            }
            times.push(dt1);
            times.sort_by(f64::total_cmp);
            times.push(tau);
            let (xm, ym) = pos(tau);
            let d = xm - ym * theta.cos() / theta.sin();
            let e = (xm - d) * theta.cos() + ym * theta.sin();
            end_s = leg.distance_m - d;
            // Every arc point integrated from the wheel-over again.
            let arc: Vec<(f64, f64, f64)> = times
                .iter()
                .map(|&ti| {
                    let (x, y) = pos(ti);
                    (x, y, ti)
                })
                .collect();
            turn = Some((arc, e, speed(tau)));
        }
        // Leg points.
        let mut s = start_s + spacing;
        let mut last_s = start_s;
        while s < end_s - 0.01 {
            let p = rhumb_direct(&ell, &w[j - 1].position, leg.course_rad, s).unwrap_or(w[j].position);
            // The interval after a turn at the mean of the two speeds.
            t += (s - last_s) / (0.5 * (v_last + vj));
            v_last = vj;
            out.push(RefPoint { p, t });
            last_s = s;
            s += spacing;
        }
        t += (end_s - last_s) / (0.5 * (v_last + vj));
        v_last = vj;
        match turn {
            Some((arc, e, v_end)) => {
                let wo = rhumb_direct(&ell, &w[j - 1].position, leg.course_rad, end_s).unwrap_or(w[j].position);
                let (sn, cs) = leg.course_rad.sin_cos();
                for &(x, y, ti) in &arc {
                    let mut p = offset_ned(&ell, &wo, &nalgebra::Vector3::new(x * cs - y * sn, x * sn + y * cs, 0.0));
                    p.alt_m = 0.0;
                    out.push(RefPoint { p, t: t + ti });
                }
                t += arc.last().map_or(0.0, |a| a.2);
                start_s = e;
                v_last = v_end;
            }
            None => {
                out.push(RefPoint { p: w[j].position, t });
                start_s = 0.0;
            }
        }
    }
    out
}

fn main() {
    let ship = match Ship::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/ships/example_container_2100teu.yaml"
    ))) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let settings = PlanSettings { draught_m: Some(9.0), braking: None, ..PlanSettings::default() };
    let Ok(at) = ship.at_draught(9.0) else { return };
    println!("waypoints    points   engine ns/pt   reference ns/pt   reference/engine   max |Δpos| m   max |Δt| s");
    for n in [10usize, 100, 1_000, 10_000] {
        let route = zigzag(n);
        // Repeat small sizes so every measurement covers at least ~0.2 s.
        let reps = (200_000 / (n * 110)).max(1);
        let t0 = Instant::now();
        let mut plan_out = None;
        for _ in 0..reps {
            plan_out = Some(plan(&route, &ship, &settings));
        }
        let engine = t0.elapsed().as_secs_f64() / reps as f64;
        let p = match plan_out {
            Some(Ok(p)) => p,
            Some(Err(e)) => {
                eprintln!("{n}: {e}");
                continue;
            }
            None => continue,
        };
        let t0 = Instant::now();
        let mut r = Vec::new();
        for _ in 0..reps {
            r = reference_plan(&route, &at, settings.leg_spacing_m);
        }
        let reference = t0.elapsed().as_secs_f64() / reps as f64;
        let pts: Vec<_> = p.points().collect();
        let max_d = pts
            .iter()
            .zip(&r)
            .map(|(a, b)| rhumb_inverse(&Ellipsoid::WGS84, &a.position(), &b.p).distance_m)
            .fold(0.0f64, f64::max);
        let max_dt = pts.iter().zip(&r).map(|(a, b)| (a.t_s - b.t).abs()).fold(0.0f64, f64::max);
        let np = pts.len() as f64;
        println!(
            "{n:>9} {:>9} {:>14.1} {:>17.1} {:>18.2} {:>14.3} {:>12.3}{}",
            pts.len(),
            engine / np * 1e9,
            reference / r.len().max(1) as f64 * 1e9,
            reference / engine,
            max_d,
            max_dt,
            if r.len() == pts.len() { "" } else { "  (point counts differ)" }
        );
    }
}
