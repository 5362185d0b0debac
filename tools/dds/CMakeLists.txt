# Zenith's thin layer over the Cyclone DDS C API: loopback-only participants, QoS, typed readers
# and a non-blocking writer for real-time paths.
add_library(zenith_dds participant.cpp entity.cpp qos.cpp domain_lease.cpp loopback_only.cpp)
target_include_directories(zenith_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(zenith_dds PRIVATE
  ZENITH_DDS_DEFAULT_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds-loopback.xml")
target_link_libraries(zenith_dds PUBLIC CycloneDDS::ddsc PRIVATE fmt::fmt zenith_warnings)

# Loaded (LD_PRELOAD) into the third-party DDS programs the bench starts: their sockets on
# loopback only. No sanitizers: the programs it is loaded into have none.
add_library(zenith_loopback_preload SHARED loopback_preload.cpp)
target_compile_options(zenith_loopback_preload PRIVATE -fno-sanitize=all)
target_link_options(zenith_loopback_preload PRIVATE -fno-sanitize=all)
target_link_libraries(zenith_loopback_preload PRIVATE ${CMAKE_DL_LIBS})

# The topics, types, QoS and codes the processes share (contract/README.md).
add_subdirectory(contract)

if(ZENITH_BUILD_TESTS)
  zenith_add_idl(zenith_dds_test_types FILES test/dds_test_types.idl)
  add_executable(zenith-dds-test-publisher test/dds_test_publisher.cpp)
  target_link_libraries(zenith-dds-test-publisher PRIVATE zenith_dds zenith_dds_test_types
                                                          zenith_warnings)
  zenith_add_test(zenith_dds_test SOURCES test/dds_test.cpp test/loopback_only_test.cpp
                  LIBS zenith_dds zenith_dds_test_types LABELS unit)
  target_compile_definitions(zenith_dds_test PRIVATE
    ZENITH_DDS_TEST_PUBLISHER="$<TARGET_FILE:zenith-dds-test-publisher>"
    ZENITH_LOOPBACK_PRELOAD="$<TARGET_FILE:zenith_loopback_preload>")
  add_dependencies(zenith_dds_test zenith_loopback_preload)
endif()
