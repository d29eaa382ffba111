# Scenario suite (tests/scenarios.rs): the 90° turn at WP 2 in a 0.5 kn current setting 090° (a head current on the first leg, from port on the second) and a 15 kn wind from 315°.
# The example 2 100 TEU container ship at 10 m draught on the sea-trial route
# (routes/sea-trial.csv; vessel graph parameters params/sea-trial), from WP 1
# on the first leg's course (270°) at 12 kn. Run it alone with:
#   launch-scripts/run-scenario.sh tests/scenarios/turn-90.yaml OUTDIR --params-dir tests/scenarios/params/sea-trial
ship_file: ../../nodes/planner/engine/ships/example_container_2100teu.yaml
draught_m: 10.0
route_file: routes/sea-trial.csv
# Handed over settled: on the course to steer against the leeway of the
# 15 kn wind from 315° (Matusevich: α = 4.7°); the current is ahead.
start:
  heading_deg: 274.7
  speed_kn: 12.0
start_utc: 2026-06-01T06:00:00Z
# Where params/sea-trial/cg_reducer.yaml has the antenna.
antenna: { forward_m: -38.0, starboard_m: 2.5, up_m: 24.0 }
steering: rudder_order
order_timeout_s: 2.0
seed: 15
current: { set_deg: 90.0, drift_kn: 0.5 }
wind: { from_deg: 315.0, speed_kn: 15.0 }
# Sea bed for the echo sounder (DPT): flat, 60 m; the transducer 7.9 m below the waterline, as
# the sensor bridge's depth.transducer_depth_m says.
depth: { default_m: 60, transducer_depth_m: 7.9 }
duration_s: 900
