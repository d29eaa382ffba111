//! AIS: fragment reassembly, decoding with nmea-0183-rs, and mapping to
//! `AisTarget` (types 1–3, 5, 18, 19, and 24 with parts A and B merged).
//!
//! Reassembly is ours rather than the crate's `FragmentCollector`, because the
//! crate keeps an unfinished assembly forever (a fragment 2 arriving an hour
//! after an unrelated fragment 1 with the same sequence id would be glued to
//! it), maps an empty channel to "A", and cannot report why a fragment was
//! refused. Assemblies here are keyed by (VDM/VDO, channel, sequence id), so
//! messages interleaved on channels A and B, or with different sequence ids,
//! assemble independently; they expire after `ais.fragment_timeout_s`. The
//! complete payload is handed to the crate's `AisParser` as one
//! single-fragment sentence, which does the armour and bit-field decoding.

use crate::config::AisConfig;
use crate::reason::Reason;
use crate::units::{KNOT_MPS, deg_per_min_to_radps, deg_to_rad};
use nmea_0183_rs::NmeaFrame;
use nmea_0183_rs::ais::{AisDecodeOutcome, AisMessage, AisParser, PositionReport, StaticDataReport};
use std::collections::HashMap;
use usv_msgs::builtin_interfaces::Time;
use usv_msgs::usv::AisTarget;

#[derive(Debug)]
struct Partial {
    total: u8,
    received: u8,
    payload: String,
    started: Time,
}

#[derive(Debug, Clone)]
struct PartA {
    name: String,
    at: Time,
}

#[derive(Debug, Clone)]
struct PartB {
    call_sign: String,
    ship_type: u8,
    dims: [u16; 4],
    at: Time,
}

/// Per-input AIS state.
pub(crate) struct AisAssembler {
    parser: AisParser,
    partial: HashMap<(bool, &'static str, String), Partial>,
    type24: HashMap<(bool, u32), (Option<PartA>, Option<PartB>)>,
}

impl std::fmt::Debug for AisAssembler {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AisAssembler")
            .field("partial", &self.partial.len())
            .field("type24", &self.type24.len())
            .finish()
    }
}

/// Outcome of one VDM/VDO line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum AisOutcome {
    /// A complete message mapped to AisTarget (header and seq not yet set).
    Target(Box<AisTarget>),
    /// Waiting for more (fragment or type-24 partner).
    Pending(Reason),
}

fn age_ok(now: Time, then: Time, max_s: f64) -> bool {
    let age = now.seconds_since(then);
    (0.0..=max_s).contains(&age)
}

fn channel_of(raw: &str) -> Result<&'static str, Reason> {
    match raw {
        "" => Ok(""),
        "A" | "1" => Ok("A"),
        "B" | "2" => Ok("B"),
        _ => Err(Reason::AisFragmentError),
    }
}

/// AIS 6-bit text: `@` (value 0) is "no character", and text is padded with
/// it; everything from the first `@` on is padding (gpsd does the same). The
/// crate only trims trailing `@` and spaces.
fn ais_text(s: &str) -> String {
    s.split('@').next().unwrap_or("").trim_end().to_owned()
}

/// A value with 0.1 resolution decoded by the crate as f32, back to its exact
/// decimal (the crate computes raw / 10.0 in f32).
fn tenths(v: f32) -> f64 {
    (f64::from(v) * 10.0).round() / 10.0
}

impl AisAssembler {
    pub fn new() -> Self {
        AisAssembler { parser: AisParser::new(), partial: HashMap::new(), type24: HashMap::new() }
    }

    /// Drops expired assemblies and type-24 halves.
    pub fn expire(&mut self, now: Time, cfg: &AisConfig) {
        self.partial.retain(|_, p| age_ok(now, p.started, cfg.fragment_timeout_s));
        self.type24.retain(|_, (a, b)| {
            a.as_ref().is_some_and(|a| age_ok(now, a.at, cfg.type24_pair_max_age_s))
                || b.as_ref().is_some_and(|b| age_ok(now, b.at, cfg.type24_pair_max_age_s))
        });
    }

