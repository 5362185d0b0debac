name: geo-step-track-day
description: "Step track on a geostationary satellite inclined 0.5 deg, over a whole day: its figure-of-eight and its drift"
tags: [tracking, geo, as-built, long]
duration_s: 86400
# One kept sample a second and no bus.log: a day at the full record would be some 10 GB
# (docs/test-cases.md, "record").
record: {every_s: 1, bus_log: false}
# The antenna is told to hold the satellite's mean position (the plant's default beacon, 13 deg
# E seen from 48.1 deg N 11.6 deg E: az 178.1 el 34.8); the satellite swings about it by some
# +-0.6 deg a day, 2 dB at the extremes for a fixed dish (TRK-3's rationale).
trajectory: {kind: hold, az_deg: 178.1, el_deg: 34.8}
plant:
  profile: typical
  seed: 1005
  antenna: {}
  beacon: {kind: geostationary, inclination_deg: 0.5, drift_deg_per_day: 0.02}
  receiver: {}
tracking: {mode: step, at_s: 30}
controller:
  mode: workspace
  config:
    tracking: {beamwidth_deg: 1.38, receiver_latency_ms: 55, sidelobe_guard_db: 10, expected_peak_dbm: -70}
criteria:
  - {metric: beacon_loss_p99_db, max: 0.3, window: {from_s: 600, to_s: 86400}, req: TRK-3}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
