name: leo-pass-low
description: "500 km LEO pass culminating at 30 deg elevation, heading south-east (ideal mount)"
tags: [accuracy, pass, ideal-mount]
duration_s: 120
trajectory: {kind: pass, max_elevation_deg: 30, heading_deg: 135, culmination_s: 59}
plant:
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
criteria:
  - {metric: pointing_error_rms_deg, max: 0.02, window: {from_s: 30, to_s: 90}, req: PNT-2}
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 30, to_s: 90}, req: PNT-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
