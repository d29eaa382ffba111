# A shore post's heartbeat to one vessel (shore/heartbeat, best effort): sent
# every heartbeat period while the post runs. The vessel measures from it the
# link's round trip and loss, and learns whether the post is resynchronised.

# stamp: when the post sent it, on the post's clock. frame_id: empty.
std_msgs/Header header

# The post's id (the same id as in its commands).
string post_id

# Per-post counter, +1 per heartbeat from 1; a gap is a lost heartbeat, a
# step back a restarted post.
uint32 seq

# The newest vessel heartbeat the post has received (VesselHeartbeat.seq and
# header.stamp; 0 / zero time when none yet), and how long the post held it
# before sending this [s]: the vessel's round trip is its own clock now
# minus echo_stamp minus echo_hold_s, with no need for synchronised clocks.
uint32 echo_seq
builtin_interfaces/Time echo_stamp
float64 echo_hold_s

# True when the post holds the vessel's present state: the plan revision, the
# alert list and the controller status the vessel's last heartbeat declared,
# received after the link last came back. A vessel refuses commands from a
# post that is not resynchronised.
bool synchronised

# What the post holds: plan id and revision, and AlertList.header.stamp of
# its alert list (zero time when none).
string plan_id
uint32 plan_revision
builtin_interfaces/Time alerts_stamp

# The link as the post measures it from the vessel heartbeats: round trip [s]
# (NaN until measured) and the fraction of vessel heartbeats lost over the
# last minute (0..1).
float64 round_trip_s
float64 loss_ratio
