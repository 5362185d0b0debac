# The ACU's safety supervision: faults, latching, reactions and fault reset. Pure logic, no I/O;
# step() and fault_reset() never allocate or throw.
add_library(zenith_controller_supervision supervisor.cpp)
target_include_directories(zenith_controller_supervision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_controller_supervision PRIVATE zenith_warnings)

zenith_add_test(zenith_controller_supervision_test
  SOURCES test/supervisor_test.cpp
  LIBS zenith_controller_supervision zenith_allocation_counter
  LABELS unit)

# Fills the network part of the inputs from the CANopen master.
add_library(zenith_controller_supervision_canopen canopen_inputs.cpp)
target_link_libraries(zenith_controller_supervision_canopen
  PUBLIC zenith_controller_supervision zenith_controller_canopen
  PRIVATE zenith_warnings)

zenith_add_test(zenith_controller_supervision_canopen_test
  SOURCES test/canopen_inputs_test.cpp
  LIBS zenith_controller_supervision_canopen zenith_plant_canopen zenith_allocation_counter
  LABELS unit)
