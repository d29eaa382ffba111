//! `planner`: the planner node (default), and the navigator's offline tools.
//!
//!   planner [--params-file FILE] ...            ROS 2 node: plan/route in, plan/trajectory out
//!   planner plan --route FILE --ship FILE [--draught M] [--fairway FILE] --out plan.json [--svg plan.svg]
//!   planner turn --a-omega DEG_S --t1 S --t2 S --turn DEG --speed-kn KN
//!   planner identify --bag DIR [--ship FILE --draught M] [--out ship.yaml]

mod identify;
mod node;
mod params;

use clap::{Args as ClapArgs, Parser, Subcommand};
use planner_engine::plan::ArcStep;
use std::path::PathBuf;

#[derive(Parser)]
#[command(name = "planner", about = "Waypoint table and ship's turning model to the CG's trajectory matrices")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    common: usv_node::CommonArgs,
}

#[derive(Subcommand)]
enum Command {
    /// Plan a route offline and write the plan as JSON (and a chart as SVG).
    Plan(PlanArgs),
    /// The two-phase turn of seed 003 for one ship and turn.
    Turn(TurnArgs),
    /// Identify the ship's turning model (seed 003 aω, T1, T2; Nomoto K, T)
    /// and the IMO MSC.137(76) figures from a recorded bag; with --out,
    /// write the turning table of the ship file for the draught recorded at.
    Identify(identify::IdentifyArgs),
}

#[derive(ClapArgs)]
struct PlanArgs {
    /// Route file: RTZ 1.0/1.1/1.2 (.rtz) or CSV waypoint table (.csv).
    #[arg(long)]
    route: PathBuf,
    /// Ship file (YAML).
    #[arg(long)]
    ship: PathBuf,
    /// Present mean draught [m] (default: from the route's legs).
    #[arg(long)]
    draught: Option<f64>,
    /// Heading step of arc points: 1, 5, 10 (degrees) or auto.
    #[arg(long, default_value = "auto")]
    arc_step: String,
    /// Spacing of leg points [m] (default 0.2 cable = 37.04 m).
    #[arg(long)]
    leg_spacing_m: Option<f64>,
    /// Plan without the braking manoeuvre at the end.
    #[arg(long)]
    no_braking: bool,
    /// Fairway and no-go areas (GeoJSON) to check the plan against; the
    /// route's RTZ safety depths are checked in any case.
    #[arg(long)]
    fairway: Option<PathBuf>,
    /// Least distance from the ship's side to the edge of navigable water [m].
    #[arg(long, default_value_t = planner_engine::CheckSettings::default().d_min_m)]
    d_min_m: f64,
    /// Least under-keel clearance against the route's safety depths [m].
    #[arg(long, default_value_t = planner_engine::CheckSettings::default().under_keel_clearance_m)]
    under_keel_clearance_m: f64,
    /// Where to write the plan document (JSON).
    #[arg(long)]
    out: PathBuf,
    /// Also draw the plan on a Mercator chart (SVG).
    #[arg(long)]
    svg: Option<PathBuf>,
}

#[derive(ClapArgs)]
struct TurnArgs {
    /// aω, steady rate of turn for the rudder used [°/s].
    #[arg(long = "a-omega")]
    a_omega: f64,
    /// Time constant T1 [s].
    #[arg(long)]
    t1: f64,
    /// Time constant T2 [s].
    #[arg(long)]
    t2: f64,
    /// Turn angle [°], positive to starboard.
    #[arg(long)]
    turn: f64,
    /// Speed [kn].
    #[arg(long = "speed-kn")]
    speed_kn: f64,
}

fn main() {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Plan(a)) => exit_with(plan_offline(a)),
        Some(Command::Turn(a)) => exit_with(turn(a)),
        Some(Command::Identify(a)) => exit_with(identify::run(&a).map(|text| print!("{text}"))),
        None => usv_node::main_of(node::NODE_NAME, || node::run(&cli.common)),
    }
}

fn exit_with(r: Result<(), String>) {
    if let Err(e) = r {
        eprintln!("planner: {e}");
        std::process::exit(1);
    }
}

fn arc_step(s: &str) -> Result<ArcStep, String> {
    match s {
        "1" => Ok(ArcStep::Deg1),
        "5" => Ok(ArcStep::Deg5),
        "10" => Ok(ArcStep::Deg10),
        "auto" => Ok(ArcStep::Auto),
        other => Err(format!("--arc-step {other}: one of 1, 5, 10, auto")),
    }
}

fn plan_offline(a: PlanArgs) -> Result<(), String> {
    let route = planner_engine::load_route(&a.route).map_err(|e| e.to_string())?;
    for w in &route.warnings {
        eprintln!("planner: {}: {w}", a.route.display());
    }
    let ship = planner_engine::Ship::load(&a.ship).map_err(|e| e.to_string())?;
    let mut settings =
        planner_engine::PlanSettings { draught_m: a.draught, arc_step: arc_step(&a.arc_step)?, ..Default::default() };
    if let Some(s) = a.leg_spacing_m {
        settings.leg_spacing_m = s;
    }
    if a.no_braking {
        settings.braking = None;
    }
    let plan = planner_engine::plan(&route, &ship, &settings).map_err(|e| format!("{}: {e}", a.route.display()))?;
    for w in &plan.warnings {
        eprintln!("planner: warning: {w}");
    }
    let areas = match &a.fairway {
        Some(path) => Some(usv_fairway::FairwayMap::load(path).map_err(|e| e.to_string())?),
        None => None,
    };
    let check = planner_engine::CheckSettings { d_min_m: a.d_min_m, under_keel_clearance_m: a.under_keel_clearance_m };
    let checker = planner_engine::PlanChecker::new(check, areas)?;
    let violations = checker.check(&plan, &route, &ship);
    if !violations.is_empty() {
        for v in &violations {
            eprintln!("planner: plan check: {v}");
        }
        return Err(format!(
            "{}: refused by the plan check: {}",
            a.route.display(),
            planner_engine::plan_check::summary(&violations)
        ));
    }
    std::fs::write(&a.out, planner_engine::export::plan_to_json(&plan))
        .map_err(|e| format!("{}: {e}", a.out.display()))?;
    if let Some(svg) = &a.svg {
        let drawing = planner_engine::svg::plan_svg(&plan, &route, &planner_engine::svg::SvgOptions::default());
        std::fs::write(svg, drawing).map_err(|e| format!("{}: {e}", svg.display()))?;
    }
    println!(
        "{}: {} waypoints, {} turns, {} points, passage {:.0} s ({:.1} h), cost {:.0} m -> {}",
        route.name,
        route.waypoints.len(),
        plan.turns.len(),
        plan.point_count(),
        plan.passage_time_s,
        plan.passage_time_s / 3600.0,
        plan.cost_m,
        a.out.display()
    );
    Ok(())
}

fn turn(a: TurnArgs) -> Result<(), String> {
    let report =
        planner_engine::turn::turn_report(a.a_omega, a.t1, a.t2, a.turn, a.speed_kn).map_err(|e| e.to_string())?;
    println!("{}", planner_engine::export::turn_report_to_json(&report));
    Ok(())
}
