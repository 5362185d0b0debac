# The real-time clock shared by both backends (CLOCK_MONOTONIC, absolute-deadline sleeps).
add_library(zenith_can_clock real_time_clock.cpp)
target_include_directories(zenith_can_clock PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_can_clock PRIVATE zenith_warnings)

# The bus API and open_bus(), which picks the backend from the URI.
add_library(zenith_can_bus bus.cpp)
target_include_directories(zenith_can_bus PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_can_bus PUBLIC zenith_can_sim zenith_can_socketcan PRIVATE fmt::fmt zenith_warnings)
