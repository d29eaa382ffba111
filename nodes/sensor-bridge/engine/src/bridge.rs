//! The engine: state, `step`, message building, health and counters.

use crate::ais::{AisAssembler, AisOutcome};
use crate::config::{BridgeConfig, ChecksumPolicy, ConfigError, HEALTH_STREAMS};
use crate::framing::{DatagramHeader, FramedLine, LineFramer, datagram_header, split_line};
use crate::nmea::{self, DepthObs, GstObs, HeadingObs, Observation, PositionObs, VelocityObs, WaterSpeedObs};
use crate::reason::{Disposition, Reason};
use std::collections::{BTreeMap, HashMap};
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::sensor_msgs::{NavSatFix, NavSatStatus};
use usv_msgs::std_msgs::Header;
use usv_msgs::usv::{
    AisTarget, Depth, GnssVelocity, Heading, NmeaSentence, Rudder, SensorHealth, SensorStream, WaterCurrent,
    WaterSpeed, Wind,
};

/// Variance \[m²\] put in the vertical element of a fix's covariance when the
/// altitude is not an ellipsoidal height (no geoid separation, or no altitude
/// at all: RMC, GLL). NavSatFix cannot say "altitude unknown" without NaN,
/// which this bridge never publishes; (100 km)² makes any weighted consumer
/// ignore it. Only set when the covariance type is not UNKNOWN.
pub const UNKNOWN_ALTITUDE_VARIANCE_M2: f64 = 1e10;

/// An input registered with [`SensorBridge::add_source`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SourceId(u32);

impl SourceId {
    /// Position in registration order (0, 1, ...).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One event for [`SensorBridge::step`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Input<'a> {
    /// A chunk of a byte stream (TCP, serial, file). Lines may span chunks;
    /// an unterminated last line waits for the next chunk (send `b"\n"` at
    /// end of file).
    Stream { source: SourceId, bytes: &'a [u8] },
    /// One whole UDP datagram: an optional IEC 61162-450 `UdPbC\0` header,
    /// then one or more lines. The datagram's end ends its last line.
    Datagram { source: SourceId, bytes: &'a [u8] },
    /// Periodic call (the node: 1 Hz): emits [`Output::Health`] and expires
    /// AIS assemblies.
    Tick,
}

/// One message to publish. The topic is [`Output::topic`].
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// `sensors/nmea`: every framed line, with what became of it.
    Nmea(NmeaSentence),
    /// `sensors/gnss/fix`.
    Fix(NavSatFix),
    /// `sensors/gnss/velocity`.
    Velocity(GnssVelocity),
    /// `sensors/heading`.
    Heading(Heading),
    /// `sensors/water_speed`.
    WaterSpeed(WaterSpeed),
    /// `sensors/wind`.
    Wind(Wind),
    /// `sensors/depth`.
    Depth(Depth),
    /// `sensors/rudder`.
    Rudder(Rudder),
    /// `sensors/current`.
    Current(WaterCurrent),
    /// `sensors/ais`.
    Ais(AisTarget),
    /// `sensors/health`.
    Health(SensorHealth),
}

impl Output {
    /// The topic this output is published on (a name from `usv_msgs::topics`).
    pub fn topic(&self) -> &'static str {
        use usv_msgs::topics as t;
        match self {
            Output::Nmea(_) => t::SENSORS_NMEA.name,
            Output::Fix(_) => t::SENSORS_GNSS_FIX.name,
            Output::Velocity(_) => t::SENSORS_GNSS_VELOCITY.name,
            Output::Heading(_) => t::SENSORS_HEADING.name,
            Output::WaterSpeed(_) => t::SENSORS_WATER_SPEED.name,
            Output::Wind(_) => t::SENSORS_WIND.name,
            Output::Depth(_) => t::SENSORS_DEPTH.name,
            Output::Rudder(_) => t::SENSORS_RUDDER.name,
            Output::Current(_) => t::SENSORS_CURRENT.name,
            Output::Ais(_) => t::SENSORS_AIS.name,
            Output::Health(_) => t::SENSORS_HEALTH.name,
        }
    }
}

