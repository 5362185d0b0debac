# Engineer tools.

# Test support: a global operator new that counts, for no-allocation tests of real-time paths.
add_library(zenith_allocation_counter STATIC testing/allocation_counter.cpp)
target_include_directories(zenith_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_allocation_counter PRIVATE zenith_warnings)
add_library(zenith_workspace_analysis zenith_kin/workspace_analysis.cpp)
target_link_libraries(zenith_workspace_analysis PUBLIC zenith_controller_kinematics PRIVATE zenith_warnings)

add_subdirectory(calibrate)
add_subdirectory(config)
add_subdirectory(crosscheck)
add_subdirectory(dds)
add_subdirectory(process)
add_subdirectory(report)

add_executable(zenith-kin zenith_kin/zenith_kin_main.cpp zenith_kin/fk_command.cpp
                          zenith_kin/demo_command.cpp)
target_link_libraries(zenith-kin PRIVATE zenith_workspace_analysis zenith_controller_kinematics
                                         zenith_plant_kinematics
                                         CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json zenith_warnings)

if(ZENITH_BUILD_TESTS)
  add_test(NAME zenith_kin_cli
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/zenith_kin/test/cli_test.sh $<TARGET_FILE:zenith-kin>
                   ${PROJECT_SOURCE_DIR}/plant/config/geometry_example.yaml)
  set_tests_properties(zenith_kin_cli PROPERTIES LABELS cli)
  # The README's examples and counts, and tools/perf-report's usage (no benchmark run).
  add_test(NAME readme_examples
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_checks/readme_examples_test.py
                   ${PROJECT_SOURCE_DIR} $<TARGET_FILE:zenith-kin>)
  add_test(NAME perf_report_usage
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/doc_checks/perf_report_test.sh ${PROJECT_SOURCE_DIR})
  # No source over 600 lines, no C++ function over 100 (docs/ARCHITECTURE.md, "Sizes"); the
  # checker tests itself first.
  add_test(NAME source_sizes
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_checks/source_sizes.py
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(readme_examples perf_report_usage source_sizes PROPERTIES LABELS docs)
endif()

# tools/vcan-vm: boots the VM twice (about 15 s); skipped (77) where it cannot run.
if(ZENITH_BUILD_TESTS)
  add_test(NAME vcan_vm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vm/test/vcan_vm_test.sh)
  set_tests_properties(vcan_vm PROPERTIES LABELS tools TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()

# tools/mutants: the mutant subset of the catalogue against the controller and each of its
# mutants (about two minutes on two cores); alone, since it holds real-time cases.
# `ctest -L mutation` runs it by itself. A sanitizer build leaves the timing mutants out: its
# controller cannot lock its memory (AddressSanitizer intercepts mlockall) and is no release
# to judge the timing of; tools/test runs them from the release build (its timing stage). It
# leaves the calibration's mutants out too (--no-calibration): their case calibrates a mount
# first, ten passes several times slower here; tools/test runs them from the release build.
if(ZENITH_BUILD_TESTS)
  set(mutants_scope)
  if(ZENITH_SANITIZE)
    set(mutants_scope --virtual-only --no-calibration)
  endif()
  add_test(NAME mutants
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mutants --build-dir ${CMAKE_BINARY_DIR} --no-build
                   --out ${CMAKE_BINARY_DIR}/mutants ${mutants_scope})
  set_tests_properties(mutants PROPERTIES LABELS mutation TIMEOUT 1200 RUN_SERIAL ON)
endif()
