name: encoder-spec-limits
description: "Upper encoders at their specification limits: noise 1 LSB, latency 1 ms with jitter (ideal mount)"
tags: [accuracy, sensors, ideal-mount]
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 89.9, heading_deg: 30, culmination_s: 39}
plant:
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
  sensors:
    upper_encoder: {noise_sigma_rad: 9.6e-5, latency_ns: 1000000, latency_jitter_ns: 300000}
criteria:
  # Encoders within their specification are a condition of the field: PNT-2 holds at its limits.
  - {metric: pointing_error_rms_deg, max: 0.02, window: {from_s: 20, to_s: 60}, req: PNT-2}
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 20, to_s: 60}, req: PNT-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
