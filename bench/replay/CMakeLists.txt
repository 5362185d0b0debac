# Replaying a recorded CAN log into a controller: the log in memory with each frame's
# side, the controller's output cut into SYNC cycles, and the comparison of two runs' cycles.
# Pure library; the processes and the bus are zenith-bench's.
add_library(zenith_bench_replay
  log_stream.cpp replay_log.cpp cycles.cpp compare.cpp compare_report.cpp tolerance_spec.cpp)
target_include_directories(zenith_bench_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_bench_replay
  PUBLIC zenith_bench_cases zenith_can_frames zenith_can_log
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt zenith_warnings)

zenith_add_test(zenith_bench_replay_test
  SOURCES test/replay_log_test.cpp test/cycles_test.cpp test/compare_test.cpp
          test/tolerance_spec_test.cpp test/python_can_log_test.cpp test/log_stream_test.cpp
  LIBS zenith_bench_replay zenith_can_frames zenith_can_log nlohmann_json::nlohmann_json
       fmt::fmt
  LABELS unit)

# Counts every allocation (operator new replaced): an executable of its own.
zenith_add_test(zenith_bench_replay_memory_test
  SOURCES test/log_memory_test.cpp
  LIBS zenith_bench_replay zenith_can_frames zenith_can_log
  LABELS unit)
if(TARGET zenith_bench_replay_test)
  target_compile_definitions(zenith_bench_replay_test PRIVATE
    ZENITH_REPLAY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    ZENITH_SYSTEM_PYTHON="/usr/bin/python3")
endif()

# The replay's processes: the bus, the controller under test, the bench as the plant's stand-in.
add_library(zenith_bench_replay_run replay_session.cpp log_import.cpp)
target_include_directories(zenith_bench_replay_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_bench_replay_run
  PUBLIC zenith_bench_replay zenith_bench_run
  PRIVATE zenith_dds_contract zenith_plant_kinematics zenith_can_sim zenith_dds
          fmt::fmt zenith_warnings)

zenith_add_test(zenith_bench_replay_run_test
  SOURCES test/log_import_test.cpp
  LIBS zenith_bench_replay_run zenith_bench_cases zenith_can_frames zenith_can_log
  LABELS unit)
