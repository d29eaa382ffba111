# An operator's acknowledgement or silencing of one alert (shore/alarm_ack; vessel-link passes
# the holder's on to the deviation alarm on alarms/ack).

# stamp: when the operator acted. frame_id: empty.
std_msgs/Header header

# Alert.id of the alert.
string alert_id

# Who acted: the shore post's id (logged, and shown in Alert.acknowledged_by).
string by

# Per-post counter of shore/alarm_ack, +1 per message from 1 (see ControlCommand.seq).
uint32 seq

# What the operator did.
uint8 ACTION_ACKNOWLEDGE = 0
uint8 ACTION_SILENCE = 1   # silence for 30 s; the alert re-alarms if still unacknowledged
uint8 action
