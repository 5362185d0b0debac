# Zenith's DDS contract: what the controller, the plant and the bench say to each other over DDS.
# zenith_dds_contract_codes: the enumerations the samples carry (header only, no DDS), for the
# CANopen models on both sides. zenith_dds_contract_types: the C types of the IDL (idlc).
# zenith_dds_contract: both, with the topics' names and QoS (topics.hpp).
add_library(zenith_dds_contract_codes INTERFACE)
target_include_directories(zenith_dds_contract_codes INTERFACE ${PROJECT_SOURCE_DIR})

zenith_add_idl(zenith_dds_contract_types FILES acu.idl plant_truth.idl)

add_library(zenith_dds_contract topics.cpp)
target_include_directories(zenith_dds_contract PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_dds_contract
  PUBLIC zenith_dds zenith_dds_contract_types zenith_dds_contract_codes
  PRIVATE zenith_warnings)

zenith_add_test(zenith_dds_contract_test SOURCES test/contract_test.cpp
                LIBS zenith_dds_contract LABELS unit)
