# Example ship file: a 2 100 TEU container ship of the "Safmarine Nuba" size.
#
# Seed 001 plans its Table 3 route (Chornomorsk, Fishing Port 8) for the
# "Safmarine Nuba" but gives none of her particulars. The figures below are of
# that class of ship, not of that ship: Safmarine's 2 100 TEU West Africa
# boxships of 2004 (Safmarine Cameroun / Nimba / Kuramo, Volkswerft Stralsund)
# are 195.5 m overall, 32.2 m beam, 27 545 dwt, 20.8 kn service speed
# (informare.it, 2004). Replace every number with the ship's own trial data
# (pilot card, manoeuvring booklet) before planning for a real ship.
#
# Units are in the key names (human edge): metres, square metres, knots,
# degrees, degrees per second, seconds.

name: "Example 2100 TEU container ship (Safmarine Nuba size)"

# Lpp ≈ 0.936 LOA, usual for a container ship with a bulbous bow and transom.
length_pp_m: 183.0
beam_m: 32.2

# Rudder: area ≈ L·T/55 at the loaded draught (container ships: 1/45..1/60),
# height along the stock 8.2 m (aspect ratio h²/S = 1.9).
rudder:
  area_m2: 35.0
  height_m: 8.2

# Stern cut-up f_k ≈ 4 % of L·T loaded: σk = 0.96 loaded, 0.935 in ballast.
stern_cutup_area_m2: 77.0

service_speed_kn: 20.8

# Turning: seed 003's model (aω, T1, T2) at the reference speed. The 10° row
# is the S175 container ship (Son & Nomoto 1982, MSS container.m, 10° rudder,
# 8 m/s, L = 175 m: advance 975 m, transfer 646 m, tactical diameter 1433 m,
# simulation.md) scaled geometrically to L = 183 m (×1.0457) at the
# Froude-equal speed 8·√1.0457 = 8.18 m/s = 15.9 kn; aω, T1, T2 are fitted to
# that advance and tactical diameter with T2 = 0.2·T1 (planner_engine::turn::
# fit_turning_circle). The 5° and 15° rows keep the time constants (linear
# Nomoto) and scale the steady rate of turn as δ^0.85: the r'–δ curve of a
# course-stable hull is concave (the linear K' of the Mariner would give
# 0.67 at 10° where the nonlinear ship turns at r' = 0.28 at 35°), and 0.85
# gives tactical diameters of 14.5 L, 8.2 L and 5.9 L at 5°, 10° and 15°.
loaded:
  draught_m: 10.5
  block_coefficient: 0.66
  # Hull 6 m freeboard × 183 m + four tiers on deck over 150 m + superstructure.
  windage_area_m2: 3000.0
  turning:
    reference_speed_kn: 15.9
    rudder:
      - { rudder_deg: 5, a_omega_deg_s: 0.3570, t1_s: 30.81, t2_s: 6.162 }
      # The model gives transfer 769 m against the scaled 676 m: it has no
      # drift angle; advance and tactical diameter are matched exactly.
      - { rudder_deg: 10, a_omega_deg_s: 0.6435, t1_s: 30.81, t2_s: 6.162,
          advance_m: 1020.0, transfer_m: 676.0, tactical_diameter_m: 1499.0 }
      - { rudder_deg: 15, a_omega_deg_s: 0.9082, t1_s: 30.81, t2_s: 6.162 }
  # Braking: order-of-magnitude figures from a momentum balance (displacement
  # ≈ 41 900 t × mean deceleration ≈ astern thrust + hull resistance), not
  # trials; e.g. slow ahead → half astern from 8 kn in 620 m is a mean
  # deceleration of 0.014 m/s², 0.57 MN. Distance must be below initial speed ×
  # time (the ship slows down); the planner takes the speed profile's shape
  # from that ratio.
  braking:
    - { from: full_ahead, to: full_astern, initial_speed_kn: 20.8, distance_m: 2000.0, time_s: 420.0 }
    - { from: half_ahead, to: full_astern, initial_speed_kn: 11.0, distance_m: 900.0, time_s: 260.0 }
    - { from: slow_ahead, to: half_astern, initial_speed_kn: 8.0, distance_m: 620.0, time_s: 250.0 }
    - { from: dead_slow_ahead, to: slow_astern, initial_speed_kn: 6.0, distance_m: 380.0, time_s: 200.0 }
    - { from: slow_ahead, to: stop, initial_speed_kn: 8.0, distance_m: 2400.0, time_s: 1500.0 }

# Ballast: 15 % less displacement and shallower draught. Assumed (to be
# replaced by trials): steady rate of turn 5 % higher, time constants 20 %
# shorter (less yaw inertia and added mass), braking 25 % shorter and 20 %
# quicker from 0.5 kn more speed per engine order.
ballast:
  draught_m: 6.5
  block_coefficient: 0.61
  # 10 m freeboard, one tier on deck.
  windage_area_m2: 2500.0
  turning:
    reference_speed_kn: 15.9
    rudder:
      - { rudder_deg: 5, a_omega_deg_s: 0.3749, t1_s: 24.65, t2_s: 4.930 }
      - { rudder_deg: 10, a_omega_deg_s: 0.6757, t1_s: 24.65, t2_s: 4.930 }
      - { rudder_deg: 15, a_omega_deg_s: 0.9536, t1_s: 24.65, t2_s: 4.930 }
  braking:
    - { from: full_ahead, to: full_astern, initial_speed_kn: 21.3, distance_m: 1500.0, time_s: 336.0 }
    - { from: half_ahead, to: full_astern, initial_speed_kn: 11.5, distance_m: 675.0, time_s: 208.0 }
    - { from: slow_ahead, to: half_astern, initial_speed_kn: 8.5, distance_m: 465.0, time_s: 200.0 }
    - { from: dead_slow_ahead, to: slow_astern, initial_speed_kn: 6.5, distance_m: 285.0, time_s: 160.0 }
    - { from: slow_ahead, to: stop, initial_speed_kn: 8.5, distance_m: 1800.0, time_s: 1200.0 }
