# An alert condition raised or cleared by a monitor other than the deviation
# alarm (alarms/conditions, reliable): vessel-link's link loss, the safety
# monitors. The deviation alarm, which keeps the alert list, gives it BAM
# states and acknowledgement like its own alerts. A source sends every
# condition when it changes and its active ones again every few seconds.

# stamp: when the condition was evaluated, on the source's clock. frame_id: empty.
std_msgs/Header header

# The node that raised it (logged; shown nowhere else).
string source

# Unique, stable id of the condition (as Alert.id): "link_lost", ...
string id

# Alert.KIND_* of the condition, and the priority it is raised with
# (Alert.PRIORITY_*).
uint8 kind
uint8 priority

# True while the condition holds; false clears it.
bool active

# For people, in human units.
string text

# Measured value and its limit, SI (seconds for LINK_LOST and LOST_TARGET,
# metres for DANGEROUS_TARGET: the CPA and D_min); 0 where the kind has none.
float64 value
float64 limit
