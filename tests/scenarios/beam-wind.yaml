# Scenario suite (tests/scenarios.rs): a 25 kn wind on the starboard beam of the first leg (from 000°): Matusevich leeway to port from the ship file's windage.
# The example 2 100 TEU container ship at 10 m draught on the sea-trial route
# (routes/sea-trial.csv; vessel graph parameters params/sea-trial), from WP 1
# on the first leg's course (270°) at 12 kn. Run it alone with:
#   launch-scripts/run-scenario.sh tests/scenarios/beam-wind.yaml OUTDIR --params-dir tests/scenarios/params/sea-trial
ship_file: ../../nodes/planner/engine/ships/example_container_2100teu.yaml
draught_m: 10.0
route_file: routes/sea-trial.csv
# Handed over settled: heading on the course to steer against the leeway
# (Matusevich, seed 000 eq. 1, 3, solved for the heading: α = 14.1° at 25 kn
# true from 000 and 12 kn, apparent 30 kn from 53° on the bow).
start:
  heading_deg: 284.1
  speed_kn: 12.0
start_utc: 2026-06-01T06:00:00Z
# Where params/sea-trial/cg_reducer.yaml has the antenna.
antenna: { forward_m: -38.0, starboard_m: 2.5, up_m: 24.0 }
steering: rudder_order
order_timeout_s: 2.0
seed: 14
current: { set_deg: 0.0, drift_kn: 0.0 }
wind: { from_deg: 0.0, speed_kn: 25.0 }
# Sea bed for the echo sounder (DPT): flat, 60 m; the transducer 7.9 m below the waterline, as
# the sensor bridge's depth.transducer_depth_m says.
depth: { default_m: 60, transducer_depth_m: 7.9 }
duration_s: 560
