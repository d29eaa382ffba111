# Set and drift of the current as an instrument reports it (VDR).
# Published on sensors/current. (The stack's own estimate is nav/drift.)

# stamp: receive time of the sentence on the vessel computer.
# frame_id: empty.
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

# Set [rad]: direction the current flows TOWARDS, clockwise from true north, [0, 2*pi).
float64 set_rad

# Drift [m/s]: speed of the current, >= 0.
float64 drift_mps
