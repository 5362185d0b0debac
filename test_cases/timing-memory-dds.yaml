name: timing-memory-dds
description: "Real time with memory and cache pressure (stress-ng) beside the plant and the bus, and DDS traffic (ddsperf, 1000 samples/s of 4 KiB) on the case's domain"
tags: [timing, realtime, stress, dds]
time: realtime
duration_s: 10
trajectory: {kind: hold, az_deg: 0, el_deg: 70}
plant: {profile: typical}
load: {cpus: [0], memory_workers: 1, memory_bytes: 256M, cache_workers: 1, dds_rate_hz: 1000, dds_bytes: 4096}
placement:
  controller: {cpus: [1], priority: 80}
  plant: {cpus: [0], priority: 70}
  bus: {cpus: [0], priority: 75}
# Memory and cache pressure beside the plant and the bus, and foreign DDS traffic on the case's
# domain: the loop on CPU 1 keeps every timing requirement.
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
