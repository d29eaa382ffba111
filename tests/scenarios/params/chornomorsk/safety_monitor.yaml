# Safety monitor of the Chornomorsk scenario's ship (the 42.8 m patrol vessel
# at 2.8 m draught): the swept path against the same constructed channel the
# planner checks the plan against, depth under the keel from the sounder
# (transducer 2.2 m below the waterline, as the sensor bridge says). Paths
# are relative to this file.
safety_monitor:
  ros__parameters:
    fairway_file: ../../../../nodes/planner/engine/tests/data/chornomorsk_fairway.geojson
    depth:
      safety_depth_m: 1.0
      transducer_depth_m: 2.2
      draught_m: 2.8
    swept_path:
      min_edge_distance_m: 10.0
      # Hull points (bow, stern, pivot point) come from the CG reducer; the beam from here.
      hull:
        length_m: 42.8
        beam_m: 7.11
        bow_forward_of_cg_m: 23.0
