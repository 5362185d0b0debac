# The controller's tracking algorithms (program track, conical scan, cross scan, step track) and
# the beam model that stands in for the receiver in their tests. Pure computation, no I/O;
# Tracker::step() never allocates or throws.
zenith_controller_library(zenith_controller_tracking MUTATION_POINTS
  SOURCES
    beam_model.cpp
    boresight_history.cpp
    conical_scan.cpp
    fade_guard.cpp
    cross_scan.cpp
    level_fits.cpp
    memory_track.cpp
    scan_correction.cpp
    spiral_search.cpp
    step_track.cpp
    tracker.cpp
    tracking_config.cpp
    tracking_params.cpp
  PUBLIC zenith_controller_kinematics zenith_param_table Eigen3::Eigen)

zenith_add_test(zenith_controller_tracking_test
  SOURCES
    test/conical_scan_test.cpp
    test/cross_scan_test.cpp
    test/step_track_test.cpp
    test/tracker_test.cpp
    test/tracking_loop.cpp
  LIBS zenith_controller_tracking zenith_allocation_counter
  LABELS unit)

zenith_add_benchmark(zenith_controller_tracking_bench
  SOURCES bench/tracker_step_bench.cpp test/tracking_loop.cpp
  LIBS zenith_controller_tracking)

# The mutants' hooks, with the mutant off and on (the twin exists in test builds).
if(TARGET zenith_controller_tracking_mutant)
  zenith_add_test(zenith_controller_tracking_mutant_test
    SOURCES test/tracking_mutants_test.cpp test/tracking_loop.cpp
    LIBS zenith_controller_tracking_mutant
    LABELS unit)
endif()
