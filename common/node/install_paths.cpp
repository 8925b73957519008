#include "node/install_paths.hpp"

#include <system_error>

namespace dive::node {

namespace {
bool is_existing_directory(const std::filesystem::path& p) {
  std::error_code ec;  // an unreadable path is simply not a candidate
  return !p.empty() && std::filesystem::is_directory(p, ec);
}
}  // namespace

std::filesystem::path executable_path() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path{} : p;
}

std::string default_config_dir(const std::filesystem::path& executable, const std::filesystem::path& source_config_dir) {
  if (!executable.empty()) {
    const auto installed = (executable.parent_path() / ".." / "share" / "dive" / "config").lexically_normal();
    if (is_existing_directory(installed)) return installed.string();
  }
  if (is_existing_directory(source_config_dir)) return source_config_dir.string();
  return "config";
}

std::string default_config_dir() {
#ifdef DIVE_SOURCE_CONFIG_DIR
  const std::filesystem::path source_config_dir = DIVE_SOURCE_CONFIG_DIR;
#else
  const std::filesystem::path source_config_dir;
#endif
  return default_config_dir(executable_path(), source_config_dir);
}

}  // namespace dive::node
