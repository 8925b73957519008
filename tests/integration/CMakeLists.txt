# Real processes on loopback with a test-unique DDS domain (see closed_loop_dds_test.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# Services run secured, as users run them: the keystore made by the fixture in tests/security.
set(DIVE_TEST_SECURITY_ENV "DIVE_KEYSTORE=${CMAKE_BINARY_DIR}/test-keystore")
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
    set_tests_properties(integration_${case} PROPERTIES TIMEOUT 300 LABELS integration RUN_SERIAL TRUE
                      FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
  endforeach()
  # divectl depth --wait losing a state (stopped past the plant's writer history), or taking one it must
  # refuse (stamped in the future), is exit 4, not a bound.
  foreach(case lost_state_is_an_error refused_state_is_an_error)
    add_test(NAME integration_divectl_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/divectl_measurement_test.py ${case}
                     --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                     --raw-publisher $<TARGET_FILE:raw_publisher>)
    set_tests_properties(integration_divectl_${case} PROPERTIES TIMEOUT 300 LABELS integration
                         RUN_SERIAL TRUE FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
  endforeach()
  # Timing-based (4 ms wall periods at x5; its Table 3 tolerances assume periods that rarely overrun), so the
  # asan preset skips it like the failover label: under ASan's slowdown its pacing is what is tested, not
  # memory (it failed the stop-16 CI's asan pass and passed on a rerun here: timing, not a bug found);
  # lockstep_table3 runs the same processes under ASan without wall-time pacing.
  set_tests_properties(integration_realtime_converges PROPERTIES LABELS "integration;timing")

  # Issue 11: one case in batch (dive-sim's loop) and over DDS lockstep: identical plane histories.
  add_executable(lockstep_twin lockstep_twin.cpp ${PROJECT_SOURCE_DIR}/services/dive-autopilot/reference_gate.cpp)
  target_include_directories(lockstep_twin PRIVATE ${PROJECT_SOURCE_DIR}/services/dive-autopilot)
  target_link_libraries(lockstep_twin PRIVATE dive_node)
  add_test(NAME integration_same_autopilot_batch_and_dds
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/same_autopilot_test.py
                   --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                   --raw-publisher $<TARGET_FILE:raw_publisher> --twin $<TARGET_FILE:lockstep_twin>)
  set_tests_properties(integration_same_autopilot_batch_and_dds PROPERTIES TIMEOUT 600 LABELS integration
                       RUN_SERIAL TRUE FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")

  # Issue 12: one dive-plant serving three vehicles, each flown by its own dive-autopilot (fleet_plant_test.py).
  # (fleet_realtime, 0 overruns over 500 ticks with 3 vehicles, is run by hand on a quiet machine: 1 overrun in
  # 500 ticks at load average 10 under nice 19; the 10-vehicle tests/fleet run asserts overruns in CI.)
  foreach(case fleet_lockstep)
    add_test(NAME integration_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fleet_plant_test.py ${case}
                     --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
    set_tests_properties(integration_${case} PROPERTIES TIMEOUT 300 LABELS integration RUN_SERIAL TRUE
                         FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
  endforeach()
  # Issue 12: one dive-autopilot serving three vehicles, one single-vehicle dive-plant each (fleet_autopilot_test.py).
  foreach(case three_vehicles_distinct_depths)
    add_test(NAME integration_fleet_autopilot_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fleet_autopilot_test.py ${case}
                     --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
    set_tests_properties(integration_fleet_autopilot_${case} PROPERTIES TIMEOUT 300 LABELS integration RUN_SERIAL TRUE
                         FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
  endforeach()

  # Issue 9: the plant status topic, dive-record on a failing disk, heartbeats (plant_status_test.py).
  if(TARGET dive-record AND TARGET dive-health)
    foreach(case plant_status_topic record_full_disk record_file_limit record_unwritable_file heartbeat_stop_cont)
      add_test(NAME integration_${case}
               COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/plant_status_test.py ${case}
                       --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                       --raw-publisher $<TARGET_FILE:raw_publisher>)
      set_tests_properties(integration_${case} PROPERTIES TIMEOUT 300 LABELS integration RUN_SERIAL TRUE
                      FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
    endforeach()
  endif()

  # Issue 12: divectl addressing one vehicle of several, and watch --fleet (fleet_divectl_test.py).
  if(TARGET dive-watchdog)
    add_test(NAME integration_fleet_watch_two_vehicles
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fleet_divectl_test.py fleet_watch_two_vehicles
                     --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
    set_tests_properties(integration_fleet_watch_two_vehicles PROPERTIES TIMEOUT 300 LABELS integration
                         RUN_SERIAL TRUE FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
  endif()

  # Issue 11: CLI habits (cli_test.py): --version, env in --help, global options after the subcommand,
  # the config found from any directory, and cmake --install.
  if(TARGET dive-record AND TARGET dive-health AND TARGET dive-watchdog)
    foreach(case version help_lists_env global_options_anywhere watch_from_any_cwd installed_tree)
      add_test(NAME integration_cli_${case}
               COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.py ${case}
                       --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                       --build-dir ${PROJECT_BINARY_DIR} --source-dir ${PROJECT_SOURCE_DIR} --cmake ${CMAKE_COMMAND}
                       --project-version ${PROJECT_VERSION} --dds-version ${CycloneDDS_VERSION})
      set_tests_properties(integration_cli_${case} PROPERTIES TIMEOUT 300 LABELS "integration;cli" RUN_SERIAL TRUE
                        FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
    endforeach()
  endif()
endif()

# Issue 12: --realtime refused with exit 2 and the capability named when it is missing, entered when granted.
# Not the memory-locking refusal in sanitizer builds: ASan intercepts mlockall and returns 0 without locking
# anything (measured: "memory locked" under a 64 KiB memlock limit without CAP_IPC_LOCK), so there is no
# refusal to see.
if(TARGET dive-plant AND TARGET dive-autopilot AND TARGET dive-watchdog)
  set(realtime_cases refused_without_sys_nice entered_with_capability)
  if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize=address")
    list(APPEND realtime_cases refused_without_ipc_lock)
  endif()
  foreach(case ${realtime_cases})
    add_test(NAME integration_realtime_${case}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/realtime_test.py ${case}
                     --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
    set_tests_properties(integration_realtime_${case} PROPERTIES TIMEOUT 120 LABELS integration
                         FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}"
                         SKIP_RETURN_CODE 77)  # entered_with_capability without the capabilities
  endforeach()
endif()
