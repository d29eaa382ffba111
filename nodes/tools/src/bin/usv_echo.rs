//! Prints the ship's state once a second in the units a watch officer reads —
//! CG position in degrees and minutes, heading, COG, SOG in knots — with the
//! track controller's mode, the cross-track error, the rudder order and the
//! number of active alerts; announces every new plan and every alert raised.
//! At the end (Ctrl-C or `--duration`) prints a summary of the watch: XTE
//! statistics while in track control, the alerts seen.
//!
//!   usv-echo [--namespace /usv] [--duration S] [--period S]

use clap::Parser;
use futures::StreamExt;
use std::collections::BTreeMap;
use std::time::{Duration, Instant};
use usv_msgs::topics;
use usv_msgs::usv::{Alert, AlertList, CgState, ControlStatus};
use usv_navmath::units::KNOT_MPS;

#[derive(Parser)]
#[command(about = "Print the ship's state, the controller's mode and XTE, and the alerts, in human units")]
struct Args {
    #[command(flatten)]
    common: usv_node::CommonArgs,
    /// Stop after this many seconds (default: until Ctrl-C).
    #[arg(long)]
    duration: Option<f64>,
    /// Seconds between lines.
    #[arg(long, default_value_t = 1.0)]
    period: f64,
}

fn dm(rad: f64, pos: char, neg: char, deg_width: usize) -> String {
    let deg = rad.to_degrees();
    let hemi = if deg >= 0.0 { pos } else { neg };
    let a = deg.abs();
    let mut d = a.floor();
    let mut m = (a - d) * 60.0;
    if m >= 59.99995 {
        d += 1.0;
        m = 0.0;
    }
    format!("{:0w$}°{:07.4}′{}", d as u32, m, hemi, w = deg_width)
}

fn mode_name(m: u8) -> &'static str {
    match m {
        ControlStatus::MODE_STOP => "stop",
        ControlStatus::MODE_MANUAL => "manual",
        ControlStatus::MODE_HEADING => "heading",
        ControlStatus::MODE_TRACK => "track",
        _ => "?",
    }
}

fn priority_name(p: u8) -> &'static str {
    match p {
        Alert::PRIORITY_ALARM => "ALARM",
        Alert::PRIORITY_WARNING => "warning",
        _ => "caution",
    }
}

/// What the watch saw, for the summary.
#[derive(Default)]
struct Watch {
    lines: u64,
    track_samples: u64,
    xte_sum_sq: f64,
    xte_max_m: f64,
    /// Alert id → (highest priority seen, text when first raised).
    alerts: BTreeMap<String, (u8, String)>,
}

impl Watch {
    fn summary(&self) -> String {
        let mut s = format!("-- summary: {} lines", self.lines);
        if self.track_samples > 0 {
            let rms = (self.xte_sum_sq / self.track_samples as f64).sqrt();
            s.push_str(&format!(
                "; in track control {} s: XTE RMS {rms:.1} m, max {:.1} m",
                self.track_samples, self.xte_max_m
            ));
        } else {
            s.push_str("; never in track control");
        }
        if self.alerts.is_empty() {
            s.push_str("; no alerts");
        } else {
            s.push_str(&format!("; {} alerts:", self.alerts.len()));
            for (id, (p, text)) in &self.alerts {
                s.push_str(&format!("\n   {:<7} {id}: {text}", priority_name(*p)));
            }
        }
        s
    }
}

fn main() {
    let args = Args::parse();
    usv_node::logging::init("usv_echo");
    if let Err(e) = run(&args) {
        eprintln!("usv-echo: {e}");
        std::process::exit(1);
    }
}

