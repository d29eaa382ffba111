//! Writes bags of several message types with the library and reads them
//! back: same bytes, times, topics, types, definitions and QoS.

use byteorder::LittleEndian;
use std::path::Path;
use usv_msgs::RosMessage;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use usv_msgs::std_msgs::Header;
use usv_msgs::topics::{self, Qos};
use usv_msgs::usv::{Alert, AlertList, CgState};
use vessel_bag::{BagReader, BagWriter, QosProfile, TopicSpec};

fn cdr<M: RosMessage>(m: &M) -> Vec<u8> {
    let mut out = vec![0x00, 0x01, 0x00, 0x00];
    out.extend(cdr_encoding::to_vec::<M, LittleEndian>(m).expect("CDR"));
    out
}

fn spec<M: RosMessage>(topic: &topics::Topic<M>, namespace: &str) -> TopicSpec {
    let info = topic.info();
    let name = if topic.name.starts_with('/') { topic.name.to_owned() } else { format!("{namespace}/{}", topic.name) };
    TopicSpec {
        name,
        type_name: info.message.ros_name(),
        definition: info.message.full_definition(),
        offered_qos_profiles: vec![QosProfile::from_table(&topic.qos)],
    }
}

fn header(sec: i32) -> Header {
    Header { stamp: Time { sec, nanosec: 250_000_000 }, frame_id: "cg".into() }
}

struct Written {
    topic: String,
    log: u64,
    publish: u64,
    data: Vec<u8>,
}

fn write_sample_bag(dir: &Path) -> Vec<Written> {
    let mut w = BagWriter::create(dir, "jazzy").expect("create");
    let cg = w.add_topic(spec(&topics::NAV_CG, "/usv")).expect("cg");
    let alarms = w.add_topic(spec(&topics::ALARMS_STATE, "/usv")).expect("alarms");
    let diag = w.add_topic(spec(&topics::DIAGNOSTICS, "/usv")).expect("diag");
    // A topic that gets no message must still be listed (as rosbag2 does).
    w.add_topic(spec(&topics::PLAN_TRAJECTORY, "/usv")).expect("plan");
    let t0 = 1_767_225_600_000_000_000u64;
    let mut written = Vec::new();
    for i in 0..5u32 {
        let m = CgState {
            header: header(1_767_225_600 + i as i32),
            seq: i,
            latitude_rad: 0.8 + f64::from(i) * 1e-6,
            longitude_rad: 0.5,
            heading_rad: 1.25,
            ..CgState::default()
        };
        let data = cdr(&m);
        let log = t0 + u64::from(i) * 100_000_000;
        w.write(cg, log, log - 1_000, &data).expect("write cg");
        written.push(Written { topic: "/usv/nav/cg".into(), log, publish: log - 1_000, data });
    }
    let list = AlertList {
        header: header(1_767_225_600),
        plan_id: "north".into(),
        plan_revision: 3,
        alerts: vec![Alert { id: "xte".into(), kind: Alert::KIND_CROSS_TRACK, value: 41.5, ..Alert::default() }],
    };
    let data = cdr(&list);
    w.write(alarms, t0 + 150_000_000, t0 + 149_000_000, &data).expect("write alarms");
    written.push(Written { topic: "/usv/alarms/state".into(), log: t0 + 150_000_000, publish: t0 + 149_000_000, data });
    let d = DiagnosticArray {
        header: header(1_767_225_601),
        status: vec![DiagnosticStatus {
            level: 0,
            name: "cg_reducer".into(),
            message: "ok".into(),
            hardware_id: String::new(),
            values: vec![KeyValue::new("fixes", 12)],
        }],
    };
    let data = cdr(&d);
    w.write(diag, t0 + 50_000_000, t0 + 50_000_000, &data).expect("write diag");
    written.push(Written { topic: "/diagnostics".into(), log: t0 + 50_000_000, publish: t0 + 50_000_000, data });
    // A flush in the middle (as the recorder does every second) must not change anything.
    w.flush().expect("flush");
    let meta = w.finish().expect("finish");
    assert_eq!(meta.message_count, 7);
    assert_eq!(meta.starting_time_ns, t0);
    assert_eq!(meta.duration_ns, 400_000_000);
    written
}

