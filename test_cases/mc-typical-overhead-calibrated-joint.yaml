name: mc-typical-overhead-calibrated-joint
description: "Mounts built within their tolerances, each calibrated first, a 500 km pass through zenith, joint mode: the drives' loops with the calibrated model, 20 draws"
tags: [accuracy, pass, monte-carlo, as-built, calibrated]
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 90, heading_deg: 30, culmination_s: 39}
# The draws and calibrations of mc-typical-overhead-calibrated: joint mode's targets come from
# the calibrated model's inverse, but no upper encoder closes the loop.
monte_carlo: {draws: 20, seed: 1000}
plant: {profile: typical}
calibration: run
controller: {mode: joint}
criteria:
  # Degraded operation (joint mode): the link holds on 95 % of the mounts.
  - {metric: pointing_error_max_deg, max: 0.365, window: {from_s: 20, to_s: 60}, over_draws: p95, req: PNT-6}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
