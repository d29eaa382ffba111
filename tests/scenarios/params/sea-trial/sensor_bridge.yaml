# The demo vessel's file (launch-scripts/params/default), copied so the suite does not move when the demo is retuned.
# Sensor bridge of the demo vessel. Inputs are given by launch-scripts/demo.sh
# on the command line (--input replaces `inputs`). Print every parameter with:
# sensor-bridge --print-defaults
sensor_bridge:
  ros__parameters:
    inputs: ["udp://0.0.0.0:10110"]
    heading:
      gyro_error_rad: 0.0
      rot_max_age_s: 1.0
    vessel:
      draught_m: 10.0
    depth:
      transducer_depth_m: 7.9
    health:
      # The demo recording repeats every 9 s; anything silent for 5 s is stale.
      stale_time_s: 5.0
