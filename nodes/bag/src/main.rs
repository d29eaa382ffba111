//! `vessel-bag`: records the stack's topics into a rosbag2 bag (MCAP
//! storage), prints what a bag holds, plays a bag back onto DDS.
//!
//!   vessel-bag record --output DIR [--topic T ...] [--duration S]
//!   vessel-bag info DIR
//!   vessel-bag play DIR [--rate X] [--loop] [--topic T ...]
//!
//! The bag format is the library (`vessel_bag`); DDS is here.

mod info;
mod play;
mod raw;
mod record;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use usv_msgs::topics::TopicInfo;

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
    },
}

/// The absolute ROS name of a topic of the table under `namespace`, as it is
/// on the wire (`nav/cg` → `/usv/nav/cg`; `/diagnostics` stays).
pub fn absolute_name(namespace: &str, name: &str) -> String {
    if name.starts_with('/') {
        name.to_owned()
    } else {
        let ns = namespace.trim_end_matches('/');
        if ns.is_empty() { format!("/{name}") } else { format!("{}/{name}", ensure_leading_slash(ns)) }
    }
}

fn ensure_leading_slash(ns: &str) -> String {
    if ns.starts_with('/') { ns.to_owned() } else { format!("/{ns}") }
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
        What::Play { common, bag, rate, looping, topics, wait_for_subscribers, delay } => {
            play::run(&common, &bag, &play::Options { rate, looping, topics, wait_for_subscribers, delay })
        }
    };
    if let Err(e) = result {
        eprintln!("vessel-bag: {e}");
        std::process::exit(1);
    }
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
