name: asymmetric-geometry
description: "A misassembled mount: the residual the workspace loop cannot remove, bounded"
tags: [accuracy, geometry]
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 80, heading_deg: 60, culmination_s: 39}
plant:
  profile: misassembled
  seed: 4
  # The mechanism's errors only: the site's are site-survey's to test.
  site: {site_draw: {min_fraction: 0, max_fraction: 0}}
criteria:
  - {metric: pointing_error_max_deg, max: 0.365, window: {from_s: 20, to_s: 60}, req: PNT-6}
  - {metric: fault_latches, max: 0, req: SAF-3}
