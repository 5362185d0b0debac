name: frame-loss
description: "1 % of all CAN frames lost during an overhead pass: the controller rides through (ideal mount)"
tags: [faults, bus, pass, ideal-mount]
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 80, heading_deg: 120, culmination_s: 39}
plant:
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
  seed: 11
  # Ideal assembly, so that what the figures show is the fault's effect (asymmetric-geometry
  # measures the geometry's).
faults:
  # Every frame on the bus (SYNC, encoder and drive PDOs, heartbeats) has a 1 % chance of being
  # lost, from 10 s to the end; seeded, so the same frames go every run.
  - {at_s: 10, target: bus, kind: frame_loss, probability: 0.01, seed: 7}
criteria:
  - {metric: pointing_error_rms_deg, max: 0.02, window: {from_s: 20, to_s: 60}, req: PNT-2}
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 20, to_s: 60}, req: PNT-1}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: sync_jitter_p99_us, max: 1000, req: TIM-1}   # a SYNC the bus lost is no jitter
  - {metric: fault_latches, max: 0, req: SAF-3}
