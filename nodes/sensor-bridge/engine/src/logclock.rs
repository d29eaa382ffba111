//! [`LogClock`]: the time a recorded line was logged, to replay a log at the
//! pace of its own timestamps. Pure: no clock reads.

use crate::fields::{Date, Fields, parse_ddmmyy, parse_time_of_day};
use crate::framing::{parse_tag_block, split_line};
use usv_msgs::builtin_interfaces::Time;

/// Tracks the log time of a recorded NMEA / AIS log, line by line.
///
/// A line's time is, in order of preference:
/// 1. the TAG block's `c:` UNIX time (checksum-verified TAG block);
/// 2. the UTC time of a GGA, RMC, GLL, GNS or ZDA (any talker, checksum
///    verified when present), on the date of the latest RMC/ZDA date. RMC
///    and ZDA carry their own date; for the others a time more than 12 h
///    earlier than the previous one is taken as a midnight rollover (and
///    more than 12 h later as the step back over midnight of a reordered
///    line). Until a date is known the date is 1970-01-01, so only the
///    differences are meaningful ([`LogClock::date_known`] tells).
///
/// Lines without a time return `None`; the replayer sends them at the
/// previous line's time.
#[derive(Debug, Clone, Default)]
pub struct LogClock {
    date: Option<Date>,
    day_offset: i64,
    last_tod: Option<f64>,
}

impl LogClock {
    pub fn new() -> LogClock {
        LogClock::default()
    }

    /// Whether a date (RMC/ZDA) has been seen.
    pub fn date_known(&self) -> bool {
        self.date.is_some()
    }

    /// The log time carried by `line` (with or without CR/LF), if any.
    pub fn observe(&mut self, line: &[u8]) -> Option<Time> {
        let text = std::str::from_utf8(line).ok()?.trim_end_matches(['\r', '\n']);
        if !text.bytes().all(|b| (0x20..0x7f).contains(&b)) {
            return None;
        }
        if let Some(after) = text.strip_prefix('\\')
            && let Some((content, _)) = after.split_once('\\')
            && let Ok(Some(ns)) = parse_tag_block(content).map(|t| t.unix_time_ns)
        {
            return Some(Time::from_nanos(ns));
        }
        let split = split_line(text, false, false, false, usize::MAX).ok()?;
        let frame = nmea_0183_rs::parse_frame(split.sentence).ok()?;
        let f = Fields::new(&frame.fields);
        let (tod_text, date) = match frame.sentence_type {
            "GGA" | "GNS" => (f.text(0), None),
            "GLL" => (f.text(4), None),
            "RMC" => (f.text(0), parse_ddmmyy(f.text(8)).ok()),
            "ZDA" => match crate::nmea::zda_date(&f) {
                Ok((_, d)) => (f.text(0), Some(d)),
                Err(_) => (f.text(0), None),
            },
            _ => return None,
        };
        if frame.prefix != '$' {
            return None;
        }
        let tod = parse_time_of_day(tod_text).ok()?;
        if let Some(d) = date {
            self.date = Some(d);
            self.day_offset = 0;
        } else if let Some(prev) = self.last_tod {
            if tod < prev - 43_200.0 {
                self.day_offset += 1;
            } else if tod > prev + 43_200.0 {
                self.day_offset -= 1;
            }
        }
        self.last_tod = Some(tod);
        let days = self.date.map_or(0, Date::days_since_epoch) + self.day_offset;
        let ns = days.saturating_mul(86_400_000_000_000).saturating_add((tod * 1e9).round() as i64);
        Some(Time::from_nanos(ns))
    }
}
