# Controller-side kinematics: closed form, no I/O, no allocation or exceptions per cycle.
zenith_controller_library(zenith_controller_kinematics MUTATION_POINTS
  SOURCES
    boresight.cpp
    estimator.cpp
    forward_conditioning.cpp
    full_geometry.cpp
    full_pose_solver.cpp
    inverse_kinematics.cpp
    mount_geometry.cpp
  PUBLIC Eigen3::Eigen
  PRIVATE fmt::fmt)

zenith_add_test(zenith_controller_kinematics_test
  SOURCES
    test/boresight_test.cpp
    test/estimator_test.cpp
    test/forward_conditioning_test.cpp
    test/full_pose_solver_test.cpp
    test/inverse_kinematics_test.cpp
    test/no_allocation_test.cpp
  LIBS zenith_controller_kinematics zenith_allocation_counter
  LABELS controller)

zenith_add_benchmark(zenith_controller_kinematics_bench
  SOURCES bench/kinematics_bench.cpp
  LIBS zenith_controller_kinematics)
