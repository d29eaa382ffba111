# The vessel's heartbeat to its shore posts (vessel/heartbeat, best effort),
# from vessel-link every heartbeat period: who holds command, the state of the
# link to every post, the minimal risk condition, and the state a post must
# hold (plan revision, alert list, controller status) before it may command.

# stamp: when the vessel sent it, on the vessel's clock. frame_id: empty.
std_msgs/Header header

# Counter, +1 per heartbeat from 1.
uint32 seq

# The post that holds command (empty: none). Only its commands are obeyed.
string command_holder

# A handover offered by the holder and not yet accepted: the post it is
# offered to (empty: none).
string handover_to

# The link to the holder: UP while its heartbeats come within link_timeout_s;
# LOST after that (or when no post holds command while the ship is steered).
uint8 LINK_UP = 0
uint8 LINK_LOST = 1
uint8 link_state

# The minimal risk condition the vessel enters when the link is lost, and
# whether it is in it now. It stays in force after the link returns until the
# holder commands again.
uint8 MRC_CONTINUE_TO_WAYPOINT = 0   # continue the plan to the next waypoint, then hold its course
uint8 MRC_HEADING_HOLD = 1           # hold the present heading
uint8 MRC_STOP = 2                   # stop steering: rudder amidships
uint8 minimal_risk_condition
bool minimal_risk_active

# Why the vessel is in its minimal risk condition, and what it did; empty when not.
string minimal_risk_text

# The state a post must hold to be resynchronised: plan in force (empty / 0:
# none), AlertList.header.stamp of the newest alert list, and the controller's
# mode (ControlStatus.MODE_*) and ControlStatus.seq.
string plan_id
uint32 plan_revision
builtin_interfaces/Time alerts_stamp
uint8 mode
uint32 status_seq

# Every post heard from since the vessel started.
LinkPeer[] peers
