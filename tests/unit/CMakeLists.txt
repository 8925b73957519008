# Each test links only the library it tests.
#   dive_add_gtest(<name> <source>... [LINK <library>...] [DEFINITIONS <definition>...]
#                  [PROPERTIES <property> <value>...])
# builds the gtest program <name> (with gtest_main) and discovers its tests into ctest.
function(dive_add_gtest name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "LINK;DEFINITIONS;PROPERTIES")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${arg_LINK} GTest::gtest_main)
  if(arg_DEFINITIONS)
    target_compile_definitions(${name} PRIVATE ${arg_DEFINITIONS})
  endif()
  if(arg_PROPERTIES)
    gtest_discover_tests(${name} PROPERTIES ${arg_PROPERTIES})
  else()
    gtest_discover_tests(${name})
  endif()
endfunction()

dive_add_gtest(core_unit_test
  projection_test.cpp
  command_generator_test.cpp
  landing_reference_test.cpp
  lyapunov_test.cpp
  plant_test.cpp
  disturbance_test.cpp
  l1_autopilot_test.cpp
  supervisor_test.cpp
  handback_gap_test.cpp
  backup_controller_test.cpp
  environment_test.cpp
  measurement_filter_test.cpp
  sample_clock_test.cpp
  awake_clock_test.cpp
  depth_autopilot_test.cpp
  world_test.cpp
  kalman_filter_test.cpp
  vehicle_estimator_test.cpp
  state_estimator_test.cpp
  sin_cos_test.cpp
  LINK dive_core)

# The plant's command protocol (node/plant_protocol.hpp): header-only and pure, no DDS to link.
dive_add_gtest(plant_protocol_test plant_protocol_test.cpp)
target_include_directories(plant_protocol_test PRIVATE ${PROJECT_SOURCE_DIR}/common)

# dive-plant's hold points (services/dive-plant/hold_points.hpp): pure, built from the service's source.
dive_add_gtest(hold_points_test hold_points_test.cpp ${PROJECT_SOURCE_DIR}/services/dive-plant/hold_points.cpp)
target_include_directories(hold_points_test PRIVATE ${PROJECT_SOURCE_DIR}/services/dive-plant)

