# Plant physics: the three lower-joint drives (CSP interpolation, cascaded loops on the motor
# encoder, gear with backlash, compliance and transmission error, limits, end stops, brake), the
# mechanism (forward kinematics, statics, loads: gravity and wind), the event queue, parameter
# profiles and their YAML form, the assembly and site draws.
add_library(zenith_plant_physics
  drive_params.cpp
  csp_interpolator.cpp
  gear_train.cpp
  servo_drive.cpp
  mechanism_statics.cpp
  payload.cpp
  wind_model.cpp
  thermal_model.cpp
  mount_deflection.cpp
  plant_events.cpp
  assembly_draw.cpp
  site_draw.cpp
  ideal_mount.cpp
  mount_summary.cpp
  plant_physics.cpp
  plant_profiles.cpp
  plant_model.cpp
  plant_param_tables.cpp
  plant_config.cpp
  plant_config_docs.cpp)
target_include_directories(zenith_plant_physics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_plant_physics
  PUBLIC zenith_plant_kinematics zenith_plant_sensors zenith_param_table Eigen3::Eigen yaml-cpp
  PRIVATE zenith_yaml_reader fmt::fmt zenith_warnings)

zenith_add_test(zenith_plant_physics_test
  SOURCES
    test/csp_interpolator_test.cpp
    test/servo_drive_test.cpp
    test/mechanism_statics_test.cpp
    test/wind_model_test.cpp
    test/plant_physics_test.cpp
    test/plant_config_test.cpp
    test/plant_config_docs_test.cpp
    test/site_config_test.cpp
    test/site_draw_test.cpp
    test/ideal_mount_test.cpp
    test/mount_error_model_test.cpp
  LIBS zenith_plant_physics zenith_allocation_counter
  LABELS unit)
if(TARGET zenith_plant_physics_test)
  target_compile_definitions(zenith_plant_physics_test PRIVATE
    ZENITH_PLANT_DOCS="${PROJECT_SOURCE_DIR}/docs/plant.md")
endif()

zenith_add_benchmark(zenith_plant_physics_bench
  SOURCES bench/plant_physics_bench.cpp
  LIBS zenith_plant_physics)

# What each part of the mount's error model costs in pointing (docs/plant-model.md).
if(ZENITH_BUILD_BENCHMARKS)
  add_executable(zenith_plant_mount_error_budget bench/mount_error_budget.cpp)
  target_link_libraries(zenith_plant_mount_error_budget PRIVATE zenith_plant_physics
                                                                zenith_warnings)
endif()
