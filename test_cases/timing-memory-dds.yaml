name: timing-memory-dds
description: "Real time with memory and cache pressure (stress-ng) beside the plant and the bus, and DDS traffic (ddsperf, 1000 samples/s of 4 KiB) on the case's domain"
tags: [timing, realtime, stress, dds]
time: realtime
duration_s: 15
trajectory: {kind: hold, az_deg: 0, el_deg: 70}
plant: {profile: typical}
load: {cpus: [0], memory_workers: 1, memory_bytes: 256M, cache_workers: 1, dds_rate_hz: 1000, dds_bytes: 4096}
placement:
  controller: {cpus: [1], priority: 80}
  plant: {cpus: [0], priority: 70}
  bus: {cpus: [0], priority: 75}
# The controller's own figures are bounded. The emulated bus (zenith-canbus) is not
# memory-locked and shares CPU 0 with the memory stress: it stalls now and then (SYNC periods of
# up to 17 ms seen at the bus, this VM), which the report shows but this case does not bound.
# Memory pressure costs the odd cycle where the controller's memory is not locked (the ASan
# build of the test suite: its mlockall is a no-op; CI saw 2 misses in 1500 cycles): a stopped
# loop misses them all.
criteria:
  - {metric: deadline_misses, max: 10}
  - {metric: telemetry_lost, max: 0}
  - {metric: wake_latency_max_us, max: 30000}
