# The tooling package's own tests (tools/dive/, issue 11): pytest over its pure functions (profile
# expansion and merge, verdict, RSS slope, envelope margin, IDL names) and the envelope-replay tool
# against closed-form responses. pytest is Debian's python3-pytest (tools/install-deps.sh).
find_program(DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(DEBIAN_PYTHON3)
  add_test(NAME tooling_pytest
           COMMAND ${DEBIAN_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set(tooling_env "")
  if(TARGET envelope-replay)
    set(tooling_env "DIVE_ENVELOPE_REPLAY=$<TARGET_FILE:envelope-replay>")
  endif()
  # Exit 77 when a test skipped and none failed (conftest.py): reported skipped, not passed.
  set_tests_properties(tooling_pytest PROPERTIES TIMEOUT 120 LABELS tooling ENVIRONMENT "${tooling_env}"
                       SKIP_RETURN_CODE 77)
endif()
