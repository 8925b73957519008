#pragma once
// Runs the paper's table cases through the closed loop and renders them side by side.
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"
#include "sim/paper_tables.hpp"

namespace dive::sim {

struct ReproductionOptions {
  double sample_time_s = 0.001;              // undisturbed cases
  double disturbed_sample_time_s = 0.001;    // Table 5 (converged: 0.5 ms gives the same to 1e-5)
  double widened_bound = 100.0;              // projection bound used for the au <= 0.5 variant rows
  unsigned jobs = 0;                         // rows run at once (threads); 0 = hardware_concurrency
};

struct ReproducedRow {
  PaperRow paper;
  std::string variant;  // "" for the paper's settings, else what was changed
  ManoeuvreMetrics ours;
  double wall_time_s = 0.0;
};

// The rows are independent runs, so they go to `jobs` threads; the output order is the paper's
// whatever finishes first (each result lands in its row's slot).

// The scenario config for one paper row on top of the base config (plant/autopilot files).
SimConfig config_for_row(const SimConfig& base, const PaperRow& row, const ReproductionOptions& opt);

std::vector<ReproducedRow> reproduce_all(const SimConfig& base, const ReproductionOptions& opt);

std::string render_markdown(const std::vector<ReproducedRow>& rows, const ReproductionOptions& opt);

}  // namespace dive::sim