/// Line counts of one input, for /diagnostics.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct InputCounters {
    pub source: Option<SourceId>,
    pub name: String,
    /// Framed lines (= NmeaSentence outputs).
    pub lines: u64,
    pub decoded: u64,
    pub ignored: u64,
    pub rejected: u64,
    pub pending: u64,
    /// Lines per reason (decoded lines have none).
    pub reasons: BTreeMap<Reason, u64>,
}

/// All counters.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Counters {
    pub inputs: Vec<InputCounters>,
    /// `step` calls naming a SourceId this bridge never issued.
    pub unknown_source_inputs: u64,
}

/// Answer of [`SensorBridge::should_log`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogDecision {
    /// Log this occurrence.
    pub log: bool,
    /// Occurrences of this (input, reason) not logged since the last one that was.
    pub suppressed: u64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stream {
    Fix = 0,
    Velocity,
    Heading,
    WaterSpeed,
    Wind,
    Depth,
    Rudder,
    Current,
    Ais,
}

fn stream_of_sentence(sentence_type: &str, prefix: char) -> Option<Stream> {
    if prefix == '!' {
        return matches!(sentence_type, "VDM" | "VDO").then_some(Stream::Ais);
    }
    Some(match sentence_type {
        "GGA" | "GNS" | "RMC" | "GLL" | "GST" => Stream::Fix,
        "VTG" => Stream::Velocity,
        "HDT" | "THS" | "HDG" | "HDM" | "ROT" => Stream::Heading,
        "VHW" | "VBW" | "VLW" => Stream::WaterSpeed,
        "MWV" | "MWD" => Stream::Wind,
        "DPT" | "DBT" => Stream::Depth,
        "RSA" => Stream::Rudder,
        "VDR" => Stream::Current,
        _ => return None,
    })
}

#[derive(Debug, Default, Clone, Copy)]
struct StreamState {
    last: Option<Time>,
    published: u64,
    rejected: u64,
    seq: u32,
}

#[derive(Debug)]
struct SourceState {
    name: String,
    framer: LineFramer,
    line_seq: u32,
    counters: InputCounters,
    last_good: Option<Time>,
    last_fix_epoch: Option<String>,
    fix_seen: [Option<Time>; 4],
    /// Epoch (UTC time text) each position sentence type last carried.
    fix_epoch: [Option<String>; 4],
    vel_seen: [Option<Time>; 2],
    gst: Option<(Time, GstObs)>,
    ais: AisAssembler,
    log: HashMap<Reason, (Option<Time>, u64)>,
}

/// The sensor bridge engine. See the crate documentation.
#[derive(Debug)]
pub struct SensorBridge {
    cfg: BridgeConfig,
    sources: Vec<SourceState>,
    streams: [StreamState; 9],
    rot: Option<(Time, f64)>,
    vlw: Option<(Time, f64, f64)>,
    unknown_source_inputs: u64,
}

fn fresh(now: Time, then: Option<Time>, max_s: f64) -> bool {
    then.is_some_and(|t| (0.0..=max_s).contains(&now.seconds_since(t)))
}

/// The line as text for `NmeaSentence.sentence`: printable ASCII as is,
/// other bytes as `\xNN` (such lines are always rejected as `non_ascii`).
fn display(bytes: &[u8]) -> String {
    let mut s = String::with_capacity(bytes.len());
    for &b in bytes {
        if (0x20..0x7f).contains(&b) {
            s.push(char::from(b));
        } else {
            s.push_str(&format!("\\x{b:02X}"));
        }
    }
    s
}

