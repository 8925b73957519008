#pragma once
#include <filesystem>

#include "node/cli_options.hpp"

namespace dive::record {

// Records every topic into `dir` (created) until SIGINT/SIGTERM or `duration_s` (0 = until signalled),
// then writes record_summary.json. Returns 0, or 1 when a file could not be written (the summary says what
// was lost). Throws config::ConfigError for a bad config or a refused credential, std::exception otherwise.
int run_recording(const node::CommonOptions& common, const std::filesystem::path& dir, double duration_s);

}  // namespace dive::record
