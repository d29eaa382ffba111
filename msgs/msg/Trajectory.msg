# The plan: every point the ship's centre of gravity must pass, for this ship,
# at this draught, on this route (plan/trajectory, reliable, transient local).
# The controller and the alarm check each observation against it.

# stamp: when the plan was made. frame_id: empty.
std_msgs/Header header

# Identity of the plan; revision grows by one with every new plan.
string plan_id
uint32 revision

# Time of the plan's t = 0 (every TrajectoryPoint.time_s counts from here).
builtin_interfaces/Time start_time

# The route the plan was made from, with its waypoints.
string route_name
RouteWaypoint[] waypoints

# The trajectory matrices, in sailing order: legs and arcs alternate.
TrajectorySegment[] segments

# One record per turn, in sailing order.
TurnPlan[] turns

# Draught the ship's tables were interpolated to [m].
float64 draught_m

# Passage time [s] and route cost (methods.md section 8; dimension of a length
# [m] weighted by the legs' safety coefficients).
float64 passage_time_s
float64 cost_m