fn run(args: &Args) -> Result<(), String> {
    let mut node = usv_node::NodeHandle::new(&format!("usv_echo_{}", std::process::id()), &args.common)
        .map_err(|e| e.to_string())?;
    let cgs = node.subscription(&topics::NAV_CG).map_err(|e| e.to_string())?;
    let plans = node.subscription(&topics::PLAN_TRAJECTORY).map_err(|e| e.to_string())?;
    let statuses = node.subscription(&topics::CONTROL_STATUS).map_err(|e| e.to_string())?;
    let alert_lists = node.subscription(&topics::ALARMS_STATE).map_err(|e| e.to_string())?;
    let spinner = node.spinner().map_err(|e| e.to_string())?;
    let ex = smol::Executor::new();
    let spin_task = ex.spawn(spinner);
    let until = args.duration.map(|s| Instant::now() + Duration::from_secs_f64(s.max(0.0)));
    let period = Duration::from_secs_f64(args.period.clamp(0.1, 60.0));
    println!(
        "{:<10} {:<16} {:<17} {:>6} {:>6} {:>6} {:<8} {:>7} {:>7} {:>6}",
        "UTC", "CG latitude", "CG longitude", "HDG °", "COG °", "SOG kn", "mode", "XTE m", "rudder°", "alerts"
    );
    smol::block_on(ex.run(async move {
        let mut watch = Watch::default();
        {
            let mut cgs = cgs.stream().fuse();
            let mut plans = plans.stream().fuse();
            let mut statuses = statuses.stream().fuse();
            let mut alert_lists = alert_lists.stream().fuse();
            let mut tick = StreamExt::fuse(smol::Timer::interval(period));
            let mut stop = Box::pin(futures::FutureExt::fuse(usv_node::shutdown::signal()));
            let (mut cg, mut status, mut alerts): (Option<CgState>, Option<ControlStatus>, Option<AlertList>) =
                (None, None, None);
            loop {
                futures::select! {
                    c = cgs.next() => cg = c.or(cg),
                    s = statuses.next() => status = s.or(status),
                    p = plans.next() => if let Some(plan) = p {
                        let points: usize = plan.segments.iter().map(|s| s.points.len()).sum();
                        println!(
                            "-- plan {} revision {}: route {}, {} waypoints, {} turns, {} trajectory points, passage {:.0} min",
                            plan.plan_id, plan.revision, plan.route_name, plan.waypoints.len(), plan.turns.len(),
                            points, plan.passage_time_s / 60.0
                        );
                    },
                    l = alert_lists.next() => if let Some(list) = l {
                        for a in &list.alerts {
                            let active = a.state != Alert::STATE_NORMAL && a.state != Alert::STATE_RECTIFIED_UNACKNOWLEDGED;
                            let seen = watch.alerts.get(&a.id).map(|(p, _)| *p);
                            if active && seen.is_none_or(|p| a.priority > p) {
                                println!("-- {} {}: {}", priority_name(a.priority), a.id, a.text);
                                let text = watch.alerts.get(&a.id).map_or(a.text.clone(), |(_, t)| t.clone());
                                watch.alerts.insert(a.id.clone(), (a.priority, text));
                            }
                        }
                        alerts = Some(list);
                    },
                    _ = tick.next() => {
                        if let Some(c) = &cg {
                            watch.lines += 1;
                            print_line(c, status.as_ref(), alerts.as_ref());
                        }
                        if let Some(s) = status.as_ref().filter(|s| s.mode == ControlStatus::MODE_TRACK && s.track_valid) {
                            watch.track_samples += 1;
                            watch.xte_sum_sq += s.xte_m * s.xte_m;
                            watch.xte_max_m = watch.xte_max_m.max(s.xte_m.abs());
                        }
                        if until.is_some_and(|u| Instant::now() >= u) {
                            break;
                        }
                    },
                    _ = stop => break,
                }
            }
        }
        println!("{}", watch.summary());
        drop((cgs, plans, statuses, alert_lists));
        usv_node::dds::leave(node, spin_task).await;
    }));
    Ok(())
}

fn print_line(cg: &CgState, status: Option<&ControlStatus>, alerts: Option<&AlertList>) {
    let secs = cg.header.stamp.sec.rem_euclid(86_400);
    // Below a tenth of a knot the course over ground is noise: a watch
    // officer must not read a course there.
    let (cog, sog) = if cg.velocity_valid && cg.speed_over_ground_mps >= 0.1 * KNOT_MPS {
        (
            format!("{:6.1}", cg.course_over_ground_rad.to_degrees()),
            format!("{:6.2}", cg.speed_over_ground_mps / KNOT_MPS),
        )
    } else if cg.velocity_valid {
        ("     –".into(), format!("{:6.2}", cg.speed_over_ground_mps / KNOT_MPS))
    } else {
        ("     –".into(), "     –".into())
    };
    let (mode, xte, rudder) = match status {
        Some(s) => (
            mode_name(s.mode),
            if s.track_valid { format!("{:+7.1}", s.xte_m) } else { "      –".into() },
            format!("{:+7.1}", s.rudder_order_rad.to_degrees()),
        ),
        None => ("–", "      –".into(), "      –".into()),
    };
    let active = alerts.map_or(0, |l| {
        l.alerts
            .iter()
            .filter(|a| a.state != Alert::STATE_NORMAL && a.state != Alert::STATE_RECTIFIED_UNACKNOWLEDGED)
            .count()
    });
    println!(
        "{:02}:{:02}:{:02}Z  {:<16} {:<17} {:6.1} {} {} {:<8} {} {} {:>6}",
        secs / 3600,
        secs / 60 % 60,
        secs % 60,
        dm(cg.latitude_rad, 'N', 'S', 2),
        dm(cg.longitude_rad, 'E', 'W', 3),
        cg.heading_rad.to_degrees(),
        cog,
        sog,
        mode,
        xte,
        rudder,
        active
    );
}
