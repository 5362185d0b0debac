# zenith-bench, the command. Today it validates and lists the catalogue; the runner follows.
add_library(zenith_bench_app process_configs.cpp)
target_include_directories(zenith_bench_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(zenith_bench_app
  PUBLIC zenith_bench_cases
  PRIVATE zenith_plant_app zenith_acu_config zenith_yaml_reader fmt::fmt zenith_warnings)

add_executable(zenith-bench zenith_bench_main.cpp)
target_link_libraries(zenith-bench PRIVATE zenith_bench_app zenith_bench_run CLI11::CLI11 fmt::fmt
                                           zenith_warnings)
target_compile_definitions(zenith-bench PRIVATE
  ZENITH_ACU_PATH="$<TARGET_FILE:zenith-acu>"
  ZENITH_PLANT_PATH="$<TARGET_FILE:zenith-plant>"
  ZENITH_CANBUS_PATH="$<TARGET_FILE:zenith-canbus>"
  ZENITH_CATALOGUE_DIR="${PROJECT_SOURCE_DIR}/test_cases")
add_dependencies(zenith-bench zenith-acu zenith-plant zenith-canbus)

# The whole catalogue must stay valid (schema, plant and controller sections).
if(ZENITH_BUILD_TESTS)
  add_test(NAME zenith_bench_validate_catalogue
           COMMAND zenith-bench validate ${PROJECT_SOURCE_DIR}/test_cases)
  set_tests_properties(zenith_bench_validate_catalogue PROPERTIES LABELS unit)
endif()

zenith_add_test(zenith_bench_app_test
  SOURCES test/process_configs_test.cpp
  LIBS zenith_bench_app zenith_yaml_reader
  LABELS unit)

# Every virtual-time case of the catalogue is a CTest test, labelled "bench" and with its tags.
if(ZENITH_BUILD_TESTS)
  file(GLOB catalogue CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test_cases/*.yaml)
  foreach(case_file ${catalogue})
    get_filename_component(case_name ${case_file} NAME_WE)
    file(READ ${case_file} case_text)
    if(case_text MATCHES "\ntime: realtime")
      continue()  # the real-time runner comes with issue 7
    endif()
    set(labels bench)
    if(case_text MATCHES "\ntags: \\[([^]]*)\\]")
      string(REPLACE "," ";" tags "${CMAKE_MATCH_1}")
      foreach(tag ${tags})
        string(STRIP "${tag}" tag)
        list(APPEND labels ${tag})
      endforeach()
    endif()
    add_test(NAME case.${case_name}
             COMMAND zenith-bench run ${case_file} --out ${CMAKE_BINARY_DIR}/bench-out/${case_name})
    set_tests_properties(case.${case_name} PROPERTIES LABELS "${labels}" TIMEOUT 300)
  endforeach()
endif()
