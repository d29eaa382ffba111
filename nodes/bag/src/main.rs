//! `vessel-bag`: records the stack's topics into a rosbag2 bag (MCAP
//! storage), prints what a bag holds, plays a bag back onto DDS, and
//! summarises or plots a recorded voyage.
//!
//!   vessel-bag record --output DIR [--topic T ...] [--duration S] [--use-sim-time]
//!   vessel-bag info DIR
//!   vessel-bag play DIR [--rate X] [--loop] [--topic T ...] [--clock]
//!   vessel-bag summary DIR [--out FILE] [--namespace NS]
//!   vessel-bag plot DIR --out FILE.svg [--namespace NS]
//!
//! The bag format, the summary and the plot are the library (`vessel_bag`);
//! DDS is here.

mod info;
mod play;
mod raw;
mod record;

use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use usv_msgs::topics::TopicInfo;
use vessel_bag::absolute_name;
use vessel_bag::{BagReader, PlotOptions};

#[derive(Parser)]
#[command(name = "vessel-bag", about = "Record, inspect and play rosbag2 bags (MCAP) of the usv-nav topics")]
struct Args {
    #[command(subcommand)]
    what: What,
}

#[derive(Subcommand)]
enum What {
    /// Record topics of the stack's topic table into a new bag directory.
    Record {
        #[command(flatten)]
        common: usv_node::CommonArgs,
        /// The bag directory to create (must not exist, or be empty).
        #[arg(long, short)]
        output: PathBuf,
        /// A topic to record (repeatable): as in the topic table (`nav/cg`) or
        /// absolute (`/usv/nav/cg`). Default: every topic of the table.
        #[arg(long = "topic", value_name = "T")]
        topics: Vec<String>,
        /// Stop by itself after this many seconds.
        #[arg(long, value_name = "S")]
        duration: Option<f64>,
    },
    /// Print what a bag holds: duration, start and end, messages per topic
    /// with type and QoS.
    Info {
        /// A bag directory, or a single .mcap file.
        bag: PathBuf,
    },
    /// Publish a bag's messages onto DDS with their recorded QoS and timing.
    Play {
        #[command(flatten)]
        common: usv_node::CommonArgs,
        /// A bag directory, or a single .mcap file.
        bag: PathBuf,
        /// Speed factor of the recorded timing (2 = twice as fast).
        #[arg(long, default_value_t = 1.0)]
        rate: f64,
        /// Start again at the end, until stopped.
        #[arg(long = "loop")]
        looping: bool,
        /// Only this topic (repeatable; names as in the bag, or as in the
        /// topic table relative to --namespace).
        #[arg(long = "topic", value_name = "T")]
        topics: Vec<String>,
        /// Before the first message, wait up to S seconds until every played
        /// topic has a matched subscriber (volatile topics deliver nothing to
        /// subscribers that match later).
        #[arg(long, value_name = "S")]
        wait_for_subscribers: Option<f64>,
        /// Wait S seconds before the first message (after any wait for subscribers).
        #[arg(long, value_name = "S", default_value_t = 0.0)]
        delay: f64,
        /// Publish the bag's time on /clock while playing (nodes started with
        /// --use-sim-time then run on it); a recorded /clock is not played.
        #[arg(long)]
        clock: bool,
        /// Play topic OLD as NEW (`OLD:=NEW`, repeatable; names as for --topic),
        /// as `ros2 bag play --remap`: a bag recorded before a topic was
        /// renamed still drives today's graph.
        #[arg(long = "remap", value_name = "OLD:=NEW")]
        remaps: Vec<String>,
    },
    /// Summarise a recorded voyage as JSON: XTE and deviation from the plan,
    /// alerts raised and cleared, controller modes, segments, rudder, plan.
    Summary {
        /// A bag directory, or a single .mcap file.
        bag: PathBuf,
        /// Write the JSON here instead of to standard output.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
        /// Vessel namespace the stack's topics were recorded under.
        #[arg(long, value_name = "NS", default_value = vessel_bag::voyage::DEFAULT_NAMESPACE, env = "USV_NAMESPACE")]
        namespace: String,
    },
    /// Draw a recorded voyage as SVG: plan against CG track, XTE against
    /// time, alerts and mode changes.
    Plot {
        /// A bag directory, or a single .mcap file.
        bag: PathBuf,
        /// The SVG file to write.
        #[arg(long, value_name = "FILE")]
        out: PathBuf,
        /// Vessel namespace the stack's topics were recorded under.
        #[arg(long, value_name = "NS", default_value = vessel_bag::voyage::DEFAULT_NAMESPACE, env = "USV_NAMESPACE")]
        namespace: String,
    },
}

/// The table entry a user-given name means: the table's own name or its
/// absolute form.
pub fn table_topic(namespace: &str, given: &str) -> Option<TopicInfo> {
    usv_msgs::topics::all().into_iter().find(|t| t.name == given || absolute_name(namespace, t.name) == given)
}

fn main() {
    let args = Args::parse();
    usv_node::logging::init("vessel_bag");
    let result = match args.what {
        What::Record { common, output, topics, duration } => record::run(&common, &output, &topics, duration),
        What::Info { bag } => info::run(&bag),
        What::Play { common, bag, rate, looping, topics, wait_for_subscribers, delay, clock, remaps } => play::run(
            &common,
            &bag,
            &play::Options { rate, looping, topics, wait_for_subscribers, delay, clock, remaps },
        ),
        What::Summary { bag, out, namespace } => summary(&bag, out.as_deref(), &namespace),
        What::Plot { bag, out, namespace } => plot(&bag, &out, &namespace),
    };
    if let Err(e) = result {
        eprintln!("vessel-bag: {e}");
        std::process::exit(1);
    }
}

fn summary(path: &Path, out: Option<&Path>, namespace: &str) -> Result<(), String> {
    let bag = BagReader::open(path).map_err(|e| e.to_string())?;
    let summary = vessel_bag::summarize_with(&bag, namespace).map_err(|e| e.to_string())?;
    let mut json = serde_json::to_string_pretty(&summary).map_err(|e| format!("summary as JSON: {e}"))?;
    json.push('\n');
    match out {
        Some(file) => std::fs::write(file, json).map_err(|e| format!("{}: cannot write: {e}", file.display())),
        None => {
            use std::io::Write;
            std::io::stdout().write_all(json.as_bytes()).map_err(|e| format!("standard output: {e}"))
        }
    }
}

fn plot(path: &Path, out: &Path, namespace: &str) -> Result<(), String> {
    let bag = BagReader::open(path).map_err(|e| e.to_string())?;
    let options = PlotOptions { namespace: namespace.to_owned(), ..PlotOptions::default() };
    let svg = vessel_bag::plot_svg(&bag, &options).map_err(|e| e.to_string())?;
    std::fs::write(out, svg).map_err(|e| format!("{}: cannot write: {e}", out.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert_eq!(absolute_name("/usv", "nav/cg"), "/usv/nav/cg");
        assert_eq!(absolute_name("/usv/", "nav/cg"), "/usv/nav/cg");
        assert_eq!(absolute_name("/", "nav/cg"), "/nav/cg");
        assert_eq!(absolute_name("/usv", "/diagnostics"), "/diagnostics");
        assert_eq!(table_topic("/usv", "/usv/nav/cg").map(|t| t.name), Some("nav/cg"));
        assert_eq!(table_topic("/usv", "nav/cg").map(|t| t.name), Some("nav/cg"));
        assert!(table_topic("/usv", "/other/nav/cg").is_none());
    }
}
