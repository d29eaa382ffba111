//! Serialized messages on DDS without their Rust type.
//!
//! `ros2-client`'s `Subscription<M>` / `Publisher<M>` are fixed to RustDDS's
//! CDR (de)serializer adapters, which decode to and from a serde type. A bag
//! must keep the bytes exactly as they came, for any type, so the recorder
//! and the player go one level down, to RustDDS: a `SimpleDataReader` and a
//! `DataWriter` with adapters of our own that pass the bytes through. Their
//! topics are still made by the ros2-client `Node` (ROS naming `rt/...`,
//! type name `pkg::msg::dds_::Type_`), on the node's participant, which is
//! restricted to the configured interfaces like every participant of the stack.
//!
//! RustDDS hands a reader the payload after the 4-byte encapsulation header,
//! with the representation identifier parsed from it; the header's two
//! option bytes are not passed on. rosbag2 stores the header too, so the
//! reader side puts it back: identifier + `00 00` (what every ROS 2 RMW
//! sends for plain CDR). On the writer side RustDDS writes the header from
//! the adapter's `output_encoding`, so there is one adapter per byte order.

use ros2_client::dds::rustdds::{self, RepresentationIdentifier, bytes::Bytes, no_key};

/// A serialized message, CDR encapsulation header included.
#[derive(Debug, Clone)]
pub struct RawCdr(pub Bytes);

#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct RawError(String);

/// The encodings a rosbag2 `cdr` channel can hold: XCDR1 (classic CDR) in
/// either byte order. XCDR2 samples are refused (and counted by the
/// recorder): rosbags and rosbag2 would misread them as XCDR1.
const CDR_ENCODINGS: [RepresentationIdentifier; 2] =
    [RepresentationIdentifier::CDR_LE, RepresentationIdentifier::CDR_BE];

/// Reader adapter: the payload back into a full serialized message.
pub struct RawReaderAdapter;

impl no_key::DeserializerAdapter<RawCdr> for RawReaderAdapter {
    type Error = RawError;
    type Decoded = RawCdr;

    fn supported_encodings() -> &'static [RepresentationIdentifier] {
        &CDR_ENCODINGS
    }

    fn transform_decoded(decoded: RawCdr) -> RawCdr {
        decoded
    }
}

#[derive(Clone)]
pub struct RawDecoder;

impl<'de> no_key::Decode<'de, RawCdr> for RawDecoder {
    type Error = RawError;

    fn decode_bytes(self, input_bytes: &'de [u8], encoding: RepresentationIdentifier) -> Result<RawCdr, RawError> {
        let mut out = Vec::with_capacity(input_bytes.len() + 4);
        out.extend_from_slice(&encoding.to_bytes());
        out.extend_from_slice(&[0, 0]);
        out.extend_from_slice(input_bytes);
        Ok(RawCdr(Bytes::from(out)))
    }
}

impl no_key::DefaultDecoder<RawCdr> for RawReaderAdapter {
    type Decoder = RawDecoder;
    const DECODER: RawDecoder = RawDecoder;
}

/// Writer adapter for one byte order: the message without its header (RustDDS
/// writes the header for `output_encoding`).
pub struct RawWriterAdapter<const LITTLE_ENDIAN: bool>;

impl<const LITTLE_ENDIAN: bool> no_key::SerializerAdapter<RawCdr> for RawWriterAdapter<LITTLE_ENDIAN> {
    type Error = RawError;

    fn output_encoding() -> RepresentationIdentifier {
        if LITTLE_ENDIAN { RepresentationIdentifier::CDR_LE } else { RepresentationIdentifier::CDR_BE }
    }

    fn to_bytes(value: &RawCdr) -> Result<Bytes, RawError> {
        if value.0.len() < 4 {
            return Err(RawError(format!("{} bytes: no encapsulation header", value.0.len())));
        }
        Ok(value.0.slice(4..))
    }
}

pub type RawReader = no_key::SimpleDataReader<RawCdr, RawReaderAdapter>;
pub type RawWriterLe = no_key::DataWriter<RawCdr, RawWriterAdapter<true>>;
pub type RawWriterBe = no_key::DataWriter<RawCdr, RawWriterAdapter<false>>;

/// The byte order of a serialized message, from its encapsulation header;
/// None when it is not classic CDR.
pub fn cdr_little_endian(data: &[u8]) -> Option<bool> {
    match data.get(..2) {
        Some([0x00, 0x01]) => Some(true),
        Some([0x00, 0x00]) => Some(false),
        _ => None,
    }
}

/// Nanoseconds since the Unix epoch of an RTPS timestamp (seconds and 2⁻³²
/// fractions); None for `Timestamp::INVALID`.
pub fn timestamp_ns(t: rustdds::Timestamp) -> Option<u64> {
    if t == rustdds::Timestamp::INVALID {
        return None;
    }
    let ticks = t.to_ticks();
    let secs = ticks >> 32;
    let frac = ticks & 0xFFFF_FFFF;
    Some(secs * 1_000_000_000 + ((frac * 1_000_000_000) >> 32))
}

#[cfg(test)]
mod tests {
    use super::*;
    use no_key::{Decode, SerializerAdapter};

    #[test]
    fn the_header_is_put_back_and_taken_off() {
        let raw = RawDecoder.decode_bytes(&[1, 2, 3, 4], RepresentationIdentifier::CDR_LE).expect("decode");
        assert_eq!(&raw.0[..], &[0, 1, 0, 0, 1, 2, 3, 4]);
        let body = RawWriterAdapter::<true>::to_bytes(&raw).expect("encode");
        assert_eq!(&body[..], &[1, 2, 3, 4]);
        assert!(RawWriterAdapter::<true>::to_bytes(&RawCdr(Bytes::from_static(&[0, 1]))).is_err());
        assert_eq!(cdr_little_endian(&raw.0), Some(true));
        assert_eq!(cdr_little_endian(&[0, 0, 0, 0]), Some(false));
        assert_eq!(cdr_little_endian(&[0, 7, 0, 0]), None);
    }

    #[test]
    fn rtps_time_to_nanoseconds() {
        // 2^31 fractions = half a second.
        let t = rustdds::Timestamp::from_ticks((1_700_000_000u64 << 32) | 0x8000_0000);
        assert_eq!(timestamp_ns(t), Some(1_700_000_000_500_000_000));
        assert_eq!(timestamp_ns(rustdds::Timestamp::INVALID), None);
    }
}
