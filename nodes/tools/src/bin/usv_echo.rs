//! Prints the ship's CG state as it arrives on `nav/cg`, in the units a
//! watch officer reads: degrees and minutes, knots, degrees of heading.
//!
//!   usv-echo [--namespace /usv] [--duration S] [--every N]

use clap::Parser;
use futures::StreamExt;
use std::time::{Duration, Instant};
use usv_msgs::topics;
use usv_navmath::units::KNOT_MPS;

#[derive(Parser)]
#[command(about = "Print nav/cg in human units")]
struct Args {
    #[command(flatten)]
    common: usv_node::CommonArgs,
    /// Stop after this many seconds (default: until Ctrl-C).
    #[arg(long)]
    duration: Option<f64>,
    /// Print every Nth sample.
    #[arg(long, default_value_t = 1)]
    every: usize,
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

fn main() {
    let args = Args::parse();
    usv_node::logging::init("usv_echo");
    let mut node = match usv_node::NodeHandle::new(&format!("usv_echo_{}", std::process::id()), &args.common) {
        Ok(n) => n,
        Err(e) => {
            eprintln!("usv-echo: {e}");
            std::process::exit(1);
        }
    };
    let sub = match node.subscription(&topics::NAV_CG) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("usv-echo: {e}");
            std::process::exit(1);
        }
    };
    let plans = match node.subscription(&topics::PLAN_TRAJECTORY) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("usv-echo: {e}");
            std::process::exit(1);
        }
    };
    let spinner = match node.spinner() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("usv-echo: {e}");
            std::process::exit(1);
        }
    };
    let ex = smol::Executor::new();
    let spin_task = ex.spawn(spinner);
    let until = args.duration.map(|s| Instant::now() + Duration::from_secs_f64(s.max(0.0)));
    println!(
        "{:<10} {:<16} {:<17} {:>7} {:>7} {:>6} {:>7}",
        "UTC", "CG latitude", "CG longitude", "HDG °", "COG °", "SOG kn", "drift °"
    );
    smol::block_on(ex.run(async move {
        {
            let mut stream = sub.stream();
        let mut plan_stream = plans.stream();
            let mut n = 0usize;
            let stop = usv_node::shutdown::signal();
            futures::pin_mut!(stop);
            loop {
                let timer = smol::Timer::after(Duration::from_millis(200));
                // A new plan is announced between the CG lines.
            if let futures::future::Either::Left((Some(plan), _)) =
                futures::future::select(plan_stream.next(), smol::Timer::after(Duration::ZERO)).await
            {
                let points: usize = plan.segments.iter().map(|s| s.points.len()).sum();
                println!(
                    "-- plan {} revision {}: route {}, {} waypoints, {} turns, {} trajectory points, passage {:.0} min",
                    plan.plan_id,
                    plan.revision,
                    plan.route_name,
                    plan.waypoints.len(),
                    plan.turns.len(),
                    points,
                    plan.passage_time_s / 60.0
                );
            }
            let next = futures::future::select(stream.next(), futures::future::select(timer, &mut stop)).await;
                match next {
                    futures::future::Either::Left((Some(cg), _)) => {
                        n += 1;
                        if !n.is_multiple_of(args.every.max(1)) {
                            continue;
                        }
                        let secs = cg.header.stamp.sec.rem_euclid(86_400);
                        // Below a tenth of a knot the course over ground, and with it the
                        // drift angle, is noise: a watch officer must not read a course there.
                        let (cog, sog, drift) = if cg.velocity_valid && cg.speed_over_ground_mps >= 0.1 * KNOT_MPS {
                            (
                                format!("{:7.1}", cg.course_over_ground_rad.to_degrees()),
                                format!("{:6.2}", cg.speed_over_ground_mps / KNOT_MPS),
                                format!("{:+7.1}", cg.drift_angle_rad.to_degrees()),
                            )
                        } else if cg.velocity_valid {
                            ("      –".into(), format!("{:6.2}", cg.speed_over_ground_mps / KNOT_MPS), "      –".into())
                        } else {
                            ("      –".into(), "     –".into(), "      –".into())
                        };
                        println!(
                            "{:02}:{:02}:{:02}Z  {:<16} {:<17} {:7.1} {} {} {}",
                            secs / 3600,
                            secs / 60 % 60,
                            secs % 60,
                            dm(cg.latitude_rad, 'N', 'S', 2),
                            dm(cg.longitude_rad, 'E', 'W', 3),
                            cg.heading_rad.to_degrees(),
                            cog,
                            sog,
                            drift
                        );
                    }
                    futures::future::Either::Left((None, _)) => break,
                    futures::future::Either::Right((futures::future::Either::Right(_), _)) => break,
                    futures::future::Either::Right(_) => {}
                }
                if until.is_some_and(|u| Instant::now() >= u) {
                    break;
                }
            }
        }
        drop(plans);
        drop(sub);
        usv_node::dds::leave(node, spin_task).await;
    }));
}
