# The SocketCAN backend (socketcan:IFACE). Its bus tests need a kernel with CAN and a vcan interface (ZENITH_VCAN, default
# vcan0); without them they skip with the reason (set ZENITH_REQUIRE_VCAN=1 to fail instead).
add_library(zenith_can_socketcan
  realtime_to_monotonic.cpp
  socketcan_bus.cpp
  socketcan_support.cpp)
target_include_directories(zenith_can_socketcan PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_can_socketcan PUBLIC zenith_can_clock PRIVATE fmt::fmt zenith_warnings)

zenith_add_test(zenith_can_socketcan_test
  SOURCES
    test/real_time_clock_test.cpp
    test/socketcan_bus_test.cpp
    test/socketcan_open_test.cpp
    test/vcan_test_support.cpp
  LIBS zenith_can_socketcan zenith_allocation_counter
  LABELS socketcan)
