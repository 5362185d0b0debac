name: ephemeris-pass
description: "A 550 km pass from a tracking program's table (1 s rows), rising from 5 deg: the controller leaves out the rows below its reach and tracks the rest (ideal mount)"
tags: [accuracy, pass, ephemeris, mutant-subset, ideal-mount]
duration_s: 400
trajectory:
  # The table as a tracking program writes it, from acquisition of signal at 5 deg elevation
  # (below the mount's 10 deg limit until 59 s) through culmination at 70 deg (about 295 s).
  # The bench sends it as it is; the controller says which rows it left out.
  kind: ephemeris
  file: ephemeris-pass.csv
plant:
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
  # Ideal assembly and site, so that what the figures show is the tracking (asymmetric-geometry
  # measures the geometry's errors).
criteria:
  # From 80 s: the mount has reached the first row it can (59 s) and acquired the track.
  - {metric: pointing_error_rms_deg, max: 0.02, window: {from_s: 80, to_s: 398}, req: PNT-2}
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 80, to_s: 398}, req: PNT-1}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
