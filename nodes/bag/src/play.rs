//! `vessel-bag play`: the bag's messages back onto DDS, byte for byte, with
//! the QoS the bag recorded (or the topic table's), at the recorded pace
//! scaled by --rate.

use crate::raw::{self, RawCdr, RawWriterAdapter, RawWriterBe, RawWriterLe};
use futures::{FutureExt, StreamExt};
use ros2_client::dds::rustdds::{
    self, DomainParticipantStatusEvent, GUID, QosPolicies, QosPolicyBuilder, RTPSEntity, StatusEvented, bytes::Bytes,
};
use ros2_client::{MessageTypeName, Name};
use std::collections::BTreeSet;
use std::path::Path;
use std::time::{Duration, Instant};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::rosgraph_msgs::Clock;
use usv_msgs::topics::{self, Qos};
use vessel_bag::BagReader;

pub struct Options {
    pub rate: f64,
    pub looping: bool,
    pub topics: Vec<String>,
    pub wait_for_subscribers: Option<f64>,
    pub delay: f64,
    /// Publish the bag's time on `/clock` (as `ros2 bag play --clock`), so
    /// that nodes on simulated time run at the bag's pace, whatever --rate.
    pub clock: bool,
    /// `OLD:=NEW` topic renames.
    pub remaps: Vec<String>,
}

/// How often /clock is published between messages, in real time: nodes'
/// timers fire on it, so it bounds how late a periodic tick can be.
const CLOCK_PERIOD: Duration = Duration::from_millis(10);

/// rosbag2's player default for a topic without recorded QoS and not in our table.
const DEFAULT_QOS: Qos =
    Qos { reliability: topics::Reliability::Reliable, durability: topics::Durability::Volatile, depth: 10 };

struct Played {
    name: String,
    type_name: String,
    qos: Qos,
    qos_from: &'static str,
    topic: rustdds::Topic,
    // One writer per byte order seen, made when first needed (RustDDS writes
    // the encapsulation header from the writer's adapter type).
    le: Option<RawWriterLe>,
    be: Option<RawWriterBe>,
    sent: u64,
    failed: u64,
    matched: BTreeSet<GUID>,
}

struct Message {
    topic: usize,
    log_ns: u64,
    data: Bytes,
}

