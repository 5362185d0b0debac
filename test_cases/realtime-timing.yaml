name: realtime-timing
description: "Real time on this machine: the 10 ms cycle holds (gross bounds; figures in the report)"
tags: [timing, realtime]
time: realtime
duration_s: 20
trajectory: {kind: hold}
plant: {profile: typical}
# As started, no placement: at normal priority on this shared VM a SYNC comes up to 30 ms late
# now and then (CI saw it); timing-nominal has the real-time settings. This case only catches a
# stopped loop or lost telemetry.
criteria:
  - {metric: sync_jitter_max_us, max: 100000}
  - {metric: telemetry_lost, max: 0}
