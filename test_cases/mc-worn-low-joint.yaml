name: mc-worn-low-joint
description: "Mounts due for maintenance (worn gears, noisier encoders), a 500 km pass culminating at 30 deg, joint mode: 20 draws"
tags: [accuracy, pass, monte-carlo, as-built]
xfail: "17 of 20 worn mounts are quick-stopped by the beta-alpha plausibility check (0.5 deg), most at start-up: the p95 of the max error is 61.2 deg (PNT-6 0.365)"
duration_s: 90
trajectory: {kind: pass, max_elevation_deg: 30, heading_deg: 135, culmination_s: 44}
# Draw j is plant seed 2000 + j: a mount of its own (geometry, encoder zero offsets, site
# heading and levelling, and the rest of the profile's draws) with its own noise and wind. The
# worn cases share their seeds, so their draw j is the same mount on each pass and mode.
monte_carlo: {draws: 20, seed: 2000}
plant: {profile: worn}
controller: {mode: joint}
criteria:
  # Degraded operation (joint mode): the link holds on 95 % of the mounts.
  - {metric: pointing_error_max_deg, max: 0.365, window: {from_s: 20, to_s: 70}, over_draws: p95, req: PNT-6}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
