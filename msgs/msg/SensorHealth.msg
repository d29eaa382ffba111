# Freshness of every input and every sensor stream of the sensor bridge, so that
# downstream nodes can tell a silent sensor from a quiet one.
# Published on sensors/health (reliable, transient local) once a second.

# stamp: time of the report. frame_id: empty.
std_msgs/Header header

# One entry per input (--input / parameter inputs), in the order given.
SensorStream[] inputs
# One entry per published sensor topic (sensors/gnss/fix, sensors/heading, ...).
SensorStream[] streams
