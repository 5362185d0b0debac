name: leo-pass-overhead
description: "500 km LEO pass through zenith (max elevation 90 deg), workspace mode (ideal mount)"
tags: [accuracy, pass, mutant-subset, ideal-mount]
duration_s: 70
trajectory:
  kind: pass
  altitude_km: 500
  max_elevation_deg: 90
  heading_deg: 30
  culmination_s: 39
plant:
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
criteria:
  - {metric: pointing_error_rms_deg, max: 0.02, window: {from_s: 20, to_s: 60}, req: PNT-2}
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 20, to_s: 60}, req: PNT-1}
  # The command follows the program track (a late or misread track shows here first).
  - {metric: track_error_max_deg, max: 0.01, window: {from_s: 20, to_s: 60}, req: PNT-4}
  - {metric: compute_p99_us, max: 1000, req: TIM-2}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