impl SensorBridge {
    /// A bridge with the given parameters (checked with `validate`).
    pub fn new(config: BridgeConfig) -> Result<SensorBridge, ConfigError> {
        config.validate()?;
        Ok(SensorBridge {
            cfg: config,
            sources: Vec::new(),
            streams: [StreamState::default(); 9],
            rot: None,
            vlw: None,
            unknown_source_inputs: 0,
        })
    }

    /// The parameters in use.
    pub fn config(&self) -> &BridgeConfig {
        &self.cfg
    }

    /// Registers an input by its name (the URI the node opened, e.g.
    /// `udp://0.0.0.0:10110`). Registering the same name again returns the
    /// same id.
    pub fn add_source(&mut self, name: &str) -> SourceId {
        if let Some(i) = self.sources.iter().position(|s| s.name == name) {
            return SourceId(i as u32);
        }
        let id = SourceId(self.sources.len() as u32);
        self.sources.push(SourceState {
            name: name.to_owned(),
            framer: LineFramer::default(),
            line_seq: 0,
            counters: InputCounters { source: Some(id), name: name.to_owned(), ..Default::default() },
            last_good: None,
            last_fix_epoch: None,
            fix_seen: [None; 4],
            fix_epoch: Default::default(),
            vel_seen: [None; 2],
            gst: None,
            ais: AisAssembler::new(),
            log: HashMap::new(),
        });
        id
    }

    /// Processes one input event at receive time `now`; returns what to
    /// publish, in order: for each line its `Nmea` output, then the messages
    /// decoded from it. Never panics; every f64 in the outputs is finite.
    pub fn step(&mut self, input: Input<'_>, now: Time) -> Vec<Output> {
        let mut out = Vec::new();
        match input {
            Input::Tick => {
                for s in &mut self.sources {
                    s.ais.expire(now, &self.cfg.ais);
                }
                out.push(Output::Health(self.health(now)));
            }
            Input::Stream { source, bytes } => {
                let Some(src) = self.sources.get_mut(source.index()) else {
                    self.unknown_source_inputs += 1;
                    return out;
                };
                let mut lines = Vec::new();
                src.framer.push(bytes, self.cfg.framing.max_line_length, &mut lines);
                for l in lines {
                    self.line(source, l, false, now, &mut out);
                }
            }
            Input::Datagram { source, bytes } => {
                if source.index() >= self.sources.len() {
                    self.unknown_source_inputs += 1;
                    return out;
                }
                let (header, body) = datagram_header(bytes);
                if let DatagramHeader::Other(name) = header {
                    let line = FramedLine {
                        bytes: name.as_bytes().to_vec(),
                        early: Some(Reason::UnsupportedDatagram),
                        cut_by_next: false,
                    };
                    self.line(source, line, false, now, &mut out);
                    return out;
                }
                let mut framer = LineFramer::default();
                let mut lines = Vec::new();
                framer.push(body, self.cfg.framing.max_line_length, &mut lines);
                framer.finish(&mut lines);
                for l in lines {
                    self.line(source, l, header == DatagramHeader::UdPbC, now, &mut out);
                }
            }
        }
        out
    }

