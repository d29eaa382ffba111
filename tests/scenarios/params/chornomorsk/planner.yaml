# Planner of the Chornomorsk scenario (tests/scenarios/chornomorsk.yaml): seed
# 001 Table 3, the approach to Fishing Port 8, for the 42.8 m patrol vessel of
# nodes/planner/engine/ships/example_patrol_vessel_42m.yaml at her loaded
# draught. It fits with room to spare (nodes/planner/engine/tests/
# chornomorsk.rs): wheel-over 137 m before WP 1 and 95 m before WP 2, the
# turns end 110 m and 75 m past them, braking starts 56 m before WP 3;
# planned passage 861 s. Paths are relative to this file.
# Print every parameter with: planner --print-defaults
planner:
  ros__parameters:
    ship_file: ../../../../nodes/planner/engine/ships/example_patrol_vessel_42m.yaml
    route_file: ../../routes/chornomorsk_table3.csv
    draught_m: 2.8
    leg_spacing_m: 37.04      # 0.2 cable
    arc_step: auto            # 1, 5, 10 degrees, or auto from the turn angle
    # Used only where the route gives none (the CSV gives 20, 15, 10 m per leg).
    default_xtd_m: 10.0
    # Seed 001's stop at the berth: slow ahead → half astern, the CG stopping at WP 3.
    braking:
      manoeuvre: { from: slow_ahead, to: half_astern }
      stop_short_of_last_wp_m: 0.0
    # The plan check: the constructed 200 m channel around the Table 3 route
    # with the pier by the last leg (nodes/planner/engine/tests/data; not a
    # chart), 10 m from the ship's side to its edges.
    fairway_file: ../../../../nodes/planner/engine/tests/data/chornomorsk_fairway.geojson
    d_min_m: 10.0
    under_keel_clearance_m: 0.5
