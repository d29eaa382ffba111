# Scenario suite (tests/scenarios.rs): a crossing target. The example 2 100
# TEU container ship on the first leg of the sea-trial route (270° at 12 kn,
# calm water, as calm.yaml) meets the bulk carrier AZOV GLORY crossing from
# starboard on 180° at 14 kn, placed to pass 150 m ahead of her 8 min after
# the start if both stand on: a crossing situation in which the own ship
# gives way (COLREG rule 15) and must not cross ahead (rule 15; rule 16: early
# and substantial action). The traffic monitor (params/sea-trial/
# traffic_monitor.yaml: D_min 0.5 nm, T_min 6 min) raises cpa/273110001
# when the TCPA falls below T_min, about 2 min after the start and 3.4 km
# away; the shore post's operator steers the starboard proposal
# (tests/scenarios.rs gives run-scenario.sh the script). Run it alone with:
#   launch-scripts/run-scenario.sh tests/scenarios/crossing-target.yaml OUTDIR --params-dir tests/scenarios/params/sea-trial \
#     --shore-exec "timeout 600; wait-alert cpa/273110001 active; retry 30 proposal 273110001 starboard"
ship_file: ../../nodes/planner/engine/ships/example_container_2100teu.yaml
draught_m: 10.0
route_file: routes/sea-trial.csv
start:
  speed_kn: 12.0
start_utc: 2026-06-01T06:00:00Z
antenna: { forward_m: -38.0, starboard_m: 2.5, up_m: 24.0 }
steering: rudder_order
order_timeout_s: 2.0
seed: 17
current: { set_deg: 0.0, drift_kn: 0.0 }
wind: { from_deg: 0.0, speed_kn: 0.0 }
targets:
  - mmsi: 273110001
    name: AZOV GLORY
    call_sign: UBXY3
    ship_type: 70
    dimensions: { to_bow_m: 150, to_stern_m: 40, to_port_m: 16, to_starboard_m: 16 }
    # At the CPA the target is on the own ship's port side: it has crossed ahead.
    encounter: { tcpa_s: 480, cpa_m: 150, cpa_side: port, course_deg: 180, speed_kn: 14 }
# Sea bed for the echo sounder (DPT): flat, 60 m; the transducer 7.9 m below the waterline, as
# the sensor bridge's depth.transducer_depth_m says.
depth: { default_m: 60, transducer_depth_m: 7.9 }
# Past the CPA of the manoeuvre and the alarm's clearing (TCPA below −30 s).
duration_s: 660
