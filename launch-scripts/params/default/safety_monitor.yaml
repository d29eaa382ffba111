# Safety monitor of the demo vessel (the example 2 100 TEU container ship at
# 10 m draught): depth under the keel and its trend from sensors/depth,
# the GNSS radial error and a dead-reckoning cross-check (log, gyro, current
# estimate), the swept path against the fairway. Conditions go to
# alarms/conditions (into the deviation alarm's alert list). Paths are
# relative to this file. Every parameter, with its default:
# safety-monitor --print-defaults
safety_monitor:
  ros__parameters:
    tick_period_s: 1.0
    # GeoJSON fairway and no-go areas (the planner's fairway_file); none here.
    fairway_file: ""
    depth:
      # Under-keel clearance the ship may not go below [m] (company UKC policy).
      safety_depth_m: 2.0
      # As the sensor bridge's depth.transducer_depth_m and vessel.draught_m:
      # used when a sounding carries no depth under the keel.
      transducer_depth_m: 7.9
      draught_m: 10.0
    position:
      radial_error_limit_m: 10.0
    dead_reckoning:
      # nav/cg/fix is already reduced to the CG.
      fix_point_body_m: [0.0, 0.0, 0.0]
    swept_path:
      min_edge_distance_m: 10.0
      # The ship file's length overall and beam (hull points from the CG
      # reducer, when it sends them, take precedence).
      hull:
        length_m: 195.5
        beam_m: 32.2
        bow_forward_of_cg_m: 97.75
