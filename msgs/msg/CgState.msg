# Position and motion of the ship's centre of gravity (CG), reduced from the GNSS
# antenna with the measured heading (methods.md section 1). Published on nav/cg
# for every accepted antenna fix. Planning, control and alarms work on this point.

# stamp: time of the antenna fix this state was computed from.
# frame_id: "cg".
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

# Geodetic position of the CG, WGS 84: latitude / longitude [rad]
# (positive north / east), height above the ellipsoid [m].
float64 latitude_rad
float64 longitude_rad
float64 altitude_m

# Position covariance of the CG [m^2], ENU tangent plane at the CG, row-major
# (as sensor_msgs/NavSatFix), including the lever-arm effect of heading error.
float64[9] position_covariance
uint8 position_covariance_type   # sensor_msgs/NavSatFix COVARIANCE_TYPE_*

# Fix status of the antenna fix (sensor_msgs/NavSatStatus STATUS_*).
int8 fix_status

# True heading [rad], clockwise from true north, [0, 2*pi): the heading used for
# the reduction, interpolated to the fix time.
float64 heading_rad

# |fix time - time of the nearest heading sample| [s]; never above the
# configured limit (a fix without a fresh heading is not reduced).
float64 heading_age_s

# Rate of turn [rad/s], positive to starboard.
float64 rate_of_turn_radps
bool rate_of_turn_valid

# Velocity over ground of the CG (antenna velocity minus the lever arm's
# rotation): course [rad] true, clockwise from north, [0, 2*pi); speed [m/s].
float64 course_over_ground_rad
float64 speed_over_ground_mps
bool velocity_valid

# Drift angle gamma = course over ground - heading [rad], wrapped into (-pi, pi];
# positive when the ship is set to starboard of her heading. Valid with velocity_valid.
float64 drift_angle_rad

# Other hull points, in the order of the cg_reducer parameter hull_points.
HullPoint[] hull_points
