# Plant-side kinematics of the real (erroneous) 3RSR mechanism: geometry model, forward solver,
# true boresight, the site frame, geometry file. Independent of the controller's kinematics by
# design.
add_library(zenith_plant_kinematics
  mechanism_geometry.cpp
  forward_solver.cpp
  boresight.cpp
  site_frame.cpp
  geometry_file.cpp
  geometry_param_tables.cpp)
target_include_directories(zenith_plant_kinematics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_plant_kinematics
  PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt zenith_param_table
  PRIVATE zenith_yaml_reader zenith_warnings)

zenith_add_test(zenith_plant_kinematics_test
  SOURCES
    test/mechanism_geometry_test.cpp
    test/forward_solver_test.cpp
    test/forward_solver_errors_test.cpp
    test/boresight_test.cpp
    test/site_frame_test.cpp
    test/geometry_file_test.cpp
  LIBS zenith_plant_kinematics zenith_allocation_counter
  LABELS plant)
if(TARGET zenith_plant_kinematics_test)
  target_compile_definitions(zenith_plant_kinematics_test PRIVATE
    ZENITH_PLANT_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../config")
endif()

zenith_add_benchmark(zenith_plant_kinematics_bench
  SOURCES bench/forward_solver_bench.cpp
  LIBS zenith_plant_kinematics)
