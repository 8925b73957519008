// divectl: the operator's CLI. Exit codes: 0 ok/settled, 1 timed out, 2 usage or bad value,
// 3 no autopilot discovered.
//   divectl depth 30 [--unit ft|m] [--wait] [--timeout-s 300] [--json]
//   divectl watch [--once] [--json] [--rate-hz N]
//   divectl status [--json]
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/strings.hpp"
#include "dds/waitset.hpp"
#include "dds/writer.hpp"
#include "model/units.hpp"
#include "node/cli_options.hpp"
#include "node/service_config.hpp"
#include "node/wire.hpp"
#include "sim/metrics.hpp"

namespace {
namespace dds = dive::dds;
using Clock = std::chrono::steady_clock;
constexpr int kOk = 0, kTimedOut = 1, kUsage = 2, kNoAutopilot = 3;
using dive::model::kDegPerRad;

struct Session {
  dds::QosProfiles qos;
  dds::Participant participant;
  dds::Topic<dive_VehicleState> state_topic;
  dds::Reader<dive_VehicleState> state_reader;
  explicit Session(const dive::node::CommonOptions& o)
      : qos(dds::load_qos_profiles(o.config_dir + "/qos.yaml")),
        participant(o.domain),
        state_topic(dds::make_topic<dive_VehicleState>(participant, qos)),
        state_reader(participant, state_topic, dds::profile_for<dive_VehicleState>(qos)) {}
};

constexpr const char* kModes[] = {"NOMINAL", "BACKUP", "SAFE"};
constexpr const char* kReasons[] = {"NONE", "STATE_DEADLINE", "COMMAND_DEADLINE", "LIVELINESS_LOST",
                                    "SATURATION", "TRACKING_ERROR", "PREDICTION_ERROR", "ESTIMATE_PINNED",
                                    "NON_FINITE", "OPERATING_LIMIT", "OPERATOR_RESUME", "RECOVERED"};

nlohmann::json state_json(const dive_VehicleState& s) {
  return {{"vehicle_id", dds::get_string(s.vehicle_id)}, {"step", s.step}, {"sim_time_s", s.sim_time_s},
          {"depth_m", s.depth_m}, {"pitch_deg", s.pitch_rad * kDegPerRad}, {"heave_velocity_mps", s.heave_velocity_mps},
          {"depth_rate_mps", s.depth_rate_mps}, {"pitch_rate_degps", s.pitch_rate_radps * kDegPerRad},
          {"bow_deg", s.bow_applied_rad * kDegPerRad}, {"stern_deg", s.stern_applied_rad * kDegPerRad}};
}

int depth_command(const dive::node::CommonOptions& o, double value, const std::string& unit, bool wait,
                  double timeout_s, bool json) {
  const auto cfg = dive::node::load_service_config(o.config_dir);
  const double target_m = unit == "ft" ? value * dive::node::kMPerFt : value;
  if (!std::isfinite(target_m) || target_m < cfg.autopilot.min_depth_m || target_m > cfg.autopilot.max_depth_m) {
    std::cerr << "divectl: depth " << value << " " << unit << " is outside the operating range ["
              << cfg.autopilot.min_depth_m << ", " << cfg.autopilot.max_depth_m << "] m\n";
    return kUsage;
  }
  Session s(o);
  auto ref_topic = dds::make_topic<dive_DepthReference>(s.participant, s.qos);
  dds::Writer<dive_DepthReference> writer(s.participant, ref_topic, dds::profile_for<dive_DepthReference>(s.qos));
  const auto discovery = std::chrono::duration_cast<dds::Duration>(
      std::chrono::duration<double>(cfg.cli.discovery_timeout_s));
  if (!writer.wait_for_readers(1, discovery)) {
    std::cerr << "divectl: no autopilot discovered on domain " << o.domain << " within "
              << cfg.cli.discovery_timeout_s << " s\n";
    return kNoAutopilot;
  }
  auto status_topic = dds::make_topic<dive_AutopilotStatus>(s.participant, s.qos);
  dds::Reader<dive_AutopilotStatus> status_reader(s.participant, status_topic,
                                                 dds::profile_for<dive_AutopilotStatus>(s.qos));
  s.state_reader.take();  // only states after the request count
  dive_DepthReference ref{};
  dds::set_string(ref.vehicle_id, o.vehicle_id);
  ref.stamp_ns = dds::wall_clock_ns();
  ref.request_id = static_cast<std::uint64_t>(ref.stamp_ns);
  ref.seq = 1;
  ref.target_depth_m = target_m;
  writer.write(ref);
  // Other readers (watchdog, recorder) may match first: only the autopilot's status echoing this
  // request id proves it was received, so the writer (and its transient-local copy) stays until then.
  bool acknowledged = false;
  const auto ack_deadline = Clock::now() + discovery;
  while (!acknowledged && Clock::now() < ack_deadline) {
    status_reader.wait_for_data(std::chrono::milliseconds(100));
    for (const auto& st : status_reader.take(256)) {
      if (dds::get_string(st.vehicle_id) != o.vehicle_id) continue;
      if (st.reference_request_id == ref.request_id) acknowledged = true;
      if (st.rejected_request_id == ref.request_id) {
        std::cerr << "divectl: the autopilot rejected the request: " << dds::get_string(st.last_reject_reason) << '\n';
        return kUsage;
      }
    }
  }
  if (!acknowledged) {
    std::cerr << "divectl: the autopilot did not acknowledge the request within " << cfg.cli.discovery_timeout_s << " s\n";
    return kNoAutopilot;
  }
  if (!json) std::cout << "requested depth " << target_m << " m (" << target_m * dive::node::kFtPerM << " ft)\n";
  if (!wait) return kOk;
  // Metrics in the paper's units (ft, deg) from the state stream, time from the first state after the request.
  const double target_ft = target_m * dive::node::kFtPerM;
  dive::sim::MetricsAccumulator metrics(target_ft, cfg.cli.settle_band, 90.0);
  dds::WaitSet ws(s.participant);
  dds::ReadCondition ready(s.state_reader);
  ws.attach(ready);
  dds::ShutdownSignal shutdown(ws);
  std::optional<double> t0;
  double last_outside = 0.0, now_sim = 0.0;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  auto last_print = Clock::now();
  const double band_ft = cfg.cli.settle_band * std::abs(target_ft);
  while (Clock::now() < deadline && !shutdown.requested()) {
    ws.wait(std::chrono::milliseconds(200));
    for (const auto& st : s.state_reader.take(256)) {
      if (dds::get_string(st.vehicle_id) != o.vehicle_id) continue;
      if (!t0) t0 = st.sim_time_s;
      if (st.sim_time_s < now_sim) continue;  // a republished step
      now_sim = st.sim_time_s;
      const double t = st.sim_time_s - *t0, h_ft = st.depth_m * dive::node::kFtPerM;
      metrics.add(t, h_ft, target_ft, st.pitch_rad * kDegPerRad, st.bow_applied_rad * kDegPerRad,
                  st.stern_applied_rad * kDegPerRad);
      if (std::abs(h_ft - target_ft) > band_ft) last_outside = t;
    }
    const double t = t0 ? now_sim - *t0 : 0.0;
    if (t0 && t - last_outside >= cfg.cli.settle_hold_s) {
      const auto m = metrics.finish(t, cfg.cli.settle_hold_s);
      if (json) {
        std::cout << nlohmann::json{{"settled", true}, {"settling_time_s", m.settling_time_s},
                                    {"max_bow_deg", m.max_bow_deg}, {"max_stern_deg", m.max_stern_deg},
                                    {"max_pitch_deg", m.max_pitch_deg}, {"final_depth_m", m.final_depth_ft * dive::node::kMPerFt},
                                    {"target_depth_m", target_m}}.dump()
                  << '\n';
      } else {
        std::printf("settled at %.2f m after %.1f s (max bow %.3f deg, stern %.3f deg, pitch %.4f deg)\n",
                    m.final_depth_ft * dive::node::kMPerFt, m.settling_time_s, m.max_bow_deg, m.max_stern_deg,
                    m.max_pitch_deg);
      }
      return kOk;
    }
    if (!json && Clock::now() - last_print > std::chrono::seconds(1)) {
      last_print = Clock::now();
      const auto m = metrics.finish(t, 0.0);
      std::printf("t %7.1f s  depth %8.3f m  error %+8.3f m  inside band for %5.1f / %.0f s\n", t,
                  m.final_depth_ft * dive::node::kMPerFt, (m.final_depth_ft - target_ft) * dive::node::kMPerFt,
                  t - last_outside, cfg.cli.settle_hold_s);
      std::fflush(stdout);
    }
  }
  std::cerr << "divectl: not settled within " << timeout_s << " s\n";
  return kTimedOut;
}

int watch_command(const dive::node::CommonOptions& o, bool once, bool json, double rate_hz) {
  Session s(o);
  auto event_topic = dds::make_topic<dive_SupervisorEvent>(s.participant, s.qos);
  dds::Reader<dive_SupervisorEvent> event_reader(s.participant, event_topic, dds::profile_for<dive_SupervisorEvent>(s.qos));
  dds::WaitSet ws(s.participant);
  dds::ReadCondition ready(s.state_reader), event_ready(event_reader);
  ws.attach(ready);
  ws.attach(event_ready);
  dds::ShutdownSignal shutdown(ws);
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  auto next = Clock::now();
  std::string mode = "-";
  if (!json)
    std::printf("%10s %10s %10s %10s %10s %10s %8s\n", "sim_s", "depth_m", "pitch_deg", "rate_mps", "bow_deg",
                "stern_deg", "mode");
  while (!shutdown.requested()) {
    ws.wait(std::chrono::milliseconds(500));
    for (const auto& e : event_reader.take()) {
      if (dds::get_string(e.vehicle_id) != o.vehicle_id) continue;
      mode = kModes[e.mode];
      if (!json) std::printf("-- watchdog: %s (%s) %s\n", mode.c_str(), kReasons[e.reason], dds::get_string(e.detail).c_str());
    }
    auto latest = s.state_reader.take_latest();
    if (!latest || Clock::now() < next) continue;
    next = Clock::now() + period;
    const auto& st = *latest;
    if (json) {
      auto j = state_json(st);
      j["mode"] = mode;
      j["stamp_ns"] = st.stamp_ns;
      std::cout << j.dump() << std::endl;
    } else {
      std::printf("%10.2f %10.3f %10.4f %10.4f %10.3f %10.3f %8s\n", st.sim_time_s, st.depth_m,
                  st.pitch_rad * kDegPerRad, st.depth_rate_mps, st.bow_applied_rad * kDegPerRad,
                  st.stern_applied_rad * kDegPerRad, mode.c_str());
    }
    std::fflush(stdout);
    if (once) return kOk;
  }
  return kOk;
}

int status_command(const dive::node::CommonOptions& o, bool json) {
  Session s(o);
  auto status_topic = dds::make_topic<dive_AutopilotStatus>(s.participant, s.qos);
  dds::Reader<dive_AutopilotStatus> status_reader(s.participant, status_topic,
                                                 dds::profile_for<dive_AutopilotStatus>(s.qos));
  auto event_topic = dds::make_topic<dive_SupervisorEvent>(s.participant, s.qos);
  dds::Reader<dive_SupervisorEvent> event_reader(s.participant, event_topic, dds::profile_for<dive_SupervisorEvent>(s.qos));
  const auto wait = std::chrono::seconds(2);
  s.state_reader.wait_for_data(wait);
  status_reader.wait_for_data(wait);
  const auto state = s.state_reader.take_latest();
  const auto ap = status_reader.take_latest();
  const auto now = dds::wall_clock_ns();
  nlohmann::json j{{"plant", state ? nlohmann::json{{"age_s", (now - state->stamp_ns) * 1e-9}, {"state", state_json(*state)}}
                                   : nlohmann::json(nullptr)}};
  if (ap) {
    j["autopilot"] = {{"age_s", (now - ap->stamp_ns) * 1e-9}, {"healthy", ap->healthy},
                      {"target_depth_m", ap->target_depth_m}, {"reference_depth_m", ap->reference_depth_m},
                      {"tracking_error_m", ap->tracking_error_m},
                      {"prediction_error_norm", ap->prediction_error_norm},
                      {"omega_hat", {ap->omega_hat[0], ap->omega_hat[1]}}, {"mu_hat", {ap->mu_hat[0], ap->mu_hat[1]}},
                      {"sigma_hat", {ap->sigma_hat[0], ap->sigma_hat[1]}}, {"at_projection_bound", ap->at_projection_bound},
                      {"bow_saturated", ap->bow_saturated}, {"stern_saturated", ap->stern_saturated},
                      {"references_rejected", ap->reference_rejected_count},
                      {"last_reject_reason", dds::get_string(ap->last_reject_reason)}};
  } else {
    j["autopilot"] = nullptr;
  }
  event_reader.wait_for_data(std::chrono::milliseconds(500));  // transient-local: the last mode, if any
  const auto ev = event_reader.take_latest();
  j["watchdog"] = ev ? nlohmann::json{{"mode", kModes[ev->mode]}, {"reason", kReasons[ev->reason]},
                                      {"since_s_ago", (now - ev->since_ns) * 1e-9}, {"since_ns", ev->since_ns},
                                      {"detail", dds::get_string(ev->detail)}}
                     : nlohmann::json(nullptr);
  if (json) std::cout << j.dump() << '\n';
  else std::cout << j.dump(2) << '\n';
  return ap ? kOk : kNoAutopilot;
}
}  // namespace

