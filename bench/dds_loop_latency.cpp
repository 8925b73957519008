// dds_loop_latency: state -> command latency of a running dive-autopilot over DDS.
//
// Plays the plant side: publishes VehicleState at --rate-hz (default 100 Hz) with consecutive step
// numbers and sim time step / rate, receives the HydroplaneCommand answering each step, and
// reports latency = (time the command answering step k was taken) - (time state k was written),
// both read from std::chrono::steady_clock in this process. The vehicle is held at rest (the
// autopilot's work per sample does not depend on the values: max_substep_s sub-steps of the law).
//
//   DIVE_DOMAIN=42 dive-autopilot &   # same domain, vehicle and config
//   dds_loop_latency --domain 42 --rate-hz 100 --samples 3000
//
// With --vehicles (issue 12) it plays one plant per vehicle: every period it writes one state per
// vehicle (in list order, one burst) and matches each command to its (vehicle, step); the figures
// cover every vehicle's steps. A fleet autopilot under test serves the same list:
//   dive-autopilot --domain 42 --vehicles sub1..sub50 &
//   dds_loop_latency --domain 42 --vehicles sub1..sub50 --rate-hz 50 --samples 1000
//
// Also splits the round trip in two legs with the wall clock (same host, so one clock): state
// stamp_ns -> the command's stamp_ns (delivery to the autopilot, its wake-up and the law update)
// and command stamp_ns -> receipt here (delivery back).
//
// Prints one human-readable line and one JSON line (latency in microseconds). Exit 0 when every
// measured step was answered, 1 if some were not (they are counted as "missing"), 3 when no
// autopilot was discovered, 2 on a usage error.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/shutdown.hpp"
#include "dds/strings.hpp"
#include "dds/waitset.hpp"
#include "dds/writer.hpp"
#include "node/cli_options.hpp"
#include "node/plant_link.hpp"
#include "node/realtime.hpp"

namespace {
namespace dds = dive::dds;
using Clock = std::chrono::steady_clock;

// Nearest-rank percentile of sorted values, p in [0, 100].
double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::nan("");
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dds_loop_latency: state->command latency of a running dive-autopilot"};
  dive::node::CommonOptions common;
  dive::node::add_common_options(app, common);
  common.log_level = "warn";
  double rate_hz = 100.0, discovery_s = 10.0, drain_s = 1.0;
  int samples = 3000, warmup = 50;
  app.add_option("--rate-hz", rate_hz, "State publication rate")->check(CLI::Range(1.0, 2000.0))->capture_default_str();
  app.add_option("--samples", samples, "Measured samples")->check(CLI::Range(1, 10000000))->capture_default_str();
  app.add_option("--warmup", warmup, "Samples sent first and not measured")->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app.add_option("--discovery-timeout-s", discovery_s, "Wait this long for the autopilot")->check(CLI::PositiveNumber);
  app.add_option("--drain-s", drain_s, "After the last state, wait this long for its command")->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  dive::node::apply_logging(common);
  if (const int rc = dive::node::check_security(common, "plant", "dds_loop_latency")) return rc;  // stands in for the plant

  try {
    const auto qos = dds::load_qos_profiles(common.config_dir + "/qos.yaml");
    dive::node::PlantLink link(dive::node::make_participant(common), qos);
    // --realtime: as the plant it stands in for (services.yaml realtime.plant), so both ends are alike.
    if (const int rc = dive::node::enter_realtime(common, "plant", "dds_loop_latency")) return rc;
    auto& state_writer = link.state_writer;
    auto& command_reader = link.command_reader;
    const auto discovery = std::chrono::duration_cast<dds::Duration>(std::chrono::duration<double>(discovery_s));
    const auto t_discovery = Clock::now();
    if (!state_writer.wait_for_readers(1, discovery) || !command_reader.wait_for_writers(1, discovery)) {
      std::fprintf(stderr, "dds_loop_latency: no autopilot discovered on domain %d within %.1f s\n", common.domain,
                   discovery_s);
      return 3;
    }
    const double discovery_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_discovery).count();

    dds::WaitSet waitset(link.participant);
    dds::ReadCondition command_ready(command_reader);
    waitset.attach(command_ready);
    dds::ShutdownSignal shutdown(waitset);

