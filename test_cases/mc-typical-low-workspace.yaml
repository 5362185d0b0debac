name: mc-typical-low-workspace
description: "Mounts built within their tolerances, a 500 km pass culminating at 30 deg, workspace mode: 20 draws"
tags: [accuracy, pass, monte-carlo, as-built]
xfail: "2 of 20 typical mounts are quick-stopped by the controller's beta-alpha plausibility check (0.5 deg) at about 13 s of the low pass, so the p95 of the max error is 26.2 deg; on the other 18 the RMS error is 0.029-0.231 deg (PNT-5 0.049), the heading error showing in full at 30 deg elevation; the ratio to joint mode is 0.679 in the median draw (PNT-8 0.2)"
duration_s: 90
trajectory: {kind: pass, max_elevation_deg: 30, heading_deg: 135, culmination_s: 44}
# Draw j is plant seed 1000 + j: a mount of its own (geometry, encoder zero offsets, site
# heading and levelling, and the rest of the profile's draws) with its own noise and wind. The
# typical cases share their seeds, so their draw j is the same mount on each pass and mode.
monte_carlo: {draws: 20, seed: 1000}
plant: {profile: typical}
controller: {mode: workspace}
criteria:
  # On 95 % of the mounts built: the beam on the target, and its RMS a third of that.
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 20, to_s: 70}, over_draws: p95, req: PNT-1}
  - {metric: pointing_error_rms_deg, max: 0.049, window: {from_s: 20, to_s: 70}, over_draws: p95, req: PNT-5}
  - {metric: track_error_max_deg, max: 0.01, window: {from_s: 20, to_s: 70}, req: PNT-4}
  # The patent's claim over real mounts: draw by draw against joint mode on the same mount.
  - {metric: pointing_error_rms_deg, against: mc-typical-low-joint, max_ratio: 0.2,
     window: {from_s: 20, to_s: 70}, over_draws: p95, req: PNT-8}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
