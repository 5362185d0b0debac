add_library(zenith_process stop_signal.cpp memory_lock.cpp heap_retention.cpp heap_trimmer.cpp)
target_include_directories(zenith_process PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(zenith_process PUBLIC Threads::Threads PRIVATE zenith_warnings)

if(ZENITH_BUILD_TESTS)
  # Without sanitizers: their allocators ignore mallopt (test/heap_retention_probe.cpp).
  add_executable(heap_retention_probe test/heap_retention_probe.cpp heap_retention.cpp)
  add_executable(heap_trim_probe test/heap_trim_probe.cpp heap_retention.cpp heap_trimmer.cpp)
  foreach(probe heap_retention_probe heap_trim_probe)
    target_include_directories(${probe} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${probe} PRIVATE Threads::Threads)
    target_compile_options(${probe} PRIVATE -fno-sanitize=all)
    target_link_options(${probe} PRIVATE -fno-sanitize=all)
  endforeach()
  zenith_add_test(zenith_process_test
    SOURCES test/heap_retention_test.cpp test/heap_trimmer_test.cpp
    LIBS zenith_process
    LABELS unit)
  target_compile_definitions(zenith_process_test
    PRIVATE ZENITH_HEAP_PROBE="$<TARGET_FILE:heap_retention_probe>"
            ZENITH_HEAP_TRIM_PROBE="$<TARGET_FILE:heap_trim_probe>")
  add_dependencies(zenith_process_test heap_retention_probe heap_trim_probe)
endif()
