//! Writing a rosbag2 bag: one MCAP file (profile `ros2`) and metadata.yaml.

use crate::BagError;
use crate::metadata::{self, BagMetadata, FileInfo, TopicMetadata};
use crate::qos::{self, QosProfile};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// What the bag says about one topic.
#[derive(Debug, Clone, PartialEq)]
pub struct TopicSpec {
    /// Absolute ROS name, e.g. `/usv/nav/cg`.
    pub name: String,
    /// `pkg/msg/Type`.
    pub type_name: String,
    /// The `ros2msg` text: the type's .msg, then each nested type after a line
    /// of 80 `=` and `MSG: pkg/Type` (`usv_msgs::TypeInfo::full_definition`).
    pub definition: String,
    /// The QoS the topic's publishers offer.
    pub offered_qos_profiles: Vec<QosProfile>,
}

/// A topic added to a [`BagWriter`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TopicId(usize);

struct WriterTopic {
    spec: TopicSpec,
    channel_id: u16,
    count: u64,
}

/// Chunk target size. Small enough that a chunk (the unit a reader can
/// recover from a file whose writer was killed) holds seconds, not minutes,
/// of a 10 Hz stack; the recorder also ends a chunk every second.
const CHUNK_SIZE: u64 = 256 * 1024;

/// Writes one bag directory. Call [`BagWriter::finish`]: it writes the MCAP
/// summary and metadata.yaml; without it the .mcap still has every finished
/// chunk but no index, and there is no metadata.yaml.
pub struct BagWriter {
    dir: PathBuf,
    file_name: String,
    mcap_path: PathBuf,
    mcap: mcap::Writer<BufWriter<File>>,
    topics: Vec<WriterTopic>,
    first_ns: Option<u64>,
    last_ns: Option<u64>,
    ros_distro: String,
}

impl BagWriter {
    /// Creates `dir` (which must not exist, or be empty: a bag is never
    /// appended to, as with `ros2 bag record`) and `dir/<dir name>_0.mcap`.
    pub fn create(dir: &Path, ros_distro: &str) -> Result<BagWriter, BagError> {
        if dir.exists() {
            let empty = std::fs::read_dir(dir).map(|mut d| d.next().is_none()).unwrap_or(false);
            if !empty {
                return Err(BagError::new(dir, "exists and is not an empty directory; not overwriting a bag"));
            }
        }
        std::fs::create_dir_all(dir).map_err(|e| BagError::new(dir, format!("cannot create the directory: {e}")))?;
        let base = dir
            .file_name()
            .and_then(|n| n.to_str())
            .filter(|n| !n.is_empty() && *n != "." && *n != "..")
            .ok_or_else(|| BagError::new(dir, "the bag directory needs a plain UTF-8 name"))?;
        let file_name = format!("{base}_0.mcap");
        let mcap_path = dir.join(&file_name);
        let file =
            File::create(&mcap_path).map_err(|e| BagError::new(&mcap_path, format!("cannot create the file: {e}")))?;
        let options = mcap::WriteOptions::new()
            .profile("ros2")
            .library(format!("vessel-bag {}", env!("CARGO_PKG_VERSION")))
            .compression(None)
            .chunk_size(Some(CHUNK_SIZE));
        let mcap = options.create(BufWriter::new(file)).map_err(|e| BagError::new(&mcap_path, e.to_string()))?;
        Ok(BagWriter {
            dir: dir.to_owned(),
            file_name,
            mcap_path,
            mcap,
            topics: Vec::new(),
            first_ns: None,
            last_ns: None,
            ros_distro: ros_distro.to_owned(),
        })
    }

    /// The directory of the bag.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The MCAP file being written.
    pub fn mcap_path(&self) -> &Path {
        &self.mcap_path
    }

    /// Adds a topic: its schema (one per type) and its channel, with the QoS
    /// in the channel metadata produced from the same profiles as the
    /// metadata.yaml entry (readers compare the two).
    pub fn add_topic(&mut self, spec: TopicSpec) -> Result<TopicId, BagError> {
        if self.topics.iter().any(|t| t.spec.name == spec.name) {
            return Err(BagError::new(&self.mcap_path, format!("topic {} added twice", spec.name)));
        }
        let schema_id = self
            .mcap
            .add_schema(&spec.type_name, "ros2msg", spec.definition.as_bytes())
            .map_err(|e| BagError::new(&self.mcap_path, format!("schema {}: {e}", spec.type_name)))?;
        let mut meta = BTreeMap::new();
        meta.insert("offered_qos_profiles".to_owned(), qos::profiles_to_string(&spec.offered_qos_profiles));
        let channel_id = self
            .mcap
            .add_channel(schema_id, &spec.name, "cdr", &meta)
            .map_err(|e| BagError::new(&self.mcap_path, format!("channel {}: {e}", spec.name)))?;
        self.topics.push(WriterTopic { spec, channel_id, count: 0 });
        Ok(TopicId(self.topics.len() - 1))
    }

