name: mc-typical-overhead-program
description: "Program track alone on the beacon, 20 typical mounts on a 500 km pass through zenith: what the conical scan corrects"
tags: [tracking, pass, as-built, monte-carlo]
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 90, heading_deg: 30, culmination_s: 39}
# Draw j is plant seed 1000 + j, the same mount as in mc-typical-overhead-conical: the
# yardstick of its correction (TRK-7).
monte_carlo: {draws: 20, seed: 1000}
plant:
  profile: typical
  antenna: {}
  beacon: {kind: track, from: trajectory}
  receiver: {}
# Program track alone, judged as the scan is: the true boresight averaged over 2 s.
tracking: {mode: program, at_s: 5, centre_period_s: 2}
controller:
  mode: workspace
  config:
    # The dish's measured beamwidth, a scan sized for 0.16 dB (TRK-2's 0.2 less a margin for the
    # pointing error), and the receiver's delay: its 100 ms average's middle plus 5 ms.
    tracking: {beamwidth_deg: 1.38, scan_loss_db: 0.16, correction_filter_s: 5, receiver_latency_ms: 55}
criteria:
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
