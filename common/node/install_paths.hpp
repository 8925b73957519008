#pragma once
// Where a program finds its default config directory when neither --config nor DIVE_CONFIG names one,
// so that it works whatever directory it is started from. First match wins:
//   1. <directory of the executable>/../share/dive/config, if it is a directory (an installed tree:
//      `cmake --install build --prefix P` puts the binaries in P/bin and config/ in P/share/dive/config);
//   2. the source tree's config/ this binary was built from (baked in at build time), if it still is a
//      directory (a binary run from its build tree);
//   3. "config", relative to the working directory (the old behaviour: a tree without either).
// The full order, with the flag and the environment (CLI11 handles those), is in node/cli_options.hpp.
#include <filesystem>
#include <string>

namespace dive::node {

// The running executable (/proc/self/exe); empty if it cannot be read.
std::filesystem::path executable_path();

// Rules 1-3 above for an executable at `executable` (empty = skip rule 1) and a source config directory
// `source_config_dir` (empty = skip rule 2). Pure apart from the two directory checks.
std::string default_config_dir(const std::filesystem::path& executable, const std::filesystem::path& source_config_dir);

// default_config_dir for this process: its executable and the source tree's config/ of this build.
std::string default_config_dir();

}  // namespace dive::node
