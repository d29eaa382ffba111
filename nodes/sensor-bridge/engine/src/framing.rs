//! Cutting byte streams and datagrams into lines, and splitting one line into
//! TAG block, sentence and checksum.
//!
//! Stream rules (per input, state kept across chunks):
//! - CR and LF each end a line; empty and all-whitespace lines are dropped.
//! - `$` and `!` are reserved characters (IEC 61162-1 §7.1.3) that only ever
//!   start a sentence, and `\` only opens or closes a TAG block. So a `$`/`!`
//!   outside a TAG block, or a `\` after sentence text, ends the line so far
//!   and starts a new one. Two sentences glued on one line therefore come out
//!   as two lines, and a sentence cut short by lost bytes is reported as
//!   `truncated` while the one after it is still decoded (resync).
//! - A line reaching `max_line_length` is reported `too_long`; the bytes after
//!   it are discarded up to the next line end or start character.
//! - A non-printable byte directly after a complete `*hh` ends the line, so a
//!   sentence followed by binary protocol bytes (u-blox UBX on the same port)
//!   is not lost.

use crate::reason::Reason;

/// One framed line, before any interpretation.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct FramedLine {
    /// The bytes, without CR/LF, at most `max_line_length` of them.
    pub bytes: Vec<u8>,
    /// `Some(TooLong)` when the line was cut at the length cap.
    pub early: Option<Reason>,
    /// The line ended because the next sentence started, not at CR/LF.
    pub cut_by_next: bool,
}

/// Per-input stream framer.
#[derive(Debug, Default)]
pub(crate) struct LineFramer {
    buf: Vec<u8>,
    in_tag: bool,
    /// The line started with `#` (a comment in recorded test logs): reserved
    /// characters in it do not start sentences.
    in_comment: bool,
    discarding: bool,
}

fn ends_with_checksum(buf: &[u8]) -> bool {
    let n = buf.len();
    n >= 3 && buf[n - 3] == b'*' && buf[n - 2].is_ascii_hexdigit() && buf[n - 1].is_ascii_hexdigit()
}

impl LineFramer {
    fn emit(&mut self, out: &mut Vec<FramedLine>, cut_by_next: bool) {
        self.in_tag = false;
        self.in_comment = false;
        if self.buf.iter().all(|b| b.is_ascii_whitespace()) {
            self.buf.clear();
            return;
        }
        out.push(FramedLine { bytes: std::mem::take(&mut self.buf), early: None, cut_by_next });
    }

    /// Feeds a chunk; returns the lines it completed.
    pub fn push(&mut self, bytes: &[u8], max_line_length: usize, out: &mut Vec<FramedLine>) {
        for &b in bytes {
            if self.buf.is_empty() && b == b'#' && !self.discarding {
                self.in_comment = true;
            }
            match b {
                b'\r' | b'\n' => {
                    if self.discarding {
                        self.discarding = false;
                        self.buf.clear();
                        self.in_tag = false;
                    } else {
                        self.emit(out, false);
                    }
                    continue;
                }
                b'$' | b'!' | b'\\' if self.in_comment => {}
                b'$' | b'!' if !self.in_tag => {
                    if self.discarding {
                        self.discarding = false;
                        self.buf.clear();
                    } else if !self.buf.is_empty() && !self.tag_block_just_closed() {
                        self.emit(out, true);
                    }
                }
                b'\\' => {
                    if self.discarding {
                        self.discarding = false;
                        self.buf.clear();
                        self.in_tag = false;
                    }
                    if self.in_tag {
                        self.in_tag = false; // closing delimiter
                    } else {
                        if !self.buf.is_empty() {
                            self.emit(out, true);
                        }
                        self.in_tag = true;
                    }
                }
                _ => {
                    if self.discarding {
                        continue;
                    }
                    if !(0x20..0x7f).contains(&b) {
                        // A TAG block is printable ASCII: binary is not one.
                        self.in_tag = false;
                    }
                    if !(0x20..0x7f).contains(&b) && ends_with_checksum(&self.buf) {
                        self.emit(out, false);
                    }
                }
            }
            self.buf.push(b);
            if self.buf.len() > max_line_length {
                self.buf.truncate(max_line_length);
                out.push(FramedLine {
                    bytes: std::mem::take(&mut self.buf),
                    early: Some(Reason::TooLong),
                    cut_by_next: false,
                });
                self.discarding = true;
                self.in_tag = false;
                self.in_comment = false;
            }
        }
    }

