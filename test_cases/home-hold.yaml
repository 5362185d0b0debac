name: home-hold
description: "Hold where the antenna stands after start-up; nothing may move (ideal mount)"
tags: [accuracy, hold, ideal-mount]
xfail: "near zenith the held error's p95 is 0.031 deg (PNT-7: 0.02 deg): the wind floats the legs in their gear backlash there (docs/acu.md), and the three encoders' eccentricities, at phases of their own, no longer cancel"
duration_s: 30
trajectory: {kind: hold}
plant:
  # Geometry as designed: a holding error here is the loop's, not an assembly error the upper
  # encoders cannot see (asymmetric-geometry measures those).
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
criteria:
  - {metric: pointing_error_rms_deg, max: 0.02, window: {from_s: 2}, req: PNT-2}
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 2}, req: PNT-1}
  - {metric: pointing_error_p95_deg, max: 0.02, window: {from_s: 2}, req: PNT-7}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
