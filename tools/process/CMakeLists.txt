add_library(zenith_process stop_signal.cpp memory_lock.cpp heap_retention.cpp child_exit.cpp
                           spawn.cpp)
target_include_directories(zenith_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_process PRIVATE zenith_warnings)

if(ZENITH_BUILD_TESTS)
  # Without sanitizers: their allocators ignore mallopt (test/heap_retention_probe.cpp).
  add_executable(heap_retention_probe test/heap_retention_probe.cpp heap_retention.cpp)
  target_include_directories(heap_retention_probe PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(heap_retention_probe PRIVATE -fno-sanitize=all)
  target_link_options(heap_retention_probe PRIVATE -fno-sanitize=all)
  zenith_add_test(zenith_process_test
    SOURCES test/heap_retention_test.cpp test/child_exit_test.cpp test/spawn_test.cpp
    LABELS unit)
  target_compile_definitions(zenith_process_test
    PRIVATE ZENITH_HEAP_PROBE="$<TARGET_FILE:heap_retention_probe>")
  target_link_libraries(zenith_process_test PRIVATE zenith_process)
  add_dependencies(zenith_process_test heap_retention_probe)
endif()
