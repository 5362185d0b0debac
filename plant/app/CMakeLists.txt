# The zenith-plant process: the plant core (plant/core) run over a bus, with its truth on DDS
# and the signals; and the executable.
add_library(zenith_plant_app plant_runner.cpp)
target_include_directories(zenith_plant_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_plant_app
  PUBLIC zenith_plant_core zenith_plant_truth zenith_can_bus zenith_can_sim
  PRIVATE zenith_process fmt::fmt zenith_warnings)

add_executable(zenith-plant zenith_plant_main.cpp)
target_link_libraries(zenith-plant PRIVATE zenith_plant_app zenith_process CLI11::CLI11 fmt::fmt
                                           zenith_warnings)

if(ZENITH_BUILD_TESTS)
  zenith_add_test(zenith_plant_process_test SOURCES test/plant_process_test.cpp
                  LIBS zenith_can_sim zenith_can_frames LABELS integration)
  target_compile_definitions(zenith_plant_process_test PRIVATE
    ZENITH_PLANT_PATH="$<TARGET_FILE:zenith-plant>"
    ZENITH_CANBUS_PATH="$<TARGET_FILE:zenith-canbus>")
  add_dependencies(zenith_plant_process_test zenith-plant zenith-canbus)
  zenith_add_test(zenith_plant_truth_test SOURCES test/plant_truth_test.cpp
                  LIBS zenith_can_sim zenith_can_frames zenith_plant_truth zenith_plant_physics
                  LABELS integration)
  target_compile_definitions(zenith_plant_truth_test PRIVATE
    ZENITH_PLANT_PATH="$<TARGET_FILE:zenith-plant>"
    ZENITH_CANBUS_PATH="$<TARGET_FILE:zenith-canbus>")
  add_dependencies(zenith_plant_truth_test zenith-plant zenith-canbus)
endif()

add_executable(zenith-plant-bench bench/plant_bench.cpp)
target_link_libraries(zenith-plant-bench PRIVATE zenith_can_sim zenith_can_frames CLI11::CLI11
                                                 fmt::fmt zenith_warnings)
