# Rudder order of the track controller for a ship without her own autopilot
# (control/rudder_order), published every control period. Already limited in
# angle and in rate; always a finite number.

# stamp: when the order was computed. frame_id: empty.
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

# Mode the order comes from (ControlStatus.MODE_*).
uint8 mode

# Rudder angle to put [rad], positive to starboard (the bow turns to
# starboard), as sensors/rudder.
float64 rudder_rad

# Limits the order was kept within: angle [rad] and rate [rad/s].
float64 rudder_limit_rad
float64 rudder_rate_limit_radps
