add_library(zenith_yaml_reader yaml_reader.cpp)
target_include_directories(zenith_yaml_reader PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_yaml_reader PUBLIC yaml-cpp PRIVATE fmt::fmt zenith_warnings)
# Parameter tables (key, unit, range, meaning, member) for the readers, checks and docs of the
# controller's and the plant's configuration files.
add_library(zenith_param_table param_table.cpp param_docs.cpp)
target_include_directories(zenith_param_table PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_param_table PRIVATE fmt::fmt zenith_warnings)
zenith_add_test(zenith_yaml_reader_test SOURCES test/yaml_reader_test.cpp LIBS zenith_yaml_reader
                LABELS unit)
