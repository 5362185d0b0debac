name: realtime-timing
description: "Real time on this machine: the 10 ms cycle holds (gross bounds; figures in the report)"
tags: [timing, realtime]
time: realtime
duration_s: 10
trajectory: {kind: hold}
plant: {profile: typical}
# As started, no placement: the controller's own configuration (normal priority, any CPU), as a
# user gets it without tuning. TIM-1 and TIM-4 assume the real-time placement (timing-nominal);
# here the cycle must not drift, compute in time and lose nothing.
criteria:
  - {metric: compute_p99_us, max: 1000, req: TIM-2}
  - {metric: sync_period_p50_us, min: 9990, req: TIM-3}   # no drift
  - {metric: sync_period_p50_us, max: 10010, req: TIM-3}
  - {metric: target_latency_p99_us, max: 5000, req: TIM-7}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: sync_stamp_error_max_us, max: 100, req: TEL-2}
