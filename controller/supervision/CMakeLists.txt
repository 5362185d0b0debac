# The ACU's safety supervision: faults, latching, reactions and fault reset. Pure logic, no I/O;
# step() and fault_reset() never allocate or throw.
zenith_controller_library(zenith_controller_supervision MUTATION_POINTS
  SOURCES supervision_params.cpp supervisor.cpp
  PUBLIC zenith_param_table)

zenith_add_test(zenith_controller_supervision_test
  SOURCES test/supervisor_test.cpp
  LIBS zenith_controller_supervision zenith_allocation_counter
  LABELS unit)

# Fills the network part of the inputs from the CANopen master.
zenith_controller_library(zenith_controller_supervision_canopen
  SOURCES canopen_inputs.cpp
  PUBLIC zenith_controller_supervision zenith_controller_canopen)

zenith_add_test(zenith_controller_supervision_canopen_test
  SOURCES test/canopen_inputs_test.cpp
  LIBS zenith_controller_supervision_canopen zenith_plant_canopen zenith_allocation_counter
  LABELS unit)
