# Compose end-to-end test (tests/e2e/test_compose.py, pytest): builds the images from this source tree, starts the
# stack with docker-compose and checks Table 3 over the compose network, then autopilot kill, pause, network cut,
# packet loss and an uncredentialed intruder against the watchdog, then `compose down`. About 5-10 min with a warm
# build cache (more when sources changed: the image compiles them). Without a Docker Engine pytest skips the module
# with "e2e: SKIPPED ..." and exits 77 (conftest.py), reported as skipped. The images do not depend on the preset,
# so it runs in one: not in sanitizer builds (the asan preset).
option(DIVE_E2E_COMPOSE "Register the docker-compose end-to-end test (skips itself without Docker)" ON)
find_program(DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)  # python3-pytest/yaml are Debian's
if(DIVE_E2E_COMPOSE AND DEBIAN_PYTHON3 AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME e2e_compose
           COMMAND ${DEBIAN_PYTHON3} -m pytest -q -s -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_compose.py)
  set_tests_properties(e2e_compose PROPERTIES
                       TIMEOUT 1500 LABELS e2e RUN_SERIAL TRUE
                       SKIP_RETURN_CODE 77
                       ENVIRONMENT "DIVE_E2E_ARTIFACTS=${CMAKE_CURRENT_BINARY_DIR}/artifacts")
endif()
