# Running a case: processes, the clock, DDS, metrics and the verdict.
add_library(zenith_bench_run case_run.cpp summary_json.cpp junit_xml.cpp)
target_include_directories(zenith_bench_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_bench_run
  PUBLIC zenith_bench_cases
  PRIVATE zenith_bench_app zenith_acu zenith_plant_truth zenith_can_sim zenith_can_log zenith_dds fmt::fmt
          zenith_warnings)
