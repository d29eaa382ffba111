# vessel-sim scenario: seed 001 Table 3, the approach to Chornomorsk Fishing
# Port 8 (routes/chornomorsk_table3.csv), sailed by the 42.8 m patrol vessel
# of nodes/planner/engine/ships/example_patrol_vessel_42m.yaml at her loaded
# draught, the ship the approach fits (the 183 m example container ship does
# not: nodes/planner/engine/tests/chornomorsk.rs). The vessel graph's
# parameters for it are in params/chornomorsk/ (the planner plans the same
# route for the same ship at the same draught). Steered by control/rudder_order
# (the track controller). Paths are relative to this file; every key of the
# format: vessel-sim --print-example
#
#   launch-scripts/run-scenario.sh tests/scenarios/chornomorsk.yaml OUTDIR \
#       --params-dir tests/scenarios/params/chornomorsk

ship_file: ../../nodes/planner/engine/ships/example_patrol_vessel_42m.yaml
draught_m: 2.8
route_file: routes/chornomorsk_table3.csv
# At WP 0 on the first leg's course (288.1°, the defaults with a route) at the
# first leg's 8 kn. vessel-sim has no engine orders: 8 kn is the speed order
# for the whole run, where the plan slows to 6 and 5 kn and stops at WP 3.
start:
  speed_kn: 8.0
# UTC of simulation time 0 in the NMEA times, fixed so that runs repeat.
start_utc: 2026-06-01T06:00:00Z
# A light current across the first leg, setting 018° (to starboard of 288°).
current: { set_deg: 18.0, drift_kn: 0.3 }
# 10 kn from the south-south-west, on the port beam of the first leg. It shows
# on the anemometer only: Matusevich's leeway (methods.md §4) is zero for
# this hull (0.1·δ = 0.033 < 0.5·d/L = 0.037), so vessel-sim gives the ship
# none, and the drift estimator's default parameters model none either.
wind: { from_deg: 200.0, speed_kn: 10.0 }
# Default noise (GNSS 1 m, gyro 0.1°, log 0.05 kn, ...) and rates (GGA/RMC/VTG
# 5 Hz, ZDA/GST 1 Hz, HDT/ROT 10 Hz, VHW/VBW/MWV/RSA 2 Hz).
# The GNSS antenna where params/chornomorsk/cg_reducer.yaml puts it:
# position_m [4.0, 0.6, -9.0] (x forward, y starboard, z down) is 4 m
# forward, 0.6 m to starboard and 9 m above the CG.
antenna: { forward_m: 4.0, starboard_m: 0.6, up_m: 9.0 }
steering: rudder_order
order_timeout_s: 2.0
# Sea bed for the echo sounder (DPT): flat, 16 m; the transducer 2.2 m below the waterline, as
# the sensor bridge's depth.transducer_depth_m says.
depth: { default_m: 16, transducer_depth_m: 2.2 }
# The plan's passage time at its speeds (8, 6, 5 kn, then slow ahead → half
# astern to a stop at WP 3) is 861 s; 900 s covers it with the time the shore
# post takes to engage track control. At a steady 8 kn the simulated ship is
# at WP 3 after about 780 s and then runs on past it.
duration_s: 900
seed: 1
output: udp://127.0.0.1:10110
