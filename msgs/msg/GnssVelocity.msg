# Velocity over ground of the GNSS antenna (from RMC or VTG).
# Published on sensors/gnss/velocity.

# stamp: receive time of the sentence on the vessel computer.
# frame_id: the antenna frame (parameter gnss.frame_id).
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

# Course over ground [rad], true, clockwise from true north, in [0, 2*pi).
# Meaningless at very low speed; 0 when the receiver blanks it at zero speed.
# (A receiver that blanks the course at a non-zero speed gives no vector, and
# then no GnssVelocity is published.)
float64 course_over_ground_rad

# Speed over ground [m/s], >= 0.
float64 speed_over_ground_mps

# The same vector in the local level frame [m/s]: north and east components.
float64 velocity_north_mps
float64 velocity_east_mps

# NMEA 2.3+ positioning system mode indicator, as received.
uint8 MODE_UNKNOWN = 0       # field absent (NMEA before 2.3)
uint8 MODE_AUTONOMOUS = 1    # 'A'
uint8 MODE_DIFFERENTIAL = 2  # 'D'
uint8 MODE_ESTIMATED = 3     # 'E' dead reckoning
uint8 MODE_RTK_FIXED = 4     # 'R'
uint8 MODE_RTK_FLOAT = 5     # 'F'
uint8 MODE_PRECISE = 6       # 'P'
uint8 MODE_MANUAL = 7        # 'M'
uint8 MODE_SIMULATOR = 8     # 'S'
uint8 mode
