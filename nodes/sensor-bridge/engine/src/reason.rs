//! Why a line was not decoded: the words used in `NmeaSentence.reason` and in
//! the /diagnostics counters.

use std::fmt;

/// What the bridge made of one framed line (`NmeaSentence.disposition`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Disposition {
    /// Parsed, and its content published (directly, or merged into a later
    /// message: GST → fix covariance, ZDA → date, ROT → heading, VLW → water speed).
    Decoded,
    /// Well formed, but nothing this bridge publishes (other sentence types,
    /// comment lines, "no fix" status, AIS types outside the AisTarget set,
    /// a position epoch already published from a better sentence).
    Ignored,
    /// Bad framing, bad checksum, bad or impossible field values.
    Rejected,
    /// An AIS fragment (or a type-24 half) waiting for the rest of its message.
    Pending,
}

impl Disposition {
    /// The `NmeaSentence.DISPOSITION_*` value.
    pub fn wire_value(self) -> u8 {
        use usv_msgs::usv::NmeaSentence as N;
        match self {
            Disposition::Decoded => N::DISPOSITION_DECODED,
            Disposition::Ignored => N::DISPOSITION_IGNORED,
            Disposition::Rejected => N::DISPOSITION_REJECTED,
            Disposition::Pending => N::DISPOSITION_PENDING,
        }
    }
}

macro_rules! reasons {
    ($( $(#[$doc:meta])* $variant:ident => $word:literal, $disp:ident; )*) => {
        /// The reason a line was not (or not yet) decoded. [`Reason::as_str`]
        /// gives the word used on the wire and in the counters.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Reason {
            $( $(#[$doc])* $variant, )*
        }

        impl Reason {
            /// Every reason, in declaration order.
            pub const ALL: &'static [Reason] = &[$(Reason::$variant),*];

            /// The snake_case word of this reason.
            pub fn as_str(self) -> &'static str {
                match self { $(Reason::$variant => $word,)* }
            }

            /// The disposition a line with this reason gets.
            pub fn disposition(self) -> Disposition {
                match self { $(Reason::$variant => Disposition::$disp,)* }
            }
        }
    };
}

reasons! {
    // ---- framing ----
    /// Longer than `framing.max_line_length` (whole line) or, for a `$`
    /// sentence, longer than `framing.max_sentence_length`.
    TooLong => "too_long", Rejected;
    /// A byte outside printable ASCII (0x20..=0x7E).
    NonAscii => "non_ascii", Rejected;
    /// The line does not start with `$`, `!` or a `\` TAG block.
    NotNmea => "not_nmea", Rejected;
    /// The line ends inside the sentence: `*` with fewer than two hex digits,
    /// or cut off by the next sentence's start character.
    Truncated => "truncated", Rejected;
    /// No `*hh` checksum where one is required (policy, TAG block, AIS, UdPbC).
    MissingChecksum => "missing_checksum", Rejected;
    /// The checksum does not match the sentence.
    BadChecksum => "bad_checksum", Rejected;
    /// Characters after `*hh` on a `$` sentence (AIS receiver metadata after
    /// `*hh` is stripped, not rejected).
    TrailingData => "trailing_data", Rejected;
    /// Malformed TAG block: unclosed, bad or missing checksum, bad field.
    BadTagBlock => "bad_tag_block", Rejected;
    /// Address field too short, not alphanumeric, or otherwise unparseable.
    BadAddress => "bad_address", Rejected;
    /// A datagram with a 61162-450 header other than `UdPbC` (e.g. `RaUdP`).
    UnsupportedDatagram => "unsupported_datagram", Rejected;
    // ---- content ----
    /// A field the mapping needs is empty (or the sentence has too few
    /// fields): the instrument has no value to give ("$GPHDT,,T"). Well formed,
    /// so ignored, not rejected.
    EmptyFields => "empty_fields", Ignored;
    /// A field is not a number / not a valid letter (`1e400`, `NaN`, `12a`, ...).
    BadField => "bad_field", Rejected;
    /// A value outside its physical range (latitude 95°, minutes ≥ 60, wind
    /// angle 400°, speed above the configured limit, ...).
    OutOfRange => "out_of_range", Rejected;
    // ---- not ours / nothing to publish ----
    /// Well-formed sentence of a type this bridge does not publish.
    UnknownSentence => "unknown_sentence", Ignored;
    /// A `#` comment line (gpsd / pyais test-log convention).
    Comment => "comment", Ignored;
    /// The sensor marks its data invalid: RMC/GLL status V, GGA quality 0,
    /// GNS/VTG mode N, THS mode V, MWV/ROT status V, VBW water status V, ...
    StatusInvalid => "status_invalid", Ignored;
    /// A position sentence for an epoch already published, or from a sentence
    /// ranked below one this source also sends (see `gnss` policy).
    Superseded => "superseded", Ignored;
    /// GNSS fix from dead reckoning, manual input or simulator (no
    /// `NavSatStatus` value says so; not published as a fix).
    NotGnssFix => "not_gnss_fix", Ignored;
    /// A valid sentence the bridge checks but has no topic for (ZDA: msgs has
    /// no GNSS time message).
    NoMessage => "no_message", Ignored;
    // ---- AIS ----
    /// AIS fragment received, waiting for the others.
    AisFragmentPending => "ais_fragment_pending", Pending;
    /// Type-24 part received, waiting for the other part of the same MMSI.
    AisType24Pending => "ais_type24_pending", Pending;
    /// Fragment n > 1 without its predecessors, out of sequence, repeated,
    /// expired, or with a bad fragment count / number / fill bits / channel.
    AisFragmentError => "ais_fragment_error", Rejected;
    /// The assembled payload is not valid armour, too short for its type, or
    /// too long.
    AisDecodeError => "ais_decode_error", Rejected;
    /// A valid AIS message of a type AisTarget does not carry (4, 6, 8, 21, ...).
    AisUnsupportedType => "ais_unsupported_type", Ignored;
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_unique_snake_case() {
        for (i, a) in Reason::ALL.iter().enumerate() {
            assert!(a.as_str().chars().all(|c| c.is_ascii_lowercase() || c == '_' || c.is_ascii_digit()));
            assert!(Reason::ALL[i + 1..].iter().all(|b| b.as_str() != a.as_str()));
        }
    }
}
