# No foreign participant can crash a service (issue 10): a PyPI cyclonedds 11.0.1 client in a venv the
# test makes (build dir, reused), reading and writing every dive topic against a running vehicle.
# Secured, an operator-identity client follows (tools/examples/operator_client.py, cyclonedds 0.10.2 built
# from its sdist against Debian's libddsc, venv operator-client-venv, ~8 s of pip); NOT RUN if it cannot be built.
# Exit 77 = SKIPPED (the package could not be installed), reported by ctest as skipped.
set(DIVE_FOREIGN_VENV ${CMAKE_BINARY_DIR}/foreign-client-venv)
set(foreign_client_env
  "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds.xml;DIVE_DDS_AUTODETERMINE=false;DIVE_DDS_INTERFACE=lo")

add_test(NAME security_foreign_client_secured
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/foreign_client_test.py
                 --bin-dir ${CMAKE_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                 --venv ${DIVE_FOREIGN_VENV} --keystore ${DIVE_TEST_KEYSTORE}
                 --operator-venv ${CMAKE_BINARY_DIR}/operator-client-venv)
set_tests_properties(security_foreign_client_secured PROPERTIES
  FIXTURES_REQUIRED keystore TIMEOUT 900 LABELS security SKIP_RETURN_CODE 77
  RESOURCE_LOCK foreign_client_venv ENVIRONMENT "${foreign_client_env}")

# The same client against services run with --insecure: it matches and exchanges data; the services decode
# its samples, refuse its 1000-strength commands and survive.
add_test(NAME security_foreign_client_insecure
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/foreign_client_test.py
                 --bin-dir ${CMAKE_BINARY_DIR}/services --config ${PROJECT_SOURCE_DIR}/config
                 --venv ${DIVE_FOREIGN_VENV})
set_tests_properties(security_foreign_client_insecure PROPERTIES
  TIMEOUT 900 LABELS security SKIP_RETURN_CODE 77
  RESOURCE_LOCK foreign_client_venv ENVIRONMENT "${foreign_client_env}")
