# Real processes on loopback with a test-unique DDS domain (see closed_loop_dds_test.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(TARGET dive-plant AND TARGET dive-autopilot AND TARGET divectl)
  foreach(case lockstep_table3 realtime_converges divectl_exit_codes)
    add_test(NAME integration_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop_dds_test.py ${case}
                     --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
    set_tests_properties(integration_${case} PROPERTIES TIMEOUT 300 LABELS integration RUN_SERIAL TRUE)
  endforeach()
endif()
