// dds_state_jitter: the period jitter of a running dive-plant, seen from a DDS subscriber (issue 12).
//
// Takes --samples VehicleState samples of --vehicle and reports, in microseconds:
//   - writer period error: (stamp_ns[k] - stamp_ns[k-1]) - 1/rate, from the plant's own wall-clock stamp
//     taken as it publishes step k: how late the plant's loop woke (its scheduling jitter), no DDS in it;
//   - arrival period error: the same for steady_clock at this reader's take: the plant's jitter plus
//     delivery and this process's wake-up;
//   - delivery: arrival (wall clock) - stamp_ns, same host so one clock.
// Each as |error| p50 / p99 / p99.9 / max (nearest rank), and the signed max late/early. One JSON line.
//
//   dive-plant --domain 42 &
//   dds_state_jitter --domain 42 --samples 3000     # --rate-hz: the plant's rate (services.yaml default)
// --realtime runs this reader as services.yaml realtime.watchdog says (a monitor of the plant).
// Exit 0, 3 when no plant was discovered, 2 on a usage error, 1 on another failure.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/strings.hpp"
#include "dds/waitset.hpp"
#include "node/cli_options.hpp"
#include "node/realtime.hpp"
#include "node/service_config.hpp"

namespace {
namespace dds = dive::dds;
using Clock = std::chrono::steady_clock;

double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::nan("");
  // 1e-9: 99.9 / 100 * 1000 is 999.0000000000001 in binary, whose ceiling would be the maximum.
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(sorted.size()) - 1e-9));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

nlohmann::json summary(std::vector<double> signed_us) {
  std::vector<double> magnitude(signed_us.size());
  std::transform(signed_us.begin(), signed_us.end(), magnitude.begin(), [](double v) { return std::abs(v); });
  std::sort(magnitude.begin(), magnitude.end());
  std::sort(signed_us.begin(), signed_us.end());
  return {{"p50", percentile(magnitude, 50)},     {"p99", percentile(magnitude, 99)},
          {"p99_9", percentile(magnitude, 99.9)}, {"max", magnitude.empty() ? std::nan("") : magnitude.back()},
          {"most_early", signed_us.empty() ? std::nan("") : signed_us.front()},
          {"most_late", signed_us.empty() ? std::nan("") : signed_us.back()}};
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dds_state_jitter: period jitter of a running dive-plant's VehicleState"};
  dive::node::CommonOptions common;
  dive::node::add_common_options(app, common);
  common.log_level = "warn";
  std::optional<double> rate_hz;
  double discovery_s = 10.0;
  int samples = 3000;
  app.add_option("--rate-hz", rate_hz, "The plant's step rate (default: services.yaml plant.rate_hz)")
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--samples", samples, "Inter-arrival intervals measured")->check(CLI::Range(10, 10000000))
      ->capture_default_str();
  app.add_option("--discovery-timeout-s", discovery_s, "Wait this long for the plant")->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  dive::node::apply_logging(common);
  if (const int rc = dive::node::check_security(common, "operator", "dds_state_jitter")) return rc;
  try {
    const double period_s = 1.0 / rate_hz.value_or(dive::node::load_service_config(common.config_dir).plant.rate_hz);
    const auto qos = dds::load_qos_profiles(common.config_dir + "/qos.yaml");
    auto participant = dive::node::make_participant(common);
    auto topic = dds::make_topic<dive_VehicleState>(participant, qos);
    dds::Reader<dive_VehicleState> reader(participant, topic, dds::profile_for<dive_VehicleState>(qos));
    // --realtime: as a monitor of the plant, at the watchdog's settings (services.yaml realtime.watchdog).
    if (const int rc = dive::node::enter_realtime(common, "watchdog", "dds_state_jitter")) return rc;
    const auto discovery = std::chrono::duration_cast<dds::Duration>(std::chrono::duration<double>(discovery_s));
    if (!reader.wait_for_writers(1, discovery)) {
      std::fprintf(stderr, "dds_state_jitter: no plant discovered on domain %d within %.1f s\n", common.domain,
                   discovery_s);
      return 3;
    }
    dds::WaitSet waitset(participant);
    dds::ReadCondition ready(reader);
    waitset.attach(ready);
    dds::ShutdownSignal shutdown(waitset);

    const auto total = static_cast<std::size_t>(samples) + 1;  // intervals need one more sample
    std::vector<Clock::time_point> arrival;
    std::vector<std::int64_t> stamp_ns, arrival_ns;
    std::vector<std::uint64_t> steps;
    arrival.reserve(total), stamp_ns.reserve(total), arrival_ns.reserve(total), steps.reserve(total);
    const auto timeout = std::chrono::duration_cast<dds::Duration>(std::chrono::duration<double>(50 * period_s + 1.0));
    while (!shutdown.requested() && arrival.size() < total) {
      const auto woke = waitset.wait(timeout);
      if (woke.woken) break;
      if (woke.timed_out()) {
        std::fprintf(stderr, "dds_state_jitter: no state for %.1f s after %zu samples\n",
                     50 * period_s + 1.0, arrival.size());
        return 1;
      }
      const auto now = Clock::now();
      const auto now_ns = dds::wall_clock_ns();
      for (const auto& s : reader.take()) {
        if (dds::get_string(s.vehicle_id) != common.vehicle_id || arrival.size() == total) continue;
        arrival.push_back(now), arrival_ns.push_back(now_ns), stamp_ns.push_back(s.stamp_ns), steps.push_back(s.step);
      }
    }
    std::vector<double> writer_error_us, arrival_error_us, delivery_us;
    std::size_t skipped_steps = 0;
    const double period_us = period_s * 1e6;
    for (std::size_t k = 1; k < arrival.size(); ++k) {
      delivery_us.push_back(static_cast<double>(arrival_ns[k] - stamp_ns[k]) * 1e-3);
      if (steps[k] != steps[k - 1] + 1) {  // a lost or repeated step: its interval is not one period
        ++skipped_steps;
        continue;
      }
      writer_error_us.push_back(static_cast<double>(stamp_ns[k] - stamp_ns[k - 1]) * 1e-3 - period_us);
      arrival_error_us.push_back(std::chrono::duration<double, std::micro>(arrival[k] - arrival[k - 1]).count() - period_us);
    }
    std::sort(delivery_us.begin(), delivery_us.end());
    const nlohmann::json j{{"period_us", period_us},
                           {"intervals", writer_error_us.size()},
                           {"non_consecutive_steps", skipped_steps},
                           {"writer_period_error_us", summary(writer_error_us)},
                           {"arrival_period_error_us", summary(arrival_error_us)},
                           {"delivery_us", {{"p50", percentile(delivery_us, 50)}, {"p99", percentile(delivery_us, 99)},
                                            {"p99_9", percentile(delivery_us, 99.9)},
                                            {"max", delivery_us.empty() ? std::nan("") : delivery_us.back()}}}};
    const auto& w = j["writer_period_error_us"];
    const auto& a = j["arrival_period_error_us"];
    std::printf("state period jitter, %zu intervals of %.0f us: plant |error| p50 %.1f p99 %.1f p99.9 %.1f max %.1f us; "
                "at the reader p50 %.1f p99 %.1f p99.9 %.1f max %.1f us\n",
                writer_error_us.size(), period_us, w["p50"].get<double>(), w["p99"].get<double>(),
                w["p99_9"].get<double>(), w["max"].get<double>(), a["p50"].get<double>(), a["p99"].get<double>(),
                a["p99_9"].get<double>(), a["max"].get<double>());
    std::printf("%s\n", j.dump().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_state_jitter: %s\n", e.what());
    return 1;
  }
}
