// dive-record: subscribes to every topic and writes one CSV per topic, counting samples lost to
// sequence gaps per writer. Flushes and writes summary.json on SIGINT/SIGTERM (or --duration-s).
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/strings.hpp"
#include "dds/waitset.hpp"
#include "node/cli_options.hpp"

namespace {
namespace dds = dive::dds;

// A recorder must not lose samples to its own history: keep every sample until it is written.
dds::QosProfile recorder_profile(dds::QosProfile p) {
  p.history = dds::History::KeepAll;
  return p;
}

// One topic: a reader, its CSV file and per-writer sequence tracking.
class TopicRecorder {
 public:
  virtual ~TopicRecorder() = default;
  virtual void drain() = 0;
  virtual const dds::Entity& condition() const = 0;
  virtual nlohmann::json summary() const = 0;
};

template <typename T>
class Recorder final : public TopicRecorder {
 public:
  using Row = std::function<void(std::ostream&, const T&)>;
  Recorder(const dds::Participant& p, const dds::QosProfiles& qos, const std::filesystem::path& dir,
           const std::string& file, const std::string& header, Row row)
      : topic_(dds::make_topic<T>(p, qos)),
        reader_(p, topic_, recorder_profile(dds::profile_for<T>(qos))),
        ready_(reader_),
        out_(dir / file),
        row_(std::move(row)) {
    if (!out_) throw std::runtime_error("cannot write " + (dir / file).string());
    out_ << "recv_ns,writer,vehicle_id,seq,stamp_ns," << header << '\n';
  }
  void drain() override {
    for (const auto& s : reader_.take_samples(256)) {
      if (!s.info.valid_data) continue;
      auto& last = last_seq_[s.info.publication_handle];
      if (last != 0 && s.data.seq > last + 1) lost_ += s.data.seq - last - 1;
      last = s.data.seq;
      ++samples_;
      out_ << dds::wall_clock_ns() << ',' << s.info.publication_handle << ',' << dds::get_string(s.data.vehicle_id) << ','
           << s.data.seq << ',' << s.data.stamp_ns << ',';
      row_(out_, s.data);
      out_ << '\n';
    }
  }
  const dds::Entity& condition() const override { return ready_; }
  nlohmann::json summary() const override {
    return {{"topic", topic_.name()}, {"samples", samples_}, {"lost", lost_}, {"writers", last_seq_.size()},
            {"sample_lost_status", reader_.sample_lost().total_count}};
  }

 private:
  dds::Topic<T> topic_;
  dds::Reader<T> reader_;
  dds::ReadCondition ready_;
  std::ofstream out_;
  Row row_;
  std::map<std::uint64_t, std::uint64_t> last_seq_;
  std::uint64_t samples_ = 0, lost_ = 0;
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dive-record: record every dive topic to CSV with sequence-gap detection"};
  dive::node::CommonOptions common;
  dive::node::add_common_options(app, common);
  std::string out_dir = "runs/record";
  double duration_s = 0.0;
  app.add_option("--out", out_dir, "Output directory (created)")->capture_default_str();
  app.add_option("--duration-s", duration_s, "Stop after this many wall seconds (0 = until signalled)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  dive::node::apply_logging(common);
  try {
    const std::filesystem::path dir(out_dir);
    std::filesystem::create_directories(dir);
    const auto qos = dds::load_qos_profiles(common.config_dir + "/qos.yaml");
    dds::Participant participant(common.domain);
    std::vector<std::unique_ptr<TopicRecorder>> recorders;
    recorders.push_back(std::make_unique<Recorder<dive_VehicleState>>(
        participant, qos, dir, "vehicle_state.csv",
        "step,sim_time_s,depth_m,pitch_rad,heave_velocity_mps,depth_rate_mps,pitch_rate_radps,bow_applied_rad,stern_applied_rad",
        [](std::ostream& o, const dive_VehicleState& s) {
          o << s.step << ',' << s.sim_time_s << ',' << s.depth_m << ',' << s.pitch_rad << ',' << s.heave_velocity_mps << ','
            << s.depth_rate_mps << ',' << s.pitch_rate_radps << ',' << s.bow_applied_rad << ',' << s.stern_applied_rad;
        }));
    recorders.push_back(std::make_unique<Recorder<dive_HydroplaneCommand>>(
        participant, qos, dir, "hydroplane_command.csv", "step,bow_rad,stern_rad,source_id",
        [](std::ostream& o, const dive_HydroplaneCommand& c) {
          o << c.step << ',' << c.bow_rad << ',' << c.stern_rad << ',' << dds::get_string(c.source_id);
        }));
    recorders.push_back(std::make_unique<Recorder<dive_AutopilotStatus>>(
        participant, qos, dir, "autopilot_status.csv",
        "step,omega1,omega2,mu1,mu2,sigma1,sigma2,prediction_error,tracking_error_m,reference_depth_m,at_bound,"
        "bow_saturated,stern_saturated,rejected,healthy,in_control",
        [](std::ostream& o, const dive_AutopilotStatus& s) {
          o << s.step << ',' << s.omega_hat[0] << ',' << s.omega_hat[1] << ',' << s.mu_hat[0] << ',' << s.mu_hat[1] << ','
            << s.sigma_hat[0] << ',' << s.sigma_hat[1] << ',' << s.prediction_error_norm << ',' << s.tracking_error_m << ','
            << s.reference_depth_m << ',' << int(s.at_projection_bound) << ',' << s.bow_saturated << ','
            << s.stern_saturated << ',' << s.reference_rejected_count << ',' << s.healthy << ',' << s.in_control;
        }));
    recorders.push_back(std::make_unique<Recorder<dive_SupervisorEvent>>(
        participant, qos, dir, "supervisor_event.csv", "mode,reason,since_ns,detail",
        [](std::ostream& o, const dive_SupervisorEvent& e) {
          std::string detail = dds::get_string(e.detail);
          std::replace(detail.begin(), detail.end(), ',', ';');
          o << e.mode << ',' << e.reason << ',' << e.since_ns << ',' << detail;
        }));
    recorders.push_back(std::make_unique<Recorder<dive_DepthReference>>(
        participant, qos, dir, "depth_reference.csv", "request_id,target_depth_m,command_omega_radps",
        [](std::ostream& o, const dive_DepthReference& r) {
          o << r.request_id << ',' << r.target_depth_m << ',' << r.command_omega_radps;
        }));
    dds::WaitSet waitset(participant);
    for (const auto& r : recorders) waitset.attach(r->condition());
    dds::ShutdownSignal shutdown(waitset);
    const auto start = std::chrono::steady_clock::now();
    spdlog::info("dive-record: domain {} -> {}", common.domain, dir.string());
    while (!shutdown.requested()) {
      waitset.wait(std::chrono::milliseconds(200));
      for (const auto& r : recorders) r->drain();
      if (duration_s > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(duration_s)) break;
    }
    for (const auto& r : recorders) r->drain();
    nlohmann::json summary = nlohmann::json::array();
    for (const auto& r : recorders) summary.push_back(r->summary());
    recorders.clear();  // closes (flushes) every CSV
    std::ofstream(dir / "record_summary.json") << summary.dump(2) << '\n';
    spdlog::info("dive-record: {}", summary.dump());
  } catch (const std::exception& e) {
    spdlog::error("dive-record: {}", e.what());
    return 1;
  }
  return 0;
}
