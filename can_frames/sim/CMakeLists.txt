# The built-in bus: daemon, wire protocol, shared-memory transport, client backend, control API,
# frame timing.
add_library(zenith_can_sim
  bus_arbiter.cpp
  bus_daemon.cpp
  bus_daemon_delivery.cpp
  bus_daemon_timeline.cpp
  daemon_process.cpp
  doorbell.cpp
  frame_timing.cpp
  shm_channel.cpp
  shared_timeline.cpp
  real_time_bus.cpp
  shm_ring.cpp
  sim_bus.cpp
  sim_bus_control.cpp
  wire_protocol.cpp)
target_include_directories(zenith_can_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_can_sim PUBLIC zenith_can_clock fmt::fmt PRIVATE zenith_process zenith_warnings)

add_executable(zenith-canbus canbus_main.cpp)
target_link_libraries(zenith-canbus PRIVATE zenith_can_sim zenith_process CLI11::CLI11 zenith_warnings)

zenith_add_test(zenith_can_sim_test
  SOURCES test/bus_arbiter_test.cpp test/fault_probability_test.cpp test/frame_timing_test.cpp test/shm_transport_test.cpp
          test/shared_timeline_test.cpp test/sim_bus_abort_test.cpp test/sim_bus_test.cpp
          test/sim_bus_realtime_faults_test.cpp test/sim_bus_transport_test.cpp
          test/daemon_socket_test.cpp
  LIBS zenith_can_sim zenith_can_bus zenith_process
  LABELS can)
if(TARGET zenith_can_sim_test)
  target_compile_definitions(zenith_can_sim_test PRIVATE
    ZENITH_CANBUS_PATH="$<TARGET_FILE:zenith-canbus>"
    ZENITH_CANBUS_CTL_PATH="$<TARGET_FILE:zenith-canbus-ctl>")
  add_dependencies(zenith_can_sim_test zenith-canbus zenith-canbus-ctl)
endif()

add_executable(zenith-canbus-bench bench/canbus_bench.cpp)
target_link_libraries(zenith-canbus-bench PRIVATE zenith_can_sim CLI11::CLI11 zenith_warnings)
add_dependencies(zenith-canbus-bench zenith-canbus)

add_executable(zenith-canbus-ctl canbus_ctl_main.cpp)
target_link_libraries(zenith-canbus-ctl PRIVATE zenith_can_sim CLI11::CLI11 nlohmann_json::nlohmann_json zenith_warnings)


add_executable(zenith-handover-bench bench/handover_bench.cpp)
target_link_libraries(zenith-handover-bench PRIVATE CLI11::CLI11 zenith_warnings)
