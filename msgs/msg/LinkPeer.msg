# One shore post as the vessel sees it. Part of vessel/heartbeat (VesselHeartbeat).

# The post's id.
string post_id

# Its last heartbeat: ShoreHeartbeat.seq and header.stamp, and how long ago
# the vessel received it [s] (on the vessel's clock).
uint32 last_seq
builtin_interfaces/Time last_stamp
float64 age_s

# Echo for the post's own round trip: the post's last heartbeat (seq and
# stamp, as above) held echo_hold_s on the vessel before this heartbeat was
# sent.
float64 echo_hold_s

# True while heartbeats come within the vessel's link timeout.
bool alive

# The post's last heartbeat said it is resynchronised with this vessel's state.
bool synchronised

# Round trip [s] measured from the post's echo of the vessel's heartbeats
# (NaN until measured), and the fraction of the post's heartbeats lost over
# the last minute (0..1).
float64 round_trip_s
float64 loss_ratio