    const std::size_t total = static_cast<std::size_t>(warmup) + static_cast<std::size_t>(samples);
    const auto& vehicles = common.vehicle_ids;
    std::unordered_map<std::string, std::size_t> vehicle_index;
    for (std::size_t v = 0; v < vehicles.size(); ++v) vehicle_index.emplace(vehicles[v], v);
    // Indexed [vehicle * total + step].
    const std::size_t slots = vehicles.size() * total;
    std::vector<Clock::time_point> written(slots);
    std::vector<std::int64_t> stamped(slots);
    std::vector<std::optional<double>> latency_us(slots);
    std::vector<double> leg_out_us(slots), leg_back_us(slots);
    dive_VehicleState st{};
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));

    std::size_t sent = 0, answered = 0, late_or_foreign = 0;
    auto next = Clock::now();
    std::optional<Clock::time_point> drain_until;
    while (!shutdown.requested()) {
      auto now = Clock::now();
      if (sent < total && now >= next) {
        st.step = sent;
        st.sim_time_s = static_cast<double>(sent) / rate_hz;
        st.seq = sent + 1;
        for (std::size_t v = 0; v < vehicles.size(); ++v) {
          dds::set_string(st.vehicle_id, vehicles[v]);
          st.stamp_ns = dds::wall_clock_ns();
          stamped[v * total + sent] = st.stamp_ns;
          written[v * total + sent] = Clock::now();
          state_writer.write(st);
        }
        ++sent;
        next += period;  // absolute schedule; an overrun sends the next one at once
        if (sent == total) drain_until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                            std::chrono::duration<double>(drain_s));
        now = Clock::now();
      }
      if (answered == slots || (drain_until && now >= *drain_until)) break;
      const auto wake_at = sent < total ? next : *drain_until;
      if (wake_at > now) waitset.wait(std::chrono::duration_cast<dds::Duration>(wake_at - now));
      const auto commands = command_reader.take(256);
      const auto received = Clock::now();
      const auto received_ns = dds::wall_clock_ns();
      for (const auto& c : commands) {
        const auto v = vehicle_index.find(dds::get_string(c.vehicle_id));
        if (v == vehicle_index.end() || c.step >= sent || latency_us[v->second * total + c.step]) {
          ++late_or_foreign;
          continue;
        }
        const std::size_t k = v->second * total + c.step;
        latency_us[k] = std::chrono::duration<double, std::micro>(received - written[k]).count();
        leg_out_us[k] = static_cast<double>(c.stamp_ns - stamped[k]) * 1e-3;
        leg_back_us[k] = static_cast<double>(received_ns - c.stamp_ns) * 1e-3;
        ++answered;
      }
    }

    std::vector<double> measured, out, back;
    measured.reserve(vehicles.size() * static_cast<std::size_t>(samples));
    std::size_t missing = 0;
    for (std::size_t v = 0; v < vehicles.size(); ++v)
      for (std::size_t step = static_cast<std::size_t>(warmup); step < sent; ++step) {
        const std::size_t k = v * total + step;
        if (latency_us[k]) {
          measured.push_back(*latency_us[k]);
          out.push_back(leg_out_us[k]);
          back.push_back(leg_back_us[k]);
        } else {
          ++missing;
        }
      }
    missing += vehicles.size() * (total - sent);
    std::sort(measured.begin(), measured.end());
    std::sort(out.begin(), out.end());
    std::sort(back.begin(), back.end());
    double mean = 0.0;
    for (double v : measured) mean += v;
    if (!measured.empty()) mean /= static_cast<double>(measured.size());
    const double p50 = percentile(measured, 50), p90 = percentile(measured, 90), p99 = percentile(measured, 99),
                 p99_9 = percentile(measured, 99.9);
    const double lo = measured.empty() ? std::nan("") : measured.front();
    const double hi = measured.empty() ? std::nan("") : measured.back();

    std::printf("state->command latency, %zu samples at %g Hz (%d warm-up, %zu missing): min %.1f us  p50 %.1f us  "
                "p90 %.1f us  p99 %.1f us  max %.1f us  mean %.1f us\n",
                measured.size(), rate_hz, warmup, missing, lo, p50, p90, p99, hi, mean);
    std::printf("  legs (wall clock): state -> autopilot's command stamp p50 %.1f us p99 %.1f us; "
                "command stamp -> received here p50 %.1f us p99 %.1f us\n",
                percentile(out, 50), percentile(out, 99), percentile(back, 50), percentile(back, 99));
    if (vehicles.size() > 1) std::printf("  %zu vehicles, one state each per period\n", vehicles.size());
    const nlohmann::json j{{"rate_hz", rate_hz},
                           {"vehicles", vehicles.size()},
                           {"samples", measured.size()},
                           {"warmup", warmup},
                           {"missing", missing},
                           {"duplicates_or_foreign", late_or_foreign},
                           {"discovery_ms", discovery_ms},
                           {"latency_us", {{"min", lo}, {"p50", p50}, {"p90", p90}, {"p99", p99}, {"p99_9", p99_9}, {"max", hi}, {"mean", mean}}},
                           {"leg_to_autopilot_us", {{"p50", percentile(out, 50)}, {"p99", percentile(out, 99)}}},
                           {"leg_back_us", {{"p50", percentile(back, 50)}, {"p99", percentile(back, 99)}}}};
    std::printf("%s\n", j.dump().c_str());
    return missing == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_loop_latency: %s\n", e.what());
    return 1;
  }
}
