name: realtime-timing
description: "Real time on this machine: the 10 ms cycle holds (gross bounds; figures in the report)"
tags: [timing, realtime]
time: realtime
duration_s: 20
trajectory: {kind: hold}
plant: {profile: typical}
criteria:
  - {metric: sync_jitter_max_us, max: 20000}
  - {metric: telemetry_lost, max: 0}
