# Scenario suite (tests/scenarios.rs): a shoal on the track, then a GNSS
# position jump — the safety monitor's grounding warning and its
# independent position check. The example 2 100 TEU container ship at 10 m
# draught on the first leg of the sea-trial route (270° at 12 kn from WP 1,
# calm water). A 9 m bank lies on the track 1.9 km west of WP 1 (radius
# 200 m, rising from the 40 m bottom over the 1.2 km around it): the slope
# begins 500 m ahead (81 s), the depth under the keel falls 0.16 m/s from
# 30 m, and reaches the safety depth (2 m under the keel, at 12 m of water)
# 1.08 km up the slope, at about 257 s. The depth trend must warn a good
# minute before that. At 270 s the GNSS positions jump 200 m north for 10 s:
# dead reckoning from log and gyro disagrees, the position disagreement alarm
# is raised. Run it alone with:
#   launch-scripts/run-scenario.sh tests/scenarios/shoal-ahead.yaml OUTDIR --params-dir tests/scenarios/params/sea-trial
ship_file: ../../nodes/planner/engine/ships/example_container_2100teu.yaml
draught_m: 10.0
route_file: routes/sea-trial.csv
start:
  speed_kn: 12.0
start_utc: 2026-06-01T06:00:00Z
antenna: { forward_m: -38.0, starboard_m: 2.5, up_m: 24.0 }
steering: rudder_order
order_timeout_s: 2.0
seed: 19
current: { set_deg: 0.0, drift_kn: 0.0 }
wind: { from_deg: 0.0, speed_kn: 0.0 }
# The transducer at the CG, 7.9 m below the waterline (the sensor bridge's
# depth.transducer_depth_m).
depth:
  default_m: 40
  transducer_depth_m: 7.9
  shoals:
    - { lat_deg: 46.3333333, lon_deg: 31.0586138, radius_m: 200, depth_m: 9, slope_m: 1200 }
faults:
  - { at_s: 270, duration_s: 10, kind: position_jump, jump_m: 200 }
duration_s: 300
