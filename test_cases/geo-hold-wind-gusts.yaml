name: geo-hold-wind-gusts
description: "Hold a GEO satellite (az 180, el 40) through two wind gusts"
tags: [accuracy, hold, wind]
duration_s: 60
trajectory: {kind: hold, az_deg: 180, el_deg: 40}
plant: {profile: typical, seed: 3}
faults:
  - {at_s: 20, duration_s: 5, target: mechanism, kind: wind_gust, speed_m_s: 12}
  - {at_s: 40, duration_s: 3, target: mechanism, kind: wind_gust, speed_m_s: 18}
criteria:
  - {metric: pointing_error_max_deg, max: 0.2, window: {from_s: 15}}
  - {metric: fault_latches, max: 0}   # the loop never gave up
