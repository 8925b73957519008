#pragma once
// What --version prints: the project version, the git revision it was built from and the Cyclone DDS
// version it was compiled against (a bug report needs all three: the wire and security behaviour differ
// between Cyclone releases).
#include <CLI/CLI.hpp>
#include <string>
#include <string_view>

namespace dive::node {

struct BuildInfo {
  std::string_view project_version;  // CMake project(VERSION)
  std::string_view git_revision;     // abbreviated commit, "-dirty" if the tree had changes; "unknown" without git
  std::string_view dds_version;      // DDS_VERSION of <dds/version.h>
};

// This binary's build (the revision is taken at build time: common/node/build_info.cmake).
BuildInfo build_info();

// "divectl 0.1.0 (git 1a2b3c4d5e6f) Cyclone DDS 0.10.2"
std::string version_text(std::string_view program, const BuildInfo& b);

// --version: prints version_text for the program's name (its argv[0] without the directory), exit 0.
void add_version_flag(CLI::App& app);

}  // namespace dive::node