    fn line(&mut self, sid: SourceId, line: FramedLine, from_udpbc: bool, now: Time, out: &mut Vec<Output>) {
        let text = display(&line.bytes);
        let mut typed = Vec::new();
        let mut stream_hint = None;
        let result = self.interpret(sid, &line, &text, from_udpbc, now, &mut typed, &mut stream_hint);
        let (disposition, reason) = match result {
            Ok(None) => (Disposition::Decoded, None),
            Ok(Some(r)) | Err(r) => (r.disposition(), Some(r)),
        };
        let src = &mut self.sources[sid.index()];
        let seq = src.line_seq;
        src.line_seq = src.line_seq.wrapping_add(1);
        let c = &mut src.counters;
        c.lines += 1;
        match disposition {
            Disposition::Decoded => c.decoded += 1,
            Disposition::Ignored => c.ignored += 1,
            Disposition::Rejected => c.rejected += 1,
            Disposition::Pending => c.pending += 1,
        }
        if let Some(r) = reason {
            *c.reasons.entry(r).or_insert(0) += 1;
        }
        if disposition != Disposition::Rejected {
            src.last_good = Some(now);
        } else if let Some(s) = stream_hint {
            self.streams[s as usize].rejected += 1;
        }
        out.push(Output::Nmea(NmeaSentence {
            header: Header { stamp: now, frame_id: String::new() },
            source: src.name.clone(),
            seq,
            sentence: text,
            disposition: disposition.wire_value(),
            reason: reason.map(|r| r.as_str().to_owned()).unwrap_or_default(),
        }));
        for mut o in typed {
            let s = match &o {
                Output::Fix(_) => Stream::Fix,
                Output::Velocity(_) => Stream::Velocity,
                Output::Heading(_) => Stream::Heading,
                Output::WaterSpeed(_) => Stream::WaterSpeed,
                Output::Wind(_) => Stream::Wind,
                Output::Depth(_) => Stream::Depth,
                Output::Rudder(_) => Stream::Rudder,
                Output::Current(_) => Stream::Current,
                Output::Ais(_) => Stream::Ais,
                Output::Nmea(_) | Output::Health(_) => continue,
            };
            let st = &mut self.streams[s as usize];
            let seq = st.seq;
            st.seq = st.seq.wrapping_add(1);
            st.last = Some(now);
            st.published += 1;
            match &mut o {
                Output::Velocity(m) => m.seq = seq,
                Output::Heading(m) => m.seq = seq,
                Output::WaterSpeed(m) => m.seq = seq,
                Output::Wind(m) => m.seq = seq,
                Output::Depth(m) => m.seq = seq,
                Output::Rudder(m) => m.seq = seq,
                Output::Current(m) => m.seq = seq,
                Output::Ais(m) => m.seq = seq,
                // NavSatFix (a standard ROS type) has no seq field.
                _ => {}
            }
            out.push(o);
        }
    }

    /// `Ok(None)`: decoded; `Ok(Some(r))`: not an error but nothing (or not
    /// yet anything) published; `Err(r)`: rejected.
    #[allow(clippy::too_many_arguments)]
    fn interpret(
        &mut self,
        sid: SourceId,
        line: &FramedLine,
        text: &str,
        from_udpbc: bool,
        now: Time,
        typed: &mut Vec<Output>,
        stream_hint: &mut Option<Stream>,
    ) -> Result<Option<Reason>, Reason> {
        if line.bytes.first() == Some(&b'#') {
            return Ok(Some(Reason::Comment));
        }
        if let Some(r) = line.early {
            return Err(r);
        }
        if !line.bytes.iter().all(|b| (0x20..0x7f).contains(b)) {
            return Err(Reason::NonAscii);
        }
        // Attribute the line to a stream by its apparent sentence type, so
        // that lines rejected before the address is checked still count
        // against the stream they were meant for (diagnostics only).
        let after_tag = if text.starts_with('\\') { text.splitn(3, '\\').nth(2).unwrap_or("") } else { text };
        if let (Some(p), Some(ty)) = (after_tag.chars().next(), after_tag.get(3..6)) {
            *stream_hint = stream_of_sentence(ty, p);
        }
        let checksum_required = self.cfg.framing.checksum == ChecksumPolicy::Required;
        let split =
            split_line(text, line.cut_by_next, checksum_required, from_udpbc, self.cfg.framing.max_sentence_length)?;
        let frame = match nmea_0183_rs::parse_frame(split.sentence) {
            Ok(f) => f,
            Err(nmea_0183_rs::FrameError::BadChecksum { .. }) => return Err(Reason::BadChecksum),
            Err(nmea_0183_rs::FrameError::MalformedChecksum) => return Err(Reason::BadChecksum),
            Err(_) => return Err(Reason::BadAddress),
        };
        let address_ok = frame.talker.chars().chain(frame.sentence_type.chars()).all(|c| c.is_ascii_alphanumeric());
        if !address_ok {
            return Err(Reason::BadAddress);
        }
        // The crate splits any address as talker + last three letters; only a
        // two-letter talker (or none) makes it one of the standard sentences
        // (`$GNGGAH` of Unicore receivers is not a GGA).
        if frame.talker.len() != 2 && !frame.talker.is_empty() {
            return Ok(Some(Reason::UnknownSentence));
        }
        *stream_hint = stream_of_sentence(frame.sentence_type, frame.prefix);
        if frame.prefix == '!' {
            if !matches!(frame.sentence_type, "VDM" | "VDO") {
                return Ok(Some(Reason::UnknownSentence));
            }
            let own = frame.sentence_type == "VDO";
            let cfg = self.cfg.ais.clone();
            let src = &mut self.sources[sid.index()];
            return match src.ais.process(&frame.fields, own, now, &cfg)? {
                AisOutcome::Pending(r) => Ok(Some(r)),
                AisOutcome::Target(mut t) => {
                    t.header = Header { stamp: now, frame_id: String::new() };
                    typed.push(Output::Ais(*t));
                    Ok(None)
                }
            };
        }
        let observations = nmea::decode(&frame, &self.cfg)?;
        let mut published = false;
        let mut not_published = None;
        for obs in observations {
            match self.apply(sid, obs, now, typed) {
                Ok(()) => published = true,
                Err(r) => not_published = Some(r),
            }
        }
        if published { Ok(None) } else { Ok(Some(not_published.unwrap_or(Reason::NoMessage))) }
    }

