# vessel-sim scenario: every key, with its default where it has one.
# Units are in the key names (degrees, knots, metres, seconds, Hz); paths are
# relative to this file. Unknown keys are an error. Run with:
#   vessel-sim --scenario this.yaml [--output udp://127.0.0.1:10110] [--duration 600]

# The ship: a planner ship file at a draught ...
#   ship_file: ../../nodes/planner/engine/ships/example_container_2100teu.yaml
#   draught_m: 10.0
# ... or the built-in MSS Mariner (160.9 m, 15 kn; no draught).
ship: mariner

# Optional: a planner route (RTZ or CSV). Without `start`, the ship starts at
# its first waypoint on the first leg's course at the first leg's speed.
#   route_file: ../params/default/routes/odesa-gulf.csv

# Where the CG starts. Every field is optional when there is a route_file;
# speed_kn defaults to the route's first leg speed, else the ship's service
# speed. The speed is the speed order for the whole run (no engine orders).
start:
  lat_deg: 46.40
  lon_deg: 31.00
  heading_deg: 225.0
  speed_kn: 12.0

# UTC of simulation time 0 for the NMEA time fields (GGA, RMC, ZDA, GST).
# Default: the wall clock when vessel-sim starts.
start_utc: 2025-06-01T06:00:00Z

# Current: set (direction it flows TOWARDS) and drift; changes at given times.
current:
  set_deg: 150.0
  drift_kn: 0.8
  changes:
    - { at_s: 600, set_deg: 120.0, drift_kn: 1.2 }

# True wind: direction it blows FROM and speed; changes at given times. It
# shows on the anemometer (MWV, apparent) and sets the ship by leeway when
# the ship model has a leeway coefficient (the Mariner has; a ship file has not).
wind:
  from_deg: 45.0
  speed_kn: 20.0
  changes:
    - { at_s: 900, from_deg: 60.0, speed_kn: 30.0 }

# Optional: wave-induced (first-order) yaw, seen by the gyro (HDT), the rate
# of turn (ROT, its rate), the built-in autopilot and the GNSS antenna's lever
# arm; it does not move the CG (the track is the low-frequency motion, no
# wave sway). Fossen's second-order wave spectrum, peak at 2*pi/period_s:
# yaw_rms_deg is the RMS of the yaw (the significant amplitude is twice it),
# period_s the peak ENCOUNTER period, damping its relative damping (default
# 0.1). Seeded by `seed`. Default: no waves.
waves: { yaw_rms_deg: 1.0, period_s: 8.0, damping: 0.1 }

# Instrument noise, one standard deviation (0 = exact). The defaults:
noise:
  gnss_horizontal_m: 1.0     # per axis
  gnss_vertical_m: 2.0
  gnss_correlation_s: 60.0   # GNSS position error wanders (Gauss-Markov); 0 = white
  gnss_velocity_kn: 0.1      # per axis
  heading_deg: 0.1
  rate_of_turn_deg_s: 0.01
  water_speed_kn: 0.05       # per axis of the log
  wind_angle_deg: 2.0
  wind_speed_kn: 0.6
  rudder_deg: 0.2
  depth_m: 0.1
  # False echoes of the sounder (fish, aeration): once in every window, at a
  # random moment, one reading this much shallower. 0 = none (the default).
  depth_false_echo_m: 0.0
  depth_false_echo_every_min: 10.0

# GNSS antenna relative to the CG (level ship). Default 0, 0, 0: where the CG
# reducer's default parameters expect it. Set the reducer's antenna.position_m
# to [forward, starboard, -up] when you move it.
antenna: { forward_m: 0.0, starboard_m: 0.0, up_m: 0.0 }

# Optional echo sounder (DPT, 1 Hz) over a charted sea bed: a flat bottom at
# default_m with round shoals, each a plateau at depth_m out to radius_m and a
# slope rising linearly to default_m over slope_m around it; where they
# overlap, the shallowest. DPT gives the water depth at the transducer less
# transducer_depth_m (0 where the ship is aground), and DPT's offset field
# (+ transducer to waterline, - to keel; 0 = none). The transducer is read at
# the CG unless moved forward/to starboard of it.
# The old form, a constant depth below the transducer, still works:
#   depth: { below_transducer_m: 25.0, offset_m: 0.0 }
depth:
  default_m: 30.0
  transducer_depth_m: 8.0
  offset_m: 8.0                 # so the bridge also gives the depth below the surface
  transducer_forward_m: 0.0
  transducer_starboard_m: 0.0
  shoals:
    # On the first leg, about 4.5 nm ahead of the start: 9 m on the plateau.
    - { lat_deg: 46.3470, lon_deg: 30.9231, radius_m: 400.0, depth_m: 9.0, slope_m: 800.0 }

