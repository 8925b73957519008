// Which vehicles a request writer may address, by its partitions (common/node/vehicle_grant.hpp).
#include "node/vehicle_grant.hpp"

#include <gtest/gtest.h>

namespace {
using dive::node::partitions_admit;

TEST(VehicleGrant, AWriterInAVehiclesPartitionAddressesThatVehicleOnly) {
  EXPECT_TRUE(partitions_admit({"vehicle.sub1"}, "sub1"));
  EXPECT_FALSE(partitions_admit({"vehicle.sub1"}, "sub2"));
  EXPECT_FALSE(partitions_admit({"vehicle.sub1"}, "sub10")) << "no prefix match";
  EXPECT_FALSE(partitions_admit({"vehicle.sub10"}, "sub1"));
  EXPECT_TRUE(partitions_admit({"vehicle.sub1", "vehicle.sub2"}, "sub2"));
}

TEST(VehicleGrant, TheDefaultPartitionAddressesEveryVehicle) {
  // Only an unlimited grant may write there (the watchdog, an unlimited operator).
  EXPECT_TRUE(partitions_admit({}, "sub7"));
  EXPECT_TRUE(partitions_admit({""}, "sub7"));
}

TEST(VehicleGrant, OtherPartitionsAddressNothing) {
  EXPECT_FALSE(partitions_admit({"watchdog"}, "sub1"));
  EXPECT_FALSE(partitions_admit({"sub1"}, "sub1")) << "the vehicle id alone is not its partition";
}

TEST(VehicleGrant, ProfilesAddressOneVehicleAndHearEvery) {
  const auto to = dive::node::addressed_to({}, "sub3");
  ASSERT_EQ(to.partitions.size(), 1u);
  EXPECT_EQ(to.partitions[0], "vehicle.sub3");
  const auto all = dive::node::hearing_every_vehicle({});
  EXPECT_EQ(all.partitions, (std::vector<std::string>{"", "vehicle.*"}));
}
}  // namespace