    /// Applies one observation: publishes, merges or stores it. `Err` names
    /// why nothing was published for it (not a rejection).
    fn apply(&mut self, sid: SourceId, obs: Observation, now: Time, typed: &mut Vec<Output>) -> Result<(), Reason> {
        let base = Header { stamp: now, frame_id: self.cfg.vessel.base_frame_id.clone() };
        match obs {
            Observation::Position(p) => {
                let fix = self.fix(sid, p, now)?;
                typed.push(Output::Fix(fix));
            }
            Observation::Velocity(v) => {
                let vel = self.velocity(sid, v, now)?;
                typed.push(Output::Velocity(vel));
            }
            Observation::Gst(g) => {
                self.sources[sid.index()].gst = Some((now, g));
            }
            Observation::Time => return Err(Reason::NoMessage),
            Observation::Heading(h) => typed.push(Output::Heading(self.heading(h, base, now))),
            Observation::RateOfTurn(r) => self.rot = Some((now, r)),
            Observation::WaterSpeed(w) => typed.push(Output::WaterSpeed(self.water_speed(w, base, now))),
            Observation::Distance(total, trip) => self.vlw = Some((now, total, trip)),
            Observation::Wind { direction_rad, speed_mps, reference } => {
                typed.push(Output::Wind(Wind { header: base, seq: 0, direction_rad, speed_mps, reference }));
            }
            Observation::Depth(d) => typed.push(Output::Depth(self.depth(d, now))),
            Observation::Rudder { starboard, port } => typed.push(Output::Rudder(Rudder {
                header: base,
                seq: 0,
                starboard_rad: starboard.unwrap_or(0.0),
                starboard_valid: starboard.is_some(),
                port_rad: port.unwrap_or(0.0),
                port_valid: port.is_some(),
            })),
            Observation::Current { set_rad, drift_mps } => {
                typed.push(Output::Current(WaterCurrent {
                    header: Header { stamp: now, frame_id: String::new() },
                    seq: 0,
                    set_rad,
                    drift_mps,
                }));
            }
        }
        Ok(())
    }

