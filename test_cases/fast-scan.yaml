name: fast-scan
description: "An elevation scan at 4 deg/s down from near zenith on an ideal mount: the estimate must not lag the mechanism"
tags: [accuracy, scan, mutant-subset, ideal-mount]
duration_s: 16
trajectory:
  kind: scan
  start: {az_deg: 200, el_deg: 89}
  rate_deg_s: {az: 0, el: -4}
  duration_s: 12
plant:
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
criteria:
  # From 7 s: the mount has caught the scan up from zenith (by 6 s; it slews at 5 deg/s at most).
  - {metric: pointing_error_rms_deg, max: 0.02, window: {from_s: 7, to_s: 13}, req: PNT-2}
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 7, to_s: 13}, req: PNT-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