    /// Processes the fields of one `!..VDM` / `!..VDO` sentence.
    pub fn process(
        &mut self,
        fields: &[&str],
        own_ship: bool,
        now: Time,
        cfg: &AisConfig,
    ) -> Result<AisOutcome, Reason> {
        if fields.len() < 6 {
            return Err(Reason::AisFragmentError);
        }
        let digit = |t: &str| if t.len() == 1 { t.parse::<u8>().ok() } else { None };
        let total = digit(fields[0]).filter(|t| (1..=9).contains(t)).ok_or(Reason::AisFragmentError)?;
        let num = digit(fields[1]).filter(|n| (1..=total).contains(n)).ok_or(Reason::AisFragmentError)?;
        let seq = fields[2];
        if !(seq.is_empty() || digit(seq).is_some()) {
            return Err(Reason::AisFragmentError);
        }
        let channel = channel_of(fields[3])?;
        let payload = fields[4];
        if payload.is_empty() {
            return Err(Reason::EmptyFields);
        }
        let fill = if fields[5].is_empty() {
            0
        } else {
            digit(fields[5]).filter(|f| *f <= 5).ok_or(Reason::AisFragmentError)?
        };

        let complete = if total == 1 {
            payload.to_owned()
        } else {
            let key = (own_ship, channel, seq.to_owned());
            if num == 1 {
                if self.partial.len() >= cfg.max_pending
                    && let Some(oldest) = self.partial.iter().min_by_key(|(_, p)| p.started).map(|(k, _)| k.clone())
                {
                    self.partial.remove(&oldest);
                }
                self.partial.insert(key, Partial { total, received: 1, payload: payload.to_owned(), started: now });
                return Ok(AisOutcome::Pending(Reason::AisFragmentPending));
            }
            let Some(p) = self.partial.get_mut(&key) else {
                return Err(Reason::AisFragmentError);
            };
            if p.total != total
                || p.received + 1 != num
                || !age_ok(now, p.started, cfg.fragment_timeout_s)
                || p.payload.len() + payload.len() > 512
            {
                self.partial.remove(&key);
                return Err(Reason::AisFragmentError);
            }
            p.payload.push_str(payload);
            p.received = num;
            if num < total {
                return Ok(AisOutcome::Pending(Reason::AisFragmentPending));
            }
            match self.partial.remove(&key) {
                Some(p) => p.payload,
                None => return Err(Reason::AisFragmentError),
            }
        };

        // The message type is the first armoured character; types AisTarget
        // does not carry are ignored before decoding (a short type 23 is not
        // an error of ours to report).
        let msg_type = match complete.as_bytes()[0] {
            c @ 0x30..=0x57 => c - 0x30,
            c @ 0x60..=0x77 => c - 0x38,
            _ => return Err(Reason::AisDecodeError),
        };
        if !matches!(msg_type, 1..=3 | 5 | 18 | 19 | 24) {
            return Err(Reason::AisUnsupportedType);
        }
        let fill_text = fill.to_string();
        let frame = NmeaFrame {
            prefix: '!',
            talker: "AI",
            sentence_type: "VDM",
            fields: vec!["1", "1", "", "A", &complete, &fill_text],
            tag_block: None,
        };
        let message = match self.parser.decode(&frame) {
            Ok(AisDecodeOutcome::Message(m)) => m,
            Ok(_) | Err(_) => return Err(Reason::AisDecodeError),
        };
        let mut t = AisTarget { own_ship, channel: channel.to_owned(), navigation_status: 15, ..Default::default() };
        match message {
            AisMessage::Position(p) => {
                fill_position(&mut t, &p);
                if let Some(x) = &p.class_b_extended {
                    t.static_valid = true;
                    t.name = ais_text(&x.vessel_name);
                    t.ship_type = x.ship_type;
                    t.to_bow_m = x.dimension_to_bow;
                    t.to_stern_m = x.dimension_to_stern;
                    t.to_port_m = x.dimension_to_port.into();
                    t.to_starboard_m = x.dimension_to_starboard.into();
                }
            }
            AisMessage::StaticVoyage(s) => {
                t.message_type = 5;
                t.mmsi = s.mmsi;
                t.static_valid = true;
                t.name = ais_text(&s.vessel_name);
                t.call_sign = ais_text(&s.callsign);
                t.imo_number = s.imo;
                t.ship_type = s.ship_type;
                t.to_bow_m = s.dimension_to_bow;
                t.to_stern_m = s.dimension_to_stern;
                t.to_port_m = s.dimension_to_port.into();
                t.to_starboard_m = s.dimension_to_starboard.into();
                t.draught_m = s.draught_meters.map(tenths).unwrap_or(0.0);
                t.destination = ais_text(&s.destination);
            }
            AisMessage::StaticReport(r) => return Ok(self.type24(r, t, own_ship, now, cfg)),
            _ => return Err(Reason::AisUnsupportedType),
        }
        Ok(AisOutcome::Target(Box::new(t)))
    }

