# DDS Security (issue 10): the keystore tool and the documents it makes, as Cyclone DDS enforces them.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(DIVE_KEYSTORE_TOOL ${PROJECT_SOURCE_DIR}/tools/dive-keystore)
set(DIVE_TEST_KEYSTORE ${CMAKE_BINARY_DIR}/test-keystore)

# Fixture `keystore`: a fresh keystore in ${CMAKE_BINARY_DIR}/test-keystore for every test that starts
# secured processes (FIXTURES_REQUIRED keystore; give them ENVIRONMENT DIVE_KEYSTORE=${DIVE_TEST_KEYSTORE}).
add_test(NAME keystore_fixture COMMAND ${DIVE_KEYSTORE_TOOL} init --force ${DIVE_TEST_KEYSTORE})
set_tests_properties(keystore_fixture PROPERTIES FIXTURES_SETUP keystore TIMEOUT 60 LABELS security)

if(TARGET dive_idl)
  # C only, against libddsc and the IDL types: proves the documents with no project C++ in between.
  add_executable(keystore_smoke keystore_smoke.c)
  target_link_libraries(keystore_smoke PRIVATE dive_idl)

  # The fixture's keystore itself: the plant may write the state and not the commands. Domain 0: the
  # participant matches nothing (all checks are local), and the tests claim ids 1..230 (tools/dive/domain.py).
  add_test(NAME security_fixture_keystore_smoke
           COMMAND keystore_smoke ${DIVE_TEST_KEYSTORE} plant 0
                   w:dive/vehicle_state=allow w:dive/hydroplane_command=deny)
  set_tests_properties(security_fixture_keystore_smoke PROPERTIES
    FIXTURES_REQUIRED keystore TIMEOUT 60 LABELS security
    ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds.xml;DIVE_DDS_AUTODETERMINE=false;DIVE_DDS_INTERFACE=lo")
  set(smoke_env "KEYSTORE_SMOKE=$<TARGET_FILE:keystore_smoke>")
else()
  set(smoke_env "")
endif()

# Runs under pytest when the interpreter has it, else with the file's own runner (same tests).
add_test(NAME security_keystore_tool COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_keystore.py)
set_tests_properties(security_keystore_tool PROPERTIES TIMEOUT 300 LABELS security ENVIRONMENT "${smoke_env}")

# The foreign-client tests (issue 10) live in their own files.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/foreign_client.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/foreign_client.cmake)
endif()
# Bad credentials refused with exit 2 (helper H2's file).
include(${CMAKE_CURRENT_SOURCE_DIR}/bad_credentials.cmake)
# Intruders against the secured vehicle (lead's file).
include(${CMAKE_CURRENT_SOURCE_DIR}/attack.cmake)
