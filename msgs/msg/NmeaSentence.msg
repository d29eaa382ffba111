# One raw NMEA 0183 / IEC 61162-1 line exactly as received, so that a bag keeps
# the original bytes and every decoded value can be traced back to them.
# Published on sensors/nmea for every line that was framed (accepted or not).

# stamp: receive time on the vessel computer (not the sensor's own time).
# frame_id: empty (a raw line has no geometric frame).
std_msgs/Header header

# Input the line arrived on, as given on the command line
# (e.g. "udp://0.0.0.0:10110", "file:/data/ship.nmea", "serial:/dev/ttyUSB0").
string source

# Per-source counter of framed lines, starting at 0; a gap means lines were lost.
uint32 seq

# The line without its CR/LF, including any IEC 61162-450 TAG block ("\s:GP01*hh\")
# but without the "UdPbC" datagram header.
string sentence

# What the bridge made of it.
uint8 DISPOSITION_DECODED = 0      # parsed and published as a typed message
uint8 DISPOSITION_IGNORED = 1      # well-formed but not a sentence this bridge publishes
uint8 DISPOSITION_REJECTED = 2     # bad checksum, bad field, impossible value, ...
uint8 DISPOSITION_PENDING = 3      # AIS fragment waiting for the rest of its message
uint8 disposition

# Empty when decoded; otherwise the reason (same words as the /diagnostics counters).
string reason
