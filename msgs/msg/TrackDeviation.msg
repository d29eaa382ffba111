# One CG fix checked against the plan by the deviation alarm (alarms/deviation),
# published for every fix while a plan is in force: the numbers behind the
# deviation, XTE, course-difference and lag alerts.

# stamp: fix time of the CG the record is for. frame_id: empty.
std_msgs/Header header

# Plan checked against.
string plan_id
uint32 plan_revision

# Plan time of the fix [s] from the plan's start_time.
float64 plan_time_s

# The plan point for the fix time, WGS 84 [rad], its course [rad] (true,
# clockwise from north) and speed [m/s].
float64 planned_latitude_rad
float64 planned_longitude_rad
float64 planned_course_rad
float64 planned_speed_mps

# The observed CG, WGS 84 [rad].
float64 observed_latitude_rad
float64 observed_longitude_rad

# Seed 001 eq. 14-19 on the ellipsoid: distance [m] and direction [rad, true,
# clockwise from north] from the planned point to the observed CG (rhumb line by
# meridional parts), and the allowed deviation [m].
float64 distance_m
float64 direction_rad
float64 allowed_m

# False when no plan track is near the CG: the track fields below are then 0.
bool track_valid

# Cross-track error [m], positive to STARBOARD of the planned track, and the
# port / starboard limits in force [m] (> 0).
float64 xte_m
float64 port_limit_m
float64 starboard_limit_m

# Distance along the plan from its first point to the point abeam the CG and
# to the plan point for the fix time [m].
float64 along_track_m
float64 planned_along_track_m

# Plan time abeam the CG minus plan time of the fix [s]: positive = ahead of the plan.
float64 time_ahead_s

# Course over ground minus planned course abeam [rad], (-pi, pi], positive =
# to starboard of the track; valid with course_valid.
float64 course_difference_rad
bool course_valid

# Segment of Trajectory.segments abeam the CG and the route waypoint it belongs to.
uint32 segment_index
uint32 waypoint_index
