// QoS as plain data: a QosProfile (normally loaded from config/qos.yaml) and make_qos() to
// turn it into an owned dds_qos_t.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dive::dds {

enum class Reliability { BestEffort, Reliable };
enum class History { KeepLast, KeepAll };
enum class Durability { Volatile, TransientLocal };
enum class Liveliness { Automatic, ManualByParticipant, ManualByTopic };
enum class Ownership { Shared, Exclusive };

// Ranges accepted by QosProfile::validate (and so by the YAML loader).
inline constexpr double kMaxBlockingMaxS = 60.0;
inline constexpr double kDurationMaxS = 3600.0;
inline constexpr std::int32_t kHistoryDepthMax = 100000;

// One entity's QoS. The same profile is used for a topic and its readers and writers, so the
// requested/offered pairs always match; ownership_strength only affects writers.
struct QosProfile {
  Reliability reliability = Reliability::Reliable;
  double max_blocking_s = 0.1;      // reliable writers: how long write() may block on a full history
  History history = History::KeepLast;
  std::int32_t history_depth = 1;   // keep_last only
  // keep_last writers only, 0 = history_depth. A writer keeps this many samples for reliable readers
  // that have not acknowledged them yet (the recorder under load) while the readers' own history
  // stays history_depth deep (controllers act on the latest). History is not a requested/offered
  // policy, so the two may differ.
  std::int32_t writer_history_depth = 0;
  Durability durability = Durability::Volatile;
  double deadline_s = 0.0;          // 0 = infinite (no deadline)
  Liveliness liveliness = Liveliness::Automatic;
  double lease_s = 0.0;             // liveliness lease; 0 = infinite
  Ownership ownership = Ownership::Shared;
  std::int32_t ownership_strength = 0;
  // Readers and writers only (a topic has none); empty = the default partition. A grant in the
  // permissions can pin a partition to one identity (tools/dive-keystore), so a reader of that
  // partition hears only writers holding that identity.
  std::vector<std::string> partitions;

  // False with a message naming the field and its allowed range when a value is out of range.
  [[nodiscard]] bool validate(std::string& error) const;
};

using QosProfiles = std::map<std::string, QosProfile>;

struct QosDeleter {
  void operator()(dds_qos_t* qos) const noexcept { dds_delete_qos(qos); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// Builds the Cyclone QoS for `profile`; throws std::invalid_argument if it does not validate.
QosPtr make_qos(const QosProfile& profile);

// Puts a reader's or writer's QoS in the profile's partitions (none: the default partition stays).
void set_partitions(dds_qos_t* qos, const QosProfile& profile);

// Seconds as a DDS duration; 0 means infinite for deadline and lease.
dds_duration_t seconds_or_infinite(double seconds);

}  // namespace dive::dds
