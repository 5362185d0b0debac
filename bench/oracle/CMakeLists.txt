# The bench's own target for every instant of a case (docs/test-cases.md, "The target"): the
# yardstick of the pointing metrics, so nothing of the controller, neither included nor linked.
add_library(zenith_bench_oracle
  site_direction.cpp pass_model.cpp ephemeris_interpolation.cpp trajectory_targets.cpp
  target_oracle.cpp trajectory_table.cpp scan_centre.cpp)
target_include_directories(zenith_bench_oracle PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_bench_oracle
  PUBLIC zenith_bench_cases Eigen3::Eigen
  PRIVATE zenith_warnings)

zenith_add_test(zenith_bench_oracle_test
  SOURCES test/site_direction_test.cpp test/pass_model_test.cpp
          test/ephemeris_interpolation_test.cpp test/interpolation_cost_test.cpp
          test/target_oracle_test.cpp test/trajectory_table_test.cpp test/no_allocation_test.cpp
          test/scan_centre_test.cpp
  LIBS zenith_bench_oracle zenith_allocation_counter
  LABELS unit)
