# A route to plan: the waypoint table sent from shore (plan/route) or loaded
# by the planner from a file. Published reliable, transient local.

# stamp: when the route was sent. frame_id: empty.
std_msgs/Header header

# Route name (RTZ routeName, or the file name of a CSV table).
string route_name

# Where the route came from: a file path, or the shore post that sent it.
string source

# From shore: per-post counter of shore/route, +1 per route from 1 (see
# ControlCommand.seq); 0 for a route loaded from a file.
uint32 seq

# At least two waypoints, in sailing order.
RouteWaypoint[] waypoints
