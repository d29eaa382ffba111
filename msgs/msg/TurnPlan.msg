# The planned turn at one waypoint (seed 003 two-phase turn, methods.md section 6).

# Index into Trajectory.waypoints of the waypoint the turn is made at.
uint32 waypoint_index

# Turn angle [rad]: new leg course minus old, wrapped into (-pi, pi]; positive to starboard.
float64 turn_rad

# Planned rudder [rad], positive to starboard (seed 001 eq. 8: 5, 10 or 15 degrees).
float64 rudder_rad

# Wheel-over point and end of turn of the CG, WGS 84 [rad].
float64 wheel_over_latitude_rad
float64 wheel_over_longitude_rad
float64 end_of_turn_latitude_rad
float64 end_of_turn_longitude_rad

# Duration of the rudder phase and of the counter-rudder phase [s], and their sum tau [s].
float64 dt1_s
float64 dt2_s
float64 tau_s

# Heading change in the rudder phase and in the counter-rudder phase [rad].
float64 dk1_rad
float64 dk2_rad

# Advance and transfer of the turn [m]: along the old leg and across it, from
# the wheel-over point to the end of turn.
float64 advance_m
float64 transfer_m

# Distance from the wheel-over point to the waypoint along the old leg [m].
float64 wheel_over_distance_m
