# zenith-bench: cases, the command, the runner, the replay. The kinematics cross-check plays the
# controller's closed form against the plant's general solver.
zenith_add_test(zenith_kinematics_crosscheck_test
  SOURCES crosscheck/kinematics_crosscheck_test.cpp
  LIBS zenith_controller_kinematics zenith_plant_kinematics
  LABELS crosscheck)
add_subdirectory(cases)
add_subdirectory(app)
add_subdirectory(run)
add_subdirectory(replay)
