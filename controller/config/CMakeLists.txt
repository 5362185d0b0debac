# zenith-acu's configuration: one YAML file onto the master, control, supervision and loop
# structs (docs/acu-config.md).
zenith_controller_library(zenith_acu_config
  SOURCES acu_config.cpp acu_params.cpp canopen_params.cpp canopen_section.cpp config_docs.cpp control_section.cpp tracking_section.cpp
    yaml_fields.cpp
  PUBLIC zenith_controller_canopen zenith_controller_control zenith_controller_supervision
    zenith_controller_tracking
  PRIVATE zenith_controller_calibration zenith_yaml_reader fmt::fmt)

# Writes the generated parts of docs/acu-config.md and examples/acu.yaml from the parameter
# tables (config_docs.hpp).
add_executable(zenith-acu-config-docs config_docs_main.cpp)
target_link_libraries(zenith-acu-config-docs PRIVATE zenith_acu_config fmt::fmt zenith_warnings)

if(ZENITH_BUILD_TESTS)
  zenith_add_test(zenith_acu_config_test SOURCES test/acu_calibration_test.cpp test/acu_config_test.cpp
                  test/config_docs_test.cpp
                  LIBS zenith_acu_config zenith_controller_calibration zenith_yaml_reader LABELS unit)
  target_compile_definitions(zenith_acu_config_test PRIVATE
    ZENITH_ACU_EXAMPLE="${CMAKE_CURRENT_SOURCE_DIR}/examples/acu.yaml"
    ZENITH_ACU_DOCS="${PROJECT_SOURCE_DIR}/docs/acu-config.md")
endif()
