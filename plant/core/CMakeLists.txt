# The plant's pure part: its configuration, and the CANopen slaves wired to the physics with the
# fault timeline and the ground truth (frames and time in, frames and truth out). Used by
# zenith-plant (plant/app) and by the controller's in-process tests and tools.
add_library(zenith_plant_core plant_setup.cpp setup_param_tables.cpp plant_core.cpp truth_sample.cpp)
target_include_directories(zenith_plant_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_plant_core
  PUBLIC zenith_plant_canopen zenith_plant_physics zenith_plant_faults zenith_plant_rf
         zenith_dds_contract_types zenith_can_frames
  PRIVATE zenith_yaml_reader fmt::fmt zenith_warnings)

# Writes docs/plant.md's parameter tables from the plant's parameter tables (the model's and the
# process file's).
add_executable(zenith-plant-config-docs plant_config_docs_main.cpp)
target_link_libraries(zenith-plant-config-docs PRIVATE zenith_plant_core zenith_param_table
                      fmt::fmt zenith_warnings)

zenith_add_test(zenith_plant_core_test SOURCES test/plant_core_test.cpp test/plant_core_receiver_test.cpp test/setup_docs_test.cpp
                LIBS zenith_plant_core LABELS unit)
if(TARGET zenith_plant_core_test)
  target_compile_definitions(zenith_plant_core_test PRIVATE
    ZENITH_PLANT_DOCS="${PROJECT_SOURCE_DIR}/docs/plant.md")
  add_test(NAME plant_config_docs_check
           COMMAND zenith-plant-config-docs --check ${PROJECT_SOURCE_DIR}/docs/plant.md)
  set_tests_properties(plant_config_docs_check PROPERTIES LABELS unit)
endif()
