name: drive-fault
description: "Drive 1 faults (over-current EMCY) while tracking: every drive stops"
tags: [faults, safety]
duration_s: 12
trajectory: {kind: scan, start: {az_deg: 0, el_deg: 50}, rate_deg_s: {az: 2, el: 0}, duration_s: 10}
plant: {profile: typical, seed: 6}
faults:
  - {at_s: 6, target: drive_1, kind: drive_fault, emcy_code: 0x2310}
criteria:
  - {metric: fault_detect_ms, max: 30}
  - {metric: safe_state_ms, max: 500}
