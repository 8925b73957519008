// raw_publisher: test-only fault injector. Publishes samples the services must reject, straight
// onto the topics (divectl refuses these values before publishing, so it cannot send them):
//
//   raw_publisher [--domain D --vehicle V --config DIR] reference nan|inf|-5|1000|10 [--stale-s 3600]
//                 [--request-id N]
//   raw_publisher [...] command --bow nan --stern 0 [--count 5] [--source-id fuzz]
//
// `reference` writes one DepthReference (target as given, parsed with strtod so nan/inf/-inf
// work; --stale-s back-dates stamp_ns) once the autopilot's reader is matched, and waits for its
// acknowledgement. `command` writes --count HydroplaneCommands, each answering the latest plant
// step read from the state topic (so lockstep would accept it if it were valid), one per new
// state so none is overwritten in the plant's keep-last reader. Exit: 0 written and acknowledged,
// 1 not acknowledged or no new state in time, 2 usage, 3 no peer discovered.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/strings.hpp"
#include "dds/waitset.hpp"
#include "dds/writer.hpp"
#include "node/cli_options.hpp"
#include "test_program.hpp"

namespace {
namespace dds = dive::dds;
using Clock = std::chrono::steady_clock;
constexpr int kOk = 0, kFailed = 1, kUsage = 2, kNoPeer = 3;

// strtod accepts "nan", "inf", "-inf", "1e3"; the whole string must be consumed.
std::optional<double> parse_double(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return v;
}

int publish_reference(const dive::node::CommonOptions& o, double target_m, double stale_s,
                      std::optional<std::uint64_t> request_id, dds::Duration timeout) {
  const auto qos = dds::load_qos_profiles(o.config_dir + "/qos.yaml");
  auto participant = dive::node::make_participant(o);
  auto topic = dds::make_topic<dive_DepthReference>(participant, qos);
  dds::Writer<dive_DepthReference> writer(participant, topic, dds::profile_for<dive_DepthReference>(qos));
  if (!writer.wait_for_readers(1, timeout)) {
    std::fprintf(stderr, "raw_publisher: no DepthReference reader on domain %d\n", o.domain);
    return kNoPeer;
  }
  dive_DepthReference ref{};
  dds::set_string(ref.vehicle_id, o.vehicle_id);
  const std::int64_t now = dds::wall_clock_ns();
  ref.stamp_ns = now - static_cast<std::int64_t>(stale_s * 1e9);
  ref.request_id = request_id.value_or(static_cast<std::uint64_t>(now));
  ref.seq = 1;
  ref.target_depth_m = target_m;
  writer.write(ref);
  if (!writer.wait_for_acks(timeout)) {
    std::fprintf(stderr, "raw_publisher: reference not acknowledged\n");
    return kFailed;
  }
  std::printf("reference request %llu target %g m stamp %.1f s ago: acknowledged\n",
              static_cast<unsigned long long>(ref.request_id), target_m, stale_s);
  return kOk;
}

int publish_commands(const dive::node::CommonOptions& o, double bow, double stern, int count,
                     const std::string& source_id, dds::Duration timeout) {
  const auto qos = dds::load_qos_profiles(o.config_dir + "/qos.yaml");
  auto participant = dive::node::make_participant(o);
  auto state_topic = dds::make_topic<dive_VehicleState>(participant, qos);
  auto command_topic = dds::make_topic<dive_HydroplaneCommand>(participant, qos);
  dds::Reader<dive_VehicleState> state_reader(participant, state_topic, dds::profile_for<dive_VehicleState>(qos));
  dds::Writer<dive_HydroplaneCommand> writer(participant, command_topic,
                                             dds::profile_for<dive_HydroplaneCommand>(qos));
  if (!writer.wait_for_readers(1, timeout)) {
    std::fprintf(stderr, "raw_publisher: no HydroplaneCommand reader on domain %d\n", o.domain);
    return kNoPeer;
  }
  dds::WaitSet waitset(participant);
  dds::ReadCondition state_ready(state_reader);
  waitset.attach(state_ready);

  // The newest state of our vehicle with a step after `after` (any step when none), within `timeout`.
  auto next_state = [&](std::optional<std::uint64_t> after) -> std::optional<dive_VehicleState> {
    const auto deadline = Clock::now() + timeout;
    std::optional<dive_VehicleState> latest;
    while (true) {
      for (const auto& s : state_reader.take()) {
        if (dds::get_string(s.vehicle_id) != o.vehicle_id) continue;
        if (!after || s.step > *after) latest = s;
      }
      if (latest) return latest;
      const auto now = Clock::now();
      if (now >= deadline) return std::nullopt;
      waitset.wait(std::chrono::duration_cast<dds::Duration>(deadline - now));
    }
  };

  dive_HydroplaneCommand cmd{};
  dds::set_string(cmd.vehicle_id, o.vehicle_id);
  dds::set_string(cmd.source_id, source_id);
  cmd.bow_rad = bow;
  cmd.stern_rad = stern;
  std::optional<std::uint64_t> last_step;
  for (int i = 0; i < count; ++i) {
    const auto state = next_state(last_step);
    if (!state) {
      std::fprintf(stderr, "raw_publisher: no new vehicle state after step %llu\n",
                   static_cast<unsigned long long>(last_step.value_or(0)));
      return kFailed;
    }
    last_step = state->step;
    cmd.step = state->step;
    cmd.seq = static_cast<std::uint64_t>(i + 1);
    cmd.stamp_ns = dds::wall_clock_ns();
    writer.write(cmd);
    std::printf("command seq %llu step %llu bow %g stern %g\n", static_cast<unsigned long long>(cmd.seq),
                static_cast<unsigned long long>(cmd.step), bow, stern);
  }
  if (!writer.wait_for_acks(timeout)) {
    std::fprintf(stderr, "raw_publisher: commands not acknowledged\n");
    return kFailed;
  }
  std::printf("%d commands acknowledged\n", count);
  return kOk;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"raw_publisher: publish malformed samples for the integration tests"};
  dive::node::CommonOptions common;
  dive::test_program::add_options(app, common);
  double timeout_s = 10.0;
  app.add_option("--timeout-s", timeout_s, "Discovery / acknowledgement / state timeout")->check(CLI::PositiveNumber);