    fn fix(&mut self, sid: SourceId, p: PositionObs, now: Time) -> Result<NavSatFix, Reason> {
        let hold = self.cfg.gnss.better_sentence_hold_s;
        let src = &mut self.sources[sid.index()];
        let rank = p.kind as usize;
        // A better-ranked sentence type suppresses this one when it is being
        // received (within the hold time) and travels with it: it carried the
        // same epoch as this type's previous sentence. So GGA+RMC receivers
        // publish from GGA, while a receiver that sends RMC and GLL for
        // different epochs loses none of them. Without times, recency alone
        // decides. "Seen" is recorded before the checks, so a GGA that loses
        // to an RMC of the same epoch still suppresses the next RMC.
        let previous = src.fix_epoch[rank].take();
        let suppressed = (0..rank).any(|b| {
            fresh(now, src.fix_seen[b], hold)
                && match (&previous, &src.fix_epoch[b], &p.epoch) {
                    (_, Some(better), Some(cur)) if better == cur => true,
                    (Some(prev), Some(better), Some(_)) => prev == better,
                    (None, Some(_), Some(_)) => false,
                    _ => true,
                }
        });
        src.fix_seen[rank] = Some(now);
        src.fix_epoch[rank] = p.epoch.clone();
        if suppressed {
            return Err(Reason::Superseded);
        }
        if p.epoch.is_some() && p.epoch == src.last_fix_epoch {
            return Err(Reason::Superseded);
        }
        let (altitude, ellipsoidal) = match (p.alt_msl_m, p.geoid_sep_m) {
            (Some(a), Some(s)) => (a + s, true),
            (Some(a), None) => (a, false),
            _ => (0.0, false),
        };
        let l = &self.cfg.limits;
        if !(l.min_altitude_m..=l.max_altitude_m).contains(&altitude) {
            return Err(Reason::OutOfRange);
        }
        let gst = src.gst.as_ref().filter(|(t, _)| fresh(now, Some(*t), self.cfg.gnss.max_gst_age_s)).map(|(_, g)| g);
        let (mut cov, cov_type) = covariance(gst, p.hdop, self.cfg.gnss.uere_m);
        if !ellipsoidal && cov_type != NavSatFix::COVARIANCE_TYPE_UNKNOWN {
            cov[8] = UNKNOWN_ALTITUDE_VARIANCE_M2;
        }
        src.last_fix_epoch = p.epoch.clone().or(src.last_fix_epoch.take());
        Ok(NavSatFix {
            header: Header { stamp: now, frame_id: self.cfg.gnss.frame_id.clone() },
            status: NavSatStatus { status: p.status, service: p.service },
            latitude: p.lat_deg,
            longitude: p.lon_deg,
            altitude,
            position_covariance: cov,
            position_covariance_type: cov_type,
        })
    }

    fn velocity(&mut self, sid: SourceId, v: VelocityObs, now: Time) -> Result<GnssVelocity, Reason> {
        let hold = self.cfg.gnss.better_sentence_hold_s;
        let src = &mut self.sources[sid.index()];
        let rank = usize::from(v.rank);
        src.vel_seen[rank] = Some(now);
        if (0..rank).any(|better| fresh(now, src.vel_seen[better], hold)) {
            return Err(Reason::Superseded);
        }
        Ok(GnssVelocity {
            header: Header { stamp: now, frame_id: self.cfg.gnss.frame_id.clone() },
            seq: 0,
            course_over_ground_rad: v.cog_rad,
            speed_over_ground_mps: v.sog_mps,
            velocity_north_mps: v.sog_mps * v.cog_rad.cos(),
            velocity_east_mps: v.sog_mps * v.cog_rad.sin(),
            mode: v.mode,
        })
    }

    fn heading(&self, h: HeadingObs, header: Header, now: Time) -> Heading {
        let rot = self.rot.filter(|(t, _)| fresh(now, Some(*t), self.cfg.heading.rot_max_age_s));
        Heading {
            header,
            seq: 0,
            heading_rad: h.heading_rad,
            raw_heading_rad: h.raw_rad,
            correction_rad: crate::units::wrap_pi(h.heading_rad - h.raw_rad),
            reference: h.reference,
            source_sentence: h.source,
            rate_of_turn_radps: rot.map_or(0.0, |(_, r)| r),
            rate_of_turn_valid: rot.is_some(),
        }
    }

