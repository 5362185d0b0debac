# zenith-acu: the antenna control unit process. The cycle logic (core) is I/O-free; the loop
# runs it over a bus; the DDS side carries commands, acknowledgements, telemetry and status.
# DDS types, topic names and QoS: the contract library zenith_dds_contract (tools/dds/contract/).
zenith_controller_library(zenith_acu MUTATION_POINTS
  SOURCES
    acu_core.cpp
    acu_dds.cpp
    acu_loop.cpp
    acu_phase.cpp
    bus_transmitter.cpp
    command_decode.cpp
    fault_events.cpp
    fault_log.cpp
    telemetry_fill.cpp
    tx_queue.cpp
  PUBLIC zenith_acu_config zenith_controller_canopen zenith_controller_control
         zenith_controller_supervision_canopen zenith_controller_realtime zenith_can_bus
         zenith_dds zenith_dds_contract
  PRIVATE fmt::fmt)

add_executable(zenith-acu zenith_acu_main.cpp)
target_link_libraries(zenith-acu PRIVATE zenith_acu zenith_can_sim zenith_process CLI11::CLI11 fmt::fmt
                                         zenith_warnings)

if(ZENITH_BUILD_TESTS)
  # Test-only: the same process over the *_mutant twins, with --mutant NAME (docs/acu.md).
  add_executable(zenith-acu-mutant zenith_acu_main.cpp)
  target_link_libraries(zenith-acu-mutant PRIVATE zenith_acu_mutant zenith_can_sim zenith_process
                                                  CLI11::CLI11 fmt::fmt zenith_warnings)

  # zenith-acu-mutant against zenith-acu: options, the names in each binary, telemetry with no
  # mutant, and a mutant reached through --mutant.
  zenith_add_test(zenith_acu_mutant_process_test
    SOURCES test/acu_mutant_process_test.cpp
    LIBS zenith_acu zenith_plant_truth zenith_can_sim zenith_bench_session
    LABELS integration)
  target_compile_definitions(zenith_acu_mutant_process_test PRIVATE
    ZENITH_ACU_PATH="$<TARGET_FILE:zenith-acu>"
    ZENITH_ACU_MUTANT_PATH="$<TARGET_FILE:zenith-acu-mutant>"
    ZENITH_PLANT_PATH="$<TARGET_FILE:zenith-plant>"
    ZENITH_CANBUS_PATH="$<TARGET_FILE:zenith-canbus>")
  add_dependencies(zenith_acu_mutant_process_test zenith-acu zenith-acu-mutant zenith-plant
                   zenith-canbus)
endif()

if(ZENITH_BUILD_TESTS)
  zenith_add_test(zenith_acu_process_test
    SOURCES test/acu_process_test.cpp
    LIBS zenith_acu zenith_plant_truth zenith_can_sim zenith_controller_control_sim zenith_bench_session
    LABELS integration)
  target_compile_definitions(zenith_acu_process_test PRIVATE
    ZENITH_ACU_PATH="$<TARGET_FILE:zenith-acu>"
    ZENITH_PLANT_PATH="$<TARGET_FILE:zenith-plant>"
    ZENITH_CANBUS_PATH="$<TARGET_FILE:zenith-canbus>")
  add_dependencies(zenith_acu_process_test zenith-acu zenith-plant zenith-canbus)
endif()

if(ZENITH_BUILD_TESTS)
  zenith_add_test(zenith_acu_core_test
    SOURCES test/acu_core_test.cpp test/acu_tracking_test.cpp test/bus_transmitter_test.cpp
            test/command_decode_test.cpp test/control_flag_bits_test.cpp test/fault_log_test.cpp
    LIBS zenith_acu zenith_plant_core zenith_allocation_counter
    LABELS unit)
endif()

if(ZENITH_BUILD_TESTS)
  # The overhead pass of zenith_acu_process_test in one process, against the plant core
  # (test/in_process_plant.hpp): figures and bursts for tuning (docs/control-tuning.md).
  add_executable(zenith-acu-pass-tuning tools/pass_tuning_main.cpp)
  target_link_libraries(zenith-acu-pass-tuning PRIVATE zenith_acu zenith_plant_core zenith_allocation_counter
    zenith_controller_control_sim fmt::fmt zenith_warnings)
endif()

if(ZENITH_BUILD_TESTS)
  zenith_add_test(zenith_acu_loop_alloc_test
    SOURCES test/acu_loop_alloc_test.cpp
    LIBS zenith_acu zenith_plant_truth zenith_can_sim zenith_allocation_counter zenith_bench_session
    LABELS integration)
  target_compile_definitions(zenith_acu_loop_alloc_test PRIVATE
    ZENITH_ACU_PATH="$<TARGET_FILE:zenith-acu>"
    ZENITH_PLANT_PATH="$<TARGET_FILE:zenith-plant>"
    ZENITH_CANBUS_PATH="$<TARGET_FILE:zenith-canbus>")
  add_dependencies(zenith_acu_loop_alloc_test zenith-plant zenith-canbus)
endif()

if(ZENITH_BUILD_TESTS)
  # The command thread's hand-over and acknowledgements, against the bench's command sender.
  zenith_add_test(zenith_acu_dds_ack_order_test
    SOURCES test/acu_dds_ack_order_test.cpp
    LIBS zenith_acu zenith_bench_session
    LABELS integration)
endif()

if(ZENITH_BUILD_TESTS)
  # Another node on the bus: a flood below the drives' RPDOs, a second master on their COB-IDs.
  zenith_add_test(zenith_acu_foreign_traffic_test
    SOURCES test/acu_foreign_traffic_test.cpp
    LIBS zenith_acu zenith_plant_truth zenith_can_sim zenith_bench_session
    LABELS integration)
  target_compile_definitions(zenith_acu_foreign_traffic_test PRIVATE
    ZENITH_ACU_PATH="$<TARGET_FILE:zenith-acu>"
    ZENITH_PLANT_PATH="$<TARGET_FILE:zenith-plant>"
    ZENITH_CANBUS_PATH="$<TARGET_FILE:zenith-canbus>")
  add_dependencies(zenith_acu_foreign_traffic_test zenith-acu zenith-plant zenith-canbus)
endif()
