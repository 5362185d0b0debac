name: mc-misassembled-overhead-workspace
description: "Misassembled mounts (every error at 1 to 1.5 x its tolerance), a 500 km pass through zenith, workspace mode: 20 draws"
tags: [accuracy, pass, monte-carlo, misassembled]
xfail: "5 of 20 misassembled mounts are quick-stopped by the beta-alpha plausibility check (0.5 deg): the p95 of the max error is 17.1 deg (PNT-6 0.365); on the other 15 it is at most 0.358 deg"
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 90, heading_deg: 30, culmination_s: 39}
# Draw j is plant seed 3000 + j: a mount of its own (geometry, encoder zero offsets, site
# heading and levelling, and the rest of the profile's draws) with its own noise and wind. The
# misassembled cases share their seeds, so their draw j is the same mount on each pass and mode.
monte_carlo: {draws: 20, seed: 3000}
plant: {profile: misassembled}
controller: {mode: workspace}
criteria:
  # Degraded operation (a misassembled mount): the link holds on 95 % of the mounts.
  - {metric: pointing_error_max_deg, max: 0.365, window: {from_s: 20, to_s: 60}, over_draws: p95, req: PNT-6}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
