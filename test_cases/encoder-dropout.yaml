name: encoder-dropout
description: "Encoder 2 falls silent while holding: detected within 30 ms, the drives on frozen targets within 40 ms"
tags: [faults, safety, mutant-subset]
xfail: "with the controller's default debounce (3 empty cycles) the dropout is detected after 35 ms and the drives hold after 47 ms (SAF-1 30 ms, SAF-2 40 ms); 2 cycles meets both but latches a hold on a chance pair of lost encoder frames under frame-loss's 1 % loss, and the hold stays latched until a fault reset"
duration_s: 10
trajectory: {kind: hold, az_deg: 90, el_deg: 60}
plant:
  profile: typical
  seed: 5
  truth: {rate_hz: 1000}   # the safe state to the millisecond
faults:
  - {at_s: 5.005, target: encoder_2, kind: dropout}
# The controller as it ships: its default supervision must meet SAF-1 and SAF-2.
criteria:
  - {metric: fault_detect_ms, max: 30, req: SAF-1}
  - {metric: safe_state_ms, max: 40, req: SAF-2}   # a hold: the drives on frozen targets