    fn water_speed(&self, w: WaterSpeedObs, header: Header, now: Time) -> WaterSpeed {
        let vlw = self.vlw.filter(|(t, _, _)| fresh(now, Some(*t), self.cfg.water_speed.vlw_max_age_s));
        WaterSpeed {
            header,
            seq: 0,
            longitudinal_mps: w.longitudinal_mps,
            transverse_mps: w.transverse_mps.unwrap_or(0.0),
            transverse_valid: w.transverse_mps.is_some(),
            source_sentence: w.source,
            total_distance_m: vlw.map_or(0.0, |v| v.1),
            trip_distance_m: vlw.map_or(0.0, |v| v.2),
            distance_valid: vlw.is_some(),
        }
    }

    fn depth(&self, d: DepthObs, now: Time) -> Depth {
        let bt = d.below_transducer_m;
        let transducer = self.cfg.depth.transducer_depth_m;
        let draught = self.cfg.vessel.draught_m;
        let (surface, keel) = match d.offset_m {
            // Positive offset: transducer to waterline.
            Some(o) if o > 0.0 => {
                let s = bt + o;
                (Some(s), draught.map(|dr| s - dr))
            }
            // Negative offset: transducer to keel.
            Some(o) if o < 0.0 => (transducer.map(|t| bt + t), Some(bt + o)),
            // No offset (or 0: the sounder has none configured): parameters.
            _ => {
                let s = transducer.map(|t| bt + t);
                (s, s.and_then(|s| draught.map(|dr| s - dr)))
            }
        };
        Depth {
            header: Header { stamp: now, frame_id: self.cfg.depth.frame_id.clone() },
            seq: 0,
            below_transducer_m: bt,
            below_surface_m: surface.unwrap_or(0.0),
            below_surface_valid: surface.is_some(),
            below_keel_m: keel.unwrap_or(0.0),
            below_keel_valid: keel.is_some(),
            source_sentence: d.source,
        }
    }

    /// Freshness of every input and stream at `now` (what `Input::Tick` emits).
    pub fn health(&self, now: Time) -> SensorHealth {
        let h = &self.cfg.health;
        let entry = |name: &str, last: Option<Time>, received: u64, rejected: u64, stale_s: f64| {
            let age = last.map(|t| now.seconds_since(t));
            SensorStream {
                name: name.to_owned(),
                last_received: last.unwrap_or(Time::ZERO),
                age_s: age.map_or(-1.0, |a| if a.is_finite() { a } else { -1.0 }),
                // A clock that went back (negative age) counts as fresh.
                stale: age.is_none_or(|a| a.is_nan() || a > stale_s),
                received_count: received,
                rejected_count: rejected,
            }
        };
        SensorHealth {
            header: Header { stamp: now, frame_id: String::new() },
            inputs: self
                .sources
                .iter()
                .map(|s| {
                    entry(
                        &s.name,
                        s.last_good,
                        s.counters.lines,
                        s.counters.rejected,
                        *h.inputs.get(&s.name).unwrap_or(&h.stale_time_s),
                    )
                })
                .collect(),
            streams: HEALTH_STREAMS
                .iter()
                .zip(self.streams.iter())
                .map(|(name, st)| {
                    entry(name, st.last, st.published, st.rejected, *h.streams.get(*name).unwrap_or(&h.stale_time_s))
                })
                .collect(),
        }
    }

    /// Line counters per input and reason, for /diagnostics.
    pub fn counters(&self) -> Counters {
        Counters {
            inputs: self.sources.iter().map(|s| s.counters.clone()).collect(),
            unknown_source_inputs: self.unknown_source_inputs,
        }
    }

