# Plant geometry: the real (erroneous) 3RSR mechanism the plant emulator simulates.
# Read by zenith::plant::load_geometry_file (plant/kinematics/geometry_file.hpp); the same
# `geometry:` mapping is meant to be embedded as a section of the plant emulator's config.
# Every field is optional: absent means nominal (plant/kinematics/nominal_geometry.hpp) or zero
# error. Unknown keys are errors. Frames: base O-xyz (x towards lower hinge 1, z up); upper C-XYZ
# (X towards upper hinge 1, Z along the mechanical boresight). See docs/kinematics.md.
geometry:
  # Nominal dimensions.
  hinge_radius_m: 0.100          # R, both hinge circles
  link_length_m: 0.300           # L, all six links
  platform_separation_m: 0.330   # H = |OC| at the home pose (solver cold start), 0 < H < 2L

  # Platform-wide errors: the hinge circle radius of each platform is R + this.
  lower_hinge_radius_error_m: 0.0
  upper_hinge_radius_error_m: 0.0

  # Reflector (RF) boresight offset from the upper frame's Z: rotations about X then Y, rad.
  boresight_offset_rad: [0.0002, -0.0001]

  # Per-leg errors, either absent or exactly three entries: legs[0] is leg 1 (theta = 0 deg),
  # legs[1] leg 2 (120 deg), legs[2] leg 3 (240 deg). An entry may be empty ({}).
  legs:
    - lower_hinge_offset_m: [0.0, 0.0, 0.0]   # P_1 - (R + dR_lower) e_1, base frame
      upper_hinge_offset_m: [0.0, 0.0, 0.0]   # Q_1 - (R + dR_upper) E_1, upper frame
      lower_axis_tilt_rad: [0.0, 0.0]         # about e_1 (tips the axis out of plane), about z
      upper_axis_tilt_rad: [0.0, 0.0]         # about E_1, about Z
      lower_link_error_m: 0.00005             # lower link is L + this
      upper_link_error_m: 0.0                 # upper link is L + this
    - lower_hinge_offset_m: [0.00002, -0.00001, 0.0]
      upper_axis_tilt_rad: [0.0005, 0.0]
    - {}
