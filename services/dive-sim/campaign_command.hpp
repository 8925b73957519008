#pragma once
// dive-sim campaign: a Monte-Carlo grid of batch supervised runs (sim/supervised_loop.hpp), N seeds per
// sea state, on threads, with a progress bar on stderr and one JSON of every run (docs/campaign.md;
// tools/dive-soak campaign --batch FILE turns it into the table and the plots).
#include <CLI/CLI.hpp>
#include <string>

namespace dive::sim_cli {

// Adds the `campaign` subcommand to `app`; its options live until the program ends.
CLI::App* add_campaign_command(CLI::App& app);
// Runs it with the config directory the program resolved; exit code (2: bad input).
int run_campaign_command(const std::string& config_dir);

}  // namespace dive::sim_cli
