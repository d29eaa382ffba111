# One AIS target of the traffic picture (TrafficPicture.targets, from the
# traffic monitor): dead-reckoned from its last position report to the
# picture's stamp, relative to the own ship, its closest point of approach,
# and for a dangerous target the avoidance proposals. The proposals are
# advice for the operator: nothing on the vessel steers by them.
# A field whose *_valid flag is false carries 0 and must not be used.

# Maritime Mobile Service Identity of the target (9 digits).
uint32 mmsi

# Static and voyage data (ITU-R M.1371 types 5, 19, 24), "" / 0 until it has
# come: name, call sign, ship and cargo type (0 = not available), and length
# and beam from the distances of the AIS reference point [m] (0 = not given).
string name
string call_sign
uint8 ship_type
float64 length_m
float64 beam_m

uint8 CLASS_A = 0   # position reports of types 1-3
uint8 CLASS_B = 1   # position reports of types 18, 19
# AIS equipment class, from its position reports.
uint8 ais_class

# Navigational status of class A (ITU-R M.1371 messages 1-3: 0 under way using
# engine, 1 at anchor, 5 moored, ...); 15 = not defined (always for class B).
uint8 navigation_status

# Position dead-reckoned to the picture's stamp: latitude / longitude [rad],
# WGS 84, positive north / east.
float64 latitude_rad
float64 longitude_rad

# Course [rad] (true, clockwise from north at the target, [0, 2*pi)) and speed
# [m/s] over ground the target is dead-reckoned and its CPA computed with,
# and where the course comes from.
uint8 COURSE_OVER_GROUND = 0   # its reported COG
uint8 COURSE_HEADING = 1       # COG not available: its heading (its drift ignored)
uint8 COURSE_STATIONARY = 2    # COG not available at 0.5 kn or less: taken as not moving
float64 course_rad
float64 speed_mps
uint8 course_source

# True heading [rad], clockwise from north, [0, 2*pi); heading_valid false:
# not reported.
bool heading_valid
float64 heading_rad

# Since its last position report [s], on the vessel's clock.
float64 age_s

# Lost: no position report for as long as its class and status allow (the
# ITU-R M.1371 reporting interval; IEC 62388); still dead-reckoned.
bool lost

# The lost-target warning (alert lost_target/<mmsi>) is active: lost, and
# within the lost-target filter (range and speed).
bool lost_warning

# Relative to the own ship; relative_valid false while
# TrafficPicture.own_valid is: range [m] and true bearing [rad] (clockwise
# from north, [0, 2*pi)) from the own ship's CG to the target's AIS antenna,
# and the relative course [rad] (true, [0, 2*pi)) and speed [m/s]: the
# target's velocity minus the own ship's.
bool relative_valid
float64 range_m
float64 bearing_rad
float64 relative_course_rad
float64 relative_speed_mps

# Closest point of approach standing on (both ships straight on): the CPA
# distance [m] and its time from the stamp [s], negative once passed (the
# range opening). cpa_valid false: relative_valid false, or no relative
# motion (TCPA undefined: cpa_m is then the present range and tcpa_s 0).
bool cpa_valid
float64 cpa_m
float64 tcpa_s

# The dangerous-target alarm (alert cpa/<mmsi>) is active: the CPA below
# D_min within T_min, held by the hysteresis of TrafficPicture.
bool dangerous

# The avoidance proposals (seed 001: a choice of manoeuvre), given only for a
# dangerous target (advice_valid): each the smallest that opens its CPA to
# goal_m [m] (D_min plus the monitor's margin), starting now from the own
# ship's course and speed over ground, the target holding its course and
# speed. manoeuvre_needed false: standing on already passes at goal_m or
# more (the alarm held by its hysteresis), no option is given. The turns are
# seed 003's two-phase turn of the own ship's turning model with the rudder
# turn_rudder_rad [rad] (unsigned).
bool advice_valid
bool manoeuvre_needed
float64 goal_m
float64 turn_rudder_rad

# The smallest course alteration to starboard: the alteration [rad]
# (positive, to starboard), the course to steer after it [rad] (true,
# clockwise from north, [0, 2*pi)), the duration of the turn from rudder over
# to steady [s], the CPA it gives [m] and its time from the stamp [s], and
# the other targets (MMSI) it would bring within D_min inside T_min.
# starboard_valid false: none up to the largest alteration searched opens the
# CPA, or the own ship is too slow to steer.
bool starboard_valid
float64 starboard_alteration_rad
float64 starboard_course_rad
float64 starboard_turn_time_s
float64 starboard_cpa_m
float64 starboard_tcpa_s
uint32[] starboard_conflicts

# The smallest course alteration to port, as to starboard, with the
# alteration [rad] negative (to port).
bool port_valid
float64 port_alteration_rad
float64 port_course_rad
float64 port_turn_time_s
float64 port_cpa_m
float64 port_tcpa_s
uint32[] port_conflicts

# The smallest speed reduction, the course held: the speed to order [m/s]
# (0: stop), the time constant of the first-order speed change it assumes
# [s], the CPA it gives [m] and its time from the stamp [s], and the other
# targets (MMSI) it would bring within D_min inside T_min.
# reduced_speed_valid false: not even stopping opens the CPA.
bool reduced_speed_valid
float64 reduced_speed_mps
float64 reduced_speed_time_constant_s
float64 reduced_speed_cpa_m
float64 reduced_speed_tcpa_s
uint32[] reduced_speed_conflicts
