# One planned point of the ship's centre of gravity (a row of a trajectory
# matrix, methods.md section 7).

# Position of the CG, WGS 84: latitude / longitude [rad], positive north / east.
float64 latitude_rad
float64 longitude_rad

# Planned course over ground of the CG [rad], true, clockwise from north, [0, 2*pi).
float64 course_rad

# Planned speed of the CG [m/s], >= 0.
float64 speed_mps

# Planned time of passing the point [s] from the plan's start_time.
float64 time_s

# Planned rudder angle [rad]: positive to starboard (the bow turns to
# starboard), as sensors/rudder.
float64 rudder_rad

# What the point is.
uint8 KIND_LEG = 0            # on a straight leg, every leg_spacing_m
uint8 KIND_WHEEL_OVER = 1     # rudder put over for the next turn
uint8 KIND_ARC = 2            # on a turn, every arc step of heading
uint8 KIND_END_OF_TURN = 3    # rate of turn back to zero on the new leg
uint8 KIND_BRAKING_START = 4  # start of the braking manoeuvre before the stop
uint8 KIND_STOP = 5           # the stop point
uint8 kind
