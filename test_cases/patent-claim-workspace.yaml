name: patent-claim-workspace
description: "The patent's claim, the same pass closed in the workspace on the upper encoders (ideal mount)"
tags: [accuracy, pass, patent, ideal-mount]
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 89.9, heading_deg: 30, culmination_s: 39}
plant:
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
controller: {mode: workspace}
criteria:
  - {metric: pointing_error_rms_deg, max: 0.02, window: {from_s: 20, to_s: 60}, req: PNT-2}
  # The claim: closing the loop in the workspace is at least 5x better than joint mode on the
  # same pass (the bench runs patent-claim-joint too when it is not in the campaign).
  - {metric: pointing_error_rms_deg, against: patent-claim-joint, max_ratio: 0.2,
     window: {from_s: 20, to_s: 60}, req: PNT-8}
  - {metric: fault_latches, max: 0, req: SAF-3}
