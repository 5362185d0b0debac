name: calibrated-pass
description: "A mount built within its tolerances, calibrated first by the calibration procedure, then a 500 km pass culminating at 70 deg that the calibration has not seen, workspace mode"
tags: [accuracy, pass, as-built, calibrated, mutant-subset]
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 70, heading_deg: 250, culmination_s: 39}
# The mount of seed 1002, whose patent estimator alone misses by 0.099 deg RMS on this pass
# (tools/calibrate/procedure --seed 1002); the bench runs the procedure's ten passes first.
plant: {profile: typical, seed: 1002}
calibration: run
controller: {mode: workspace}
criteria:
  - {metric: pointing_error_rms_deg, max: 0.012, window: {from_s: 20, to_s: 60}, req: CAL-1}
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 20, to_s: 60}, req: PNT-1}
  - {metric: track_error_max_deg, max: 0.01, window: {from_s: 20, to_s: 60}, req: PNT-4}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
