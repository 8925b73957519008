# Watchdog failover with the real processes on loopback (realtime plant, 5x time multiplier).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(TARGET dive-watchdog)
  foreach(case kill_and_restart freeze_and_thaw disturbance_10x malformed_commands)
    add_test(NAME failover_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/watchdog_test.py ${case}
                     --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
    set_tests_properties(failover_${case} PROPERTIES TIMEOUT 400 LABELS failover RUN_SERIAL TRUE)
  endforeach()
endif()