int resume_command(const dive::node::CommonOptions& o) {
  Session s(o);
  auto topic = dds::make_topic<dive_OperatorRequest>(s.participant, s.qos);
  dds::Writer<dive_OperatorRequest> writer(s.participant, topic, dds::profile_for<dive_OperatorRequest>(s.qos));
  if (!writer.wait_for_readers(1, std::chrono::seconds(5))) {
    std::cerr << "divectl: no watchdog discovered on domain " << o.domain << '\n';
    return kNoAutopilot;
  }
  dive_OperatorRequest r{};
  dds::set_string(r.vehicle_id, o.vehicle_id);
  r.kind = dive_OPERATOR_RESUME;
  r.stamp_ns = dds::wall_clock_ns();
  r.request_id = static_cast<std::uint64_t>(r.stamp_ns);
  r.seq = 1;
  writer.write(r);
  writer.wait_for_acks(std::chrono::seconds(5));
  std::cout << "resume requested\n";
  return kOk;
}

int main(int argc, char** argv) {
  CLI::App app{"divectl: command depth and watch the dive-plane autopilot"};
  app.require_subcommand(1);
  dive::node::CommonOptions common;
  dive::node::add_common_options(app, common);
  common.log_level = "warn";

  double depth = 0.0, timeout_s = 300.0, rate_hz = 2.0;
  std::string unit = "m";
  bool wait = false, json = false, once = false;
  auto* d = app.add_subcommand("depth", "Publish a depth reference (optionally wait until settled)");
  d->add_option("value", depth, "Target depth")->required()->check(CLI::Range(0.0, 1e4));
  d->add_option("--unit", unit, "m or ft")->check(CLI::IsMember({"m", "ft"}))->capture_default_str();
  d->add_flag("--wait", wait, "Wait until the depth settles (2 % band)");
  d->add_option("--timeout-s", timeout_s, "Give up after this many wall seconds")->check(CLI::PositiveNumber);
  d->add_flag("--json", json, "Machine-readable output");
  auto* w = app.add_subcommand("watch", "Print the vehicle state");
  w->add_flag("--once", once, "Print one sample and exit");
  w->add_flag("--json", json, "JSON lines");
  w->add_option("--rate-hz", rate_hz, "Print rate")->check(CLI::Range(0.01, 100.0));
  auto* st = app.add_subcommand("status", "Show the plant and autopilot status");
  st->add_flag("--json", json, "One JSON object");
  auto* rs = app.add_subcommand("resume", "Operator acknowledgement: let the watchdog leave BACKUP/SAFE");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kUsage;
  }
  dive::node::apply_logging(common);
  try {
    if (*d) return depth_command(common, depth, unit, wait, timeout_s, json);
    if (*w) return watch_command(common, once, json, rate_hz);
    if (*rs) return resume_command(common);
    return status_command(common, json);
  } catch (const std::exception& e) {
    std::cerr << "divectl: " << e.what() << '\n';
    return kUsage;
  }
}
