# The zenith-plant process: configuration, the loop wiring the CANopen slaves to the plant
# model, and the executable.
add_library(zenith_plant_app plant_setup.cpp plant_runner.cpp)
target_include_directories(zenith_plant_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_plant_app
  PUBLIC zenith_plant_canopen zenith_plant_physics zenith_plant_faults zenith_plant_truth
         zenith_can_bus zenith_can_sim
  PRIVATE zenith_process fmt::fmt zenith_warnings)

add_executable(zenith-plant zenith_plant_main.cpp)
target_link_libraries(zenith-plant PRIVATE zenith_plant_app zenith_process CLI11::CLI11 fmt::fmt
                                           zenith_warnings)
