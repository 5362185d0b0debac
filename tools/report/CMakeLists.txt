# zenith-report: the offline HTML report of a zenith-bench results folder. A Python script run
# from the source tree: nothing to build, only its end-to-end test to register.
if(ZENITH_BUILD_TESTS)
  add_test(NAME zenith_report_test COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_zenith_report.py)
  set_tests_properties(zenith_report_test PROPERTIES LABELS "tools")
endif()
