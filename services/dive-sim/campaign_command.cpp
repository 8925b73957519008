#include "campaign_command.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <unistd.h>
#include <vector>

#include "config/config_error.hpp"
#include "config/supervised_config.hpp"
#include "supervision/mode.hpp"

namespace dive::sim_cli {
namespace {

constexpr int kExitUsage = 2;
constexpr int kProgressBarWidth = 30;

struct CampaignOptions {
  std::string profile;  // "" = <config>/profiles/sea-1x.yaml: the paper's Table 5 manoeuvre
  std::string scales = "0,2,4,6,8,10";
  unsigned seeds = 20;
  std::uint64_t first_seed = 1;
  double duration_s = 600.0;
  unsigned jobs = 0;
  std::string json;
};

CampaignOptions& options() {
  static CampaignOptions o;
  return o;
}

std::vector<double> parse_scales(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    std::size_t used = 0;
    double v = std::nan("");
    try {
      v = std::stod(item, &used);
    } catch (...) {
    }
    if (used != item.size() || !std::isfinite(v) || v < 0.0)
      throw config::ConfigError("--scales: '" + item + "' is not a sea-state scale (allowed: numbers >= 0, comma-separated)");
    out.push_back(v);
  }
  if (out.empty()) throw config::ConfigError("--scales: no sea state given");
  return out;
}

struct Cell {
  double scale;
  std::uint64_t seed;
};

nlohmann::json to_json(const Cell& c, const sim::SupervisedResult& r, double wall_s) {
  using supervision::to_string;
  nlohmann::json changes = nlohmann::json::array();
  for (const auto& ch : r.changes) changes.push_back({ch.time_s, to_string(ch.mode), to_string(ch.reason)});
  return {{"scale", c.scale},
          {"seed", c.seed},
          {"fell_back", r.fell_back},
          {"handed_over", r.handed_over},
          {"handover_s", r.handover_s},
          {"first_fallback_s", r.first_fallback_s},
          {"first_fallback_reason", to_string(r.first_fallback_reason)},
          {"final_mode", to_string(r.final_mode)},
          {"time_in_mode_s",
           {{"NOMINAL", r.time_in_mode_s[0]}, {"BACKUP", r.time_in_mode_s[1]}, {"SAFE", r.time_in_mode_s[2]}}},
          {"max_settled_error_m", r.max_settled_error_m},
          {"max_pitch_deg", r.max_pitch_deg},
          {"max_envelope_error_m", r.max_envelope_error_m},
          {"max_prediction_error", r.max_prediction_error},
          {"finite", r.finite},
          {"simulated_s", r.simulated_s},
          {"wall_s", wall_s},
          {"changes", changes}};
}

void print_progress(std::size_t done, std::size_t total, double elapsed_s) {
  const double frac = static_cast<double>(done) / static_cast<double>(total);
  const int filled = static_cast<int>(frac * kProgressBarWidth);
  const double eta_s = done ? elapsed_s / static_cast<double>(done) * static_cast<double>(total - done) : 0.0;
  std::fprintf(stderr, "[%-*s] %zu/%zu runs %5.1f%%  %.0f s, eta %.0f s%s", kProgressBarWidth,
               std::string(static_cast<std::size_t>(filled), '#').c_str(), done, total, frac * 100.0, elapsed_s, eta_s,
               isatty(STDERR_FILENO) ? "\r" : "\n");
  std::fflush(stderr);
}

}  // namespace

