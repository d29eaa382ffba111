# vessel-sim scenario: the example 2 100 TEU container ship on the demo route
# (launch-scripts/params/default/routes/odesa-gulf.csv), starting at its first
# waypoint on the first leg's course at 12 kn, in a 0.8 kn current setting
# 150° and a 20 kn wind from 45°. Steered by control/rudder_order (the track
# controller). Paths are relative to this file; every key of the format:
# vessel-sim --print-example
#
#   vessel-sim --scenario launch-scripts/scenarios/odesa-gulf.yaml --output udp://127.0.0.1:10110

ship_file: ../../nodes/planner/engine/ships/example_container_2100teu.yaml
draught_m: 10.0
route_file: ../params/default/routes/odesa-gulf.csv
start:
  speed_kn: 12.0
current: { set_deg: 150.0, drift_kn: 0.8 }
wind: { from_deg: 45.0, speed_kn: 20.0 }
# Default noise (GNSS 1 m, gyro 0.1°, log 0.05 kn, ...) and rates (GGA/RMC/VTG
# 5 Hz, ZDA/GST 1 Hz, HDT/ROT 10 Hz, VHW/VBW/MWV/RSA 2 Hz).
# The GNSS antenna where the demo vessel's CG reducer parameters put it
# (launch-scripts/params/default/cg_reducer.yaml: 38 m aft of the CG, 2.5 m to
# starboard, 24 m above it), so the reducer's CG is the simulated CG.
antenna: { forward_m: -38.0, starboard_m: 2.5, up_m: 24.0 }
steering: rudder_order
order_timeout_s: 2.0
# Sea bed for the echo sounder (DPT): flat, 60 m; the transducer 7.9 m below the waterline, as
# the sensor bridge's depth.transducer_depth_m says.
depth: { default_m: 60, transducer_depth_m: 7.9 }
# The whole route at the simulated 12 kn (the plan slows to 10 and 8 kn on
# the last legs; vessel-sim has no engine orders) and a few minutes beyond
# the last waypoint, in heading hold.
duration_s: 5700
seed: 1
output: udp://127.0.0.1:10110
