name: patent-claim-joint
description: "The patent's claim, baseline: the overhead pass in joint mode (prior art) (ideal mount)"
tags: [accuracy, pass, patent, ideal-mount]
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 89.9, heading_deg: 30, culmination_s: 39}
plant:
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
controller: {mode: joint}
criteria:
  # patent-claim-workspace compares itself with this run (at least 5x better).
  # Joint mode is the controller's degraded operation: the link must hold.
  - {metric: pointing_error_max_deg, max: 0.365, window: {from_s: 20, to_s: 60}, req: PNT-6}
  - {metric: fault_latches, max: 0, req: SAF-3}
