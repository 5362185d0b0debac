name: site-survey
description: "A mount set up at heading 35 deg and not quite level, surveyed: the controller is told the site, and points on the sky as well as on a level mount (ideal mount)"
tags: [accuracy, pass, alignment, mutant-subset, ideal-mount]
duration_s: 70
trajectory:
  kind: pass
  altitude_km: 500
  max_elevation_deg: 75
  heading_deg: 120
  culmination_s: 39
plant:
  profile: typical
  ideal_mount: true   # built, assembled and sited exactly; real drives and encoders
  # The true site, as the survey found it (a levelling error well above the tolerance, so that
  # each tilt's sign shows on the sky); the ideal mount draws no residual beyond it.
  site:
    heading_deg: 35
    tilt_about_x_deg: 0.3
    tilt_about_y_deg: -0.2
controller:
  config:
    control:
      alignment: {heading_deg: 35, tilt_about_x_deg: 0.3, tilt_about_y_deg: -0.2}
criteria:
  # The site is known exactly: the ideal-mount figure applies.
  - {metric: pointing_error_rms_deg, max: 0.02, window: {from_s: 20, to_s: 60}, req: PNT-2}
  - {metric: pointing_error_max_deg, max: 0.146, window: {from_s: 20, to_s: 60}, req: PNT-1}
  - {metric: telemetry_lost, max: 0, req: TEL-1}
  - {metric: fault_latches, max: 0, req: SAF-3}
