name: mc-typical-overhead-workspace
description: "Mounts built within their tolerances, a 500 km pass through zenith, workspace mode: 20 draws"
tags: [accuracy, pass, monte-carlo, as-built]
xfail: "over 20 typical mounts the p95 of the RMS error is 0.121 deg and of the max 0.180 deg (PNT-5 0.049, PNT-1 0.146): the estimator uses the nominal geometry and the surveyed site and cannot see the drawn heading, levelling, reflector offset and assembly errors; against joint mode on the same mount the RMS ratio is 0.525 in the median draw and 1.18 at p95 (PNT-8 0.2)"
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 90, heading_deg: 30, culmination_s: 39}
# Draw j is plant seed 1000 + j: a mount of its own (geometry, encoder zero offsets, site
# heading and levelling, and the rest of the profile's draws) with its own noise and wind. The
# typical cases share their seeds, so their draw j is the same mount on each pass and mode.
monte_carlo: {draws: 20, seed: 1000}
plant: {profile: typical}
controller: {mode: workspace}
criteria:
  # On 95 % of the mounts built: the beam on the target, and its RMS a third of that.
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 20, to_s: 60}, over_draws: p95, req: PNT-1}
  - {metric: pointing_error_rms_deg, max: 0.049, window: {from_s: 20, to_s: 60}, over_draws: p95, req: PNT-5}
  - {metric: track_error_max_deg, max: 0.01, window: {from_s: 20, to_s: 60}, req: PNT-4}
  # The patent's claim over real mounts: draw by draw against joint mode on the same mount.
  - {metric: pointing_error_rms_deg, against: mc-typical-overhead-joint, max_ratio: 0.2,
     window: {from_s: 20, to_s: 60}, over_draws: p95, req: PNT-8}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
