# Each test links only the library it tests.
add_executable(core_unit_test
  projection_test.cpp
  command_generator_test.cpp
  lyapunov_test.cpp
  plant_test.cpp
  disturbance_test.cpp
  l1_autopilot_test.cpp
  supervisor_test.cpp
  backup_controller_test.cpp
  environment_test.cpp
  measurement_filter_test.cpp
)
target_link_libraries(core_unit_test PRIVATE dive_core GTest::gtest_main)
gtest_discover_tests(core_unit_test)

add_executable(config_test config_test.cpp)
target_link_libraries(config_test PRIVATE dive_config GTest::gtest_main)
target_compile_definitions(config_test PRIVATE DIVE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
gtest_discover_tests(config_test)

# Closed loop against the paper's tables (the numbers are the paper's, not ours).
add_executable(paper_tables_test paper_tables_test.cpp)
target_link_libraries(paper_tables_test PRIVATE dive_core GTest::gtest_main)
gtest_discover_tests(paper_tables_test PROPERTIES TIMEOUT 600)

# dive-sim refuses bad input with exit code 2 and runs nothing.
foreach(bad "--dt-s=0" "--dt-s=-0.01" "--au=nan" "--au=0" "--depth-ft=inf" "--bogus-flag")
  add_test(NAME dive_sim_rejects_${bad} COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:dive-sim>
           "-DARGS=run;${bad}" -DEXPECT_RC=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
endforeach()
add_test(NAME dive_sim_rejects_unreadable_config COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:dive-sim>
         "-DARGS=--config;${CMAKE_CURRENT_SOURCE_DIR}/bad_config;run" -DEXPECT_RC=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
add_test(NAME dive_sim_json_keys COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:dive-sim>
         "-DARGS=run;--depth-ft;10;--duration-s;200;--json" -DEXPECT_RC=0
         "-DEXPECT_OUTPUT=settling_time_s.*max_bow_deg|max_bow_deg" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
