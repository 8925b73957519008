# DDS layer tests: loopback, in-process, one process per test with a pid-derived domain id.
# Stand-in autopilot process for the cross-process failover tests.
add_executable(command_peer command_peer.cpp)
target_link_libraries(command_peer PRIVATE dive_dds)

add_executable(dds_layer_test
  command_gate_test.cpp
  failover_test.cpp
  ownership_test.cpp
  pubsub_test.cpp
  qos_config_test.cpp
  recorder_wait_test.cpp
  security_log_test.cpp
  waitset_test.cpp
)
target_link_libraries(dds_layer_test PRIVATE dive_dds dive_node GTest::gtest_main)
target_compile_definitions(dds_layer_test PRIVATE
  DIVE_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../config"
  COMMAND_PEER_PATH="$<TARGET_FILE:command_peer>")
add_dependencies(dds_layer_test command_peer)

# Names are prefixed "dds." so `ctest -R dds` selects them.
# Exercise the shipped Cyclone configuration, on loopback so no test traffic leaves the host.
gtest_discover_tests(dds_layer_test
  TEST_PREFIX "dds."
  PROPERTIES
    ENVIRONMENT "CYCLONEDDS_URI=file://${CMAKE_CURRENT_SOURCE_DIR}/../../config/cyclonedds.xml;DIVE_DDS_AUTODETERMINE=false;DIVE_DDS_INTERFACE=lo"
    TIMEOUT 30
    LABELS dds)
