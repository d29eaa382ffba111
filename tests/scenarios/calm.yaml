# Scenario suite (tests/scenarios.rs): calm water, the 90° turn at WP 2 with no current or wind.
# The example 2 100 TEU container ship at 10 m draught on the sea-trial route
# (routes/sea-trial.csv; vessel graph parameters params/sea-trial), from WP 1
# on the first leg's course (270°) at 12 kn. Run it alone with:
#   launch-scripts/run-scenario.sh tests/scenarios/calm.yaml OUTDIR --params-dir tests/scenarios/params/sea-trial
ship_file: ../../nodes/planner/engine/ships/example_container_2100teu.yaml
draught_m: 10.0
route_file: routes/sea-trial.csv
start:
  speed_kn: 12.0
start_utc: 2026-06-01T06:00:00Z
# Where params/sea-trial/cg_reducer.yaml has the antenna.
antenna: { forward_m: -38.0, starboard_m: 2.5, up_m: 24.0 }
steering: rudder_order
order_timeout_s: 2.0
seed: 11
current: { set_deg: 0.0, drift_kn: 0.0 }
wind: { from_deg: 0.0, speed_kn: 0.0 }
# Sea bed for the echo sounder (DPT): flat, 60 m; the transducer 7.9 m below the waterline, as
# the sensor bridge's depth.transducer_depth_m says.
depth: { default_m: 60, transducer_depth_m: 7.9 }
# Through the turn and most of the second leg (WP 3 at about 980 s).
duration_s: 900
