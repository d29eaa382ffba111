# A shore post asks for, releases or hands over command of a vessel
# (shore/authority). vessel-link answers on vessel/command_result and shows
# the holder in vessel/heartbeat. Only one post holds command at a time.

# stamp: when the operator acted, on the post's clock. frame_id: empty.
std_msgs/Header header

# The post that acts.
string post_id

# Per-post counter of shore/authority, +1 per message from 1; the vessel
# refuses one not above the last it accepted from this post (a replayed or
# reordered frame).
uint32 seq

uint8 ACTION_TAKE = 0       # take command: granted when no post holds it, or the holder's link is lost
uint8 ACTION_RELEASE = 1    # the holder gives command up (no post holds it after)
uint8 ACTION_HAND_OVER = 2  # the holder offers command to to_post_id, which must accept
uint8 ACTION_ACCEPT = 3     # the post a handover was offered to accepts it
uint8 action

# HAND_OVER: the post command is offered to; empty otherwise.
string to_post_id
