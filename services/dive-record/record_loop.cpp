// dive-record's loop: drain every reader when the waitset wakes, flush every kFlushPeriod, stop at the
// first file that fails; then the summary.
#include "record_loop.hpp"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "dds/shutdown.hpp"
#include "node/heartbeat.hpp"
#include "topics.hpp"

namespace dive::record {

int run_recording(const node::CommonOptions& common, const std::filesystem::path& dir, double duration_s) {
  std::filesystem::create_directories(dir);
  const auto qos = dds::load_qos_profiles(common.config_dir + "/qos.yaml");
  auto participant = node::make_participant(common);
  auto recorders = make_recorders(participant, qos, dir);
  dds::WaitSet waitset(participant);
  for (const auto& r : recorders) waitset.attach(r->condition());
  dds::ShutdownSignal shutdown(waitset);
  auto heartbeat = node::make_heartbeat(common);
  const auto start = std::chrono::steady_clock::now();
  spdlog::info("dive-record: domain {} -> {}", common.domain, dir.string());
  // The first file that failed, "" while all are fine.
  auto failed = [&]() -> std::string {
    for (const auto& r : recorders)
      if (!r->write_error().empty()) return r->write_error();
    return {};
  };
  // Not after every drain: at lockstep speed the loop wakes for nearly every sample, and a write(2)
  // per row and topic slowed the recorder enough to lose samples to the writers' history.
  constexpr auto kFlushPeriod = std::chrono::milliseconds(200);
  // At most one drain per kDrainPeriod: a lockstep vehicle sends ~3 samples per step at thousands of
  // steps per second, and a wake-up and six takes per sample made the recorder the most expensive
  // process of a soak (2026-12-17: 5.8 s of CPU for a 600 s calm soak, more than the plant). The readers
  // keep every sample (KeepAll) and acknowledge on arrival, so a later take loses nothing and holds no
  // writer back; at 50 Hz realtime a state still lands within 5 ms.
  constexpr auto kDrainPeriod = std::chrono::milliseconds(5);
  auto last_flush = std::chrono::steady_clock::now();
  auto last_drain = last_flush - kDrainPeriod;
  std::string failure;
  while (!shutdown.requested() && failure.empty()) {
    waitset.wait(std::chrono::milliseconds(200));
    std::this_thread::sleep_until(last_drain + kDrainPeriod);
    last_drain = std::chrono::steady_clock::now();
    std::size_t taken = 0;
    for (const auto& r : recorders) taken += r->drain();
    if (const auto now = std::chrono::steady_clock::now(); now - last_flush >= kFlushPeriod) {
      for (const auto& r : recorders) r->flush();
      last_flush = now;
    }
    failure = failed();
    // Healthy = recording: something arrived and every file took it.
    if (taken > 0 && failure.empty()) heartbeat.beat();
    if (duration_s > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(duration_s)) break;
  }
  if (failure.empty()) {
    for (const auto& r : recorders) r->drain();
  }
  for (const auto& r : recorders) r->close();  // flushes every CSV; a failure here counts too
  if (failure.empty()) failure = failed();
  nlohmann::json summary = nlohmann::json::array();
  for (const auto& r : recorders) summary.push_back(r->summary());
  if (!failure.empty()) {
    // Samples published after the stop are not counted anywhere: the summary says it stopped early.
    for (auto& t : summary) t["recording_stopped_early"] = true;
  }
  recorders.clear();
  const auto summary_path = dir / "record_summary.json";
  std::ofstream summary_file(summary_path);
  summary_file << summary.dump(2) << '\n';
  summary_file.close();
  if (!summary_file) {
    spdlog::error("dive-record: cannot write {}: {}; the summary was: {}", summary_path.string(), std::strerror(errno),
                  summary.dump());
    return 1;
  }
  if (!failure.empty()) {
    spdlog::error("dive-record: recording stopped, cannot write {}; what was lost: {}", failure,
                  summary_path.string());
    return 1;
  }
  spdlog::info("dive-record: {}", summary.dump());
  return 0;
}

}  // namespace dive::record
