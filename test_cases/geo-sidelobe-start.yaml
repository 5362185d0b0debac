name: geo-sidelobe-start
description: "Step track on a geostationary beacon from a start 2.2 deg off, on the first sidelobe: the guard searches for the main lobe"
tags: [tracking, geo, as-built, mutant-subset]
duration_s: 720
# The beacon (the plant's default: 13 deg E seen from 48.1 deg N 11.6 deg E, az 178.1 el 34.8)
# 2.2 deg below where the antenna is told to look: on the ring of the first sidelobe (2.189 deg
# off axis, -22.9 dB; docs/plant-rf.md), where a step track alone would climb and stay.
trajectory: {kind: hold, az_deg: 178.1, el_deg: 37.0}
plant:
  profile: typical
  seed: 1004
  antenna: {}
  beacon: {kind: geostationary}
  receiver: {}
tracking: {mode: step, at_s: 30}
controller:
  mode: workspace
  config:
    # The guard knows the beacon's level on the main lobe's peak; 10 dB below it is no main lobe.
    tracking: {beamwidth_deg: 1.38, receiver_latency_ms: 55, sidelobe_guard_db: 10, expected_peak_dbm: -70}
criteria:
  - {metric: beacon_loss_p99_db, max: 0.3, window: {from_s: 630, to_s: 720}, req: TRK-6}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
