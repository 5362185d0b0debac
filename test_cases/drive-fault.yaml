name: drive-fault
description: "Drive 1 faults (over-current EMCY) while tracking: every drive stops"
tags: [faults, safety, mutant-subset]
duration_s: 12
trajectory: {kind: scan, start: {az_deg: 0, el_deg: 50}, rate_deg_s: {az: 2, el: 0}, duration_s: 10}
plant:
  profile: typical
  seed: 6
  truth: {rate_hz: 1000}   # the safe state to the millisecond
faults:
  - {at_s: 6, target: drive_1, kind: drive_fault, emcy_code: 0x2310}
criteria:
  - {metric: fault_detect_ms, max: 30, req: SAF-1}
  # Every drive stopped (disabled, quick stop or fault), as the plant's truth shows: frozen
  # targets are not enough beside a faulted leg.
  - {metric: drives_stopped_ms, max: 500, req: SAF-4}
  - {metric: safe_state_ms, max: 500, req: SAF-2}
  - {metric: targets_outside_limits, max: 0, req: SAF-5}
