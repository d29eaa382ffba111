# One decoded AIS message (!AIVDM from other ships, !AIVDO own ship), types 1-3
# (class A position), 5 (static and voyage), 18, 19 (class B position), 24
# (class B static, parts A and B). Published on sensors/ais.
# A field whose *_valid flag is false carries 0 / "" and must not be used.

# stamp: receive time of the last fragment on the vessel computer.
# frame_id: empty.
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

uint8 message_type          # ITU-R M.1371 message id (1..27)
uint32 mmsi                 # Maritime Mobile Service Identity of the sender (9 digits)
bool own_ship               # true for !AIVDO
string channel              # radio channel "A" / "B", "" when absent

# Position: latitude / longitude [rad], WGS 84, positive north / east.
bool position_valid
float64 latitude_rad
float64 longitude_rad
bool position_accuracy_high # true: DGNSS quality, < 10 m

# Speed over ground [m/s] and course over ground [rad] (true, clockwise from north).
bool speed_over_ground_valid
float64 speed_over_ground_mps
bool course_over_ground_valid
float64 course_over_ground_rad

# True heading [rad], clockwise from north.
bool heading_valid
float64 heading_rad

# Rate of turn [rad/s], positive to starboard, as decoded from the ROT indicator.
bool rate_of_turn_valid
float64 rate_of_turn_radps

# Navigational status (class A), 15 = not defined.
uint8 navigation_status

# Static and voyage data (types 5, 19, 24).
bool static_valid
string name
string call_sign
uint32 imo_number
uint8 ship_type
# Position of the AIS reference point: distances to bow, stern, port, starboard [m].
uint16 to_bow_m
uint16 to_stern_m
uint16 to_port_m
uint16 to_starboard_m
# Maximum present static draught [m].
float64 draught_m
string destination
