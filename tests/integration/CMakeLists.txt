# Real processes on loopback with a test-unique DDS domain (see closed_loop_dds_test.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(TARGET dive-plant AND TARGET dive-autopilot AND TARGET divectl)
  # Test-only fault injector: publishes malformed references/commands straight onto the topics.
  add_executable(raw_publisher raw_publisher.cpp)
  target_link_libraries(raw_publisher PRIVATE dive_node)

  foreach(case lockstep_table3 realtime_converges divectl_exit_codes
               rejects_bad_references plant_rejects_nonfinite_commands)
    add_test(NAME integration_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_dds_test.py ${case}
                     --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                     --raw-publisher $<TARGET_FILE:raw_publisher>)
    set_tests_properties(integration_${case} PROPERTIES TIMEOUT 300 LABELS integration RUN_SERIAL TRUE)
  endforeach()
endif()
