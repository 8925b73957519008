// dive-record: subscribes to every topic and writes one CSV per topic, counting per writer and vehicle
// the samples missing before the first one received (its seq - 1) and in sequence gaps after it
// (WriterSequence, recorder.hpp). Flushes and writes record_summary.json on SIGINT/SIGTERM (or --duration-s).
// Its readers keep every sample (history keep_all): that is how a lockstep plant started with
// --wait-for-recorder knows it is matched before the first state.
//
// A file that cannot be written (full disk, I/O error) stops the recording: every CSV is flushed
// every kFlushPeriod (and the stream checked after each drain) so the failure is seen within a
// fraction of a second, the recorder logs the file and
// the error, writes record_summary.json saying what was lost (per topic: the rows received since
// the last successful flush, which may not be on disk) and exits 1. A DDS take error is counted
// (summary "read_errors") and the loop goes on. --heartbeat-file is renewed while samples arrive
// and every file is writable.
#include <spdlog/spdlog.h>

#include <exception>
#include <string>

#include "config/param_reader.hpp"
#include "node/cli_options.hpp"
#include "record_loop.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dive-record: record every dive topic to CSV with sequence-gap detection"};
  dive::node::CommonOptions common;
  dive::node::add_common_options(app, common);
  std::string out_dir = "runs/record";
  double duration_s = 0.0;
  app.add_option("--out", out_dir, "Output directory (created)")->capture_default_str();
  app.add_option("--duration-s", duration_s, "Stop after this many wall seconds (0 = until signalled)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  dive::node::apply_logging(common);
  if (const int rc = dive::node::check_security(common, "recorder", "dive-record")) return rc;
  try {
    return dive::record::run_recording(common, out_dir, duration_s);
  } catch (const dive::config::ConfigError& e) {  // a credential Cyclone refused (dds::SecurityError)
    spdlog::error("dive-record: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("dive-record: {}", e.what());
    return 1;
  }
}
