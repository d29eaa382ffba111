# Wind as measured by the anemometer (MWV) or computed by an instrument (MWD).
# Published on sensors/wind.

# stamp: receive time of the sentence on the vessel computer.
# frame_id: "base_link".
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

# Direction the wind blows FROM [rad], clockwise, in [0, 2*pi): relative to the
# bow for REFERENCE_APPARENT / REFERENCE_THEORETICAL, from true north for
# REFERENCE_TRUE_NORTH.
float64 direction_rad

# Wind speed [m/s], >= 0.
float64 speed_mps

uint8 REFERENCE_APPARENT = 0     # MWV 'R': relative to the moving ship
uint8 REFERENCE_THEORETICAL = 1  # MWV 'T': true speed, angle relative to the bow
uint8 REFERENCE_TRUE_NORTH = 2   # MWD: true wind, direction from true north
uint8 reference