CLI::App* add_campaign_command(CLI::App& app) {
  auto& o = options();
  auto* c = app.add_subcommand("campaign",
                               "Monte-Carlo grid of supervised batch runs (plant + L1 autopilot + watchdog logic, no "
                               "DDS): N seeds per sea state, one JSON of every run");
  c->add_option("--profile", o.profile, "Soak profile flown (initial depth, commands); default <config>/profiles/sea-1x.yaml");
  c->add_option("--scales", o.scales, "Sea states: disturbance scales, comma-separated (x Table 5)")->capture_default_str();
  c->add_option("--seeds", o.seeds, "Seeds per sea state")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--first-seed", o.first_seed, "Seeds first-seed .. first-seed + seeds - 1")->capture_default_str();
  c->add_option("--duration-s", o.duration_s, "Simulated seconds per run")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--jobs", o.jobs, "Runs at once (threads; 0 = one per hardware thread)")->capture_default_str();
  c->add_option("--json", o.json, "Write every run's figures to this JSON file ('' = none)");
  return c;
}

int run_campaign_command(const std::string& config_dir) {
  const auto& o = options();
  const std::vector<double> scales = parse_scales(o.scales);
  const std::string profile = o.profile.empty() ? config_dir + "/profiles/sea-1x.yaml" : o.profile;
  const sim::SupervisedSetup setup = config::load_supervised_setup(config_dir);
  const sim::SupervisedScenario base = config::load_supervised_profile(profile, o.duration_s);
  std::ofstream json_out;
  if (!o.json.empty()) {
    json_out.open(o.json);
    if (!json_out) throw config::ConfigError("--json: cannot write " + o.json);
  }

  std::vector<Cell> cells;
  for (double scale : scales)
    for (unsigned i = 0; i < o.seeds; ++i) cells.push_back({scale, o.first_seed + i});
  const unsigned jobs = std::max(1u, std::min<unsigned>(o.jobs ? o.jobs : std::thread::hardware_concurrency(),
                                                        static_cast<unsigned>(cells.size())));
  std::vector<nlohmann::json> runs(cells.size());
  std::atomic<std::size_t> next{0};
  std::mutex m;
  std::condition_variable finished;
  std::size_t done = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  const auto since_start = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); };
  auto worker = [&] {
    for (std::size_t i = next++; i < cells.size(); i = next++) {
      sim::SupervisedScenario sc = base;
      sc.sea_scale = cells[i].scale;
      sc.seed = cells[i].seed;
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = sim::run_supervised(setup, sc);
      const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      runs[i] = to_json(cells[i], r, wall_s);  // each slot written by one thread only
      {
        std::lock_guard lock(m);
        ++done;
      }
      finished.notify_one();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned j = 0; j < jobs; ++j) pool.emplace_back(worker);
  {
    std::unique_lock lock(m);
    std::size_t shown = 0;
    while (shown < cells.size()) {
      finished.wait(lock, [&] { return done > shown; });
      shown = done;
      print_progress(shown, cells.size(), since_start());
    }
  }
  for (auto& t : pool) t.join();
  if (isatty(STDERR_FILENO)) std::fputc('\n', stderr);
  const double wall_s = since_start();

  // A one-line summary per sea state; the full report is tools/dive-soak campaign --batch.
  for (double scale : scales) {
    int n = 0, k = 0;
    for (const auto& r : runs)
      if (r["scale"] == scale) ++n, k += r["fell_back"].get<bool>() ? 1 : 0;
    std::printf("sea %5.2fx: %3d of %3d runs fell back\n", scale, k, n);
  }
  std::printf("%zu runs of %.0f s simulated in %.1f s wall on %u threads\n", cells.size(), o.duration_s, wall_s, jobs);
  if (json_out) {
    nlohmann::json doc{{"source", "dive-sim campaign (batch: World + DepthAutopilot + watchdog logic, no DDS)"},
                       {"profile", profile},
                       {"config_dir", config_dir},
                       {"scales", scales},
                       {"seeds", o.seeds},
                       {"first_seed", o.first_seed},
                       {"duration_s", o.duration_s},
                       {"plant_step_s", setup.services.plant_step_s},
                       {"jobs", jobs},
                       {"wall_s", wall_s},
                       {"runs", runs}};
    json_out << doc.dump(1) << '\n';
    std::cerr << "wrote " << o.json << '\n';
  }
  return 0;
}

}  // namespace dive::sim_cli
