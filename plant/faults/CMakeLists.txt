# The plant's fault timeline and its YAML section.
add_library(zenith_plant_faults fault_kind.cpp fault_timeline.cpp fault_file.cpp)
target_include_directories(zenith_plant_faults PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_plant_faults PUBLIC zenith_yaml_reader PRIVATE fmt::fmt zenith_warnings)
zenith_add_test(zenith_plant_faults_test SOURCES test/fault_timeline_test.cpp test/fault_file_test.cpp
                LIBS zenith_plant_faults LABELS unit)
