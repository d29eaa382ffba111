# Calm water's run (calm.yaml: the 90° turn at WP 2, no current or wind) with
# wave-induced yaw on the gyro, the rate of turn and the antenna's lever arm:
# 1.5° RMS (significant amplitude 3°) at an 8 s encounter period. Compare the
# rudder order with wave_filter.enabled true and false in the track
# controller's parameters (launch-scripts/params/default/track_controller.yaml).
# tests/scenarios.rs sails it twice (filter on and off) and judges the first
# leg, up to the wheel-over of the turn (450 s); alone:
#   launch-scripts/run-scenario.sh tests/scenarios/waves.yaml OUTDIR --params-dir tests/scenarios/params/sea-trial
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
waves: { yaw_rms_deg: 1.5, period_s: 8.0, damping: 0.1 }
depth: { default_m: 60, transducer_depth_m: 7.9 }
duration_s: 450