pub fn run(common: &usv_node::CommonArgs, path: &Path, opts: &Options) -> Result<(), String> {
    if !(opts.rate.is_finite() && opts.rate > 0.0) {
        return Err(format!("--rate {}: give a positive factor", opts.rate));
    }
    if !(opts.delay.is_finite() && opts.delay >= 0.0) {
        return Err(format!("--delay {}: give seconds >= 0", opts.delay));
    }
    let bag = BagReader::open(path).map_err(|e| e.to_string())?;
    let wanted: Vec<String> = opts.topics.iter().map(|t| crate::absolute_name(&common.namespace, t)).collect();
    let mut remaps: Vec<(String, String)> = Vec::new();
    for r in &opts.remaps {
        let Some((old, new)) = r.split_once(":=").filter(|(o, n)| !o.is_empty() && !n.is_empty()) else {
            return Err(format!("--remap {r:?}: give OLD:=NEW"));
        };
        remaps.push((crate::absolute_name(&common.namespace, old), crate::absolute_name(&common.namespace, new)));
    }
    let played_name = |recorded: &str| -> String {
        remaps.iter().find(|(o, _)| o == recorded).map_or_else(|| recorded.to_owned(), |(_, n)| n.clone())
    };
    let (all, errors) = bag.messages_by_time();
    // A bag whose recorder was killed: play what its finished chunks hold.
    for e in &errors {
        tracing::warn!("{e}; playing the messages before it");
    }

    let mut handle = usv_node::NodeHandle::new("bag_player", common).map_err(|e| e.to_string())?;
    let clock_pub = if opts.clock { Some(handle.publisher(&topics::CLOCK).map_err(|e| e.to_string())?) } else { None };
    let participant = handle.context.domain_participant();
    let publisher =
        participant.create_publisher(&QosPolicyBuilder::new().build()).map_err(|e| format!("DDS publisher: {e:?}"))?;

    let mut played: Vec<Played> = Vec::new();
    let mut messages: Vec<Message> = Vec::new();
    let mut skipped = 0u64;
    for m in all {
        let c = &m.channel;
        if !wanted.is_empty() && !wanted.contains(&c.topic) {
            continue;
        }
        // With --clock the player is the clock: a recorded /clock would run it backwards.
        if opts.clock && c.topic == topics::CLOCK.name {
            continue;
        }
        if c.message_encoding != "cdr" {
            return Err(format!(
                "{}: topic {} has message encoding {:?}, not cdr",
                path.display(),
                c.topic,
                c.message_encoding
            ));
        }
        let name = played_name(&c.topic);
        let topic = match played.iter().position(|p| p.name == name) {
            Some(i) => {
                if played[i].type_name != c.type_name {
                    return Err(format!(
                        "{}: topic {name} has two types, {} and {}",
                        path.display(),
                        played[i].type_name,
                        c.type_name
                    ));
                }
                i
            }
            None => {
                let (qos, qos_from) = match vessel_bag::qos::playback_qos(&c.offered_qos_profiles) {
                    Some(q) => (q, "bag"),
                    None => match crate::table_topic(&common.namespace, &name) {
                        Some(t) => (t.qos, "topic table"),
                        None => (DEFAULT_QOS, "default"),
                    },
                };
                let (pkg, ty) = split_type(&c.type_name).ok_or_else(|| {
                    format!("{}: topic {}: type {:?} is not pkg/msg/Type", path.display(), c.topic, c.type_name)
                })?;
                let ros_name = Name::parse(&name).map_err(|e| format!("topic name {name}: {e:?}"))?;
                let topic = handle
                    .node
                    .create_topic(&ros_name, MessageTypeName::new(pkg, ty), &usv_node::dds::qos_profile(&qos))
                    .map_err(|e| format!("topic {name}: {e:?}"))?;
                if name != c.topic {
                    tracing::info!(recorded = %c.topic, played = %name, "remapped");
                }
                played.push(Played {
                    name: name.clone(),
                    type_name: c.type_name.clone(),
                    qos,
                    qos_from,
                    topic,
                    le: None,
                    be: None,
                    sent: 0,
                    failed: 0,
                    matched: BTreeSet::new(),
                });
                played.len() - 1
            }
        };
        // Only classic CDR can be put back on the wire with its byte order.
        let Some(little) = raw::cdr_little_endian(&m.data) else {
            skipped += 1;
            if skipped == 1 {
                tracing::warn!(topic = %c.topic, header = ?m.data.get(..4), "message without a CDR header skipped");
            }
            continue;
        };
        let p = &mut played[topic];
        let qos = QosPolicies::from(usv_node::dds::qos_profile(&p.qos));
        if little && p.le.is_none() {
            p.le = Some(
                publisher
                    .create_datawriter_no_key::<RawCdr, RawWriterAdapter<true>>(&p.topic, Some(qos))
                    .map_err(|e| format!("writer {}: {e:?}", p.name))?,
            );
        } else if !little && p.be.is_none() {
            p.be = Some(
                publisher
                    .create_datawriter_no_key::<RawCdr, RawWriterAdapter<false>>(&p.topic, Some(qos))
                    .map_err(|e| format!("writer {}: {e:?}", p.name))?,
            );
        }
        messages.push(Message { topic, log_ns: m.log_time_ns, data: Bytes::from(m.data) });
    }
    if messages.is_empty() {
        return Err(format!(
            "{}: no message to play{}",
            path.display(),
            if wanted.is_empty() { "" } else { " on the topics asked for" }
        ));
    }
    for p in &played {
        tracing::info!(topic = %p.name, r#type = %p.type_name, qos = ?p.qos, from = p.qos_from, "playing");
    }

    let result = smol::block_on(async {
        let status_listener = participant.status_listener();
        let mut status = status_listener.as_async_status_stream();
        let mut stop = Box::pin(usv_node::shutdown::signal().fuse());
        if let Some(s) = opts.wait_for_subscribers {
            let deadline = smol::Timer::at(Instant::now() + Duration::from_secs_f64(s.max(0.0)));
            let mut deadline = FutureExt::fuse(deadline);
            while played.iter().any(|p| p.matched.is_empty()) {
                futures::select_biased! {
                    _ = stop => return Ok(false),
                    _ = deadline => {
                        let missing: Vec<_> = played.iter().filter(|p| p.matched.is_empty()).map(|p| p.name.as_str()).collect();
                        tracing::warn!(topics = ?missing, "no subscriber matched in time; playing anyway");
                        break;
                    }
                    event = status.select_next_some() => note_match(&mut played, event),
                }
            }
        }
        if opts.delay > 0.0 {
            futures::select_biased! {
                _ = stop => return Ok(false),
                _ = FutureExt::fuse(smol::Timer::after(Duration::from_secs_f64(opts.delay))) => {}
            }
        }
        let first = messages[0].log_ns;
        let publish_clock = |ns: u64| {
            if let Some(p) = &clock_pub {
                p.publish(Clock { clock: Time::from_nanos(i64::try_from(ns).unwrap_or(i64::MAX)) });
            }
        };
        let mut clock_tick = StreamExt::fuse(smol::Timer::interval(CLOCK_PERIOD));
        loop {
            let t0 = Instant::now();
            publish_clock(first);
            for m in &messages {
                let offset = Duration::from_secs_f64((m.log_ns.saturating_sub(first)) as f64 * 1e-9 / opts.rate);
                let mut due = FutureExt::fuse(smol::Timer::at(t0 + offset));
                // Keep serving status events while waiting, so the channel never fills.
                loop {
                    futures::select_biased! {
                        _ = stop => return Ok(false),
                        _ = due => break,
                        event = status.select_next_some() => note_match(&mut played, event),
                        _ = clock_tick.next() => {
                            let elapsed_ns = (t0.elapsed().as_secs_f64() * opts.rate * 1e9) as u64;
                            publish_clock(first.saturating_add(elapsed_ns).min(m.log_ns));
                        }
                    }
                }
                // The time of the message first: a node that reads the clock on it finds it no older.
                publish_clock(m.log_ns);
                let p = &mut played[m.topic];
                let sample = RawCdr(m.data.clone());
                let now = Some(rustdds::Timestamp::now());
                let written = match raw::cdr_little_endian(&m.data) {
                    Some(true) => p.le.as_ref().map(|w| w.async_write(sample, now).boxed()),
                    _ => p.be.as_ref().map(|w| async move { w.async_write(sample, now).await }.boxed()),
                };
                let ok = match written {
                    Some(f) => f.await.is_ok(),
                    None => false,
                };
                if ok {
                    p.sent += 1;
                } else {
                    p.failed += 1;
                    if p.failed % 100 == 1 {
                        tracing::warn!(topic = %p.name, failed = p.failed, "publish failed");
                    }
                }
            }
            if !opts.looping {
                break;
            }
        }
        Ok::<bool, String>(true)
    });

    // Let reliable subscribers acknowledge the last messages before the
    // writers go away (a process that exits at once loses its send queue).
    for p in &played {
        if p.qos.reliability == topics::Reliability::Reliable {
            if let Some(w) = &p.le {
                let _ = w.wait_for_acknowledgments(Duration::from_secs(2));
            }
            if let Some(w) = &p.be {
                let _ = w.wait_for_acknowledgments(Duration::from_secs(2));
            }
        }
    }
    let complete = result?;
    println!(
        "played {} messages from {}{}",
        played.iter().map(|p| p.sent).sum::<u64>(),
        path.display(),
        if complete { "" } else { " (stopped)" }
    );
    for p in &played {
        let failed = if p.failed > 0 { format!("  ({} failed)", p.failed) } else { String::new() };
        println!("  {:<28} {:<40} {:>8}  QoS from {}{failed}", p.name, p.type_name, p.sent, p.qos_from);
    }
    if skipped > 0 {
        println!("  ({skipped} messages without a CDR header skipped)");
    }
    drop(played);
    drop(clock_pub);
    drop(publisher);
    drop(handle);
    Ok(())
}

fn note_match(played: &mut [Played], event: DomainParticipantStatusEvent) {
    if let DomainParticipantStatusEvent::RemoteReaderMatched { local_writer, remote_reader } = event {
        for p in played.iter_mut() {
            let ours = p.le.as_ref().map(|w| w.guid()) == Some(local_writer)
                || p.be.as_ref().map(|w| w.guid()) == Some(local_writer);
            if ours {
                tracing::info!(topic = %p.name, subscriber = ?remote_reader, "subscriber matched");
                p.matched.insert(remote_reader);
            }
        }
    }
}

/// `pkg/msg/Type` (or `pkg/Type`) → (`pkg`, `Type`).
fn split_type(t: &str) -> Option<(&str, &str)> {
    let parts: Vec<&str> = t.split('/').collect();
    match parts.as_slice() {
        [pkg, "msg", ty] | [pkg, ty] if !pkg.is_empty() && !ty.is_empty() => Some((pkg, ty)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type_names() {
        assert_eq!(split_type("usv_msgs/msg/CgState"), Some(("usv_msgs", "CgState")));
        assert_eq!(split_type("std_msgs/Header"), Some(("std_msgs", "Header")));
        assert_eq!(split_type("CgState"), None);
        assert_eq!(split_type("a/srv/B"), None);
    }
}
