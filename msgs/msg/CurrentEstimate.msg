# The stack's estimate of the current (set and drift) with its uncertainty,
# the wind leeway and the drift angle (methods.md sections 3-5). Published on
# nav/drift by the drift estimator at every CG fix and once a second.

# stamp: time the estimate is valid for. frame_id: empty.
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

# False until the first update with ground and water velocity.
bool initialised

# False while the current cannot be observed (log missing or stale): the
# estimate is then held and its covariance grows; do not steer by it.
bool observable

# Current velocity [m/s], north and east components (the direction it flows TOWARDS).
float64 current_north_mps
float64 current_east_mps

# Set [rad]: direction the current flows TOWARDS, clockwise from true north,
# [0, 2*pi); drift [m/s], >= 0.
float64 set_rad
float64 drift_mps

# Covariance of (current_north_mps, current_east_mps) [m^2/s^2], row-major 2x2.
float64[4] current_covariance

# One-sigma uncertainty of the drift [m/s] and of the set [rad] (pi when the
# set is undefined, e.g. no current).
float64 drift_sigma_mps
float64 set_sigma_rad

# Leeway angle from the apparent wind (Matusevich, seed 000 eq. 1) [rad]:
# positive when the wind sets the ship to starboard of her heading.
float64 leeway_rad
bool leeway_valid

# Drift angle gamma = course over ground - heading [rad], (-pi, pi]; positive
# when the ship is set to starboard. Invalid at very low speed.
float64 drift_angle_rad
bool drift_angle_valid

# Course [rad] (true, clockwise from north) and speed [m/s] made good over ground.
float64 course_made_good_rad
float64 speed_made_good_mps
bool made_good_valid

# Ground-velocity measurements rejected by the innovation gate since start.
uint64 gnss_jumps_gated
