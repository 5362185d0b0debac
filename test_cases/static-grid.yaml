name: static-grid
description: "Points across the workspace on an ideal mount, each held until settled: the held error at each"
tags: [accuracy, grid, ideal-mount]
xfail: "the held error's p95 exceeds PNT-7's 0.02 deg at 8 of the 9 points: 0.055 deg at el 89, 0.022-0.028 deg at the others, 0.016 deg at az 0 el 30; the three encoders' eccentricities, at phases of their own, and the wind floating the legs in their backlash"
duration_s: 178
trajectory:
  kind: points
  # Each dwell: the slew (5 deg/s, 5 deg/s^2: distance / 5 + 1 s), PNT-3's 6 s of settling, and
  # the 4 s judged at its end, rounded up to the second.
  points:
    - {az_deg: 0, el_deg: 89, dwell_s: 11}   # 1 deg from the last: 0.9 s
    - {az_deg: 0, el_deg: 60, dwell_s: 17}   # 29 deg from the last: 6.8 s
    - {az_deg: 120, el_deg: 60, dwell_s: 22}   # 51 deg from the last: 11.3 s
    - {az_deg: 240, el_deg: 60, dwell_s: 22}   # 51 deg from the last: 11.3 s
    - {az_deg: 240, el_deg: 30, dwell_s: 17}   # 30 deg from the last: 7.0 s
    - {az_deg: 180, el_deg: 30, dwell_s: 22}   # 51 deg from the last: 11.3 s
    - {az_deg: 120, el_deg: 30, dwell_s: 22}   # 51 deg from the last: 11.3 s
    - {az_deg: 60, el_deg: 30, dwell_s: 22}   # 51 deg from the last: 11.3 s
    - {az_deg: 0, el_deg: 30, dwell_s: 22}   # 51 deg from the last: 11.3 s
plant:
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
  seed: 2
criteria:
  # The last 4 s of each dwell: settled, the error at that point of the workspace.
  - {metric: pointing_error_p95_deg, max: 0.02, window: {from_s: 8, to_s: 12}, req: PNT-7}   # az 0, el 89
  - {metric: pointing_error_p95_deg, max: 0.02, window: {from_s: 25, to_s: 29}, req: PNT-7}   # az 0, el 60
  - {metric: pointing_error_p95_deg, max: 0.02, window: {from_s: 47, to_s: 51}, req: PNT-7}   # az 120, el 60
  - {metric: pointing_error_p95_deg, max: 0.02, window: {from_s: 69, to_s: 73}, req: PNT-7}   # az 240, el 60
  - {metric: pointing_error_p95_deg, max: 0.02, window: {from_s: 86, to_s: 90}, req: PNT-7}   # az 240, el 30
  - {metric: pointing_error_p95_deg, max: 0.02, window: {from_s: 108, to_s: 112}, req: PNT-7}   # az 180, el 30
  - {metric: pointing_error_p95_deg, max: 0.02, window: {from_s: 130, to_s: 134}, req: PNT-7}   # az 120, el 30
  - {metric: pointing_error_p95_deg, max: 0.02, window: {from_s: 152, to_s: 156}, req: PNT-7}   # az 60, el 30
  - {metric: pointing_error_p95_deg, max: 0.02, window: {from_s: 174, to_s: 178}, req: PNT-7}   # az 0, el 30
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
