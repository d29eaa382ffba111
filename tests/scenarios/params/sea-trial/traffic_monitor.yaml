# Traffic monitor of the scenario suite (tests/scenarios/crossing-target.yaml):
# D_min 0.5 nm and T_min 6 min, so that an encounter fits a short voyage; the
# avoidance turns with the example ship's turning tables at the planner's
# draught. Paths are relative to this file.
traffic_monitor:
  ros__parameters:
    ship_file: ../../../../nodes/planner/engine/ships/example_container_2100teu.yaml
    draught_m: 10.0
    cpa_limit_m: 926.0          # D_min: 0.5 nm
    tcpa_limit_s: 360.0         # T_min: 6 min
