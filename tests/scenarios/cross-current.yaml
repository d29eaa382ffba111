# Scenario suite (tests/scenarios.rs): a steady 1 kn current across the first leg (setting 180°: from starboard, to port); on the second leg it is a head current.
# The example 2 100 TEU container ship at 10 m draught on the sea-trial route
# (routes/sea-trial.csv; vessel graph parameters params/sea-trial), from WP 1
# on the first leg's course (270°) at 12 kn. Run it alone with:
#   launch-scripts/run-scenario.sh tests/scenarios/cross-current.yaml OUTDIR --params-dir tests/scenarios/params/sea-trial
ship_file: ../../nodes/planner/engine/ships/example_container_2100teu.yaml
draught_m: 10.0
route_file: routes/sea-trial.csv
# Handed over settled: heading on the course to steer for the 270° leg in this current
# (seed 000 eq. 2, 3: sin β = 1/12, β = 4.8°), as the ship would be steaming when
# track control is engaged. The transient of a current that sets in is current-step's.
start:
  heading_deg: 274.8
  speed_kn: 12.0
start_utc: 2026-06-01T06:00:00Z
# Where params/sea-trial/cg_reducer.yaml has the antenna.
antenna: { forward_m: -38.0, starboard_m: 2.5, up_m: 24.0 }
steering: rudder_order
order_timeout_s: 2.0
seed: 12
current: { set_deg: 180.0, drift_kn: 1.0 }
wind: { from_deg: 0.0, speed_kn: 0.0 }
# Sea bed for the echo sounder (DPT): flat, 60 m; the transducer 7.9 m below the waterline, as
# the sensor bridge's depth.transducer_depth_m says.
depth: { default_m: 60, transducer_depth_m: 7.9 }
duration_s: 560