    /// Ends the current line as if CR/LF had arrived (end of a datagram).
    pub fn finish(&mut self, out: &mut Vec<FramedLine>) {
        if self.discarding {
            self.discarding = false;
            self.buf.clear();
        } else {
            self.emit(out, false);
        }
        self.in_tag = false;
    }

    /// True when the buffer holds exactly one closed TAG block (`\...\`), i.e.
    /// a `$`/`!` now is the sentence that block belongs to.
    fn tag_block_just_closed(&self) -> bool {
        self.buf.len() >= 2 && self.buf[0] == b'\\' && self.buf[self.buf.len() - 1] == b'\\' && !self.in_tag
    }
}

/// The IEC 61162-450 header of a datagram.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum DatagramHeader<'a> {
    /// No header: the datagram is plain lines (common NMEA-over-UDP).
    None,
    /// `UdPbC\0`: sentences with TAG blocks.
    UdPbC,
    /// Another 61162-450 header (`RaUdP`, `RrUdP`, `NkPgN`, ...): binary.
    Other(&'a str),
}

/// Splits a datagram into its header and body.
pub(crate) fn datagram_header(bytes: &[u8]) -> (DatagramHeader<'_>, &[u8]) {
    if bytes.len() >= 6 && bytes[5] == 0 && bytes[..5].iter().all(u8::is_ascii_alphabetic) {
        let tag = std::str::from_utf8(&bytes[..5]).unwrap_or("");
        if tag == "UdPbC" { (DatagramHeader::UdPbC, &bytes[6..]) } else { (DatagramHeader::Other(tag), &bytes[6..]) }
    } else {
        (DatagramHeader::None, bytes)
    }
}

/// An IEC 61162-450 TAG block, checksum verified.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct TagBlock {
    /// `s:` source identification (e.g. `GP0001`).
    pub source: Option<String>,
    /// `d:` destination identification.
    pub destination: Option<String>,
    /// `c:` UNIX time \[s\] (values above 1e11 are taken as milliseconds, as some
    /// AIS networks send them, and converted), as nanoseconds since the epoch.
    pub unix_time_ns: Option<i64>,
    /// `n:` line count.
    pub line_count: Option<u32>,
    /// `r:` relative time.
    pub relative_time: Option<u32>,
    /// `g:` sentence-grouping: (sentence number, sentences in group, group id).
    pub group: Option<(u32, u32, u32)>,
    /// `t:` free text.
    pub text: Option<String>,
}

/// Parses the content of a TAG block (between the `\` delimiters), verifying
/// its `*hh` checksum, which this bridge requires.
pub(crate) fn parse_tag_block(content: &str) -> Result<TagBlock, Reason> {
    let (body, cs) = content.rsplit_once('*').ok_or(Reason::BadTagBlock)?;
    if cs.len() != 2 || !cs.bytes().all(|c| c.is_ascii_hexdigit()) {
        return Err(Reason::BadTagBlock);
    }
    let want = u8::from_str_radix(cs, 16).map_err(|_| Reason::BadTagBlock)?;
    if body.bytes().fold(0u8, |a, b| a ^ b) != want {
        return Err(Reason::BadTagBlock);
    }
    let mut tag = TagBlock::default();
    if body.is_empty() {
        return Err(Reason::BadTagBlock);
    }
    for item in body.split(',') {
        let (k, v) = item.split_once(':').ok_or(Reason::BadTagBlock)?;
        let uint = |v: &str| crate::fields::parse_uint(v).ok_or(Reason::BadTagBlock);
        match k {
            "s" => tag.source = Some(v.to_owned()),
            "d" => tag.destination = Some(v.to_owned()),
            "t" => tag.text = Some(v.to_owned()),
            "n" => tag.line_count = Some(uint(v)?),
            "r" => tag.relative_time = Some(uint(v)?),
            "c" => {
                if v.is_empty() || v.len() > 16 || !v.bytes().all(|c| c.is_ascii_digit()) {
                    return Err(Reason::BadTagBlock);
                }
                let n: i64 = v.parse().map_err(|_| Reason::BadTagBlock)?;
                tag.unix_time_ns = Some(if n > 100_000_000_000 {
                    n.saturating_mul(1_000_000)
                } else {
                    n.saturating_mul(1_000_000_000)
                });
            }
            "g" => {
                let mut parts = v.split('-');
                let (a, b, c) = (parts.next(), parts.next(), parts.next());
                match (a, b, c, parts.next()) {
                    (Some(a), Some(b), Some(c), None) => tag.group = Some((uint(a)?, uint(b)?, uint(c)?)),
                    _ => return Err(Reason::BadTagBlock),
                }
            }
            // Other keys (ORBCOMM's `T:`, `q:`, ...) are allowed and ignored.
            _ => {}
        }
    }
    Ok(tag)
}