    fn type24(
        &mut self,
        r: StaticDataReport,
        mut t: AisTarget,
        own_ship: bool,
        now: Time,
        cfg: &AisConfig,
    ) -> AisOutcome {
        t.message_type = 24;
        let mmsi = match &r {
            StaticDataReport::PartA { mmsi, .. } | StaticDataReport::PartB { mmsi, .. } => *mmsi,
            _ => return AisOutcome::Pending(Reason::AisUnsupportedType),
        };
        if !self.type24.contains_key(&(own_ship, mmsi)) && self.type24.len() >= cfg.max_pending {
            let oldest = self
                .type24
                .iter()
                .min_by_key(|(_, (a, b))| a.as_ref().map(|a| a.at).max(b.as_ref().map(|b| b.at)))
                .map(|(k, _)| *k);
            if let Some(k) = oldest {
                self.type24.remove(&k);
            }
        }
        let entry = self.type24.entry((own_ship, mmsi)).or_default();
        match r {
            StaticDataReport::PartA { vessel_name, .. } => {
                entry.0 = Some(PartA { name: ais_text(&vessel_name), at: now })
            }
            StaticDataReport::PartB {
                callsign,
                ship_type,
                dimension_to_bow,
                dimension_to_stern,
                dimension_to_port,
                dimension_to_starboard,
                ..
            } => {
                // Auxiliary craft (MMSI 98MIDXXXX) carry the mothership's MMSI
                // in the dimension bits (ITU-R M.1371-5, message 24B).
                let dims = if mmsi / 10_000_000 == 98 {
                    [0; 4]
                } else {
                    [dimension_to_bow, dimension_to_stern, dimension_to_port.into(), dimension_to_starboard.into()]
                };
                entry.1 = Some(PartB { call_sign: ais_text(&callsign), ship_type, dims, at: now });
            }
            _ => {}
        }
        match (&entry.0, &entry.1) {
            (Some(a), Some(b))
                if age_ok(now, a.at, cfg.type24_pair_max_age_s) && age_ok(now, b.at, cfg.type24_pair_max_age_s) =>
            {
                t.mmsi = mmsi;
                t.static_valid = true;
                t.name = a.name.clone();
                t.call_sign = b.call_sign.clone();
                t.ship_type = b.ship_type;
                [t.to_bow_m, t.to_stern_m, t.to_port_m, t.to_starboard_m] = b.dims;
                AisOutcome::Target(Box::new(t))
            }
            _ => AisOutcome::Pending(Reason::AisType24Pending),
        }
    }
}

fn fill_position(t: &mut AisTarget, p: &PositionReport) {
    t.message_type = p.msg_type;
    t.mmsi = p.mmsi;
    if let (Some(lat), Some(lon)) = (p.latitude, p.longitude) {
        t.position_valid = true;
        t.latitude_rad = deg_to_rad(lat);
        t.longitude_rad = deg_to_rad(lon);
    }
    t.position_accuracy_high = p.position_accuracy;
    if let Some(sog) = p.sog {
        t.speed_over_ground_valid = true;
        t.speed_over_ground_mps = tenths(sog) * KNOT_MPS;
    }
    if let Some(cog) = p.cog {
        t.course_over_ground_valid = true;
        t.course_over_ground_rad = deg_to_rad(tenths(cog));
    }
    if let Some(h) = p.heading {
        t.heading_valid = true;
        t.heading_rad = deg_to_rad(f64::from(h));
    }
    if let Some(rate) = p.rate_of_turn.and_then(rot_indicator_deg_per_min) {
        t.rate_of_turn_valid = true;
        t.rate_of_turn_radps = deg_per_min_to_radps(rate);
    }
    if let Some(s) = p.nav_status {
        t.navigation_status = s.into();
    }
}

/// ITU-R M.1371 ROT_AIS indicator to degrees per minute:
/// ROT = sign(ind) × (ind / 4.733)², for |ind| ≤ 126. ±127 means "turning
/// faster than 5° per 30 s, no turn indicator": a direction without a rate,
/// so it is reported invalid; −128 (not available) never gets here.
pub(crate) fn rot_indicator_deg_per_min(ind: f32) -> Option<f64> {
    let i = f64::from(ind);
    if !(-126.0..=126.0).contains(&i) {
        return None;
    }
    let r = (i / 4.733).powi(2);
    Some(if i < 0.0 { -r } else { r })
}
