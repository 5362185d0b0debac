# The ACU's CANopen master: SDO client and configuration steps, network start-up, heartbeat and
# EMCY consumers, CiA 402 drive commander, PDO in/out, SYNC, shutdown. Pure logic: frames in,
# frames out, time passed in; no allocation or exception after construction.
# No mutation points: the mutant build links this library as it is.
zenith_controller_library(zenith_controller_canopen
  SOURCES
    canopen_master.cpp
    config_step.cpp
    drive_commander.cpp
    emcy_monitor.cpp
    events.cpp
    heartbeat_monitor.cpp
    master_config.cpp
    network_startup.cpp
    node_configurator.cpp
    node_slots.cpp
    pdo_input.cpp
    pdo_output.cpp
    receiver_link.cpp
    sdo_client.cpp
    shutdown_sequence.cpp
    startup_plan.cpp
  PUBLIC zenith_can_frames zenith_dds_contract_codes)

zenith_add_test(zenith_controller_canopen_test
  SOURCES
    test/cia402_test.cpp
    test/config_step_test.cpp
    test/drive_commander_test.cpp
    test/master_config_test.cpp
    test/monitoring_test.cpp
    test/monitors_test.cpp
    test/no_allocation_test.cpp
    test/operation_test.cpp
    test/pdo_test.cpp
    test/receiver_link_test.cpp
    test/recovery_test.cpp
    test/sdo_client_test.cpp
    test/shutdown_test.cpp
    test/startup_test.cpp
  LIBS zenith_controller_canopen zenith_plant_canopen zenith_allocation_counter
  LABELS unit)
