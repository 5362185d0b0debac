name: timing-cpu-stress
description: "Real time with both cores under CPU stress (stress-ng), the controller at SCHED_FIFO 80 on CPU 1"
tags: [timing, realtime, stress]
time: realtime
duration_s: 15
trajectory: {kind: hold, az_deg: 0, el_deg: 70}
plant: {profile: typical}
load: {cpus: [0, 1], cpu_workers: 2, cpu_load_percent: 100}
placement:
  controller: {cpus: [1], priority: 80}
  plant: {cpus: [0], priority: 70}
  bus: {cpus: [0], priority: 75}
criteria:
  - {metric: sync_jitter_max_us, max: 250000}
  - {metric: deadline_misses, max: 20}
  - {metric: telemetry_lost, max: 0}
  - {metric: targets_missed, max: 5}
  - {metric: wake_latency_p99_us, max_ratio_to_os: 50}
