# The shore session test (tests/shore_post.rs): the sea-trial route in calm
# water with a 40 s GNSS dropout on the first leg (from 60 s), so that an
# alert (position_lost) is raised while shore posts watch and command.
ship_file: ../../nodes/planner/engine/ships/example_container_2100teu.yaml
draught_m: 10.0
route_file: routes/sea-trial.csv
start:
  heading_deg: 270.0
  speed_kn: 12.0
start_utc: 2026-06-01T06:00:00Z
antenna: { forward_m: -38.0, starboard_m: 2.5, up_m: 24.0 }
steering: rudder_order
order_timeout_s: 2.0
seed: 21
current: { set_deg: 180.0, drift_kn: 0.0 }
wind: { from_deg: 0.0, speed_kn: 0.0 }
faults:
  - { at_s: 60, duration_s: 40, kind: gnss_dropout }
# Sea bed for the echo sounder (DPT): flat, 60 m; the transducer 7.9 m below the waterline, as
# the sensor bridge's depth.transducer_depth_m says.
depth: { default_m: 60, transducer_depth_m: 7.9 }
duration_s: 400
