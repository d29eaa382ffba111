# The vessel's answer to every command it receives from shore
# (vessel/command_result, reliable): accepted and passed on, or refused and why.
# A command accepted here may still be refused by the node that obeys it (the
# track controller then says why in ControlStatus.mode_reason).

# stamp: when the vessel decided, on the vessel's clock. frame_id: empty.
std_msgs/Header header

# The post that sent the command and its seq on its topic.
string post_id
uint32 seq

# Which topic the command came on.
uint8 TOPIC_COMMAND = 0     # shore/command (ControlCommand)
uint8 TOPIC_AUTHORITY = 1   # shore/authority (CommandAuthority)
uint8 TOPIC_ALARM_ACK = 2   # shore/alarm_ack (AlarmAck)
uint8 TOPIC_ROUTE = 3       # shore/route (Route)
uint8 topic

# True when the command was accepted.
bool accepted

# Why a command was refused (not in command, stale, out of sequence, not
# resynchronised, ...), or what was done; for people.
string reason
