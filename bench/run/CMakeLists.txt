# What a session with the plant and a controller is made of, apart from any case: child
# processes, the command writer and its acknowledgements, the bus flood. The controller's
# process tests build their bench on it too (controller/acu/test/acu_bench.hpp).
add_library(zenith_bench_session child_process.cpp command_sender.cpp bus_flood.cpp)
target_include_directories(zenith_bench_session PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_bench_session
  PUBLIC zenith_dds_contract zenith_can_bus zenith_can_sim zenith_dds
  PRIVATE fmt::fmt zenith_process zenith_warnings)

# Running a case: processes, the clock, DDS, metrics and the verdict.
add_library(zenith_bench_run
  case_run.cpp case_verdict.cpp case_session.cpp case_children.cpp case_station.cpp case_crash.cpp case_commands.cpp case_metrics.cpp tracking_metrics.cpp station_metrics.cpp station_client.cpp outcome_json.cpp case_artifacts.cpp
  comparisons.cpp bus_choice.cpp placement.cpp case_slots.cpp load_processes.cpp
  os_floor.cpp summary_json.cpp junit_xml.cpp huge_pages.cpp monte_carlo.cpp
  atomic_file.cpp process_memory.cpp record_coverage.cpp sample_stream.cpp plant_calibration.cpp)
target_include_directories(zenith_bench_run PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(zenith_bench_run PRIVATE
  ZENITH_LOOPBACK_PRELOAD="$<TARGET_FILE:zenith_loopback_preload>")
add_dependencies(zenith_bench_run zenith_loopback_preload)
target_link_libraries(zenith_bench_run
  PUBLIC zenith_bench_session zenith_bench_cases zenith_bench_oracle zenith_dds_contract zenith_can_bus zenith_can_sim
         zenith_dds
  PRIVATE zenith_bench_app zenith_plant_core zenith_can_log nlohmann_json::nlohmann_json fmt::fmt
          zenith_warnings)

zenith_add_test(zenith_bench_run_test
  SOURCES test/case_metrics_test.cpp test/case_commands_test.cpp test/comparisons_test.cpp
          test/bus_choice_test.cpp test/os_floor_test.cpp test/load_placement_test.cpp
          test/huge_pages_test.cpp test/monte_carlo_test.cpp
          test/record_coverage_test.cpp test/atomic_file_test.cpp test/sample_stream_test.cpp
          test/tracking_metrics_test.cpp test/plant_calibration_test.cpp test/case_slots_test.cpp
          test/station_metrics_test.cpp test/station_client_test.cpp test/outcome_json_test.cpp
          test/fixed_format_test.cpp test/sample_stats_test.cpp
  LIBS zenith_bench_run nlohmann_json::nlohmann_json
  LABELS unit)

# A session with the real processes (its start and end; the cases run whole in bench/app).
zenith_add_test(zenith_bench_session_test
  SOURCES test/case_session_test.cpp
  LIBS zenith_bench_run zenith_bench_app
  LABELS integration)
if(ZENITH_BUILD_TESTS)
  target_compile_definitions(zenith_bench_session_test
    PRIVATE ZENITH_ACU_PATH="$<TARGET_FILE:zenith-acu>"
            ZENITH_PLANT_PATH="$<TARGET_FILE:zenith-plant>"
            ZENITH_CANBUS_PATH="$<TARGET_FILE:zenith-canbus>")
  add_dependencies(zenith_bench_session_test zenith-acu zenith-plant zenith-canbus)
endif()
