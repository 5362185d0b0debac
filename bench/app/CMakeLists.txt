# zenith-bench, the command. Today it validates and lists the catalogue; the runner follows.
add_library(zenith_bench_app process_configs.cpp)
target_include_directories(zenith_bench_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_bench_app
  PUBLIC zenith_bench_cases
  PRIVATE zenith_plant_app zenith_acu_config zenith_yaml_reader fmt::fmt zenith_warnings)

add_executable(zenith-bench zenith_bench_main.cpp)
target_link_libraries(zenith-bench PRIVATE zenith_bench_app CLI11::CLI11 fmt::fmt zenith_warnings)

# The whole catalogue must stay valid (schema, plant and controller sections).
if(ZENITH_BUILD_TESTS)
  add_test(NAME zenith_bench_validate_catalogue
           COMMAND zenith-bench validate ${PROJECT_SOURCE_DIR}/test_cases)
  set_tests_properties(zenith_bench_validate_catalogue PROPERTIES LABELS unit)
endif()

zenith_add_test(zenith_bench_app_test
  SOURCES test/process_configs_test.cpp
  LIBS zenith_bench_app zenith_yaml_reader
  LABELS unit)
