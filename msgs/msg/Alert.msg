# One alert of the bridge alert management model (IMO MSC.302(87) BAM) as the
# deviation alarm keeps it. Part of alarms/state (AlertList).

# Unique, stable id per condition: "deviation", "xte", "wheel_over/WP3", ...
# Acknowledge with this id on shore/alarm_ack.
string id

# What the alert is about.
uint8 KIND_DEVIATION = 0           # CG displaced from the plan point for the present time (seed 001 eq. 14-19)
uint8 KIND_CROSS_TRACK = 1         # cross-track error beyond the leg's port/starboard limit
uint8 KIND_COURSE_DIFFERENCE = 2   # course over ground differs from the planned course
uint8 KIND_TIME_LAG = 3            # ahead of or behind the plan along the track
uint8 KIND_EARLY_COURSE_CHANGE = 4 # 1 min before a wheel-over point
uint8 KIND_WHEEL_OVER = 5          # wheel-over point reached, until the end of the turn
uint8 KIND_END_OF_TRACK = 6        # 1 min before the last waypoint
uint8 KIND_POSITION_LOST = 7
uint8 KIND_HEADING_LOST = 8
uint8 KIND_LOG_LOST = 9
uint8 KIND_STALE_PLAN = 10         # no plan in force, or past its end
uint8 KIND_TRACK_CONTROL = 11      # the track controller left the commanded mode by itself (fallback)
uint8 KIND_DEAD_RECKONING = 12     # the track controller steers on dead reckoning
uint8 KIND_LINK_LOST = 13          # no heartbeat from the post in command (vessel-link): minimal risk condition
uint8 KIND_DANGEROUS_TARGET = 14   # an AIS target's CPA below D_min within T_min (traffic monitor)
uint8 KIND_LOST_TARGET = 15        # an AIS target stopped reporting (traffic monitor; IEC 62388 lost target)
uint8 KIND_SHALLOW_WATER = 16      # depth under keel below the safety depth (safety monitor)
uint8 KIND_DEPTH_TREND = 17        # depth under keel falling towards the safety depth (safety monitor)
uint8 KIND_POSITION_INTEGRITY = 18 # estimated radial position error beyond its limit (safety monitor)
uint8 KIND_POSITION_DISAGREEMENT = 19 # primary and secondary position sources disagree (safety monitor; MSC.74(69))
uint8 KIND_SWEPT_PATH = 20         # swept path's margin to the fairway edge below d_min (safety monitor)
uint8 KIND_PLAN_REFUSED = 21       # a route refused by the plan check: leaves the fairway, too near its edge, too shallow (planner)
uint8 kind

# Present priority (an escalated warning shows ALARM) and the priority the
# condition is raised with.
uint8 PRIORITY_CAUTION = 0
uint8 PRIORITY_WARNING = 1
uint8 PRIORITY_ALARM = 2
uint8 priority
uint8 base_priority

# BAM state.
uint8 STATE_ACTIVE_UNACKNOWLEDGED = 0
uint8 STATE_ACTIVE_SILENCED = 1
uint8 STATE_ACTIVE_ACKNOWLEDGED = 2
uint8 STATE_RECTIFIED_UNACKNOWLEDGED = 3
uint8 STATE_NORMAL = 4
uint8 state

# True when an unacknowledged warning was escalated to an alarm.
bool escalated

# For people, in human units (metres, degrees, minutes).
string text

# Measured value and its limit, SI: metres for DEVIATION and CROSS_TRACK,
# radians for COURSE_DIFFERENCE, seconds for TIME_LAG, the lead times and the
# sensor ages; 0 where the kind has no value.
float64 value
float64 limit

# When the alert last became active, and when its state or priority last changed.
builtin_interfaces/Time raised_at
builtin_interfaces/Time changed_at

# Who acknowledged it (shore post id); empty until acknowledged.
string acknowledged_by
