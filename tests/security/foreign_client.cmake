# No foreign participant can crash a service: a PyPI cyclonedds 11.0.1 client in a venv the test makes
# (build dir, reused), reading and writing every dive topic against a running vehicle, secured and insecure.
# Then an authenticated operator against the secured vehicle (tools/examples/operator_client.py, cyclonedds
# 0.10.2 built from its sdist against Debian's libddsc, venv operator-client-venv, ~8 s of pip), its own test
# so that a client leg that passed is not hidden when the operator's binding cannot be built.
# Exit 77 = skipped (the venv could not be built: no PyPI, no libddsc, no compiler), reported by ctest as
# skipped; tools/ci-skips.py fails CI when one skipped although PyPI answered.
set(DIVE_FOREIGN_VENV ${CMAKE_BINARY_DIR}/foreign-client-venv)
set(foreign_client_env
  "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds.xml;DIVE_DDS_AUTODETERMINE=false;DIVE_DDS_INTERFACE=lo")

add_test(NAME security_foreign_client_secured
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/foreign_client_test.py --leg client
                 --bin-dir ${CMAKE_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                 --venv ${DIVE_FOREIGN_VENV} --keystore ${DIVE_TEST_KEYSTORE})
set_tests_properties(security_foreign_client_secured PROPERTIES
  FIXTURES_REQUIRED keystore TIMEOUT 900 LABELS security SKIP_RETURN_CODE 77
  RESOURCE_LOCK foreign_client_venv ENVIRONMENT "${foreign_client_env}")

# The same client against services run with --insecure: it matches and exchanges data; the services decode
# its samples, refuse its 1000-strength commands and survive.
add_test(NAME security_foreign_client_insecure
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/foreign_client_test.py --leg client
                 --bin-dir ${CMAKE_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                 --venv ${DIVE_FOREIGN_VENV})
set_tests_properties(security_foreign_client_insecure PROPERTIES
  TIMEOUT 900 LABELS security SKIP_RETURN_CODE 77
  RESOURCE_LOCK foreign_client_venv ENVIRONMENT "${foreign_client_env}")

# The operator enclave's client: reads state and status, asks for a depth, and the vehicle goes there.
add_test(NAME security_foreign_client_operator
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/foreign_client_test.py --leg operator
                 --bin-dir ${CMAKE_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                 --venv ${CMAKE_BINARY_DIR}/operator-client-venv --keystore ${DIVE_TEST_KEYSTORE})
set_tests_properties(security_foreign_client_operator PROPERTIES
  FIXTURES_REQUIRED keystore TIMEOUT 900 LABELS security SKIP_RETURN_CODE 77
  ENVIRONMENT "${foreign_client_env}")
