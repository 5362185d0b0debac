name: timing-cpu-stress
description: "Real time with both cores under CPU stress (stress-ng), the controller at SCHED_FIFO 80 on CPU 1"
tags: [timing, realtime, stress, mutant-subset]
time: realtime
duration_s: 10
trajectory: {kind: hold, az_deg: 0, el_deg: 70}
plant: {profile: typical}
load: {cpus: [0, 1], cpu_workers: 2, cpu_load_percent: 100}
placement:
  controller: {cpus: [1], priority: 80}
  plant: {cpus: [0], priority: 70}
  bus: {cpus: [0], priority: 75}
# Both cores saturated by stress-ng at normal priority: SCHED_FIFO 80 must keep every timing
# requirement; a loop left at normal priority does not (mutant normal-priority).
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
