# One trajectory matrix of a plan: a straight leg or a turn arc. The plan is
# their concatenation, each segment starting where the one before ended.

uint8 KIND_LEG = 0
uint8 KIND_ARC = 1
# Straight leg or turn arc.
uint8 kind

# Index into Trajectory.waypoints of the waypoint the leg arrives at, or of
# the waypoint the turn is made at.
uint32 waypoint_index

# The rows of the matrix, in sailing order.
TrajectoryPoint[] points
