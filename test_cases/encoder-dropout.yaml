name: encoder-dropout
description: "Encoder 2 falls silent while holding: safe state within 30 ms"
tags: [faults, safety]
duration_s: 10
trajectory: {kind: hold, az_deg: 90, el_deg: 60}
plant: {profile: typical, seed: 5}
faults:
  - {at_s: 5.005, target: encoder_2, kind: dropout}
controller:
  config:
    # Two empty cycles: with ±50 ppm encoder clocks one empty 10 ms window happens, two in a row
    # only when frames stop; three would take up to 40 ms from the fault.
    supervision: {encoder_missing_hold_cycles: 2}
criteria:
  - {metric: fault_detect_ms, max: 30}
  - {metric: safe_state_ms, max: 30}
