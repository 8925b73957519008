// raw_publisher: test-only fault injector. Publishes samples the services must reject, straight
// onto the topics (divectl refuses these values before publishing, so it cannot send them):
//
//   raw_publisher [--domain D --vehicle V --config DIR] reference nan|inf|-5|1000|10 [--stale-s 3600 |
//                 --ahead-s 3600] [--request-id N] [--seq N [--then-seq M]]
//   raw_publisher [...] command --bow nan --stern 0 [--count 5] [--source-id fuzz]
//   raw_publisher [...] state --ahead-s 3600 [--readers 3]
//
// `reference` writes one DepthReference (target as given, parsed with strtod so nan/inf/-inf
// work; --stale-s back-dates stamp_ns, --ahead-s dates it in the future) once the autopilot's reader is
// matched, and waits for its acknowledgement. --then-seq: once the autopilot's status has answered that
// request (accepted or rejected), the same writer writes it again as request id + 1 with seq M (a seq
// that does not move forward when M <= N). `command` writes --count HydroplaneCommands, each answering the latest plant
// step read from the state topic (so lockstep would accept it if it were valid), one per new
// state so none is overwritten in the plant's keep-last reader. `state` writes one valid VehicleState of the
// vehicle stamped --ahead-s in the future (the plant's identity: a process holding its credentials, gone
// wrong) once --readers readers are matched. Exit: 0 written and acknowledged,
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

struct ReferenceArgs {
  double target_m = 0.0;
  double stale_s = 0.0, ahead_s = 0.0;
  std::optional<std::uint64_t> request_id;
  std::uint64_t seq = 1;
  std::optional<std::uint64_t> then_seq;
};

