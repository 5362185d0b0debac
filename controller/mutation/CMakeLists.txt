# The mutant build's switch (mutant.hpp): the names and the selected mutant, and ZENITH_MUTANTS=1
# for everything that links it, i.e. the controller libraries' *_mutant twins
# (zenith_controller_library in cmake/ZenithHelpers.cmake) and zenith-acu-mutant. Test-only.
if(ZENITH_BUILD_TESTS)
  add_library(zenith_controller_mutation mutant.cpp)
  target_include_directories(zenith_controller_mutation PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_definitions(zenith_controller_mutation PUBLIC ZENITH_MUTANTS=1)
  target_link_libraries(zenith_controller_mutation PRIVATE zenith_warnings)
endif()

# Each mutant reached at unit level: the hooks against the twins, with the mutant off and on.
zenith_add_test(zenith_controller_mutant_test
  SOURCES
    test/acu_core_mutants_test.cpp
    test/calibration_mutants_test.cpp
    test/control_mutants_test.cpp
    test/kinematics_mutants_test.cpp
    test/mutant_catalogue_test.cpp
    test/supervision_mutants_test.cpp
  LIBS zenith_acu_mutant zenith_plant_core
    zenith_allocation_counter
  LABELS unit)
