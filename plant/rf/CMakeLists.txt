# The plant's RF physics: the antenna's pattern, the beacons (geostationary, a tracked pass) in
# the site frame, the tracking receiver's signal model behind its CANopen node (ReceiverSource),
# and the `antenna:`, `beacon:`, `receiver:` sections' tables and reader. Pure computation.
add_library(zenith_plant_rf
  antenna_pattern.cpp
  geo_beacon.cpp
  track_beacon.cpp
  beacon.cpp
  scintillation.cpp
  receiver_model.cpp
  rf_param_tables.cpp
  rf_config.cpp)
target_include_directories(zenith_plant_rf PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_plant_rf
  PUBLIC zenith_plant_kinematics zenith_plant_sensors zenith_param_table zenith_yaml_reader
         Eigen3::Eigen yaml-cpp
  PRIVATE fmt::fmt zenith_warnings)

zenith_add_test(zenith_plant_rf_test
  SOURCES
    test/antenna_pattern_test.cpp
    test/geo_beacon_test.cpp
    test/track_beacon_test.cpp
    test/receiver_model_test.cpp
    test/receiver_faults_test.cpp
    test/rf_config_test.cpp
  LIBS zenith_plant_rf zenith_allocation_counter
  LABELS unit)

zenith_add_benchmark(zenith_plant_rf_bench
  SOURCES bench/rf_bench.cpp
  LIBS zenith_plant_rf)
if(TARGET zenith_plant_rf_test)
  target_compile_definitions(zenith_plant_rf_test PRIVATE
    ZENITH_PLANT_DOCS="${PROJECT_SOURCE_DIR}/docs/plant.md")
endif()
