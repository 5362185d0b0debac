# The calibration: the pointing model of the mount as built and its fit from sightings. Offline
# (it allocates and throws); the controller's per-cycle part is controller/kinematics.
zenith_controller_library(zenith_controller_calibration
  SOURCES
    calibration_file.cpp
    calibration_fit.cpp
    pointing_model.cpp
  PUBLIC zenith_controller_kinematics zenith_controller_control Eigen3::Eigen
  PRIVATE zenith_yaml_reader fmt::fmt)

zenith_add_test(zenith_controller_calibration_test
  SOURCES
    test/calibration_file_test.cpp
    test/calibration_fit_test.cpp
    test/pointing_model_test.cpp
  LIBS zenith_controller_calibration zenith_yaml_reader
  LABELS controller)
