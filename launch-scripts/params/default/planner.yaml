# Planner of the demo vessel. Paths are relative to this file.
# Print every parameter with: planner --print-defaults
planner:
  ros__parameters:
    ship_file: ../../../nodes/planner/engine/ships/example_container_2100teu.yaml
    route_file: routes/odesa-gulf.csv
    draught_m: 10.0
    leg_spacing_m: 37.04      # 0.2 cable
    arc_step: auto            # 1, 5, 10 degrees, or auto from the turn angle
    default_xtd_m: 20.0
    # The plan check before a plan is activated: fairway and no-go areas
    # (GeoJSON; empty: none), d_min from the ship's side to their edge, and
    # the under-keel clearance against the route's RTZ safety depths.
    fairway_file: ""
    d_min_m: 10.0
    under_keel_clearance_m: 1.0
