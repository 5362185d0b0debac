name: emulated-step-response
description: "test_cases/step-response in real time on socketcan:vcan0 inside tools/vcan-vm: function, not timing"
tags: [vcan, realtime]
xfail: "under the VM's software emulation of the sanitizer build the step settles in 12 s and ends 0.0236 deg off (measured; bounds 10 s and 0.02 deg): the controller now sends its frames one at a time on SocketCAN, each after the echo of the one before, and the emulator delays the echoes by milliseconds"
time: realtime
duration_s: 15
trajectory:
  kind: step
  from: {az_deg: 0, el_deg: 60}
  to: {az_deg: 0, el_deg: 70}
  at_s: 2
plant:
  profile: typical
  physics: {geometry_draw: {max_fraction: 0}}
  sensors: {zero_offset_draw: {max_fraction: 0}}
controller:
  config:
    # Software emulation of the sanitizer build stalls a process for up to 150 ms at times:
    # timeouts and supervision that tolerate such gaps (the drives' RPDO timeout and following
    # error timeout, the heartbeat consumers, missing PDOs), so that the case checks what the bus
    # carries and how the loop closes over it, not the emulator's speed.
    canopen:
      startup: {rpdo_timeout_ms: 1000, following_error_timeout_ms: 1000, heartbeat_timeout_factor: 10}
      cycle: {pdo_missing_limit_cycles: 30}
    supervision: {encoder_missing_hold_cycles: 30, encoder_missing_quick_stop_cycles: 60,
                  beta_alpha_debounce_cycles: 30, following_error_debounce_cycles: 30}
    control: {max_beta_age_ms: 300}
criteria:
  # 4.3-5.5 s in the VM against 2.5 s on a real machine (the emulated loop runs late): the bound
  # catches a slew that never settles.
  - {metric: settle_time_s, max: 10}
  - {metric: pointing_error_max_deg, max: 0.02, window: {from_s: 12, to_s: 15}}
  - {metric: telemetry_lost, max: 0}
