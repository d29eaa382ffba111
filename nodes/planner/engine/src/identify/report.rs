//! The identification as text for people: degrees, degrees per second,
//! knots; ± are 95 % intervals.

use super::{Estimated, FitSource, Identification, ModelOrder, RateSource, RudderFit, RudderSource, SpeedSource};
use std::fmt::Write;
use usv_navmath::units::mps_to_knots;

fn pm(e: &Estimated, scale: f64, digits: usize) -> String {
    match e.half_width_95 {
        Some(h) => format!("{:.*} ± {:.*}", digits, e.value * scale, digits, h * scale),
        None => format!("{:.*} ± ?", digits, e.value * scale),
    }
}

fn rows(out: &mut String, fits: &[RudderFit]) {
    let _ = writeln!(
        out,
        "  {:>6} {:>3} {:>6} | {:>17} {:>15} {:>15} | {:>19} {:>14} | {:>7}",
        "rudder", "n", "kn", "aω °/s", "T1 s", "T2 s", "K 1/s", "T s", "rms °/s"
    );
    for f in fits {
        let head = format!(
            "  {:>5.0}° {:>3} {:>6.2}",
            f.rudder_rad.to_degrees(),
            f.manoeuvres,
            mps_to_knots(f.reference_speed_mps)
        );
        let first = f.first.as_ref().map_or_else(
            || format!("{:>19} {:>14}", "—", "—"),
            |p| format!("{:>19} {:>14}", pm(&p.k_per_s, 1.0, 5), pm(&p.t_s, 1.0, 1)),
        );
        let second = match (&f.order, &f.second) {
            (Some(ModelOrder::Second), Some(s)) => format!(
                "{:>17} {:>15} {:>15}",
                pm(&s.a_omega_rad_s, 180.0 / std::f64::consts::PI, 4),
                pm(&s.t1_s, 1.0, 2),
                pm(&s.t2_s, 1.0, 2)
            ),
            _ => match &f.model {
                Some(m) => format!(
                    "{:>17} {:>15} {:>15}",
                    format!("{:.4}", m.a_omega_rad_s.to_degrees()),
                    format!("({:.2})", m.t1_s),
                    format!("({:.2})", m.t2_s)
                ),
                None => format!("{:>17} {:>15} {:>15}", "—", "—", "—"),
            },
        };
        let rms = f.first.as_ref().map(|p| p.rms_radps);
        let rms = match (&f.order, &f.second) {
            (Some(ModelOrder::Second), Some(s)) => Some(s.rms_radps),
            _ => rms,
        };
        let rms = rms.map_or("—".to_owned(), |r| format!("{:.4}", r.to_degrees()));
        let _ = writeln!(out, "{head} | {second} | {first} | {rms:>7}");
        if let Some(why) = &f.refused {
            let _ = writeln!(out, "         refused: {why}");
        } else if let Some(ModelOrder::First { why }) = &f.order {
            let tail = if f.source == FitSource::Turns && f.model.is_some() {
                " — first order: the table gets T1 + T2 = T split as the ship file's t2_over_t1 (in brackets)"
            } else {
                " — first order"
            };
            let _ = writeln!(out, "         {why}{tail}");
        }
        for n in &f.notes {
            let _ = writeln!(out, "         note: {n}");
        }
    }
}

