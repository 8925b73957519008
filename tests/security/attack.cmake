# Nobody else takes the planes (issue 10): an uncredentialed and an observer intruder try every attack
# (tests/security/intruder.cpp) on the secured vehicle; attack_test.py asserts nothing moved.
add_executable(intruder intruder.cpp)
target_link_libraries(intruder PRIVATE dive_node nlohmann_json::nlohmann_json)
add_test(NAME security_attack
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/attack_test.py
                 --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                 --keystore ${DIVE_TEST_KEYSTORE} --intruder $<TARGET_FILE:intruder>
                 --keystore-tool ${DIVE_KEYSTORE_TOOL})
set_tests_properties(security_attack PROPERTIES TIMEOUT 400 LABELS "security;failover" RUN_SERIAL TRUE
                     FIXTURES_REQUIRED keystore ENVIRONMENT "DIVE_KEYSTORE=${DIVE_TEST_KEYSTORE}")

# No identity but the watchdog's outranks the autopilot: insiders with the vehicle's own credentials
# (autopilot, operator, recorder) write commands at the watchdog's strength; insider_test.py asserts the
# plant never applied them and counted the ones it matched.
add_test(NAME security_insider
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/insider_test.py
                 --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                 --keystore ${DIVE_TEST_KEYSTORE} --intruder $<TARGET_FILE:intruder>)
set_tests_properties(security_insider PROPERTIES TIMEOUT 400 LABELS "security;failover" RUN_SERIAL TRUE
                     FIXTURES_REQUIRED keystore ENVIRONMENT "DIVE_KEYSTORE=${DIVE_TEST_KEYSTORE}")

# Remote rejection: insiders whose enclaves pass their own checks (a grant of a foreign permissions CA, an
# identity of a foreign CA, a governance without write checks); remote_rejection_test.py asserts the vehicle's
# services refused each (no match, nothing applied) and counted it.
add_test(NAME security_remote_rejection
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/remote_rejection_test.py
                 --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                 --keystore ${DIVE_TEST_KEYSTORE} --intruder $<TARGET_FILE:intruder>
                 --keystore-tool ${DIVE_KEYSTORE_TOOL})
set_tests_properties(security_remote_rejection PROPERTIES TIMEOUT 400 LABELS "security;failover" RUN_SERIAL TRUE
                     FIXTURES_REQUIRED keystore ENVIRONMENT "DIVE_KEYSTORE=${DIVE_TEST_KEYSTORE}")

# Operators limited to vehicles and domains (dive-keystore add --vehicles --domains): vehicle_grant_test.py.
add_test(NAME security_vehicle_grant
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/vehicle_grant_test.py
                 --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                 --keystore ${DIVE_TEST_KEYSTORE} --intruder $<TARGET_FILE:intruder>
                 --keystore-tool ${DIVE_KEYSTORE_TOOL})
set_tests_properties(security_vehicle_grant PROPERTIES TIMEOUT 400 LABELS "security;fleet" RUN_SERIAL TRUE
                     FIXTURES_REQUIRED keystore ENVIRONMENT "DIVE_KEYSTORE=${DIVE_TEST_KEYSTORE}")

# Insecure mode visible on the wire: divectl status and watch against a stack run with DIVE_INSECURE=1.
add_test(NAME security_insecure_visible
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/insecure_visible_test.py
                 --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
set_tests_properties(security_insecure_visible PROPERTIES TIMEOUT 300 LABELS "security;failover" RUN_SERIAL TRUE)

# A replayed announcement (SPDP, never protected) of a killed autopilot: the watchdog still goes BACKUP.
add_test(NAME security_liveliness_replay
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/liveliness_replay_test.py
                 --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
set_tests_properties(security_liveliness_replay PROPERTIES TIMEOUT 400 LABELS "security;failover" RUN_SERIAL TRUE
                     SKIP_RETURN_CODE 77 FIXTURES_REQUIRED keystore ENVIRONMENT "DIVE_KEYSTORE=${DIVE_TEST_KEYSTORE}")