# Plant transport delays (issue 13): the delay line, the World's shifts and the plant.yaml keys.
dive_add_gtest(transport_delay_test transport_delay_test.cpp LINK dive_config
               DEFINITIONS DIVE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# dive-sim robustness's bisection (sim/bisect.hpp): header-only and pure, no library to link.
dive_add_gtest(bisect_test bisect_test.cpp)
target_include_directories(bisect_test PRIVATE ${PROJECT_SOURCE_DIR}/common)

dive_add_gtest(config_test config_test.cpp LINK dive_config DEFINITIONS DIVE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
# Issue 13: autopilot.yaml estimator keys, and the sensor-noise profile flown in-process with its estimator.
dive_add_gtest(estimator_config_test estimator_config_test.cpp LINK dive_config
               DEFINITIONS DIVE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config" DIVE_PROFILE_DIR="${PROJECT_SOURCE_DIR}/config/profiles"
               PROPERTIES TIMEOUT 300)

# Closed loop against the paper's tables (the numbers are the paper's, not ours).
dive_add_gtest(paper_tables_test paper_tables_test.cpp LINK dive_core PROPERTIES TIMEOUT 600)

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

# Issue 13: the batch supervised loop (plant + L1 autopilot + the watchdog lane's logic, no DDS) on the
# shipped config, and dive-sim campaign's command line.
dive_add_gtest(supervised_loop_test supervised_loop_test.cpp LINK dive_config
               DEFINITIONS DIVE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config" PROPERTIES LABELS unit TIMEOUT 300)
foreach(bad "--scales=1,x" "--scales=-1" "--seeds=0" "--duration-s=0")
  add_test(NAME dive_sim_campaign_rejects_${bad} COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:dive-sim>
           "-DARGS=campaign;${bad}" -DEXPECT_RC=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(dive_sim_campaign_rejects_${bad} PROPERTIES LABELS unit)
endforeach()
add_test(NAME dive_sim_campaign_rejects_fault_profile COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:dive-sim>
         "-DARGS=campaign;--profile;${PROJECT_SOURCE_DIR}/config/profiles/faults.yaml" -DEXPECT_RC=2
         -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
set_tests_properties(dive_sim_campaign_rejects_fault_profile PROPERTIES LABELS unit)

# Heartbeat for container healthchecks (node/heartbeat.hpp): pure parts and the atomic file.
if(TARGET dive_node)
  dive_add_gtest(heartbeat_test heartbeat_test.cpp LINK dive_node)

  # Wire validation of every received field (node/wire.hpp): pure functions on IDL samples.
  dive_add_gtest(wire_validation_test wire_validation_test.cpp LINK dive_node)
  # seq and step moving forward per writer and vehicle (node/writer_progress.hpp), restarts as new writers.
  dive_add_gtest(writer_progress_test writer_progress_test.cpp LINK dive_node)

  # The one table of mode and reason names (supervision/mode.hpp) against the IDL's enumerators.
  dive_add_gtest(mode_names_test mode_names_test.cpp LINK dive_node)

  # Issue 11: qos.yaml through the one config reader, and the checks across config files at load.
  dive_add_gtest(config_cross_test config_cross_test.cpp LINK dive_node
                 DEFINITIONS DIVE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

  # Options every program shares: global options after a subcommand, config lookup, --version, --help's env.
  dive_add_gtest(cli_options_test cli_options_test.cpp LINK dive_node
                 DEFINITIONS DIVE_TEST_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
                             DIVE_TEST_PROJECT_VERSION="${PROJECT_VERSION}")

  # Which vehicles an operator's request writer may address, by its partitions.
  dive_add_gtest(vehicle_grant_test vehicle_grant_test.cpp LINK dive_node)

  # Issue 12: real-time mode's pure parts, the services.yaml 'realtime' section, thread-only scheduling.
  dive_add_gtest(realtime_test realtime_test.cpp LINK dive_node DEFINITIONS DIVE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endif()

# dive-autopilot's lane refusing future stamps and seq/step going back per writer, accepting new writers.
if(TARGET dive_autopilot_lane)
  dive_add_gtest(autopilot_lane_test autopilot_lane_test.cpp LINK dive_autopilot_lane
                 DEFINITIONS DIVE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endif()

# Issue 12: divectl watch --fleet's lost-sample and mode accounting (services/divectl/fleet_tally.hpp).
if(TARGET divectl_fleet_tally)
  dive_add_gtest(fleet_tally_test fleet_tally_test.cpp LINK divectl_fleet_tally)
endif()

# Issue 11: a bad value in any config file, qos.yaml included, or a check across files that fails, stops
# every program with exit 2 and "<file>: <key>: <why> (allowed: ...)" (expect_bad_config.cmake).
if(TARGET dive-plant AND TARGET dive-autopilot AND TARGET dive-watchdog AND TARGET dive-record AND TARGET divectl)
  set(bad_qos_cases
      "reliability|    reliability: reliable|    reliability: sometimes|qos.yaml: profiles.state.reliability: unknown value 'sometimes' .allowed: reliable, best_effort."
      "strength|strength: 10|strength: -3|qos.yaml: profiles.command_backup.strength: -3 is out of range .allowed: an integer in .0, 2147483647.."
      "typo|deadline_s: 0.25|deadlin_s: 0.25|qos.yaml: profiles.state.deadlin_s: unknown key .allowed: [a-z_, ]*deadline_s")
  set(bad_plant_cases  # plant.yaml is SI: an old imperial key names its successor
      "imperial_length|  length_m: 87.17280000000001|  length_ft: 286.0|plant.yaml: plant.length_ft: this key was removed: config files are in SI: use length_m"
      "negative_delay|  actuator_delay_s: 0.0 |  actuator_delay_s: -0.5 |plant.yaml: plant.actuator_delay_s: -0.5 s is out of range")
  set(cross_cases  # checks across files: only the programs that load every file run them
      "override_strength|strength: 30|strength: 15|qos.yaml: profiles.command_override.strength: 15 cannot take the planes from a live autopilot .allowed: > profiles.command.strength .20.."
      "status_deadline|status_deadline_s: 0.25|status_deadline_s: 0.1|watchdog.yaml: detectors.status_deadline_s: 0.1 s is shorter than the autopilot_status topic's QoS deadline")
  set(program_args_dive-plant "")
  set(program_args_dive-autopilot "")
  set(program_args_dive-watchdog "")
  set(program_args_dive-record "--out;${CMAKE_CURRENT_BINARY_DIR}/bad_config_record;--duration-s;1")
  set(program_args_divectl "depth;10")  # depth loads every file (status reads qos.yaml only)
  foreach(group bad_qos_cases bad_plant_cases cross_cases)
    foreach(case IN LISTS ${group})
      string(REPLACE "|" ";" parts "${case}")
      list(GET parts 0 name)
      list(GET parts 1 find)
      list(GET parts 2 replace)
      list(GET parts 3 expect)
      set(config_file qos.yaml)
      if(name STREQUAL "status_deadline")
        set(config_file watchdog.yaml)
      elseif(group STREQUAL "bad_plant_cases")
        set(config_file plant.yaml)
      endif()
      foreach(program dive-plant dive-autopilot dive-watchdog dive-record divectl)
        if((group STREQUAL "cross_cases" OR group STREQUAL "bad_plant_cases") AND program STREQUAL "dive-record")
          continue()  # the recorder reads qos.yaml only (checked by the single-file cases)
        endif()
        add_test(NAME config_bad_${name}_exits_2_${program}
                 COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${program}> "-DARGS=${program_args_${program}}"
                         -DCONFIG_SRC=${PROJECT_SOURCE_DIR}/config
                         -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/bad_config_${name}_${program} -DFILE=${config_file}
                         "-DFIND=${find}" "-DREPLACE=${replace}" "-DEXPECT_MESSAGE=${expect}"
                         -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_bad_config.cmake)
        set_tests_properties(config_bad_${name}_exits_2_${program} PROPERTIES LABELS unit TIMEOUT 90)
      endforeach()
    endforeach()
  endforeach()
endif()

# Issue 12: a bad services.yaml 'realtime' value stops each service that reads it, --realtime or not.
foreach(program dive-plant dive-autopilot dive-watchdog)
  if(TARGET ${program})
    add_test(NAME config_bad_realtime_priority_exits_2_${program}
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${program}> -DARGS= -DCONFIG_SRC=${PROJECT_SOURCE_DIR}/config
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/bad_config_realtime_${program} -DFILE=services.yaml
                     "-DFIND=    priority: 70" "-DREPLACE=    priority: 0"
                     "-DEXPECT_MESSAGE=services.yaml: realtime.autopilot.priority: "
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_bad_config.cmake)
    set_tests_properties(config_bad_realtime_priority_exits_2_${program} PROPERTIES LABELS unit TIMEOUT 90)
  endif()
endforeach()

# services.yaml wire.max_clock_skew_s outside its range stops every service that loads the service config.
foreach(program dive-plant dive-autopilot dive-watchdog)
  if(TARGET ${program})
    add_test(NAME config_bad_clock_skew_exits_2_${program}
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${program}> -DARGS= -DCONFIG_SRC=${PROJECT_SOURCE_DIR}/config
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/bad_config_clock_skew_${program} -DFILE=services.yaml
                     "-DFIND=  max_clock_skew_s: 1.0" "-DREPLACE=  max_clock_skew_s: 0"
                     "-DEXPECT_MESSAGE=services.yaml: wire.max_clock_skew_s: 0 s is out of range"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_bad_config.cmake)
    set_tests_properties(config_bad_clock_skew_exits_2_${program} PROPERTIES LABELS unit TIMEOUT 90)
  endif()
endforeach()