/// The report `planner identify` prints.
pub fn format_identification(id: &Identification) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Record {:.1} s … {:.1} s on a {:.2} s grid; rate of turn from {}; speed {}; rudder {}.",
        id.span_s.0,
        id.span_s.1,
        id.sample_interval_s,
        match id.rate_source {
            RateSource::Gyro => "the gyro's ROT",
            RateSource::DifferentiatedHeading => "the differentiated heading",
        },
        match id.speed_source {
            SpeedSource::ThroughWater => "through the water (log)",
            SpeedSource::OverGround => "over the ground",
        },
        match id.rudder_source {
            RudderSource::Order => "ordered (control/rudder_order)",
            RudderSource::Feedback => "angle indicator (sensors/rudder)",
        }
    );
    let _ = writeln!(out, "\nManoeuvres:");
    for m in &id.manoeuvres {
        let levels: Vec<String> = m.levels_rad.iter().map(|x| format!("{:+.1}°", x.to_degrees())).collect();
        let _ = writeln!(
            out,
            "  t = {:>8.1} s  {:<24} rudder {}  held {:.0} s  approach {:.2} kn  speed change {:.0} %{}",
            m.execute_s,
            m.kind.name(),
            levels.join(" "),
            m.hold_s,
            mps_to_knots(m.approach_speed_mps),
            100.0 * m.max_speed_change,
            m.skipped.as_ref().map_or(String::new(), |w| format!("\n      not used: {w}"))
        );
        for n in &m.notes {
            let _ = writeln!(out, "      note: {n}");
        }
    }
    for (t, why) in &id.not_manoeuvres {
        let _ = writeln!(out, "  t = {t:>8.1} s  not a manoeuvre: {why}");
    }
    if !id.turns.is_empty() {
        let _ = writeln!(
            out,
            "\nTurning (seed 003: ω1(t) = aω·[1 − (T1·e^(−t/T1) − T2·e^(−t/T2))/(T1 − T2)]; Nomoto first order \
             T·ṙ + r = K·δ), at the approach speed, ± 95 %:"
        );
        rows(&mut out, &id.turns);
    }
    if !id.zigzags.is_empty() {
        let _ = writeln!(
            out,
            "\nZig-zags (aω = K·β of the linear model, not written to a ship file: it over-predicts a steady turn):"
        );
        rows(&mut out, &id.zigzags);
    }
    let msc = &id.msc;
    if !(msc.turning_circles.is_empty() && msc.zigzags.is_empty() && msc.initial_turning.is_empty()) {
        let _ =
            writeln!(out, "\nIMO MSC.137(76){}:", msc.length_m.map_or(String::new(), |l| format!(", L = {l:.1} m")));
        for c in &msc.turning_circles {
            let l = msc.length_m;
            let inl = |x: f64| l.map_or(String::new(), |l| format!(" ({:.2} L)", x / l));
            let _ = writeln!(
                out,
                "  turning circle {:.0}° {} at {:.2} kn (t = {:.0} s): advance {:.0} m{}, transfer {:.0} m{}, \
                 tactical diameter {}{}",
                c.rudder_rad.abs().to_degrees(),
                if c.rudder_rad > 0.0 { "stbd" } else { "port" },
                mps_to_knots(c.approach_speed_mps),
                c.execute_s,
                c.advance_m,
                inl(c.advance_m),
                c.transfer_m,
                inl(c.transfer_m),
                c.tactical_diameter_m.map_or("not reached".to_owned(), |d| format!("{d:.0} m{}", inl(d))),
                c.current_ne_mps.map_or(", not corrected for current".to_owned(), |(n, e)| {
                    format!(", corrected for a current of {:.2} kn", mps_to_knots(n.hypot(e)))
                })
            );
        }
        for z in &msc.zigzags {
            let _ = writeln!(
                out,
                "  zig-zag {:.0}°/{:.1}° (t = {:.0} s): first overshoot {:.1}°, second {}",
                z.rudder_rad.abs().to_degrees(),
                z.switch_heading_rad.to_degrees(),
                z.execute_s,
                z.first_overshoot_rad.to_degrees(),
                z.second_overshoot_rad.map_or("—".to_owned(), |x| format!("{:.1}°", x.to_degrees()))
            );
        }
        for it in &msc.initial_turning {
            let _ = writeln!(
                out,
                "  10° heading change with {:.0}° rudder (t = {:.0} s) after {:.0} m of track",
                it.rudder_rad.abs().to_degrees(),
                it.execute_s,
                it.distance_m
            );
        }
        for c in &msc.criteria {
            let (v, lim) =
                if c.unit == "°" { (c.value.to_degrees(), c.limit.to_degrees()) } else { (c.value, c.limit) };
            let _ = writeln!(
                out,
                "  {} {:.1} {} ≤ {:.1} {}: {}{}",
                c.name,
                v,
                c.unit,
                lim,
                c.unit,
                if c.pass { "pass" } else { "FAIL" },
                c.note.as_ref().map_or(String::new(), |n| format!(" ({n})"))
            );
        }
        for n in &msc.notes {
            let _ = writeln!(out, "  note: {n}");
        }
    }
    for n in &id.notes {
        let _ = writeln!(out, "note: {n}");
    }
    out
}
