#pragma once
// The command line the integration test programs share (raw_publisher, lockstep_twin): one subcommand,
// the options every program takes with logging at warn (the tests read the programs' stdout), and
// CLI11's parse turned into an exit code.
#include <CLI/CLI.hpp>
#include <optional>

#include "node/cli_options.hpp"

namespace dive::test_program {

// Call before the program's own options and subcommands (they inherit the common options).
inline void add_options(CLI::App& app, node::CommonOptions& common) {
  app.require_subcommand(1);
  node::add_common_options(app, common);
  common.log_level = "warn";
}

// Parses the command line and applies the log level. nullopt: go on; else the exit code to return,
// 0 after --help, `usage_rc` for a bad command line.
inline std::optional<int> parse(CLI::App& app, node::CommonOptions& common, int argc, char** argv, int usage_rc) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : usage_rc;
  }
  node::apply_logging(common);
  return std::nullopt;
}

}  // namespace dive::test_program
