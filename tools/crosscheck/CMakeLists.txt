# Cross-checks: each plays one implementation against another written apart, and is the one
# place that links both: the controller's closed-form kinematics against the plant's general
# solver, the controller's pass model against the bench's oracle.
zenith_add_test(zenith_kinematics_crosscheck_test
  SOURCES kinematics_crosscheck_test.cpp full_pose_crosscheck_test.cpp
  LIBS zenith_controller_kinematics zenith_plant_kinematics
  LABELS crosscheck)
zenith_add_test(zenith_oracle_pass_crosscheck_test
  SOURCES oracle_pass_crosscheck_test.cpp
  LIBS zenith_bench_oracle zenith_controller_control_sim
  LABELS crosscheck)
