name: controller-restart
description: "The controller is killed mid-pass and restarted: the drives stop safely, it takes the pass up again (ideal mount)"
tags: [faults, safety, pass, ideal-mount]
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 80, heading_deg: 200, culmination_s: 39}
plant:
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
  seed: 12
  # Ideal assembly, so that what the figures show is the fault's effect (asymmetric-geometry
  # measures the geometry's).
faults:
  # SIGKILL: no shutdown. The drives' RPDO timeout quick-stops them; the new controller
  # re-enables them and the bench sends it the pass again.
  - {at_s: 30, target: controller, kind: crash, restart_after_s: 0.5}
criteria:
  - {metric: pointing_error_rms_deg, max: 0.02, window: {from_s: 15, to_s: 29}, req: PNT-2}
  - {metric: pointing_error_rms_deg, max: 0.02, window: {from_s: 40, to_s: 60}, req: PNT-2}
  # Back on the pass within SAF-6's 10 s of the restart (30.5 s): what it commands is what the
  # bench asks for, to PNT-4's figure.
  - {metric: track_error_max_deg, max: 0.01, window: {from_s: 40, to_s: 60}, req: SAF-6}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: targets_outside_limits, max: 0, req: SAF-5}
  - {metric: fault_latches, max: 0, req: SAF-3}
