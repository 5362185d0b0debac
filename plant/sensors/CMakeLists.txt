# Plant sensor models: the upper absolute encoders (CiA 406 position value), the drives' motor
# encoders, the joint-angle history the encoders sample from, and the plant's deterministic RNG.
add_library(zenith_plant_sensors
  deterministic_random.cpp
  joint_history.cpp
  upper_encoder.cpp
  motor_encoder.cpp)
target_include_directories(zenith_plant_sensors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_plant_sensors PRIVATE fmt::fmt zenith_warnings)

zenith_add_test(zenith_plant_sensors_test
  SOURCES
    test/deterministic_random_test.cpp
    test/joint_history_test.cpp
    test/upper_encoder_test.cpp
    test/motor_encoder_test.cpp
  LIBS zenith_plant_sensors zenith_allocation_counter Eigen3::Eigen
  LABELS unit)