# Other ships: AIS targets, sent as !AIVDM on the same output (talker AI,
# channels A and B alternating). They sail over the ground on rhumb lines
# (AIS reports COG/SOG; the current and the wind above do not move them;
# heading = course). Position reports at the ITU-R M.1371-5 intervals (class
# A message 1: 10 s up to 14 kn, 3 1/3 s while changing course; 6 s up to
# 23 kn, 2 s while changing course; 2 s above; class B message 18: 30 s above
# 2 kn, 3 min below), static data (message 5, or 24 A and B) at the start and
# every 6 min.
targets:
  - mmsi: 272100001           # 9 digits
    name: DNIPRO TRADER       # at most 20 characters: A-Z 0-9 space and !"#$%&'()*+,-./:;<=>?[\]^_
    call_sign: UBCD7          # optional, at most 7
    class: A                  # A (default) or B
    ship_type: 70             # ITU code; default 70, cargo
    # Optional: the AIS antenna from bow, stern, port side, starboard side [m].
    dimensions: { to_bow_m: 150, to_stern_m: 40, to_port_m: 14, to_starboard_m: 16 }
    # Either an absolute start { lat_deg, lon_deg, course_deg, speed_kn } or an
    # encounter with the own ship: placed so that, if she kept her start
    # course and speed over ground (current and leeway included) and the
    # target its own, the CPA would be cpa_m at tcpa_s. cpa_side is the side
    # of the OWN ship the target is on at the CPA (starboard: relative bearing
    # from her start heading in 0-180 deg). This one crosses from starboard
    # and passes 0.5 nm ahead of her (on her port bow) in 15 min.
    encounter: { tcpa_s: 900, cpa_m: 926, cpa_side: port, course_deg: 135, speed_kn: 14 }
    # Course and/or speed alterations, at turn_rate_deg_min (default 30) and
    # speed_change_kn_min (default 1); a course change goes the short way.
    changes:
      - { at_s: 1500, course_deg: 180 }
    turn_rate_deg_min: 30
    speed_change_kn_min: 1
    # The target stops transmitting from this time on (a lost target).
    silent_from_s: 2400
  - mmsi: 272100002
    name: SEA FOX
    class: B
    ship_type: 37             # pleasure craft
    start: { lat_deg: 46.36, lon_deg: 30.95, course_deg: 45, speed_kn: 6 }

# Faults, active from at_s for duration_s (simulation time):
#   gnss_dropout              no GGA, RMC, VTG, GST (ZDA goes on)
#   position_jump  jump_m     GGA/RMC position moved jump_m north (negative: south)
#   frozen_heading            HDT keeps its value at the fault's start, ROT reads 0
#   silent         sensor     gnss | gyro | log | wind | rudder | depth | ais stops talking
#   garbage        lines_per_s  non-NMEA lines and bad checksums on the same output
#   bottom_lost               the sounder loses the bottom: DPT with an empty depth
faults:
  - { at_s: 120, duration_s: 30, kind: gnss_dropout }
  - { at_s: 200, duration_s: 10, kind: position_jump, jump_m: 50.0 }
  - { at_s: 240, duration_s: 20, kind: frozen_heading }
  - { at_s: 300, duration_s: 15, kind: silent, sensor: gyro }
  - { at_s: 330, duration_s: 15, kind: silent, sensor: log }
  - { at_s: 360, duration_s: 10, kind: garbage, lines_per_s: 5.0 }
  - { at_s: 420, duration_s: 20, kind: bottom_lost }

# What the ship obeys: rudder_order (control/rudder_order to the steering
# gear, the default) or heading_order (control/heading_order to the built-in
# autopilot).
steering: rudder_order

# An order older than this is held (the gear keeps the last order, the
# autopilot the last heading) and reported stale on /diagnostics.
order_timeout_s: 2.0

# Built-in autopilot (steering: heading_order): heading loop natural
# frequency and damping, PID on the ship's own Nomoto K and T.
autopilot: { natural_frequency_rad_s: 0.08, damping_ratio: 0.9 }

# Sentences per second (0 = not sent). The defaults:
rates_hz:
  gga: 5
  rmc: 5
  vtg: 5
  zda: 1
  gst: 1
  hdt: 10
  rot: 10
  vhw: 2
  vbw: 2
  mwv: 2
  rsa: 2
  dpt: 1

# Stop after this much simulation time [s]. Default: run until Ctrl-C/SIGTERM.
duration_s: 3600

# Seed of every noise stream and of the garbage lines: the same seed, the same run.
seed: 1

# Where the NMEA goes, one sentence per UDP datagram (--output overrides it).
output: udp://127.0.0.1:10110
