# Issue 10: bad credentials (missing keystore or file, expired, wrong CA, permissions for another
# identity, key not matching) refuse to start with exit 2 naming the file and the reason; --insecure
# starts and warns. Makes its own keystore (the breakage must not touch the shared fixture's).
if(TARGET dive-plant AND TARGET divectl)
  add_test(NAME security_bad_credentials
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bad_credentials_test.py
                   --bin-dir ${PROJECT_BINARY_DIR}/services --keystore-tool ${PROJECT_SOURCE_DIR}/tools/dive-keystore
                   --config ${PROJECT_SOURCE_DIR}/config)
  set_tests_properties(security_bad_credentials PROPERTIES TIMEOUT 300 LABELS security)
endif()

# Identity expiry shown before it stops the vehicle: start-up log, healthcheck, divectl status; renew.
if(TARGET dive-plant AND TARGET divectl AND TARGET dive-health)
  add_test(NAME security_identity_expiry
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/expiry_test.py
                   --bin-dir ${PROJECT_BINARY_DIR}/services --keystore-tool ${PROJECT_SOURCE_DIR}/tools/dive-keystore
                   --config ${PROJECT_SOURCE_DIR}/config)
  set_tests_properties(security_identity_expiry PROPERTIES TIMEOUT 300 LABELS security)
endif()
