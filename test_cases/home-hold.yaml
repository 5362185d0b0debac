name: home-hold
description: "Hold where the antenna stands after start-up; nothing may move"
tags: [accuracy, hold]
duration_s: 30
trajectory: {kind: hold}
plant: {profile: typical, seed: 1}
criteria:
  - {metric: pointing_error_max_deg, max: 0.03, window: {from_s: 2}}
  - {metric: telemetry_lost, max: 0}
  - {metric: deadline_misses, max: 0}
