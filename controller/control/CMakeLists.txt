# The controller's control law: frames, trajectories, command validation, the workspace loop,
# and a simple in-process mount model for closed-loop tests. Pure computation, no I/O; step()
# never allocates or throws.
zenith_controller_library(zenith_controller_control MUTATION_POINTS
  SOURCES
    beta_samples.cpp
    command_validation.cpp
    control_config.cpp
    control_params.cpp
    control_law.cpp
    joint_target_limiter.cpp
    program_track.cpp
    reference_sample.cpp
    simple_mount_model.cpp
    site_frame.cpp
    site_tangent.cpp
    slew_profile.cpp
    tangent_pi.cpp
    trajectory.cpp
  PUBLIC zenith_controller_kinematics zenith_param_table Eigen3::Eigen
  PRIVATE fmt::fmt)

# The control law closed around the simple model, and satellite passes: tests, tuning, benchmark.
# Not part of zenith-acu, so it has no mutant twin.
add_library(zenith_controller_control_sim closed_loop.cpp overhead_pass.cpp scenarios.cpp)
target_link_libraries(zenith_controller_control_sim
  PUBLIC zenith_controller_control
  PRIVATE zenith_warnings)

# Prints the closed-loop figures of docs/control-tuning.md.
add_executable(zenith-control-tuning tools/control_tuning_main.cpp)
target_link_libraries(zenith-control-tuning PRIVATE zenith_controller_control_sim fmt::fmt
                                                    zenith_warnings)

zenith_add_test(zenith_controller_control_test
  SOURCES
    test/calibrated_estimate_test.cpp
    test/closed_loop_test.cpp
    test/command_validation_test.cpp
    test/control_law_test.cpp
    test/fusion_test.cpp
    test/loop_parts_test.cpp
    test/simple_mount_model_test.cpp
    test/site_frame_test.cpp
    test/site_tangent_test.cpp
    test/trajectory_test.cpp
  LIBS zenith_controller_control_sim zenith_allocation_counter
  LABELS unit)

zenith_add_benchmark(zenith_controller_control_bench
  SOURCES bench/control_step_bench.cpp
  LIBS zenith_controller_control_sim)