/// A line split into its parts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct SplitLine<'a> {
    pub tag: Option<TagBlock>,
    /// From `$`/`!` up to (excluding) `*`.
    pub body: &'a str,
    /// The sentence with its checksum, without TAG block and receiver metadata.
    pub sentence: &'a str,
    pub has_checksum: bool,
}

/// Splits and checks a line (already known to be printable ASCII).
///
/// `checksum_required` is the policy for `$` sentences; TAG-block lines and
/// `!` lines always need a checksum (`from_udpbc` lines too).
pub(crate) fn split_line(
    line: &str,
    cut_by_next: bool,
    checksum_required: bool,
    from_udpbc: bool,
    max_sentence_length: usize,
) -> Result<SplitLine<'_>, Reason> {
    let (tag, rest) = if let Some(after) = line.strip_prefix('\\') {
        let (content, rest) =
            after.split_once('\\').ok_or(if cut_by_next { Reason::Truncated } else { Reason::BadTagBlock })?;
        (Some(parse_tag_block(content)?), rest)
    } else {
        (None, line)
    };
    let rest = rest.trim_end_matches([' ', '\t']);
    let Some(first) = rest.bytes().next() else {
        return Err(Reason::Truncated);
    };
    if first != b'$' && first != b'!' {
        return Err(Reason::NotNmea);
    }
    let ais = first == b'!';
    let (body, sentence, has_checksum) = match rest.find('*') {
        Some(star) => {
            let after = &rest[star + 1..];
            if after.len() < 2 {
                return Err(Reason::Truncated);
            }
            let cs = &after[..2];
            if !cs.bytes().all(|c| c.is_ascii_hexdigit()) {
                return Err(Reason::BadChecksum);
            }
            let trailing = &after[2..];
            if !(trailing.is_empty() || ais && trailing.starts_with(',')) {
                return Err(Reason::TrailingData);
            }
            let body = &rest[..star];
            let want = u8::from_str_radix(cs, 16).map_err(|_| Reason::BadChecksum)?;
            if body.bytes().skip(1).fold(0u8, |a, b| a ^ b) != want {
                return Err(Reason::BadChecksum);
            }
            (body, &rest[..star + 3], true)
        }
        None => {
            if cut_by_next {
                return Err(Reason::Truncated);
            }
            if ais || tag.is_some() || from_udpbc || checksum_required {
                return Err(Reason::MissingChecksum);
            }
            (rest, rest, false)
        }
    };
    if !ais && sentence.len() > max_sentence_length {
        return Err(Reason::TooLong);
    }
    Ok(SplitLine { tag, body, sentence, has_checksum })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame_all(chunks: &[&[u8]], max: usize) -> Vec<(String, Option<Reason>, bool)> {
        let mut f = LineFramer::default();
        let mut out = Vec::new();
        for c in chunks {
            f.push(c, max, &mut out);
        }
        out.into_iter().map(|l| (String::from_utf8_lossy(&l.bytes).into_owned(), l.early, l.cut_by_next)).collect()
    }

    #[test]
    fn crlf_split_across_chunks() {
        let got = frame_all(&[b"$GPHDT,1.0,T*3", b"4\r", b"\n\r\n$GPHDT,2", b".0,T*37\n"], 256);
        assert_eq!(got, vec![("$GPHDT,1.0,T*34".into(), None, false), ("$GPHDT,2.0,T*37".into(), None, false)]);
    }

    #[test]
    fn glued_and_resync() {
        let got = frame_all(&[b"$GPHDT,1.0,T*34$GPHDT,2.0,T*37\r\n$GPGGA,12$GPHDT,2.0,T*37\n"], 256);
        assert_eq!(got.len(), 4);
        assert_eq!(got[0], ("$GPHDT,1.0,T*34".into(), None, true));
        assert_eq!(got[2], ("$GPGGA,12".into(), None, true));
        assert_eq!(got[3].0, "$GPHDT,2.0,T*37");
    }

    #[test]
    fn tag_block_keeps_its_sentence() {
        let got = frame_all(&[b"\\s:GP01*5F\\$GPHDT,1.0,T*34\r\n\\s:a*00\\!AIVDM,1\n"], 256);
        assert_eq!(got[0].0, "\\s:GP01*5F\\$GPHDT,1.0,T*34");
        assert_eq!(got[1].0, "\\s:a*00\\!AIVDM,1");
    }

    #[test]
    fn too_long_discards_to_next_line() {
        let long = vec![b'A'; 300];
        let got = frame_all(&[b"$GPTXT,", &long, b"\r\n$GPHDT,1.0,T*34\n"], 100);
        assert_eq!(got.len(), 2);
        assert_eq!(got[0].1, Some(Reason::TooLong));
        assert_eq!(got[0].0.len(), 100);
        assert_eq!(got[1].0, "$GPHDT,1.0,T*34");
    }

    #[test]
    fn binary_after_checksum_ends_line() {
        let got = frame_all(&[b"$GPHDT,1.0,T*34\xb5\x62\x01\x07$GPHDT,2.0,T*37\n"], 256);
        assert_eq!(got[0].0, "$GPHDT,1.0,T*34");
        assert!(got[1].0.starts_with('\u{fffd}'));
        assert_eq!(got[2].0, "$GPHDT,2.0,T*37");
    }

    #[test]
    fn tag_parse() {
        let t = parse_tag_block("g:1-2-1604,s:rORBCOMM008,c:1418169601,T:2014-12-10 00.00.01*37").unwrap();
        assert_eq!(t.group, Some((1, 2, 1604)));
        assert_eq!(t.source.as_deref(), Some("rORBCOMM008"));
        assert_eq!(t.unix_time_ns, Some(1_418_169_601_000_000_000));
        assert_eq!(parse_tag_block("s:GP01*00"), Err(Reason::BadTagBlock));
        assert_eq!(parse_tag_block("s:GP01"), Err(Reason::BadTagBlock));
    }

    #[test]
    fn split_rules() {
        let ok = split_line("$GPHDT,1.0,T*34", false, true, false, 102).unwrap();
        assert_eq!(ok.body, "$GPHDT,1.0,T");
        assert_eq!(split_line("$HEHDT,4.0,T*2b", false, true, false, 102).unwrap().sentence, "$HEHDT,4.0,T*2b");
        assert_eq!(split_line("$GPHDT,1.0,T", false, true, false, 102), Err(Reason::MissingChecksum));
        assert!(split_line("$GPHDT,1.0,T", false, false, false, 102).is_ok());
        assert_eq!(split_line("$GPHDT,1.0,T", false, false, true, 102), Err(Reason::MissingChecksum));
        assert_eq!(split_line("$GPHDT,1.0,T*", false, true, false, 102), Err(Reason::Truncated));
        assert_eq!(split_line("$GPHDT,1.0,T*0", false, true, false, 102), Err(Reason::Truncated));
        assert_eq!(split_line("$GPHDT,1.0,T*35", false, true, false, 102), Err(Reason::BadChecksum));
        assert_eq!(split_line("$GPHDT,1.0,T*34,x", false, true, false, 102), Err(Reason::TrailingData));
        let ais = split_line(
            "!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4A,d-122,S1458,r003669945,1218065242",
            false,
            true,
            false,
            102,
        )
        .unwrap();
        assert_eq!(ais.sentence, "!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4A");
        assert_eq!(split_line("GPHDT,1.0,T*34", false, true, false, 102), Err(Reason::NotNmea));
    }
}
