# The plant's side of the DDS contract (tools/dds/contract/): the truth and event publisher and
# the fault command reader.
add_library(zenith_plant_truth truth_publisher.cpp)
target_include_directories(zenith_plant_truth PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_plant_truth PUBLIC zenith_dds zenith_dds_contract
                                         PRIVATE zenith_warnings)
