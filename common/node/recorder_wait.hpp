#pragma once
// Waiting for the recorder before a service's first write (--wait-for-recorder, passed by the soak harness
// whenever it runs dive-record). A soak's accounting compares what the recorder received from each writer
// against what that writer says it wrote, and counts every sample written before the recorder's reader
// matched the writer as missing: a restarted autopilot or watchdog that answers its first state before
// discovery with the running recorder completes makes a clean run fail.
//
// dive-record's readers keep every sample (history keep_all) and no other reader of the plant's, the
// autopilot's or the watchdog's output topics does (config/qos.yaml: the controllers' and divectl's readers
// are keep_last), so a keep-all reader matched on a writer is the recorder receiving it from then on.
//
// The wait is bounded: a recorder that never comes (crashed, or started without its keystore) must not keep
// a vehicle without its plant or its supervision. After the bound the service logs the writers left
// unmatched and writes anyway; the recording then misses their first samples and the soak says so.
// It never holds up a lockstep plant for good either: while a restarted autopilot waits the watchdog's
// backup answers every state, and a restarted watchdog's wait ends at the bound at the latest.
#include <functional>
#include <string>
#include <vector>

#include "dds/participant.hpp"
#include "dds/writer.hpp"

namespace dive::node {

// True when a reader that keeps every sample (history keep_all) is matched on `writer`.
[[nodiscard]] bool keep_all_reader_matched(const dds::WriterBase& writer);

struct RecorderWait {
  bool matched = false;                      // every writer has a keep-all reader
  bool stopped = false;                      // `stop` ended the wait first
  double waited_s = 0.0;                     // wall time spent waiting
  std::vector<std::string> unmatched_topics; // the writers still without one (by topic name)
};

// Waits until every writer of `writers` has a keep-all reader matched, `stop()` returns true, or
// `timeout_s` passes, and logs what happened under `service`'s name ("dive-watchdog: ..."). `stop` is
// asked between slices of the wait (a service's SIGINT/SIGTERM wakes only its own waitset).
RecorderWait wait_for_recorder(const char* service, const dds::Participant& participant,
                               const std::vector<dds::WriterBase*>& writers, double timeout_s,
                               const std::function<bool()>& stop);

}  // namespace dive::node
