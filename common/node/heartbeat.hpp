#pragma once
// Liveness evidence for container healthchecks: a file the service loop rewrites only while it does
// its work (publishes, receives), so a frozen (SIGSTOP), deadlocked or state-blind service goes stale
// even though its process still exists (which is all `pgrep` could tell).
//
//   dive::node::Heartbeat hb(common.heartbeat_file, std::chrono::milliseconds(common.heartbeat_interval_ms));
//   while (...) { ...; if (published) hb.beat(); }
//   $ dive-health /tmp/dive-heartbeat --max-age-s 2     # exit 0 fresh, 1 stale/missing/garbled
//
// File content: one line "dive-heartbeat <wall_ns> <pid> <beats>\n", then the program's security line
// (node/credential_expiry.hpp: its identity and when it expires, or "insecure"), written to "<path>.tmp" and
// renamed over <path> (atomic on POSIX), so the checker never reads a half-written file. The checker
// judges age by the stamp inside, not the mtime, so coarse-mtime filesystems do not matter.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dive::node {

class Heartbeat {
 public:
  using Clock = std::chrono::steady_clock;
  // An empty path disables it (beat() is then a no-op): the default, so tests and hand runs need nothing.
  explicit Heartbeat(std::string path = {}, std::chrono::milliseconds min_interval = std::chrono::milliseconds(250));

  [[nodiscard]] bool enabled() const noexcept { return !path_.empty(); }
  // Rewrites the file unless the last rewrite was less than min_interval ago (a 50 Hz loop must not
  // do 50 renames a second). Returns true if it wrote. Never throws: a failed write is counted and
  // logged (rate-limited); the file then goes stale, which is the right verdict.
  bool beat();
  bool beat(Clock::time_point now, std::int64_t wall_ns);  // the testable core

  [[nodiscard]] std::uint64_t beats() const noexcept { return beats_; }
  [[nodiscard]] std::uint64_t failures() const noexcept { return failures_; }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  // What the program runs as (format_security_line), written with every beat for the healthcheck.
  void set_security_line(std::string line) { security_line_ = std::move(line); }

 private:
  std::string path_;
  std::string security_line_;
  Clock::duration min_interval_;
  std::optional<Clock::time_point> last_;
  std::uint64_t beats_ = 0, failures_ = 0;
};

// Pure parts, shared by Heartbeat, the dive-health checker and the unit test.
[[nodiscard]] bool heartbeat_due(std::optional<Heartbeat::Clock::time_point> last, Heartbeat::Clock::time_point now,
                                 Heartbeat::Clock::duration min_interval) noexcept;
[[nodiscard]] std::string format_heartbeat(std::int64_t wall_ns, long pid, std::uint64_t beats,
                                           std::string_view security_line = {});
// The wall-clock stamp in a heartbeat file's content; nullopt if it is not one.
[[nodiscard]] std::optional<std::int64_t> parse_heartbeat(std::string_view content) noexcept;

struct HeartbeatCheck {
  bool healthy = false;
  std::string message;  // why (age, or what is wrong with the file)
};
// Fresh when the stamp is at most max_age_s before now_wall_ns (and not more than max_age_s in the
// future: a clock step must not make a dead service look healthy forever). The security line, when
// there, adds the identity's expiry (a warning within its warning days) or INSECURE to the message; an
// expired identity is unhealthy.
[[nodiscard]] HeartbeatCheck check_heartbeat_content(std::string_view content, double max_age_s,
                                                     std::int64_t now_wall_ns);
[[nodiscard]] HeartbeatCheck check_heartbeat_file(const std::string& path, double max_age_s, std::int64_t now_wall_ns);

// A program that refused to start (bad or expired credentials) and holds instead of exiting, so that a
// restart policy does not restart it forever, leaves "dive-refused <why>\n" in its heartbeat file: the
// healthcheck is then unhealthy and says why, whatever the file's age.
[[nodiscard]] std::string format_refusal(std::string_view why);
// Writes format_refusal(why) to `path` as a beat is written; "" when done, else what failed.
[[nodiscard]] std::string write_refusal(const std::string& path, std::string_view why);

}  // namespace dive::node
