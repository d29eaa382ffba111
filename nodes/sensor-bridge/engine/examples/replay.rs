//! Replays a recorded NMEA/AIS file through the engine and prints every line
//! whose disposition is not "decoded" (or, with `--all`, every output).
//!
//! `cargo run -p sensor-bridge-engine --example replay -- FILE [--all] [REASON]`

use sensor_bridge_engine::{BridgeConfig, Input, Output, SensorBridge};
use usv_msgs::builtin_interfaces::Time;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: replay FILE [--all] [REASON]");
        std::process::exit(2);
    };
    let all = args.iter().any(|a| a == "--all");
    let filter = args.iter().skip(1).find(|a| !a.starts_with("--")).cloned();
    let bytes = std::fs::read(path).unwrap_or_else(|e| {
        eprintln!("{path}: {e}");
        std::process::exit(1)
    });
    let mut b = SensorBridge::new(BridgeConfig::default()).expect("default config");
    let s = b.add_source(path);
    for (i, line) in bytes.split_inclusive(|&c| c == b'\n').enumerate() {
        let now = Time::from_nanos(1_765_000_000_000_000_000 + i as i64 * 50_000_000);
        for o in b.step(Input::Stream { source: s, bytes: line }, now) {
            match &o {
                Output::Nmea(n) if (!n.reason.is_empty() || all) && filter.as_ref().is_none_or(|f| *f == n.reason) => {
                    println!("{:>5} {:<22} {}", i + 1, n.reason, n.sentence);
                }
                Output::Nmea(_) => {}
                other if all => println!("      -> {other:?}"),
                _ => {}
            }
        }
    }
}
