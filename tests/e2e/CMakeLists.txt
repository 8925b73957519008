# Compose end-to-end test: tools/e2e-compose.sh builds the images from this source tree, starts the stack with
# docker-compose and checks Table 3 over the compose network, then autopilot kill, network cut and 20 % packet
# loss against the watchdog, then `compose down`. About 5 min with a warm build cache (more when sources changed:
# the image compiles them). Without a Docker Engine it prints "e2e: SKIPPED ..." and exits 0, reported as skipped.
# The images do not depend on the preset, so it runs in one: not in sanitizer builds (the asan preset).
option(DIVE_E2E_COMPOSE "Register the docker-compose end-to-end test (skips itself without Docker)" ON)
if(DIVE_E2E_COMPOSE AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME e2e_compose COMMAND bash ${PROJECT_SOURCE_DIR}/tools/e2e-compose.sh)
  set_tests_properties(e2e_compose PROPERTIES
                       TIMEOUT 1500 LABELS e2e RUN_SERIAL TRUE
                       SKIP_REGULAR_EXPRESSION "e2e: SKIPPED"
                       ENVIRONMENT "DIVE_E2E_ARTIFACTS=${CMAKE_CURRENT_BINARY_DIR}/artifacts")
endif()
