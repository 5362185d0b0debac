name: pass-conical-scan
description: "A typical mount on a 500 km pass through zenith: program track corrected by a conical scan on the beacon"
tags: [tracking, pass, as-built, mutant-subset]
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 90, heading_deg: 30, culmination_s: 39}
# Draw 2 of the typical Monte Carlo cases: its heading, levelling and reflector offset are what
# the program track alone carries (mc-typical-overhead-program).
plant:
  profile: typical
  seed: 1002
  antenna: {}
  beacon: {kind: track, from: trajectory}
  receiver: {}
# The scan starts at 5 s, from program track alone (TRK-4).
tracking: {mode: conical, at_s: 5}
controller:
  mode: workspace
  config:
    # The dish's measured beamwidth, a scan sized for 0.16 dB (TRK-2's 0.2 less a margin for the
    # pointing error), and the receiver's delay: its 100 ms average's middle plus 5 ms.
    tracking: {beamwidth_deg: 1.38, scan_loss_db: 0.16, correction_filter_s: 5, receiver_latency_ms: 55}
criteria:
  - {metric: beacon_centre_error_rms_deg, max: 0.02, window: {from_s: 20, to_s: 60}, req: TRK-1}
  - {metric: beacon_loss_mean_db, max: 0.2, window: {from_s: 20, to_s: 60}, req: TRK-2}
  - {metric: acquisition_s, max: 60, req: TRK-4}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
