//! Reading rosbag2 bags with MCAP storage: ours, rosbags', rosbag2's
//! (uncompressed chunks; see the README for compression).

use crate::BagError;
use crate::metadata::BagMetadata;
use crate::qos::{self, QosProfile};
use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A channel of the bag: a topic with its type and the QoS its publishers offered.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelInfo {
    pub topic: String,
    /// `pkg/msg/Type` (the MCAP schema name, or metadata.yaml's type when the
    /// channel has no schema).
    pub type_name: String,
    /// `cdr` for every rosbag2 bag.
    pub message_encoding: String,
    /// `ros2msg` / `ros2idl`, empty without a schema.
    pub schema_encoding: String,
    pub schema_text: String,
    /// From the channel metadata, or metadata.yaml when the channel has none.
    pub offered_qos_profiles: Vec<QosProfile>,
}

/// One message of the bag.
#[derive(Debug, Clone, PartialEq)]
pub struct BagMessage {
    pub channel: Arc<ChannelInfo>,
    /// Nanoseconds since the Unix epoch: when the recorder received it.
    pub log_time_ns: u64,
    /// Nanoseconds since the Unix epoch: when the publisher sent it (the
    /// receive time where the recorder did not know).
    pub publish_time_ns: u64,
    pub sequence: u32,
    /// The serialized message, CDR encapsulation header included.
    pub data: Vec<u8>,
}

/// A bag opened for reading: a rosbag2 directory (metadata.yaml and its
/// storage files), or a single .mcap file.
#[derive(Debug, Clone)]
pub struct BagReader {
    pub path: PathBuf,
    /// None for a lone .mcap file, or a directory without metadata.yaml
    /// (e.g. a recorder that was killed): the storage files are then every
    /// `*.mcap` of the directory, in name order.
    pub metadata: Option<BagMetadata>,
    pub files: Vec<PathBuf>,
}