  std::string target_text;
  double stale_s = 0.0;
  auto* ref = app.add_subcommand("reference", "Publish one DepthReference");
  ref->add_option("target", target_text, "Target depth in m (nan, inf, -inf accepted)")->required();
  ref->add_option("--stale-s", stale_s, "Back-date stamp_ns by this many seconds")->check(CLI::NonNegativeNumber);
  std::optional<std::uint64_t> request_id;  // default: the wall-clock stamp, as divectl does
  ref->add_option("--request-id", request_id, "request_id field (any value: ids need not be monotonic)");

  std::string bow_text = "0", stern_text = "0", source_id = "fuzz";
  int count = 1;
  auto* cmd = app.add_subcommand("command", "Publish HydroplaneCommands answering the current plant step");
  cmd->add_option("--bow", bow_text, "Bow plane angle in rad (nan, inf, -inf accepted)");
  cmd->add_option("--stern", stern_text, "Stern plane angle in rad (nan, inf, -inf accepted)");
  cmd->add_option("--count", count, "Number of commands, one per new plant state")->check(CLI::Range(1, 100000));
  cmd->add_option("--source-id", source_id, "source_id field")->capture_default_str();
  if (const auto rc = dive::test_program::parse(app, common, argc, argv, kUsage)) return *rc;
  // An authenticated but malformed writer: the identity whose permission covers the topic it writes.
  if (const int rc = dive::node::check_security(common, *cmd ? "autopilot" : "operator", "raw_publisher")) return rc;
  const auto timeout = std::chrono::duration_cast<dds::Duration>(std::chrono::duration<double>(timeout_s));
  try {
    if (*ref) {
      const auto target = parse_double(target_text);
      if (!target) {
        std::fprintf(stderr, "raw_publisher: '%s' is not a number\n", target_text.c_str());
        return kUsage;
      }
      return publish_reference(common, *target, stale_s, request_id, timeout);
    }
    const auto bow = parse_double(bow_text), stern = parse_double(stern_text);
    if (!bow || !stern) {
      std::fprintf(stderr, "raw_publisher: --bow/--stern must be numbers\n");
      return kUsage;
    }
    return publish_commands(common, *bow, *stern, count, source_id, timeout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "raw_publisher: %s\n", e.what());
    return kFailed;
  }
}
