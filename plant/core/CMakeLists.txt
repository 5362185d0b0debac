# The plant's pure part: its configuration, and the CANopen slaves wired to the physics with the
# fault timeline and the ground truth (frames and time in, frames and truth out). Used by
# zenith-plant (plant/app) and by the controller's in-process tests and tools.
add_library(zenith_plant_core plant_setup.cpp plant_core.cpp truth_sample.cpp)
target_include_directories(zenith_plant_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_plant_core
  PUBLIC zenith_plant_canopen zenith_plant_physics zenith_plant_faults zenith_dds_contract_types
         zenith_can_frames
  PRIVATE zenith_yaml_reader fmt::fmt zenith_warnings)

zenith_add_test(zenith_plant_core_test SOURCES test/plant_core_test.cpp LIBS zenith_plant_core
                LABELS unit)