impl BagReader {
    pub fn open(path: &Path) -> Result<BagReader, BagError> {
        if path.is_file() {
            return Ok(BagReader { path: path.to_owned(), metadata: None, files: vec![path.to_owned()] });
        }
        if !path.is_dir() {
            return Err(BagError::new(path, "no such bag (neither a directory nor an .mcap file)"));
        }
        let meta_path = path.join("metadata.yaml");
        if meta_path.exists() {
            let text = std::fs::read_to_string(&meta_path)
                .map_err(|e| BagError::new(&meta_path, format!("cannot read: {e}")))?;
            let meta = BagMetadata::from_yaml(&text).map_err(|e| BagError::new(&meta_path, e))?;
            if meta.storage_identifier != "mcap" {
                return Err(BagError::new(
                    &meta_path,
                    format!("storage {:?} is not supported (only mcap)", meta.storage_identifier),
                ));
            }
            if !meta.compression_mode.is_empty() && !meta.compression_mode.eq_ignore_ascii_case("none") {
                return Err(BagError::new(
                    &meta_path,
                    format!(
                        "compression mode {:?} ({}) is not supported; decompress the bag first",
                        meta.compression_mode, meta.compression_format
                    ),
                ));
            }
            let mut files = Vec::new();
            for rel in &meta.relative_file_paths {
                // As rosbag2 and rosbags: the file name, relative to the bag directory.
                let name = Path::new(rel).file_name().unwrap_or(rel.as_ref());
                let f = path.join(name);
                if !f.is_file() {
                    return Err(BagError::new(&meta_path, format!("lists {rel}, which is not in the bag directory")));
                }
                files.push(f);
            }
            return Ok(BagReader { path: path.to_owned(), metadata: Some(meta), files });
        }
        let mut files: Vec<PathBuf> = std::fs::read_dir(path)
            .map_err(|e| BagError::new(path, format!("cannot list: {e}")))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "mcap"))
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(BagError::new(path, "neither metadata.yaml nor an .mcap file in the directory"));
        }
        Ok(BagReader { path: path.to_owned(), metadata: None, files })
    }

    /// Every message, file by file in file order (our recorder writes in
    /// receive order; use [`BagReader::messages_by_time`] to sort). Streams:
    /// memory holds one chunk, not the file. After an error in a file (e.g. a
    /// truncated end) the iterator goes on with the next file.
    pub fn messages(&self) -> Messages<'_> {
        Messages { bag: self, file: 0, reader: None, channels: HashMap::new() }
    }

    /// Every readable message in log-time order (stable: equal times keep
    /// file order), all in memory, and what could not be read (e.g. the
    /// truncated end of a file whose recorder was killed).
    pub fn messages_by_time(&self) -> (Vec<BagMessage>, Vec<BagError>) {
        let (mut all, mut errors) = (Vec::new(), Vec::new());
        for m in self.messages() {
            match m {
                Ok(m) => all.push(m),
                Err(e) => errors.push(e),
            }
        }
        all.sort_by_key(|m| m.log_time_ns);
        (all, errors)
    }

    /// Counts and times per topic, from the messages themselves (not from
    /// metadata.yaml, which a killed recorder did not write), and what could
    /// not be read.
    pub fn scan(&self) -> Scan {
        let mut scan = Scan::default();
        for m in self.messages() {
            let m = match m {
                Ok(m) => m,
                Err(e) => {
                    scan.errors.push(e);
                    continue;
                }
            };
            scan.message_count += 1;
            scan.first_ns = Some(scan.first_ns.map_or(m.log_time_ns, |f| f.min(m.log_time_ns)));
            scan.last_ns = Some(scan.last_ns.map_or(m.log_time_ns, |l| l.max(m.log_time_ns)));
            let e = scan.topics.entry(m.channel.topic.clone()).or_insert_with(|| TopicScan {
                channel: m.channel.clone(),
                count: 0,
                first_ns: m.log_time_ns,
                last_ns: m.log_time_ns,
            });
            e.count += 1;
            e.first_ns = e.first_ns.min(m.log_time_ns);
            e.last_ns = e.last_ns.max(m.log_time_ns);
        }
        scan
    }

    fn metadata_topic(&self, topic: &str) -> Option<&crate::metadata::TopicMetadata> {
        self.metadata.as_ref().and_then(|m| m.topics.iter().find(|t| t.name == topic))
    }

    fn channel_info(&self, c: &mcap::Channel<'_>, file: &Path) -> Result<ChannelInfo, BagError> {
        let meta = self.metadata_topic(&c.topic);
        let (type_name, schema_encoding, schema_text) = match &c.schema {
            Some(s) => (s.name.clone(), s.encoding.clone(), String::from_utf8_lossy(&s.data).into_owned()),
            None => (meta.map(|t| t.type_name.clone()).unwrap_or_default(), String::new(), String::new()),
        };
        let offered_qos_profiles = match c.metadata.get("offered_qos_profiles") {
            Some(text) => qos::parse_profiles_str(text)
                .map_err(|e| BagError::new(file, format!("channel {} ({}): {e}", c.id, c.topic)))?,
            None => meta.map(|t| t.offered_qos_profiles.clone()).unwrap_or_default(),
        };
        Ok(ChannelInfo {
            topic: c.topic.clone(),
            type_name,
            message_encoding: c.message_encoding.clone(),
            schema_encoding,
            schema_text,
            offered_qos_profiles,
        })
    }
}

/// What [`BagReader::scan`] found.
#[derive(Debug, Default, Clone)]
pub struct Scan {
    pub message_count: u64,
    pub first_ns: Option<u64>,
    pub last_ns: Option<u64>,
    /// By topic name.
    pub topics: BTreeMap<String, TopicScan>,
    /// What could not be read (the counts are of what could).
    pub errors: Vec<BagError>,
}

#[derive(Debug, Clone)]
pub struct TopicScan {
    pub channel: Arc<ChannelInfo>,
    pub count: u64,
    pub first_ns: u64,
    pub last_ns: u64,
}

/// Iterator of [`BagReader::messages`].
pub struct Messages<'a> {
    bag: &'a BagReader,
    file: usize,
    reader: Option<mcap::io::MessageReader<BufReader<File>>>,
    // The channels of the present file, converted once.
    channels: HashMap<u16, Arc<ChannelInfo>>,
}

