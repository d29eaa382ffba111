# vessel-sim scenario: calm water. The MSS Mariner (built in) at 12 kn on a
# steady course of 045° off Odesa, no current, no wind, default instrument
# noise, rudder amidships until control/rudder_order says otherwise.
# Every key of the format: vessel-sim --print-example
#
#   vessel-sim --scenario launch-scripts/scenarios/calm.yaml --output udp://127.0.0.1:10110

ship: mariner
start: { lat_deg: 46.30, lon_deg: 30.90, heading_deg: 45.0, speed_kn: 12.0 }
steering: rudder_order
# Sea bed for the echo sounder (DPT): flat, 60 m; the transducer 7.9 m below the waterline, as
# the sensor bridge's depth.transducer_depth_m says.
depth: { default_m: 60, transducer_depth_m: 7.9 }
duration_s: 600
seed: 1
output: udp://127.0.0.1:10110
