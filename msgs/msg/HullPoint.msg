# A named characteristic point of the hull (bow, stern, pivot point, ...)
# reduced from the GNSS antenna like the CG.

# Name of the point as configured (cg_reducer parameter hull_points), e.g. "bow".
string name

# Position of the point relative to the CG in the body frame [m]:
# x forward, y to starboard, z down.
float64[3] offset_body_m

# Geodetic position, WGS 84: latitude / longitude [rad] (positive north / east),
# height above the ellipsoid [m].
float64 latitude_rad
float64 longitude_rad
float64 altitude_m
