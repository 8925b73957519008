// The DDS layer tests run WITHOUT DDS Security, on purpose: they exercise the RAII layer and QoS
// on their own "test/<suite>/<test>/..." topics, which the vehicle's governance does not name, so
// a secure participant could not create them (access control refuses unknown topics). The real
// services, and every test that starts them, run secured (tests/failover, tests/integration,
// tests/security). Kept apart from test_support.hpp because command_peer has no gtest.
#pragma once

#include "dds/security.hpp"

namespace dive::dds::test {

inline const SecurityOptions kInsecure{.keystore_dir = "", .enclave = "", .insecure = true, .trusted_ca_dir = ""};

}  // namespace dive::dds::test
