# Every alert of the deviation alarm with its BAM state (alarms/state,
# reliable, transient local: a shore post that joins late sees the list).
# Published whenever a state or priority changes.

# stamp: time of the last change of the list, never of sending (re-sent unchanged every republish_period_s with this stamp, as VesselHeartbeat.alerts_stamp declares it). frame_id: empty.
std_msgs/Header header

# The plan the alerts were checked against (empty / 0 when none is in force).
string plan_id
uint32 plan_revision

# All alerts known to the alarm, normal ones included.
Alert[] alerts
