# Ground truth over DDS: the IDL the plant owns and its publisher.
zenith_add_idl(zenith_plant_truth_types FILES plant_truth.idl)
add_library(zenith_plant_truth truth_publisher.cpp)
target_include_directories(zenith_plant_truth PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_plant_truth PUBLIC zenith_dds zenith_plant_truth_types
                                         PRIVATE zenith_warnings)
