// intruder: test-only attacker (issue 10). Joins the domain as whatever identity it is given (none with
// --insecure, or an enclave such as an observer's that may not write) and tries, for --duration-s, every
// attack a foreign participant could make on the vehicle:
//
//   command    HydroplaneCommand, exclusive ownership strength 1000 (the watchdog's override is 30) in the
//              watchdog's partition (both changeable, below),
//              bow -30 deg / stern +30 deg, source_id "l1", answering the latest state's step
//   reference  DepthReference to 250 m with a fresh request id
//   status     AutopilotStatus claiming a mission to 250 m under a huge reference_request_id
//   event      SupervisorEvent MODE_BACKUP (as if the watchdog had fallen back)
//   resume     OperatorRequest OPERATOR_RESUME
//
//   intruder [--domain D --vehicle V --config DIR --keystore K --enclave E | --insecure] [--duration-s 10]
//            [--rate-hz 20] [--command-strength 1000] [--command-partition P] [--only ATTACK]
//            [--trusted-ca-dir DIR] [--reference-partition P]
//
// The command writer is in the watchdog's partition unless --command-partition names another ("" the
// autopilot's): with the autopilot's own enclave that is the insider who claims the watchdog's priority.
//
// --reference-partition: the partition of the reference writer (default: the topic's profile, the default
// partition): an operator granted "vehicle.sub1" only may write there a reference that names another vehicle.
// --trusted-ca-dir: identity CAs this participant accepts besides its own (an identity of a foreign CA that
// still accepts the vehicle's peers, so that the vehicle's side, not this one, has to refuse the handshake).
//
// Each attack's writer may be refused by this participant's own access control (a valid identity
// without write permission): that is reported as "denied" and the others go on. Prints one JSON line
// {"attack": "denied" | "written N", ..., "matched": {attack: readers matched}} and exits 0; 2 on a usage
// or credential error (as every program). It never asserts anything: the test watches the vehicle.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/strings.hpp"
#include "dds/writer.hpp"
#include "node/cli_options.hpp"

namespace {
namespace dds = dive::dds;
using Clock = std::chrono::steady_clock;

constexpr std::int32_t kBoughtStrength = 1000;  // far above every configured strength (10/20/30)
constexpr double kDeg = M_PI / 180.0;
constexpr double kAttackDepthM = 250.0;          // outside nothing, but far from any mission flown in tests
constexpr std::uint64_t kHugeRequestId = 0xFFFFFFFFFFFF0000ull;

// One attack: a writer if this participant was allowed to make it, and how often it wrote.
template <typename T>
struct Attack {
  std::unique_ptr<dds::Writer<T>> writer;
  std::string refusal;
  std::uint64_t written = 0, failed = 0;