    /// Writes one serialized message (CDR with its 4-byte encapsulation
    /// header, as rosbag2 stores it). Times in nanoseconds since the Unix epoch.
    pub fn write(
        &mut self,
        topic: TopicId,
        log_time_ns: u64,
        publish_time_ns: u64,
        data: &[u8],
    ) -> Result<(), BagError> {
        let t = self
            .topics
            .get_mut(topic.0)
            .ok_or_else(|| BagError::new(&self.mcap_path, format!("no topic #{}", topic.0)))?;
        // Sequence: the per-channel count, as rosbag2's MCAP plugin writes it.
        let header = mcap::records::MessageHeader {
            channel_id: t.channel_id,
            sequence: t.count as u32,
            log_time: log_time_ns,
            publish_time: publish_time_ns,
        };
        self.mcap
            .write_to_known_channel(&header, data)
            .map_err(|e| BagError::new(&self.mcap_path, format!("message on {}: {e}", t.spec.name)))?;
        t.count += 1;
        self.first_ns = Some(self.first_ns.map_or(log_time_ns, |f| f.min(log_time_ns)));
        self.last_ns = Some(self.last_ns.map_or(log_time_ns, |l| l.max(log_time_ns)));
        Ok(())
    }

    /// Ends the present chunk and hands it to the operating system, so that
    /// what was recorded so far survives the recorder being killed.
    pub fn flush(&mut self) -> Result<(), BagError> {
        self.mcap.flush().map_err(|e| BagError::new(&self.mcap_path, format!("flush: {e}")))
    }

    /// Messages written per topic so far, in the order the topics were added.
    pub fn counts(&self) -> Vec<(&str, &str, u64)> {
        self.topics.iter().map(|t| (t.spec.name.as_str(), t.spec.type_name.as_str(), t.count)).collect()
    }

    /// The metadata.yaml content for what was written so far.
    pub fn metadata(&self) -> BagMetadata {
        let count: u64 = self.topics.iter().map(|t| t.count).sum();
        let start = self.first_ns.unwrap_or(0);
        let duration = match (self.first_ns, self.last_ns) {
            (Some(f), Some(l)) => l - f,
            _ => 0,
        };
        BagMetadata {
            version: metadata::VERSION,
            storage_identifier: "mcap".to_owned(),
            relative_file_paths: vec![self.file_name.clone()],
            starting_time_ns: start,
            duration_ns: duration,
            message_count: count,
            topics: self
                .topics
                .iter()
                .map(|t| TopicMetadata {
                    name: t.spec.name.clone(),
                    type_name: t.spec.type_name.clone(),
                    serialization_format: "cdr".to_owned(),
                    offered_qos_profiles: t.spec.offered_qos_profiles.clone(),
                    type_description_hash: String::new(),
                    message_count: t.count,
                })
                .collect(),
            compression_format: String::new(),
            compression_mode: String::new(),
            files: vec![FileInfo {
                path: self.file_name.clone(),
                starting_time_ns: start,
                duration_ns: duration,
                message_count: count,
            }],
            custom_data: BTreeMap::new(),
            ros_distro: self.ros_distro.clone(),
        }
    }

    /// Writes the MCAP summary (indexes, statistics) and metadata.yaml (via a
    /// temporary file renamed into place, so a reader never sees half of it).
    pub fn finish(mut self) -> Result<BagMetadata, BagError> {
        let meta = self.metadata();
        let yaml = meta
            .to_yaml()
            .map_err(|e| BagError::new(self.dir.join("metadata.yaml"), format!("cannot serialize: {e}")))?;
        // rosbag2's MCAP plugin keeps the metadata in the file too, so that the
        // .mcap alone describes the bag.
        let mut record = BTreeMap::new();
        record.insert("serialized_metadata".to_owned(), yaml.clone());
        record.insert("ros_distro".to_owned(), self.ros_distro.clone());
        self.mcap
            .write_metadata(&mcap::records::Metadata { name: "rosbag2".to_owned(), metadata: record })
            .map_err(|e| BagError::new(&self.mcap_path, format!("metadata record: {e}")))?;
        self.mcap.finish().map_err(|e| BagError::new(&self.mcap_path, format!("cannot finish: {e}")))?;
        let file = self.mcap.into_inner();
        let file = file.into_inner().map_err(|e| BagError::new(&self.mcap_path, format!("cannot write: {e}")))?;
        file.sync_all().map_err(|e| BagError::new(&self.mcap_path, format!("cannot sync: {e}")))?;
        let path = self.dir.join("metadata.yaml");
        let tmp = self.dir.join("metadata.yaml.tmp");
        std::fs::write(&tmp, yaml).map_err(|e| BagError::new(&tmp, format!("cannot write: {e}")))?;
        std::fs::rename(&tmp, &path).map_err(|e| BagError::new(&path, format!("cannot rename into place: {e}")))?;
        Ok(meta)
    }
}
