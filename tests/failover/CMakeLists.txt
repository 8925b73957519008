# Watchdog failover with the real processes on loopback (realtime plant, 5x time multiplier).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# Services run secured, as users run them: the keystore made by the fixture in tests/security.
set(DIVE_TEST_SECURITY_ENV "DIVE_KEYSTORE=${CMAKE_BINARY_DIR}/test-keystore")
if(TARGET dive-watchdog)
  foreach(case kill_and_restart freeze_and_thaw disturbance_10x malformed_commands)
    add_test(NAME failover_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/watchdog_test.py ${case}
                     --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
    set_tests_properties(failover_${case} PROPERTIES TIMEOUT 400 LABELS failover RUN_SERIAL TRUE
                      FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
  endforeach()
  # Up to eight 24 s dives (wall, at x5) before the take-over, then 150 s of simulated time under it.
  set_tests_properties(failover_disturbance_10x PROPERTIES TIMEOUT 600)
endif()

# Every service restartable (issue 9): kill -9 + restart and SIGSTOP + SIGCONT of each service, in
# realtime and in lockstep; each cell's expected outcome is in restart_test.py.
if(TARGET dive-watchdog AND TARGET dive-record)
  foreach(service plant autopilot watchdog recorder)
    foreach(fault kill pause)
      foreach(clock realtime lockstep)
        add_test(NAME restart_${service}_${fault}_${clock}
                 COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.py ${service}-${fault}-${clock}
                         --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
        set_tests_properties(restart_${service}_${fault}_${clock} PROPERTIES TIMEOUT 400 LABELS failover RUN_SERIAL TRUE
                      FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
      endforeach()
    endforeach()
  endforeach()
endif()

# One truth for the mission: two clients with non-monotonic request ids and a restarted autopilot.
if(TARGET dive-watchdog AND TARGET raw_publisher)
  add_test(NAME mission_nonmonotonic_ids
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mission_test.py
                   --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                   --raw-publisher $<TARGET_FILE:raw_publisher>)
  set_tests_properties(mission_nonmonotonic_ids PROPERTIES TIMEOUT 400 LABELS failover RUN_SERIAL TRUE
                      FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
endif()

# Calm-water manoeuvre matrix (lockstep, no sea): hard manoeuvres are not faults; six legs in parallel.
if(TARGET dive-watchdog)
  add_test(NAME failover_calm_matrix
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/calm_matrix_test.py
                   --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
  set_tests_properties(failover_calm_matrix PROPERTIES TIMEOUT 600 LABELS failover RUN_SERIAL TRUE
                      FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
endif()

# One watchdog for three vehicles (issue 12): a killed autopilot takes its vehicle alone to BACKUP.
# Label `fleet` (not failover): realtime x1, about 40 s.
if(TARGET dive-watchdog)
  add_test(NAME fleet_watchdog_isolation
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fleet_watchdog_test.py one_watchdog_three_vehicles
                   --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
  set_tests_properties(fleet_watchdog_isolation PROPERTIES TIMEOUT 300 LABELS fleet RUN_SERIAL TRUE
                      FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
endif()
