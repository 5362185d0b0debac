name: timing-bus-load
description: "Real time with the bus at 70 % load from a low-priority flooding node"
tags: [timing, realtime, stress, bus]
time: realtime
duration_s: 15
trajectory: {kind: hold, az_deg: 0, el_deg: 70}
plant: {profile: typical}
load: {bus_load: 0.7, bus_flood_id: 0x7F0}
placement:
  controller: {cpus: [1], priority: 80}
  plant: {cpus: [0], priority: 70}
  bus: {cpus: [0], priority: 75}
criteria:
  - {metric: bus_load, min: 0.6}
  - {metric: sync_jitter_max_us, max: 250000}
  - {metric: deadline_misses, max: 20}
  - {metric: telemetry_lost, max: 0}
  - {metric: target_latency_max_us, max: 9000}