impl Iterator for Messages<'_> {
    type Item = Result<BagMessage, BagError>;

    fn next(&mut self) -> Option<Self::Item> {
        loop {
            let path = self.bag.files.get(self.file)?;
            if self.reader.is_none() {
                match File::open(path) {
                    Ok(f) => {
                        let mut reader = mcap::io::MessageReader::new(BufReader::new(f));
                        if let Err(e) = reader.add_decompressor(ZstdChunks::default()) {
                            self.file += 1;
                            return Some(Err(BagError::new(path, format!("zstd decoder: {e}"))));
                        }
                        self.reader = Some(reader);
                    }
                    Err(e) => {
                        self.file += 1;
                        return Some(Err(BagError::new(path, format!("cannot open: {e}"))));
                    }
                }
                self.channels.clear();
            }
            let next = self.reader.as_mut().and_then(|r| r.next());
            match next {
                None => {
                    self.reader = None;
                    self.file += 1;
                }
                Some(Err(e)) => {
                    // The reader yields nothing after its first error.
                    self.reader = None;
                    self.file += 1;
                    return Some(Err(BagError::new(path, format!("MCAP: {e}"))));
                }
                Some(Ok(m)) => {
                    let channel = match self.channels.get(&m.channel.id) {
                        Some(c) => c.clone(),
                        None => match self.bag.channel_info(&m.channel, path) {
                            Ok(c) => {
                                let c = Arc::new(c);
                                self.channels.insert(m.channel.id, c.clone());
                                c
                            }
                            Err(e) => return Some(Err(e)),
                        },
                    };
                    return Some(Ok(BagMessage {
                        channel,
                        log_time_ns: m.log_time,
                        publish_time_ns: m.publish_time,
                        sequence: m.sequence,
                        data: m.data.into_owned(),
                    }));
                }
            }
        }
    }
}

/// zstd chunks, decoded by ruzstd (pure Rust) instead of the mcap crate's
/// `zstd` feature, which builds the C library. rosbag2's MCAP plugin writes
/// zstd chunks by default (the MCAP C++ writer's default); ours are
/// uncompressed.
///
/// The whole compressed chunk is asked for at once (`next_read_size`) and
/// decoded in one go: a chunk is ~1 MiB, and decoding frame by frame from
/// partial input would need ruzstd's sans-io API, which cannot start on an
/// incomplete frame header.
#[derive(Default)]
struct ZstdChunks {
    out: Vec<u8>,
    pos: usize,
    decoded: bool,
}

impl mcap::sans_io::decompressor::Decompressor for ZstdChunks {
    fn next_read_size(&self) -> usize {
        if self.decoded { 0 } else { usize::MAX }
    }

    fn decompress(
        &mut self,
        src: &[u8],
        dst: &mut [u8],
    ) -> mcap::McapResult<mcap::sans_io::decompressor::DecompressResult> {
        let mut consumed = 0;
        if !self.decoded {
            let mut rest = src;
            // A chunk may hold several frames.
            while !rest.is_empty() {
                let mut frame = ruzstd::decoding::StreamingDecoder::new(&mut rest)
                    .map_err(|e| mcap::McapError::DecompressionError(format!("zstd frame header: {e}")))?;
                std::io::Read::read_to_end(&mut frame, &mut self.out)
                    .map_err(|e| mcap::McapError::DecompressionError(format!("zstd: {e}")))?;
            }
            consumed = src.len();
            self.decoded = true;
        }
        let n = dst.len().min(self.out.len() - self.pos);
        dst[..n].copy_from_slice(&self.out[self.pos..self.pos + n]);
        self.pos += n;
        Ok(mcap::sans_io::decompressor::DecompressResult { consumed, wrote: n })
    }

    fn reset(&mut self) -> mcap::McapResult<()> {
        self.out.clear();
        self.pos = 0;
        self.decoded = false;
        Ok(())
    }

    fn name(&self) -> &'static str {
        "zstd"
    }
}
