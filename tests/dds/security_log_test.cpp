// Which Cyclone log lines are DDS Security refusals. The inputs are Cyclone 0.10's own messages as its
// sources print them (src/core/ddsi/src/ddsi_handshake.c, ddsi_security_omg.c, ddsi_proxy_participant.c),
// with the exception text its plugins append.
#include <gtest/gtest.h>

#include "dds/security_log.hpp"

namespace {
using dive::dds::security_refusal_in;
using dive::dds::SecurityRefusal;

TEST(SecurityLog, AFailedHandshakeIsAnAuthenticationRefusal) {
  EXPECT_EQ(security_refusal_in("Begin handshake reply failed: Certificate verification failed: "
                                "certificate signature failure (0)"),
            SecurityRefusal::kAuthentication);
  EXPECT_EQ(security_refusal_in("Process handshake failed: Certificate verification failed"),
            SecurityRefusal::kAuthentication);
  EXPECT_EQ(security_refusal_in("Validate remote identity failed: Invalid identity token"),
            SecurityRefusal::kAuthentication);
}

TEST(SecurityLog, PermissionsOfAnotherCaArePermissionsRefusals) {
  EXPECT_EQ(security_refusal_in("Could not get remote participant 1234:5678:9abc:1c1 permissions from plugin: "
                                "Failed to verify signature of permissions document"),
            SecurityRefusal::kPermissions);
  EXPECT_EQ(security_refusal_in("Plugin does not allow remote participant 1234:5678:9abc:1c1: not allowed"),
            SecurityRefusal::kPermissions);
}

TEST(SecurityLog, AnEndpointWhoseProtectionDiffersIsAnEndpointRefusal) {
  EXPECT_EQ(security_refusal_in("match_remote_writer 1:2:3:102 with reader 4:5:6:107 security_attributes mismatch: "
                                "0x80000019.0x80000002 - 0x8000001b.0x80000002"),
            SecurityRefusal::kEndpoint);
  EXPECT_EQ(security_refusal_in("Non secure remote writer 1:2:3:102 is not allowed."), SecurityRefusal::kEndpoint);
}

TEST(SecurityLog, TheStartUpRaceAndOrdinaryWarningsAreNotRefusals) {
  // Logged when a peer's first announcement beats its own handshake; the next announcement matches it.
  EXPECT_FALSE(security_refusal_in("Remote secure participant 1:2:3:1c1 not allowed"));
  EXPECT_FALSE(security_refusal_in("Send handshake: failed to send message (lguid=1:2:3:1c1 rguid=4:5:6:1c1)"));
  EXPECT_FALSE(security_refusal_in("writer 1:2:3:102 topic dive/vehicle_state: write timed out"));
  EXPECT_FALSE(security_refusal_in(""));
}
}  // namespace
