# candump -L logs and the can-utils frame text grammar: parse, format, read, write, remap.
add_library(zenith_can_log
  frame_text.cpp
  interface_map.cpp
  log_line.cpp
  log_reader.cpp
  log_timestamp.cpp
  log_writer.cpp)
target_include_directories(zenith_can_log PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_can_log PRIVATE fmt::fmt zenith_warnings)

zenith_add_test(zenith_can_log_test
  SOURCES
    test/frame_text_test.cpp
    test/log_line_test.cpp
    test/log_reader_test.cpp
    test/log_writer_test.cpp
  LIBS zenith_can_log zenith_allocation_counter
  LABELS can)
if(TARGET zenith_can_log_test)
  target_compile_definitions(zenith_can_log_test
    PRIVATE ZENITH_CAN_LOG_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
endif()

# Interoperability with python-can's canutils reader and writer, through Debian's python3-can
# for /usr/bin/python3 (a `python3` on PATH may be a virtualenv or pyenv shim without it).
if(ZENITH_BUILD_TESTS)
  add_executable(zenith_can_log_interop_tool test/log_interop_tool.cpp)
  target_link_libraries(zenith_can_log_interop_tool PRIVATE zenith_can_log fmt::fmt zenith_warnings)
  set(system_python /usr/bin/python3)
  if(EXISTS ${system_python})
    add_test(NAME zenith_can_log_python_interop
             COMMAND ${system_python} ${CMAKE_CURRENT_SOURCE_DIR}/test/python_can_interop_test.py
                     $<TARGET_FILE:zenith_can_log_interop_tool>
                     ${CMAKE_CURRENT_BINARY_DIR}/python_interop)
  else()
    add_test(NAME zenith_can_log_python_interop
             COMMAND sh -c "echo 'SKIP: no ${system_python} (install python3-can)'; exit 77")
  endif()
  set_tests_properties(zenith_can_log_python_interop PROPERTIES LABELS can SKIP_RETURN_CODE 77)
endif()
