# Speed through the water from the log (VHW, VBW), and distance run (VLW).
# Published on sensors/water_speed.

# stamp: receive time of the sentence on the vessel computer.
# frame_id: "base_link" (speeds are along the hull axes).
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

# Longitudinal speed through water [m/s], positive ahead, negative astern.
float64 longitudinal_mps

# Transverse speed through water [m/s], positive to starboard. Only a dual-axis
# log (VBW) measures it; otherwise 0 with transverse_valid = false.
float64 transverse_mps
bool transverse_valid

# Which sentence this sample was decoded from.
uint8 SOURCE_VHW = 0
uint8 SOURCE_VBW = 1
uint8 source_sentence

# Distance run through the water [m] from the latest VLW, when it is no older
# than the configured age; else 0 with distance_valid = false.
float64 total_distance_m
float64 trip_distance_m
bool distance_valid
