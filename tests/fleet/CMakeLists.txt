# A fleet on one domain (issue 12): real processes on loopback, realtime; timing-based, so the asan pass
# skips it (label fleet, CMakePresets.json) like failover.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(DIVE_TEST_SECURITY_ENV "DIVE_KEYSTORE=${CMAKE_BINARY_DIR}/test-keystore")
if(TARGET dive-watchdog AND TARGET divectl)
  add_test(NAME fleet_isolation_10
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fleet_test.py isolation_10
                   --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
  set_tests_properties(fleet_isolation_10 PROPERTIES TIMEOUT 400 LABELS fleet RUN_SERIAL TRUE
                       FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
endif()
