# Traffic monitor of the demo vessel: AIS targets against the own ship,
# dangerous-target alarm cpa/<mmsi> (CPA < D_min within T_min) and
# lost-target warning lost_target/<mmsi> on alarms/conditions, the picture
# with the avoidance proposals on traffic/targets. Paths are relative to
# this file. Every parameter, with its default: traffic-monitor --print-defaults
traffic_monitor:
  ros__parameters:
    tick_period_s: 1.0
    picture_max_targets: 200
    # The avoidance turns with the demo ship's own turning tables, at the
    # draught the planner plans her at (planner.yaml).
    ship_file: ../../../nodes/planner/engine/ships/example_container_2100teu.yaml
    draught_m: 10.0
    cpa_limit_m: 1852.0         # D_min: 1 nm
    tcpa_limit_s: 720.0         # T_min: 12 min
    cpa_hysteresis_m: 185.2     # 1 cable
    tcpa_hysteresis_s: 30.0
    lost_after_s: 60.0          # class A underway (IEC 62388, 0-14 kn)
    lost_after_class_b_s: 180.0
    lost_after_slow_s: 240.0
    age_out_s: 180.0
    age_out_slow_s: 360.0
    lost_filter_range_m: 11112.0  # 6 nm
    own_mmsi: 0                 # 0: learnt from !AIVDO
    advice:
      enabled: true
      max_alteration_rad: 1.5707963267948966  # 90°
      margin_m: 0.0
      speed_time_constant_s: 180.0
      turning:
        rudder_rad: 0.17453292519943295     # 10°
        reference_speed_mps: 8.179666666666668  # 15.9 kn
