# Heading order of the track controller for a ship with its own heading
# autopilot (control/heading_order), published every control period.

# stamp: when the order was computed. frame_id: empty.
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

# Mode the order comes from (ControlStatus.MODE_*).
uint8 mode

# False in the stop and manual modes and whenever the controller has no valid
# heading: then the autopilot must not act on heading_rad.
bool valid

# Heading to steer [rad], true, clockwise from north, [0, 2*pi).
float64 heading_rad

# Rate of turn the autopilot is to turn at [rad/s], positive to starboard: the
# planned rate on a turn arc, the slew rate while a heading change is under
# way, 0 when steady.
float64 rate_of_turn_radps

# Largest rudder angle the autopilot may use for this order [rad], > 0.
float64 rudder_limit_rad
