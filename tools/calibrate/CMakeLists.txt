# zenith-calibrate: sightings from the bench's tracking runs, the fit, calibration.yaml
# (docs/calibration.md).
add_library(zenith_calibrate_sightings csv_table.cpp telemetry_sightings.cpp)
target_include_directories(zenith_calibrate_sightings PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_calibrate_sightings PUBLIC zenith_controller_calibration
                      PRIVATE fmt::fmt zenith_warnings)

add_executable(zenith-calibrate zenith_calibrate_main.cpp)
target_link_libraries(zenith-calibrate PRIVATE zenith_calibrate_sightings zenith_acu_config
                      zenith_yaml_reader CLI11::CLI11 fmt::fmt zenith_warnings)

if(ZENITH_BUILD_TESTS)
  zenith_add_test(zenith_calibrate_test SOURCES test/calibrate_pipeline_test.cpp
                  test/telemetry_sightings_test.cpp
                  LIBS zenith_calibrate_sightings LABELS unit)
  add_test(NAME zenith_calibrate_cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.sh $<TARGET_FILE:zenith-calibrate>)
  set_tests_properties(zenith_calibrate_cli PROPERTIES LABELS cli)
endif()