#[test]
fn messages_come_back_with_the_same_bytes_times_and_topics() {
    let tmp = tempfile::tempdir().expect("tmp");
    let dir = tmp.path().join("sample");
    let written = write_sample_bag(&dir);
    assert!(dir.join("sample_0.mcap").is_file());
    assert!(dir.join("metadata.yaml").is_file());

    let bag = BagReader::open(&dir).expect("open");
    let got: Vec<_> = bag.messages().collect::<Result<_, _>>().expect("read");
    assert_eq!(got.len(), written.len());
    for (g, w) in got.iter().zip(&written) {
        assert_eq!(g.channel.topic, w.topic);
        assert_eq!(g.log_time_ns, w.log);
        assert_eq!(g.publish_time_ns, w.publish);
        assert_eq!(g.data, w.data, "{}", w.topic);
        assert_eq!(g.channel.message_encoding, "cdr");
        assert_eq!(g.channel.schema_encoding, "ros2msg");
    }
    let cg = &got[0].channel;
    assert_eq!(cg.type_name, "usv_msgs/msg/CgState");
    assert_eq!(cg.schema_text, CgState::type_info().full_definition());
    assert_eq!(cg.offered_qos_profiles, vec![QosProfile::from_table(&Qos::SENSOR_STREAM)]);
    let alarms = got.iter().find(|m| m.channel.topic == "/usv/alarms/state").expect("alarms");
    assert_eq!(alarms.channel.offered_qos_profiles, vec![QosProfile::from_table(&Qos::LATCHED_STATE)]);
    let decoded: AlertList =
        cdr_encoding::from_bytes::<AlertList, LittleEndian>(&alarms.data[4..]).expect("decode alert list").0;
    assert_eq!(decoded.alerts[0].value, 41.5);

    // Sorted by log time: the /diagnostics message (t0 + 50 ms) comes second.
    let (by_time, errors) = bag.messages_by_time();
    assert!(errors.is_empty(), "{errors:?}");
    let order: Vec<_> = by_time.iter().map(|m| m.log_time_ns).collect();
    assert!(order.windows(2).all(|w| w[0] <= w[1]));
    assert_eq!(by_time[1].channel.topic, "/diagnostics");

    // metadata.yaml and the messages agree.
    let meta = bag.metadata.as_ref().expect("metadata");
    let count = |t: &str| meta.topics.iter().find(|x| x.name == t).map(|x| x.message_count);
    assert_eq!(count("/usv/nav/cg"), Some(5));
    assert_eq!(count("/usv/alarms/state"), Some(1));
    assert_eq!(count("/diagnostics"), Some(1));
    assert_eq!(count("/usv/plan/trajectory"), Some(0));
    let scan = bag.scan();
    assert!(scan.errors.is_empty(), "{:?}", scan.errors);
    assert_eq!(scan.message_count, 7);
    assert_eq!(scan.topics["/usv/nav/cg"].count, 5);
    for t in &meta.topics {
        assert_eq!(t.serialization_format, "cdr");
        assert_eq!(t.offered_qos_profiles.len(), 1, "{}", t.name);
    }
}

#[test]
fn the_mcap_alone_and_a_bag_without_metadata_are_read() {
    let tmp = tempfile::tempdir().expect("tmp");
    let dir = tmp.path().join("lone");
    let written = write_sample_bag(&dir);
    let file = BagReader::open(&dir.join("lone_0.mcap")).expect("open file");
    assert!(file.metadata.is_none());
    assert_eq!(file.messages().count(), written.len());
    std::fs::remove_file(dir.join("metadata.yaml")).expect("rm");
    let dir_only = BagReader::open(&dir).expect("open dir");
    assert_eq!(dir_only.scan().message_count, written.len() as u64);
}

#[test]
fn an_unfinished_file_gives_its_finished_chunks_then_an_error() {
    let tmp = tempfile::tempdir().expect("tmp");
    let dir = tmp.path().join("cut");
    write_sample_bag(&dir);
    let path = dir.join("cut_0.mcap");
    let full = std::fs::read(&path).expect("read");
    // Cut the summary and footer off, as if the recorder had been killed
    // after its last flush.
    let bag_bytes = &full[..full.len() * 3 / 4];
    std::fs::write(&path, bag_bytes).expect("write");
    std::fs::remove_file(dir.join("metadata.yaml")).expect("rm");
    let bag = BagReader::open(&dir).expect("open");
    let results: Vec<_> = bag.messages().collect();
    let errors: Vec<_> = results.iter().filter_map(|r| r.as_ref().err()).collect();
    assert_eq!(errors.len(), 1, "{results:?}");
    assert!(errors[0].to_string().contains("cut_0.mcap"), "{}", errors[0]);
    // The chunks before the cut are there: the sample bag's messages were
    // flushed in one chunk before the summary, so they all survive here.
    let read = results.iter().filter(|r| r.is_ok()).count();
    let scan = bag.scan();
    assert_eq!(scan.message_count as usize, read);
    assert_eq!(scan.errors.len(), 1);
    assert!(read > 0, "no message before the cut");
}

#[test]
fn refuses_to_overwrite_and_names_the_file() {
    let tmp = tempfile::tempdir().expect("tmp");
    let dir = tmp.path().join("twice");
    write_sample_bag(&dir);
    let e = BagWriter::create(&dir, "jazzy").err().expect("refused");
    assert!(e.to_string().contains("twice"), "{e}");
    std::fs::write(dir.join("metadata.yaml"), "rosbag2_bagfile_information: [").expect("garble");
    let e = BagReader::open(&dir).expect_err("bad yaml");
    assert!(e.to_string().contains("metadata.yaml"), "{e}");
}
