# True heading of the ship's centre line and its rate of turn
# (from HDT, THS, HDG or HDM, with ROT). Published on sensors/heading.

# stamp: receive time of the heading sentence on the vessel computer.
# frame_id: "base_link" of the vessel (the heading is of the hull, not of a sensor).
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

# True heading [rad], clockwise from true north, in [0, 2*pi). Gyro error (for
# true-referenced sources) or deviation and magnetic variation (for magnetic
# sources) already applied, once, here.
float64 heading_rad

# The heading as the sensor reported it, before any correction [rad], clockwise
# from the reference below, in [0, 2*pi).
float64 raw_heading_rad

# correction_rad = heading_rad - raw_heading_rad, wrapped into (-pi, pi] [rad].
float64 correction_rad

uint8 REFERENCE_TRUE = 0       # HDT, THS: gyro or GNSS compass
uint8 REFERENCE_MAGNETIC = 1   # HDG, HDM: magnetic compass
uint8 reference

# Which sentence this sample was decoded from.
uint8 SOURCE_HDT = 0
uint8 SOURCE_THS = 1
uint8 SOURCE_HDG = 2
uint8 SOURCE_HDM = 3
uint8 source_sentence

# Rate of turn [rad/s] about the vertical, positive when the bow turns to
# starboard (heading increasing). From ROT when one arrived within the
# configured age, else 0 with rate_of_turn_valid = false.
float64 rate_of_turn_radps
bool rate_of_turn_valid
