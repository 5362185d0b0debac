name: step-response
description: "From a settled hold, a 10 degree step in workspace mode on an ideal mount: settling against the final target"
tags: [accuracy, step, ideal-mount]
duration_s: 30
trajectory:
  # The hold at el 60 from 1 s: the slew from zenith (30 deg, 7 s) and PNT-3's settling; the
  # step 15 s later, at 16 s of case time.
  kind: step
  from: {az_deg: 0, el_deg: 60}
  to: {az_deg: 0, el_deg: 70}
  at_s: 15
plant:
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
criteria:
  # The step starts from a settled hold: the last 4 s before it.
  - {metric: pointing_error_p95_deg, max: 0.02, window: {from_s: 12, to_s: 16}, req: PNT-7}
  # From the step's command: below 0.02 deg for good within 6 s, and still there at the end.
  - {metric: settle_time_s, max: 6, req: PNT-3}
  - {metric: pointing_error_max_deg, max: 0.02, window: {from_s: 22, to_s: 30}, req: PNT-3}
  - {metric: fault_latches, max: 0, req: SAF-3}