int publish_reference(const dive::node::CommonOptions& o, const ReferenceArgs& a, dds::Duration timeout) {
  const auto qos = dds::load_qos_profiles(o.config_dir + "/qos.yaml");
  auto participant = dive::node::make_participant(o);
  auto topic = dds::make_topic<dive_DepthReference>(participant, qos);
  auto status_topic = dds::make_topic<dive_AutopilotStatus>(participant, qos);
  dds::Writer<dive_DepthReference> writer(participant, topic, dds::profile_for<dive_DepthReference>(qos));
  dds::Reader<dive_AutopilotStatus> status_reader(participant, status_topic,
                                                  dds::profile_for<dive_AutopilotStatus>(qos));
  if (!writer.wait_for_readers(1, timeout)) {
    std::fprintf(stderr, "raw_publisher: no DepthReference reader on domain %d\n", o.domain);
    return kNoPeer;
  }
  dive_DepthReference ref{};
  dds::set_string(ref.vehicle_id, o.vehicle_id);
  const std::int64_t now = dds::wall_clock_ns();
  ref.stamp_ns = now - static_cast<std::int64_t>(a.stale_s * 1e9) + static_cast<std::int64_t>(a.ahead_s * 1e9);
  ref.request_id = a.request_id.value_or(static_cast<std::uint64_t>(now));
  ref.seq = a.seq;
  ref.target_depth_m = a.target_m;
  writer.write(ref);
  if (!writer.wait_for_acks(timeout)) {
    std::fprintf(stderr, "raw_publisher: reference not acknowledged\n");
    return kFailed;
  }
  std::printf("reference request %llu seq %llu target %g m stamp %.1f s ago: acknowledged\n",
              static_cast<unsigned long long>(ref.request_id), static_cast<unsigned long long>(ref.seq), a.target_m,
              a.stale_s - a.ahead_s);
  if (!a.then_seq) return kOk;

  // The reference reader keeps only the latest sample: the second must not overwrite the first before
  // the autopilot took it, so wait until its status names the first request (accepted or rejected).
  dds::WaitSet waitset(participant);
  dds::ReadCondition status_ready(status_reader);
  waitset.attach(status_ready);
  const auto deadline = Clock::now() + timeout;
  bool answered = false;
  while (!answered) {
    for (const auto& st : status_reader.take())
      if (dds::get_string(st.vehicle_id) == o.vehicle_id &&
          (st.reference_request_id == ref.request_id || st.rejected_request_id == ref.request_id))
        answered = true;
    if (answered) break;
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero()) {
      std::fprintf(stderr, "raw_publisher: no autopilot status answered request %llu\n",
                   static_cast<unsigned long long>(ref.request_id));
      return kFailed;
    }
    waitset.wait(std::chrono::duration_cast<dds::Duration>(left));
  }
  ref.request_id += 1;
  ref.seq = *a.then_seq;
  ref.stamp_ns = dds::wall_clock_ns();
  writer.write(ref);
  if (!writer.wait_for_acks(timeout)) {
    std::fprintf(stderr, "raw_publisher: second reference not acknowledged\n");
    return kFailed;
  }
  std::printf("reference request %llu seq %llu from the same writer: acknowledged\n",
              static_cast<unsigned long long>(ref.request_id), static_cast<unsigned long long>(ref.seq));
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
int publish_state(const dive::node::CommonOptions& o, double ahead_s, int readers, dds::Duration timeout) {
  const auto qos = dds::load_qos_profiles(o.config_dir + "/qos.yaml");
  auto participant = dive::node::make_participant(o);
  auto state_topic = dds::make_topic<dive_VehicleState>(participant, qos);
  dds::Writer<dive_VehicleState> writer(participant, state_topic, dds::profile_for<dive_VehicleState>(qos));
  if (!writer.wait_for_readers(readers, timeout)) {
    std::fprintf(stderr, "raw_publisher: fewer than %d VehicleState readers on domain %d\n", readers, o.domain);
    return kNoPeer;
  }
  // A vehicle at rest at 3 m, every field valid: only the stamp is wrong.
  dive_VehicleState st{};
  dds::set_string(st.vehicle_id, o.vehicle_id);
  st.seq = 1;
  st.step = 1;
  st.sim_time_s = 0.02;
  st.depth_m = 3.0;
  st.stamp_ns = dds::wall_clock_ns() + static_cast<std::int64_t>(ahead_s * 1e9);
  writer.write(st);
  if (!writer.wait_for_acks(timeout)) {
    std::fprintf(stderr, "raw_publisher: state not acknowledged\n");
    return kFailed;
  }
  std::printf("state stamped %.1f s ahead: acknowledged\n", ahead_s);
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
  ReferenceArgs ref_args;
  auto* ref = app.add_subcommand("reference", "Publish one DepthReference");
  ref->add_option("target", target_text, "Target depth in m (nan, inf, -inf accepted)")->required();
  auto* stale = ref->add_option("--stale-s", ref_args.stale_s, "Back-date stamp_ns by this many seconds")
                    ->check(CLI::NonNegativeNumber);
  ref->add_option("--ahead-s", ref_args.ahead_s, "Date stamp_ns this many seconds in the future")
      ->check(CLI::NonNegativeNumber)
      ->excludes(stale);
  // default: the wall-clock stamp, as divectl does
  ref->add_option("--request-id", ref_args.request_id, "request_id field (any value: ids need not be monotonic)");
  ref->add_option("--seq", ref_args.seq, "seq field of the (first) reference")->capture_default_str();
  ref->add_option("--then-seq", ref_args.then_seq,
                  "Once the autopilot answered it, write it again from the same writer with this seq");

  std::string bow_text = "0", stern_text = "0", source_id = "fuzz";
  int count = 1;
  auto* cmd = app.add_subcommand("command", "Publish HydroplaneCommands answering the current plant step");
  cmd->add_option("--bow", bow_text, "Bow plane angle in rad (nan, inf, -inf accepted)");
  cmd->add_option("--stern", stern_text, "Stern plane angle in rad (nan, inf, -inf accepted)");
  cmd->add_option("--count", count, "Number of commands, one per new plant state")->check(CLI::Range(1, 100000));
  cmd->add_option("--source-id", source_id, "source_id field")->capture_default_str();
  double state_ahead_s = 3600.0;
  auto* state = app.add_subcommand("state", "Publish one VehicleState stamped in the future");
  state->add_option("--ahead-s", state_ahead_s, "Date stamp_ns this many seconds in the future")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  int state_readers = 1;
  state->add_option("--readers", state_readers, "Matched readers to wait for (its own included)")
      ->check(CLI::Range(1, 100));
  if (const auto rc = dive::test_program::parse(app, common, argc, argv, kUsage)) return *rc;
  // An authenticated but malformed writer: the identity whose permission covers the topic it writes.
  const char* identity = *cmd ? "autopilot" : *state ? "plant" : "operator";
  if (const int rc = dive::node::check_security(common, identity, "raw_publisher")) return rc;
  const auto timeout = std::chrono::duration_cast<dds::Duration>(std::chrono::duration<double>(timeout_s));
  try {
    if (*ref) {
      const auto target = parse_double(target_text);
      if (!target) {
        std::fprintf(stderr, "raw_publisher: '%s' is not a number\n", target_text.c_str());
        return kUsage;
      }
      ref_args.target_m = *target;
      return publish_reference(common, ref_args, timeout);
    }
    if (*state) return publish_state(common, state_ahead_s, state_readers, timeout);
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
