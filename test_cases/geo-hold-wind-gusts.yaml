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
  # As built (the typical profile's draws): the pointing requirement holds through the gusts.
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 15}, req: PNT-1}
  - {metric: pointing_error_rms_deg, max: 0.049, window: {from_s: 15}, req: PNT-5}
  - {metric: fault_latches, max: 0, req: SAF-3}
