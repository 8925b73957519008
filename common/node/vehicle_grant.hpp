#pragma once
// Operators limited to some vehicles. An operator's depth requests and operator requests travel in the
// partition of the vehicle they address ("vehicle.<id>", divectl), and `dive-keystore add --vehicles` grants
// an operator only its vehicles' partitions. Cyclone checks a writer's partitions against its grant where the
// writer is made and at every remote reader, so a writer's partitions are what its identity may address.
// A sample still names its vehicle itself, and a limited operator could write "sub7" into its "vehicle.sub1"
// writer: the readers (autopilot, watchdog) therefore take a request only if its writer's partitions admit
// the vehicle it names. The default partition is admitted for every vehicle: only an unlimited grant (the
// watchdog's mission resend, an unlimited operator) may write there.
#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dds/qos.hpp"

namespace dive::node {

inline constexpr std::string_view kVehiclePartitionPrefix = "vehicle.";

// "vehicle.<id>"
[[nodiscard]] std::string vehicle_partition(std::string_view vehicle_id);
// A writer profile that addresses one vehicle (divectl's requests).
[[nodiscard]] dds::QosProfile addressed_to(dds::QosProfile profile, std::string_view vehicle_id);
// A reader profile that hears requests for any vehicle: the default partition and every "vehicle.*".
[[nodiscard]] dds::QosProfile hearing_every_vehicle(dds::QosProfile profile);

// Pure: may a writer in `writer_partitions` (empty = the default partition) address `vehicle_id`?
[[nodiscard]] bool partitions_admit(const std::vector<std::string>& writer_partitions, std::string_view vehicle_id);

// The partitions of each writer matched by one reader, read from its discovered QoS (never from a sample)
// and cached per publication handle. Not thread-safe: the service loop that takes the samples asks.
class WriterPartitions {
 public:
  explicit WriterPartitions(dds_entity_t reader) : reader_(reader) {}
  // "" when the writer may address `vehicle_id`, else why not (its partitions, or that they could not be read:
  // a writer gone before its first sample was taken).
  [[nodiscard]] std::string refusal(std::uint64_t publication_handle, std::string_view vehicle_id);
  [[nodiscard]] std::uint64_t refused() const noexcept { return refused_; }

 private:
  static constexpr std::size_t kMaxCachedWriters = 1024;  // a churn of short-lived divectl writers: bounded
  std::optional<std::vector<std::string>> read(std::uint64_t publication_handle) const;
  dds_entity_t reader_;
  std::map<std::uint64_t, std::vector<std::string>> partitions_;
  std::uint64_t refused_ = 0;
};

}  // namespace dive::node
