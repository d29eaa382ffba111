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

# GNSS antenna relative to the CG (level ship). Default 0, 0, 0: where the CG
# reducer's default parameters expect it. Set the reducer's antenna.position_m
# to [forward, starboard, -up] when you move it.
antenna: { forward_m: 0.0, starboard_m: 0.0, up_m: 0.0 }

# Optional echo sounder: constant depth below the transducer (DPT), and
# DPT's offset (+ transducer to waterline, - to keel; 0 = none).
depth: { below_transducer_m: 25.0, offset_m: 0.0 }

# Faults, active from at_s for duration_s (simulation time):
#   gnss_dropout              no GGA, RMC, VTG, GST (ZDA goes on)
#   position_jump  jump_m     GGA/RMC position moved jump_m north (negative: south)
#   frozen_heading            HDT keeps its value at the fault's start, ROT reads 0
#   silent         sensor     gnss | gyro | log | wind | rudder | depth stops talking
#   garbage        lines_per_s  non-NMEA lines and bad checksums on the same output
faults:
  - { at_s: 120, duration_s: 30, kind: gnss_dropout }
  - { at_s: 200, duration_s: 10, kind: position_jump, jump_m: 50.0 }
  - { at_s: 240, duration_s: 20, kind: frozen_heading }
  - { at_s: 300, duration_s: 15, kind: silent, sensor: gyro }
  - { at_s: 330, duration_s: 15, kind: silent, sensor: log }
  - { at_s: 360, duration_s: 10, kind: garbage, lines_per_s: 5.0 }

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
