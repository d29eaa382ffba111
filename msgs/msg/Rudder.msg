# Rudder angle feedback (RSA). Published on sensors/rudder.

# stamp: receive time of the sentence on the vessel computer.
# frame_id: "base_link".
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

# Rudder angle [rad] of the starboard (or single) rudder and of the port rudder.
# Positive: rudder to starboard, i.e. the bow turns to starboard (heading
# increases); negative to port. IEC 61162-1 RSA uses the same sign.
float64 starboard_rad
bool starboard_valid
float64 port_rad
bool port_valid
