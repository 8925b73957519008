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
#include <mutex>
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
// and cached per publication handle. They are read when the writer matches (a subscription-matched listener
// on `reader`), not only when its first sample is taken: a requester that writes, sees its sample
// acknowledged and exits is often gone before the service takes the sample, and a gone writer's QoS can no
// longer be asked for. The listener runs on a Cyclone thread, hence the mutex; it takes the reader's
// subscription-matched status (a waitset on that status would no longer wake).
class WriterPartitions {
 public:
  explicit WriterPartitions(dds_entity_t reader);
  ~WriterPartitions();  // removes the listener (waits for a running callback) before the state goes
  WriterPartitions(const WriterPartitions&) = delete;
  WriterPartitions& operator=(const WriterPartitions&) = delete;

  // "" when the writer may address `vehicle_id`, else why not (its partitions, or that they could never be
  // read).
  [[nodiscard]] std::string refusal(std::uint64_t publication_handle, std::string_view vehicle_id);

 private:
  // Bounds the cache against a churn of short-lived requesters: past this many entries, those of writers no
  // longer matched are dropped (their samples were taken long ago).
  static constexpr std::size_t kMaxCachedWriters = 1024;
  static void on_subscription_matched(dds_entity_t reader, dds_subscription_matched_status_t status, void* self);
  std::optional<std::vector<std::string>> read(std::uint64_t publication_handle) const;
  void remember(std::uint64_t publication_handle);  // mutex_ held
  void prune();                                     // mutex_ held

  dds_entity_t reader_;
  mutable std::mutex mutex_;
  std::map<std::uint64_t, std::vector<std::string>> partitions_;
  dds_listener_t* listener_ = nullptr;
};

}  // namespace dive::node
