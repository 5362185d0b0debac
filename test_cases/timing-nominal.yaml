name: timing-nominal
description: "Real time, two cores, no load: the controller alone on CPU 1 at SCHED_FIFO 80, the plant and the bus on CPU 0"
tags: [timing, realtime, stress]
time: realtime
duration_s: 15
trajectory: {kind: hold, az_deg: 0, el_deg: 70}
plant: {profile: typical}
placement:
  controller: {cpus: [1], priority: 80}
  plant: {cpus: [0], priority: 70}
  bus: {cpus: [0], priority: 75}
# Gross bounds only (this is a shared VM): no lost cycle, no lost telemetry, no deadlock (a SYNC
# period off by 15 ms is two lost cycles; single OS spikes here reach 5 ms). The
# figures and their ratio to the OS floor go to docs/PERFORMANCE.md.
criteria:
  - {metric: sync_jitter_max_us, max: 15000}
  - {metric: deadline_misses, max: 0}
  - {metric: telemetry_lost, max: 0}
  - {metric: targets_missed, max: 0}
  - {metric: wake_latency_p99_us, max_ratio_to_os: 50}
