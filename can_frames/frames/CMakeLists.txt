# CANopen frames: the frame table (frame_table.hpp), the codecs that read it, decode_any and
# describe, the DBC and Markdown writers, and the generator zenith-canframes. No I/O here.
add_library(zenith_can_frames
  bus_messages.cpp
  can_config.cpp
  dbc_writer.cpp
  decode_any.cpp
  decode_status.cpp
  describe.cpp
  doc_writer.cpp
  emcy.cpp
  nmt.cpp
  node_map.cpp
  pdo.cpp
  scaling.cpp
  sdo.cpp
  sync.cpp)
target_include_directories(zenith_can_frames PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_can_frames PRIVATE fmt::fmt zenith_warnings)

add_executable(zenith-canframes zenith_canframes_main.cpp)
target_link_libraries(zenith-canframes PRIVATE zenith_can_frames CLI11::CLI11 fmt::fmt
                                               zenith_warnings)

zenith_add_test(zenith_can_frames_test
  SOURCES
    test/byte_layout_test.cpp
    test/dbc_syntax_test.cpp
    test/decode_any_test.cpp
    test/describe_test.cpp
    test/frame_table_test.cpp
    test/malformed_input_test.cpp
    test/no_allocation_test.cpp
    test/receiver_level_test.cpp
    test/round_trip_test.cpp
    test/scaling_test.cpp
  LIBS zenith_can_frames zenith_allocation_counter
  LABELS can)
if(TARGET zenith_can_frames_test)
  # GCC 12 reports a false -Wmaybe-uninitialized inside libstdc++'s <regex> at -O1.
  set_source_files_properties(test/dbc_syntax_test.cpp PROPERTIES COMPILE_OPTIONS
                              -Wno-maybe-uninitialized)
endif()

if(ZENITH_BUILD_TESTS)
  # The committed DBC file and frame reference must be what the generator writes now.
  add_test(NAME can_frames_generated_files
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/check_generated_files.sh
                   $<TARGET_FILE:zenith-canframes> ${PROJECT_SOURCE_DIR})
  set_tests_properties(can_frames_generated_files PROPERTIES LABELS can)

  # An independent DBC reader (python3-canmatrix) loads the file and decodes known frames;
  # skipped when canmatrix is not installed.
  add_test(NAME can_frames_dbc_external
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/check_dbc_external.sh
                   ${PROJECT_SOURCE_DIR}/can_frames/zenith.dbc)
  set_tests_properties(can_frames_dbc_external PROPERTIES LABELS can SKIP_RETURN_CODE 77)

  # libFuzzer over every decoder, decode_any and describe, built with clang by the script
  # (the project itself builds with g++). About 10 s to compile and 20 s to run.
  add_test(NAME can_frames_fuzz
           COMMAND ${PROJECT_SOURCE_DIR}/can_frames/fuzz/run_frames_fuzz.sh
                   ${CMAKE_CURRENT_BINARY_DIR}/fuzz 20)
  set_tests_properties(can_frames_fuzz PROPERTIES LABELS fuzz TIMEOUT 120)
endif()