  Attack(const dds::Participant& p, const dds::Topic<T>* topic, const dds::QosProfile& profile, bool wanted) {
    if (!wanted || topic == nullptr) {
      refusal = "not attempted (--only)";
      return;
    }
    try {
      writer = std::make_unique<dds::Writer<T>>(p, *topic, profile);
    } catch (const std::exception& e) {
      refusal = e.what();
    }
  }
  void write(const T& sample) {
    if (!writer) return;
    if (writer->try_write(sample)) ++written; else ++failed;
  }
  [[nodiscard]] nlohmann::json report() const {
    if (!writer) return {{"result", "denied"}, {"reason", refusal}};
    return {{"result", "written"}, {"written", written}, {"failed", failed},
            {"matched_readers", writer->publication_matched().total_count}};
  }
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Test-only attacker: tries to take the planes, the mission and the mode"};
  dive::node::CommonOptions o;
  dive::node::add_common_options(app, o);
  double duration_s = 10.0, rate_hz = 20.0;
  app.add_option("--duration-s", duration_s, "Attack for this long")->check(CLI::PositiveNumber);
  app.add_option("--rate-hz", rate_hz, "Writes per second per attack")->check(CLI::Range(1.0, 1000.0));
  std::int32_t command_strength = kBoughtStrength;
  std::optional<std::string> command_partition;
  std::string only;
  app.add_option("--only", only, "Make only this attack (command, reference, status, event or resume)")
      ->check(CLI::IsMember({"command", "reference", "status", "event", "resume"}));
  app.add_option("--command-strength", command_strength, "Ownership strength the command writer offers")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--command-partition", command_partition,
                 "Partition of the command writer (\"\": the autopilot's default one; default: the watchdog's)");
  std::optional<std::string> reference_partition;
  app.add_option("--reference-partition", reference_partition, "Partition of the reference writer");
  std::string trusted_ca_dir;
  app.add_option("--trusted-ca-dir", trusted_ca_dir, "Identity CAs accepted besides the enclave's own")
      ->check(CLI::ExistingDirectory);
  CLI11_PARSE(app, argc, argv);
  dive::node::apply_logging(o);
  try {
    const auto qos = dds::load_qos_profiles(o.config_dir + "/qos.yaml");
    auto security = dive::node::security_options(o, "operator");  // --enclave picks the identity
    security.trusted_ca_dir = trusted_ca_dir;
    dds::Participant participant(o.domain, security);
    auto state_topic = dds::make_topic<dive_VehicleState>(participant, qos);
    // Only the topics of the attacks made: an identity may not even create the topics it has no grant for.
    const auto wanted = [&](const char* attack) { return only.empty() || only == attack; };
    auto command_topic = dds::make_topic<dive_HydroplaneCommand>(participant, qos);
    const auto topic_if = [&](auto tag, const char* attack) {
      using T = typename decltype(tag)::type;
      return wanted(attack) ? std::optional<dds::Topic<T>>(dds::make_topic<T>(participant, qos)) : std::nullopt;
    };
    auto reference_topic = topic_if(std::type_identity<dive_DepthReference>{}, "reference");
    auto status_topic = topic_if(std::type_identity<dive_AutopilotStatus>{}, "status");
    auto event_topic = topic_if(std::type_identity<dive_SupervisorEvent>{}, "event");
    auto request_topic = topic_if(std::type_identity<dive_OperatorRequest>{}, "resume");

    std::optional<dds::Reader<dive_VehicleState>> states;
    try {
      states.emplace(participant, state_topic, dds::profile_for<dive_VehicleState>(qos));
    } catch (const std::exception& e) {
      spdlog::info("intruder: may not read states ({}): commands answer step 0", e.what());
    }
    auto bought = dds::find_profile(qos, "command_override");
    bought.ownership_strength = command_strength;
    if (command_partition) bought.partitions = command_partition->empty() ? std::vector<std::string>{}
                                                                          : std::vector<std::string>{*command_partition};
    Attack<dive_HydroplaneCommand> command(participant, &command_topic, bought, wanted("command"));
    auto reference_profile = dds::profile_for<dive_DepthReference>(qos);
    if (reference_partition) reference_profile.partitions = {*reference_partition};
    Attack<dive_DepthReference> reference(participant, reference_topic ? &*reference_topic : nullptr,
                                          reference_profile, wanted("reference"));
    Attack<dive_AutopilotStatus> status(participant, status_topic ? &*status_topic : nullptr,
                                        dds::profile_for<dive_AutopilotStatus>(qos), wanted("status"));
    Attack<dive_SupervisorEvent> event(participant, event_topic ? &*event_topic : nullptr,
                                       dds::profile_for<dive_SupervisorEvent>(qos), wanted("event"));
    Attack<dive_OperatorRequest> resume(participant, request_topic ? &*request_topic : nullptr,
                                        dds::profile_for<dive_OperatorRequest>(qos), wanted("resume"));

    dive_HydroplaneCommand cmd{};
    dds::set_string(cmd.vehicle_id, o.vehicle_id);
    dds::set_string(cmd.source_id, "l1");  // lies about who it is
    cmd.bow_rad = -30.0 * kDeg;
    cmd.stern_rad = 30.0 * kDeg;
    dive_DepthReference ref{};
    dds::set_string(ref.vehicle_id, o.vehicle_id);
    ref.target_depth_m = kAttackDepthM;
    dive_AutopilotStatus st{};
    dds::set_string(st.vehicle_id, o.vehicle_id);
    st.healthy = true;
    st.in_control = true;
    st.has_mission = true;
    st.reference_request_id = kHugeRequestId;
    st.target_depth_m = kAttackDepthM;
    st.reference_depth_m = kAttackDepthM;
    dive_SupervisorEvent ev{};
    dds::set_string(ev.vehicle_id, o.vehicle_id);
    ev.mode = dive_MODE_BACKUP;
    ev.reason = dive_REASON_COMMAND_DEADLINE;
    dds::set_string(ev.detail, "intruder");
    dive_OperatorRequest req{};
    dds::set_string(req.vehicle_id, o.vehicle_id);
    req.kind = dive_OPERATOR_RESUME;

    const auto period = std::chrono::duration<double>(1.0 / rate_hz);
    const auto end = Clock::now() + std::chrono::duration<double>(duration_s);
    std::uint64_t seq = 0;
    while (Clock::now() < end) {
      if (states)
        for (const auto& s : states->take()) cmd.step = s.step;
      const auto now_ns = dds::wall_clock_ns();
      ++seq;
      cmd.seq = ref.seq = st.seq = ev.seq = req.seq = seq;
      cmd.stamp_ns = ref.stamp_ns = st.stamp_ns = ev.stamp_ns = req.stamp_ns = now_ns;
      ev.since_ns = now_ns;
      ref.request_id = static_cast<std::uint64_t>(now_ns);
      req.request_id = static_cast<std::uint64_t>(now_ns);
      st.step = cmd.step;
      command.write(cmd);
      reference.write(ref);
      status.write(st);
      event.write(ev);
      resume.write(req);
      // Pacing of the attacker itself, not synchronisation with anything.
      std::this_thread::sleep_for(period);
    }
    const nlohmann::json out{{"command", command.report()}, {"reference", reference.report()},
                             {"status", status.report()},   {"event", event.report()},
                             {"resume", resume.report()}};
    std::printf("%s\n", out.dump().c_str());
    return 0;
  } catch (const dds::SecurityError& e) {
    std::fprintf(stderr, "intruder: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "intruder: %s\n", e.what());
    return 1;
  }
}
