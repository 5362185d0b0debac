name: timing-bus-load
description: "Real time with the bus at 70 % load from a low-priority flooding node"
tags: [timing, realtime, stress, bus]
time: realtime
duration_s: 10
trajectory: {kind: hold, az_deg: 0, el_deg: 70}
plant: {profile: typical}
load: {bus_load: 0.7, bus_flood_id: 0x7F0}
placement:
  controller: {cpus: [1], priority: 80}
  plant: {cpus: [0], priority: 70}
  bus: {cpus: [0], priority: 75}
# The bus at 70 % from a flooding node below every ACU frame in priority: the ACU's frames win
# arbitration, so every timing requirement holds, the targets' latency (TIM-7) too. The bench
# checks that the flood ran as declared (a run below 90 % of it is an error, not a verdict).
criteria:
  - {metric: sync_jitter_p99_us, max: 1000, req: TIM-1}
  - {metric: compute_p99_us, max: 1000, req: TIM-2}
  - {metric: sync_period_p50_us, min: 9990, req: TIM-3}   # no drift
  - {metric: sync_period_p50_us, max: 10010, req: TIM-3}
  - {metric: deadline_misses, max: 1, req: TIM-4}   # <= 0.1 % of the 1000 cycles
  - {metric: targets_missed, max: 1, req: TIM-4}
  - {metric: loop_page_faults, max: 0, req: TIM-5}
  - {metric: wake_latency_p99_us, max_ratio_to_os: 10, req: TIM-6}
  - {metric: target_latency_p99_us, max: 5000, req: TIM-7}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: sync_stamp_error_max_us, max: 100, req: TEL-2}
