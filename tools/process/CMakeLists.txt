add_library(zenith_process stop_signal.cpp memory_lock.cpp)
target_include_directories(zenith_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_process PRIVATE zenith_warnings)
