// Communication statuses as plain structs. Reading a status resets its *_change counters and
// lowers the status flag (so a WaitSet stops triggering on it).
#pragma once

#include <cstdint>

namespace dive::dds {

struct DeadlineMissed {              // requested (reader) or offered (writer)
  std::uint32_t total_count = 0;
  std::int32_t total_count_change = 0;
  std::uint64_t last_instance_handle = 0;
};

struct LivelinessChanged {           // reader: liveliness of the matched writers
  std::uint32_t alive_count = 0;
  std::uint32_t not_alive_count = 0;
  std::int32_t alive_count_change = 0;
  std::int32_t not_alive_count_change = 0;
  std::uint64_t last_publication_handle = 0;
};

struct LivelinessLost {              // writer: times it failed to assert liveliness in time
  std::uint32_t total_count = 0;
  std::int32_t total_count_change = 0;
};

struct Matched {                     // subscription (reader) or publication (writer) matched
  std::uint32_t total_count = 0;
  std::int32_t total_count_change = 0;
  std::uint32_t current_count = 0;
  std::int32_t current_count_change = 0;
  std::uint64_t last_handle = 0;     // last matched publication/subscription
};

struct IncompatibleQos {             // requested (reader) or offered (writer)
  std::uint32_t total_count = 0;
  std::int32_t total_count_change = 0;
  std::uint32_t last_policy_id = 0;  // DDS_*_QOS_POLICY_ID
};

struct SampleLost {
  std::uint32_t total_count = 0;
  std::int32_t total_count_change = 0;
};

}  // namespace dive::dds
