# Track controller of the demo vessel: the planner's example 2 100 TEU
# container ship (nodes/planner/engine/ships/example_container_2100teu.yaml).
# Print every parameter with: track-controller --print-defaults
#
# Heading loop: first-order Nomoto K, T of the ship for small rudder angles.
# Fitted to the ship file's 5° and 15° turning rows at 15.9 kn (K = 0.074 1/s,
# T = T1 + T2 = 36 s; nodes/track-controller/engine/tests/closed_loop.rs) and
# scaled to the demo route's 12 kn (K ∝ U, T ∝ 1/U).
track_controller:
  ros__parameters:
    control_period_s: 0.2
    nomoto_gain_per_s: 0.056
    nomoto_time_constant_s: 47.7
    heading_natural_frequency_radps: 0.06
    heading_damping_ratio: 0.9
    rudder_limit_rad: 0.349        # 20°
    observation_interval_s: 30.0   # seed 001 Δt_obs
    min_lookahead_m: 300.0
    arc_control: feedback
    dead_reckoning_limit_s: 120.0
    on_heading_lost: hold_last
    # Wave filtering of the heading (engine README, "Wave filter"): the heading
    # loop steers on the low-frequency heading and rate of an observer (the
    # Nomoto model above with the rudder lag below, a wave model, a rudder
    # bias and a gain error), whose encounter frequency is learnt online within
    # [min, max]_frequency_radps. In calm water it changes the track by
    # centimetres and quiets the rudder; off, the rudder chases the wave yaw.
    wave_filter:
      enabled: true
      min_frequency_radps: 0.3      # 21 s encounter period; must stay above the heading loop (0.06)
      max_frequency_radps: 1.5      # 4.2 s
      initial_frequency_radps: 0.6  # 10.5 s, until the sea is learnt (within a minute or two)
      damping: 0.1                  # λ of the wave model (Fossen's typical value)
      adaptation_time_s: 120.0      # forgetting time of the frequency and wave-amplitude estimates
      rudder_lag_ratio: 0.1667      # the ship's T2 / T (6.0 of 36.1 s at 15.9 kn; both scale with 1/U)
      model_noise_radps2: 0.00003   # unmodelled yaw acceleration σ (white, per √s): trust in the Nomoto model
      rudder_bias_noise_radps: 0.0017  # how fast the rudder bias may wander (random walk σ per √s)
      heading_noise_rad: 0.0035     # gyro heading noise (0.2°)
      rate_noise_radps: 0.00087     # rate-of-turn noise (0.05°/s)
