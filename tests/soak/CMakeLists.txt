# Lockstep soaks of one simulated hour per profile in config/profiles (issue 5): PASS for calm, 1x
# and 5x; at 10x the verdict is PASS when the watchdog's fallback engaged and the vehicle stayed
# within its limits; gusts, sensor noise/dropouts, injected faults and a depth sequence judge
# themselves by their own thresholds. About 30-70 s of wall time each.
find_program(DEBIAN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)  # python3-yaml/matplotlib are Debian's
# Services run secured, as users run them: the keystore made by the fixture in tests/security.
set(DIVE_TEST_SECURITY_ENV "DIVE_KEYSTORE=${CMAKE_BINARY_DIR}/test-keystore")
if(TARGET dive-record AND DEBIAN_PYTHON3)
  foreach(profile calm sea-1x sea-5x sea-10x gusts sensor-noise faults depth-sequence)
    add_test(NAME soak_${profile}
             COMMAND ${DEBIAN_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/dive-soak run ${PROJECT_SOURCE_DIR}/config/profiles/${profile}.yaml
                     --mode lockstep --duration-s 3600 --out ${CMAKE_CURRENT_BINARY_DIR}/runs
                     --bin-dir ${PROJECT_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config)
    set_tests_properties(soak_${profile} PROPERTIES TIMEOUT 900 LABELS soak
                      FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
  endforeach()
  # Issue 13: two sequenced lockstep runs of the faults profile (600 s, a kill and a restart of the
  # autopilot) fly the same trajectory bit for bit (determinism_test.py, `dive-soak replay`). About 1 min.
  add_test(NAME soak_determinism_faults
           COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/determinism_test.py ${PROJECT_BINARY_DIR}/services
                   ${PROJECT_SOURCE_DIR}/config ${CMAKE_CURRENT_BINARY_DIR}/determinism)
  set_tests_properties(soak_determinism_faults PROPERTIES TIMEOUT 900 LABELS soak
                       FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
  # Sample accounting (docs/soak.md): a clean short lockstep dive has recorded = written for every writer of
  # every reliable topic; the same dive with the recorder stopped for 8 s of wall time FAILS on lost samples;
  # with the autopilot and the watchdog killed and restarted, the restarted writers are recorded = written too.
  foreach(case clean pause restart)
    add_test(NAME soak_accounting_${case}
             COMMAND ${DEBIAN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/accounting_test.py ${case} ${PROJECT_BINARY_DIR}/services
                     ${PROJECT_SOURCE_DIR}/config ${CMAKE_CURRENT_BINARY_DIR}/accounting)
    set_tests_properties(soak_accounting_${case} PROPERTIES TIMEOUT 300 LABELS soak
                         FIXTURES_REQUIRED keystore ENVIRONMENT "${DIVE_TEST_SECURITY_ENV}")
  endforeach()
endif()
