# zenith-acu's configuration with every key at its default (docs/acu-config.md). Omitted keys
# keep their defaults, so a real file names only what differs. Angles in degrees, times in the
# unit of their suffix.

# generated from the parameter tables: canopen
canopen:
  nodes:
    drives: [1, 2, 3]
    encoders: [0x11, 0x12, 0x13]
    receiver: 0x21
  encoders:
    counts_per_rev: 65536
    zero_offset_counts: 0
    range: plus_minus_pi
  drive:
    pu_per_rev: 1048576
  startup:
    sdo:
      response_timeout_ms: 200
      retries: 2
    boot_timeout_ms: 2000
    operational_timeout_ms: 1000
    max_boot_ups_per_node: 3
    heartbeat_producer_ms: 100
    heartbeat_timeout_factor: 3
    encoder_cyclic_timer_ms: 10
    encoder_transmission_type: 254
    following_error_window_pu: 8192
    following_error_timeout_ms: 50
    rpdo_timeout_ms: 100
    mode_display_reads: 5
    mode_display_reread_ms: 10
  cycle:
    sync_counter_overflow: 240
    pdo_missing_limit_cycles: 3
  drive_commander:
    state_timeout_ms: 500
    quick_stop_wait_ms: 2000
    disable_timeout_ms: 1000
    fault_reset_attempts: 3
    max_target_step_pu: 0
  shutdown:
    standstill_velocity_pu_s: 1024
    standstill_timeout_ms: 2000
    disable_timeout_ms: 1500
  receiver:
    expected: false
    lost_timeout_ms: 500
  node_fault_reaction: quick_stop_drives
# end of the generated canopen

# generated from the parameter tables: control
control:
  mode: workspace
  geometry:
    hinge_radius_m: 0.1
    link_length_m: 0.3
    platform_separation_m: 0.33
  alignment:
    heading_deg: 0
    tilt_about_x_deg: 0
    tilt_about_y_deg: 0
  joints:
    min_deg: 5
    max_deg: 65
    max_rate_deg_s: 10
    max_accel_deg_s2: 20
  slew:
    max_rate_deg_s: 5
    max_accel_deg_s2: 5
  track:
    max_rate_deg_s: 8
    max_accel_deg_s2: 8
  gains:
    kp: 0
    ki_1_s: 10
    rest_deadzone_deg: 0.016
    deadzone_fade_rate_deg_s: 0.1
    rest_filter_s: 0.05
    integrator_limit_deg: 1
    integrator_leak_1_s: 0
    velocity_feedforward_s: 0
    accel_feedforward_s2: 0
  stow:
    az_deg: 0
    el_deg: 90
  workspace:
    min_elevation_deg: 10
    min_leg_transmission: 0.25
    min_middle_radius_m: 0.05
    max_condition: 12
    min_forward_rcond: 0.009
  target_lead_ms: 20
  beta_latency_ms: 0.6
  max_beta_age_ms: 30
  max_plausible_error_deg: 2
  mode_transfer_time_s: 1
  fusion_crossover_s: 0
  max_track_points: 100000
# end of the generated control

# generated from the parameter tables: tracking
tracking:
  mode: program
  beamwidth_deg: 1.458
  scan_loss_db: 0.2
  scan_period_s: 2
  cross_axis_time_s: 4
  min_valid_fraction: 0.8
  correction_filter_s: 10
  scan_memory_time_s: 30
  correction_decay_s: 10
  step_fraction: 0.05
  settle_time_s: 0.3
  dwell_time_s: 1
  hysteresis_db: 0.02
  fade_margin_db: 3
  step_memory_time_s: 1800
  memory_window_s: 1800
  sidelobe_guard_db: 0
  expected_peak_dbm: -60
  search_pitch_fraction: 0.5
  search_radius_fraction: 3
  search_speed_deg_s: 0.5
  receiver_latency_ms: 20
# end of the generated tracking

# generated from the parameter tables: supervision
supervision:
  encoder_missing_hold_cycles: 3
  encoder_missing_quick_stop_cycles: 5
  beta_alpha_threshold_deg: 0.5
  beta_alpha_debounce_cycles: 3
  following_error_threshold_deg: 1.1459155902616465
  following_error_debounce_cycles: 2
  command_limited_cycles: 100
# end of the generated supervision

# generated from the parameter tables: loop
loop:
  cycle_ms: 10
  input_window_ms: 3
  rt_priority: 0
  cpus: []
  lock_memory: true
  enable_on_start: true
  shutdown_timeout_s: 5
  telemetry_ring_samples: 4096
# end of the generated loop
