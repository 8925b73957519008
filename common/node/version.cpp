#include "node/version.hpp"

#include <dds/version.h>

#include <filesystem>

#include "dive_build_info.h"  // generated into the build tree by common/node/build_info.cmake

namespace dive::node {

BuildInfo build_info() { return {DIVE_PROJECT_VERSION, DIVE_GIT_REVISION, DDS_VERSION}; }

std::string version_text(std::string_view program, const BuildInfo& b) {
  std::string text(program);
  text.append(" ").append(b.project_version);
  text.append(" (git ").append(b.git_revision).append(")");
  text.append(" Cyclone DDS ").append(b.dds_version);
  return text;
}

void add_version_flag(CLI::App& app) {
  // The name is read when the flag fires: CLI11 sets it from argv[0] during parse.
  app.set_version_flag("--version", [&app] {
    return version_text(std::filesystem::path(app.get_name()).filename().string(), build_info());
  });
}

}  // namespace dive::node
