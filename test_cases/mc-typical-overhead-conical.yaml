name: mc-typical-overhead-conical
description: "Program track corrected by a conical scan on the beacon, 20 typical mounts on a 500 km pass through zenith"
tags: [tracking, pass, as-built, monte-carlo]
xfail: "over 20 typical mounts the p95 of the scan centre's RMS error is 0.025 deg (TRK-1 0.02; median 0.019, 11 mounts within it): the receiver's scintillation (0.1 dB, corner 0.5 Hz, the scan's own frequency) scatters each circle's estimate; program track alone on the same mounts: mean 0.066, p95 0.121; the mean ratio 0.37 (TRK-7 0.5); acquired within 41 s on every mount (TRK-4 60)"
duration_s: 70
trajectory: {kind: pass, max_elevation_deg: 90, heading_deg: 30, culmination_s: 39}
# Draw j is plant seed 1000 + j, the same mount as in the other typical cases: its heading,
# levelling and reflector offset are what program track alone carries
# (mc-typical-overhead-program, on the same draws).
monte_carlo: {draws: 20, seed: 1000}
plant:
  profile: typical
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
  - {metric: beacon_centre_error_rms_deg, max: 0.02, window: {from_s: 20, to_s: 60}, over_draws: p95, req: TRK-1}
  - {metric: beacon_loss_mean_db, max: 0.2, window: {from_s: 20, to_s: 60}, req: TRK-2}
  - {metric: acquisition_s, max: 60, req: TRK-4}
  # Against program track alone on the same mount, draw by draw.
  - {metric: beacon_centre_error_rms_deg, against: mc-typical-overhead-program, max_ratio: 0.5,
     window: {from_s: 20, to_s: 60}, over_draws: mean, req: TRK-7}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
