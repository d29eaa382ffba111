# The traffic monitor's picture (traffic/targets, reliable, transient local:
# a shore post that joins late gets the last one), once per evaluation (1 Hz):
# the AIS targets against the own ship, each with range, bearing and CPA/TCPA
# against the limits D_min / T_min (seed 004), and for a dangerous target the
# avoidance proposals (TrafficTarget). The proposals are advice for the
# operator: nothing on the vessel steers by them.

# stamp: the time of the evaluation on the vessel's clock; every position,
# age and TCPA of the targets is at or from it. frame_id: empty.
std_msgs/Header header

# Counter, +1 per picture from 1; a gap means a picture was lost.
uint32 seq

# The own ship as the CPAs take it; own_valid false while nav/cg is unknown or
# stale or neither its velocity nor the log can be used (no relative fields in
# the targets then): position dead-reckoned to the stamp, latitude /
# longitude [rad], WGS 84, positive north / east; course [rad] (true,
# clockwise from north, [0, 2*pi)) and speed [m/s] of the velocity used.
bool own_valid
float64 own_latitude_rad
float64 own_longitude_rad
float64 own_course_rad
float64 own_speed_mps

uint8 VELOCITY_NONE = 0            # own ship unknown or stale: no CPA
uint8 VELOCITY_OVER_GROUND = 1     # nav/cg course and speed over ground
uint8 VELOCITY_THROUGH_WATER = 2   # nav/cg velocity invalid: heading and the log's speed through the water (CPAs off by the current times the TCPA)
# Which velocity of the own ship the CPAs are computed with.
uint8 velocity_source

# The limits in force: a target is dangerous when its CPA is below
# cpa_limit_m [m] (D_min) at a TCPA in [0, tcpa_limit_s) [s] (T_min); a
# dangerous target stays so until its CPA reaches D_min + cpa_hysteresis_m
# [m], or its TCPA leaves [-tcpa_hysteresis_s, T_min + tcpa_hysteresis_s)
# [s].
float64 cpa_limit_m
float64 tcpa_limit_s
float64 cpa_hysteresis_m
float64 tcpa_hysteresis_s

# Targets in the monitor's table; targets[] holds fewer when the node caps the
# picture (the dangerous and lost-warning ones always, then the nearest).
uint32 tracked_count

# The targets: by range when own_valid, else by MMSI.
TrafficTarget[] targets
