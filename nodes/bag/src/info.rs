//! `vessel-bag info`: what a bag holds, like `ros2 bag info`. Counts and
//! times come from the messages themselves; where metadata.yaml says
//! otherwise, that is printed too (a bag whose recorder was killed has none).

use std::path::Path;
use vessel_bag::{BagReader, format_duration, format_utc};

pub fn run(path: &Path) -> Result<(), String> {
    let bag = BagReader::open(path).map_err(|e| e.to_string())?;
    let scan = bag.scan();
    print!("{}", text(&bag, &scan));
    // Printed with what could be read; the exit status tells scripts.
    match scan.errors.len() {
        0 => Ok(()),
        n => Err(format!("{n} part(s) of the bag could not be read (listed above)")),
    }
}

fn text(bag: &BagReader, scan: &vessel_bag::read::Scan) -> String {
    let mut s = String::new();
    let files: Vec<String> = bag.files.iter().map(|f| f.display().to_string()).collect();
    let size: u64 = bag.files.iter().filter_map(|f| std::fs::metadata(f).ok()).map(|m| m.len()).sum();
    s.push_str(&format!("Files:             {}\n", files.join(", ")));
    s.push_str(&format!("Bag size:          {:.1} KiB\n", size as f64 / 1024.0));
    s.push_str("Storage id:        mcap\n");
    match &bag.metadata {
        Some(m) => s.push_str(&format!("ROS Distro:        {}\n", m.ros_distro)),
        None => s.push_str("Metadata:          none (no metadata.yaml: counted from the messages)\n"),
    }
    let (first, last) = (scan.first_ns.unwrap_or(0), scan.last_ns.unwrap_or(0));
    s.push_str(&format!("Duration:          {}\n", format_duration(last - first)));
    if scan.message_count > 0 {
        s.push_str(&format!(
            "Start:             {} ({}.{:09})\n",
            format_utc(first),
            first / 1_000_000_000,
            first % 1_000_000_000
        ));
        s.push_str(&format!(
            "End:               {} ({}.{:09})\n",
            format_utc(last),
            last / 1_000_000_000,
            last % 1_000_000_000
        ));
    }
    s.push_str(&format!("Messages:          {}\n", scan.message_count));
    if let Some(m) = bag.metadata.as_ref().filter(|m| m.message_count != scan.message_count) {
        s.push_str(&format!("                   (metadata.yaml says {})\n", m.message_count));
    }
    // Every topic metadata.yaml lists (with the ones that got no message),
    // then any the messages have and the metadata does not.
    let mut rows: Vec<(String, String, u64, String, String)> = Vec::new();
    if let Some(m) = &bag.metadata {
        for t in &m.topics {
            let found = scan.topics.get(&t.name);
            let count = found.map_or(0, |f| f.count);
            let qos = found.map_or(&t.offered_qos_profiles, |f| &f.channel.offered_qos_profiles);
            let note =
                if count != t.message_count { format!(" (metadata.yaml: {})", t.message_count) } else { String::new() };
            rows.push((t.name.clone(), t.type_name.clone(), count, qos_text(qos), note));
        }
    }
    for (name, t) in &scan.topics {
        if !rows.iter().any(|r| &r.0 == name) {
            rows.push((
                name.clone(),
                t.channel.type_name.clone(),
                t.count,
                qos_text(&t.channel.offered_qos_profiles),
                String::new(),
            ));
        }
    }
    for e in &scan.errors {
        s.push_str(&format!("Unreadable:        {e}\n"));
    }
    let mut first_row = true;
    for (name, type_name, count, qos, note) in rows {
        let lead = if first_row { "Topic information: " } else { "                   " };
        first_row = false;
        s.push_str(&format!(
            "{lead}Topic: {name} | Type: {type_name} | Count: {count}{note} | Serialization Format: cdr | QoS: {qos}\n"
        ));
    }
    s
}

fn qos_text(profiles: &[vessel_bag::QosProfile]) -> String {
    if profiles.is_empty() {
        return "not recorded".to_owned();
    }
    profiles.iter().map(|p| p.short()).collect::<Vec<_>>().join("; ")
}
