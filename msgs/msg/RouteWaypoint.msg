# One waypoint of a route, with the leg that ARRIVES at it (IEC 61174 / RTZ
# semantics: the leg belongs to the waypoint it ends at; the first waypoint's
# leg fields are unused).

# Waypoint id as in the route file (RTZ waypoint id, or the CSV id column).
string id
# Waypoint name; may be empty.
string name

# Position, WGS 84: latitude / longitude [rad], positive north / east.
float64 latitude_rad
float64 longitude_rad

# Planned speed on the leg arriving here [m/s]; 0 when the route gives none
# (the planner then uses its default speed).
float64 speed_mps

# Turn radius at this waypoint requested by the route [m]; 0 when not given
# (the planner then uses the ship's own turning model).
float64 turn_radius_m

# Allowed cross-track deviation of the leg arriving here, to port and to
# starboard of the track [m], >= 0; 0 when not given.
float64 port_xtd_m
float64 starboard_xtd_m

# Geometry of the leg arriving here.
uint8 GEOMETRY_LOXODROME = 0   # rhumb line
uint8 GEOMETRY_ORTHODROME = 1  # great circle (geodesic)
uint8 leg_geometry
