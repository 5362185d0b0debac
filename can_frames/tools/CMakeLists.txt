# Command-line tools on either bus backend, one source file per program.
foreach(tool candump cansend canplayer)
  add_executable(zenith-${tool} ${tool}_main.cpp)
  target_link_libraries(zenith-${tool} PRIVATE zenith_can_bus zenith_can_log zenith_can_frames
                                               CLI11::CLI11 zenith_warnings)
endforeach()

if(ZENITH_BUILD_TESTS)
  add_test(NAME can_tools COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/tools_test.sh ${PROJECT_BINARY_DIR}/can_frames)
  set_tests_properties(can_tools PROPERTIES LABELS cli TIMEOUT 120)
endif()

# can-utils against Zenith's tools on a kernel's vcan: skipped (77) without one; the VM stage of
# tools/test runs it inside tools/vcan-vm.
if(ZENITH_BUILD_TESTS)
  add_test(NAME can_utils_vcan
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/can_utils_vcan_test.sh ${PROJECT_BINARY_DIR}/can_frames)
  set_tests_properties(can_utils_vcan PROPERTIES LABELS vcan TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
