name: timing-normal-priority
description: "What the real-time settings buy: the same CPU stress with every process at normal priority"
tags: [timing, realtime, stress]
time: realtime
duration_s: 10
trajectory: {kind: hold, az_deg: 0, el_deg: 70}
plant: {profile: typical}
load: {cpus: [0, 1], cpu_workers: 2, cpu_load_percent: 100}
placement:
  controller: {cpus: [1], priority: 0}
  plant: {cpus: [0], priority: 0}
  bus: {cpus: [0], priority: 0}
# What the real-time settings buy: the stress of timing-cpu-stress with every process at normal
# priority. TIM-1 does not apply (the configured priority is the normal one); the case checks
# that the stress matters: without SCHED_FIFO the jitter is at least twice that of
# timing-cpu-stress (a stress that a normal-priority loop shrugs off would prove nothing there).
criteria:
  - {metric: sync_jitter_p99_us, against: timing-cpu-stress, min_ratio: 2, req: BEN-1}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  # At normal priority under full stress the controller may miss encoder frames, latch a fault
  # and refuse the hold: that is part of what this case shows, so its one command's refusal is
  # not judged here (it is everywhere else).
  - {metric: commands_refused, max: 1, req: BEN-2}
