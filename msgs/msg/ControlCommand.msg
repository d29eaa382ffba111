# An operator's steering command from the shore post (shore/command).
# vessel-link checks it (command authority, age, sequence, resynchronisation),
# answers on vessel/command_result, and passes it on to the track controller
# on control/command; vessel-link's own minimal risk commands come there too.
# The track controller answers on control/status: the mode it is in and, when
# it refused the command, why (mode_reason).

# stamp: when the operator gave the command. frame_id: empty.
std_msgs/Header header

# Who commands: the shore post's id (logged and shown in ControlStatus.commanded_by).
string post_id

# Per-post counter of shore/command, +1 per command from 1: vessel-link
# refuses a command not above the last it accepted from the post (a replayed
# or reordered frame). On control/command, the seq the post gave.
uint32 seq

# Requested mode (the values of ControlStatus.MODE_*).
uint8 MODE_STOP = 0      # stop steering: rudder amidships, no heading order
uint8 MODE_MANUAL = 1    # manual rudder: rudder_rad below
uint8 MODE_HEADING = 2   # heading hold: heading_rad below
uint8 MODE_TRACK = 3     # track control on the plan in force (plan_id / plan_revision)
uint8 mode

# Heading hold: heading to hold [rad], true, clockwise from north; NaN = the
# heading the ship has when the command arrives.
float64 heading_rad

# Manual rudder: rudder angle to order [rad], positive to starboard (the bow
# turns to starboard), as sensors/rudder.
float64 rudder_rad

# Track control: the plan the operator approved. Empty id / revision 0 = the
# plan in force, whichever it is; otherwise a different plan in force is refused.
string plan_id
uint32 plan_revision
