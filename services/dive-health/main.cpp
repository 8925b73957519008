// dive-health: container healthcheck. Exit 0 when FILE holds a heartbeat (node/heartbeat.hpp) stamped
// at most --max-age-s ago, 1 when it is stale, missing or garbled (the reason on stdout, which
// `docker inspect` shows as the health log), 2 on a usage error.
//   dive-health /tmp/dive-heartbeat --max-age-s 2
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>

#include "node/heartbeat.hpp"
#include "node/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dive-health: exit 0 if a service's heartbeat file is fresh"};
  std::string file;
  double max_age_s = 2.0;
  app.add_option("file", file, "Heartbeat file (the service's --heartbeat-file / DIVE_HEARTBEAT_FILE)")
      ->envname("DIVE_HEARTBEAT_FILE")
      ->required();
  app.add_option("--max-age-s", max_age_s, "Oldest beat still healthy")->check(CLI::Range(0.001, 3600.0))
      ->capture_default_str();
  dive::node::add_version_flag(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch()).count();
  const auto r = dive::node::check_heartbeat_file(file, max_age_s, now_ns);
  std::printf("%s\n", r.message.c_str());
  return r.healthy ? 0 : 1;
}