    /// Rate limit for logging bad input: true at most once per
    /// `log.interval_s` for each (input, reason); `suppressed` tells how many
    /// occurrences were swallowed since the last logged one. Unknown sources
    /// are never logged.
    pub fn should_log(&mut self, source: SourceId, reason: Reason, now: Time) -> LogDecision {
        let interval = self.cfg.log.interval_s;
        let Some(src) = self.sources.get_mut(source.index()) else {
            return LogDecision { log: false, suppressed: 0 };
        };
        let e = src.log.entry(reason).or_insert((None, 0));
        let due = match e.0 {
            None => true,
            Some(t) => {
                let age = now.seconds_since(t);
                !(0.0..interval).contains(&age)
            }
        };
        if due {
            let suppressed = e.1;
            *e = (Some(now), 0);
            LogDecision { log: true, suppressed }
        } else {
            e.1 += 1;
            LogDecision { log: false, suppressed: e.1 }
        }
    }
}

/// Position covariance (ENU, m², row-major) and its type.
///
/// - A fresh GST with σlat and σlon: DIAGONAL_KNOWN (σlon² east, σlat² north,
///   σalt² up) — unless its error ellipse is present and agrees with σlat/σlon
///   (each marginal within 10 % + 5 cm), then KNOWN from the ellipse, which
///   adds the east–north correlation. u-blox sends an ellipse that does not
///   match its own σlat/σlon (2.5 × 2.4 m vs 0.98 / 1.0 m in
///   `ublox-neo-m9n-nmea.log`), hence the check.
/// - A GST with only the ellipse: KNOWN from it.
/// - Else, with HDOP: APPROXIMATED, σ = HDOP × UERE horizontally, 2 × that up.
/// - Else UNKNOWN (all zeros).
fn covariance(gst: Option<&GstObs>, hdop: Option<f64>, uere: f64) -> ([f64; 9], u8) {
    let mut c = [0.0; 9];
    if let Some(g) = gst {
        let up = g.std_alt_m.map_or(UNKNOWN_ALTITUDE_VARIANCE_M2, |s| s * s);
        let ellipse = match (g.std_major_m, g.std_minor_m, g.orient_rad) {
            (Some(a), Some(b), Some(th)) => {
                let (s, co) = th.sin_cos();
                let (a2, b2) = (a * a, b * b);
                Some((a2 * s * s + b2 * co * co, a2 * co * co + b2 * s * s, (a2 - b2) * s * co))
            }
            _ => None,
        };
        match (g.std_lat_m, g.std_lon_m, ellipse) {
            (Some(sn), Some(se), Some((ee, nn, en))) => {
                let agrees = |sigma: f64, var: f64| (var.sqrt() - sigma).abs() <= 0.1 * sigma + 0.05;
                if agrees(se, ee) && agrees(sn, nn) {
                    c[0] = ee;
                    c[4] = nn;
                    c[1] = en;
                    c[3] = en;
                    c[8] = up;
                    return (c, NavSatFix::COVARIANCE_TYPE_KNOWN);
                }
                c[0] = se * se;
                c[4] = sn * sn;
                c[8] = up;
                return (c, NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN);
            }
            (Some(sn), Some(se), None) => {
                c[0] = se * se;
                c[4] = sn * sn;
                c[8] = up;
                return (c, NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN);
            }
            (_, _, Some((ee, nn, en))) => {
                c[0] = ee;
                c[4] = nn;
                c[1] = en;
                c[3] = en;
                c[8] = up;
                return (c, NavSatFix::COVARIANCE_TYPE_KNOWN);
            }
            _ => {}
        }
    }
    if let Some(h) = hdop {
        let s = h * uere;
        c[0] = s * s;
        c[4] = s * s;
        c[8] = (2.0 * s) * (2.0 * s);
        return (c, NavSatFix::COVARIANCE_TYPE_APPROXIMATED);
    }
    (c, NavSatFix::COVARIANCE_TYPE_UNKNOWN)
}
