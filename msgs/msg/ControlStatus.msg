# State of the track controller (control/status, reliable, transient local):
# once a second and at every change of mode, for the shore post.

# stamp: when the state was reported. frame_id: empty.
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

uint8 MODE_STOP = 0      # steering stopped: rudder amidships, no heading order
uint8 MODE_MANUAL = 1    # manual rudder from shore
uint8 MODE_HEADING = 2   # heading hold
uint8 MODE_TRACK = 3     # track control on the plan
# Mode the controller is in.
uint8 mode

# Why the controller is in this mode when it is not the one last commanded, or
# why it refused the last command; empty when it does what it was told.
string mode_reason

# Post that gave the last accepted command.
string commanded_by

# Where the position came from.
uint8 POSITION_NONE = 0            # no usable position
uint8 POSITION_GNSS = 1            # nav/cg, fresh
uint8 POSITION_DEAD_RECKONING = 2  # heading + log + last current since the last fix
uint8 position_source

# Time on dead reckoning since the last valid fix [s]; 0 with GNSS.
float64 dead_reckoning_s

# False while the heading is stale or invalid (the rudder is then held).
bool heading_valid

# Plan followed (empty / 0 outside track mode and with no plan).
string plan_id
uint32 plan_revision

# Where on the plan the CG is (valid with track_valid): segment of
# Trajectory.segments and its kind (TrajectorySegment.KIND_*), the index of the
# trajectory point last passed in that segment, and the route waypoint.
bool track_valid
uint32 segment_index
uint8 segment_kind
uint32 point_index
uint32 waypoint_index

# Cross-track error of the CG [m]: positive to STARBOARD of the planned track
# (the one function usv_navmath::track::cross_track, as alarms/deviation).
float64 xte_m

# Distance along the plan from its first point to the point abeam the CG [m].
float64 along_track_m

# Plan time abeam the CG minus plan time now [s]: positive = ahead of the plan.
float64 time_ahead_s

# Distance along the plan [m] and time [s] to the next wheel-over point; both
# negative when there is none ahead.
float64 distance_to_wheel_over_m
float64 time_to_wheel_over_s

# Planned course of the track abeam [rad], true, clockwise from north.
float64 track_course_rad

# Parts of the heading order [rad] (heading = track course + sum): the
# feed-forward drift correction from nav/drift (minus current and leeway
# angle), the seed 001 drift-angle correction measured over the last
# observation interval, the cross-track correction, and the integral of the
# cross-track error. Positive = to starboard of the track course.
float64 feed_forward_rad
float64 drift_correction_rad
float64 cross_track_correction_rad
float64 integral_rad

# Drift angle gamma measured over the last observation interval [rad]:
# course made good minus mean heading, positive when set to starboard.
float64 drift_angle_rad

# The orders in force: heading [rad] (valid with heading_order_valid) and rudder [rad, + starboard].
float64 heading_order_rad
bool heading_order_valid
float64 rudder_order_rad
