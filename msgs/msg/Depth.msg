# Water depth from the echo sounder (DPT, DBT). Published on sensors/depth.

# stamp: receive time of the sentence on the vessel computer.
# frame_id: the transducer frame (parameter depth.frame_id).
std_msgs/Header header

# Per-topic counter, starting at 0; a gap means a message was lost.
uint32 seq

# Depth below the transducer [m], >= 0.
float64 below_transducer_m

# Depth below the surface and below the keel [m]. From the DPT offset when the
# sounder sends one (positive offset: transducer to waterline; negative:
# transducer to keel), else from the parameters depth.transducer_depth_m and
# vessel.draught_m. A value is valid only when it could be computed.
float64 below_surface_m
bool below_surface_valid
float64 below_keel_m
bool below_keel_valid

# Which sentence this sample was decoded from.
uint8 SOURCE_DPT = 0
uint8 SOURCE_DBT = 1
uint8 source_sentence
