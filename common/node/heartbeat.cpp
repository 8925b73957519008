#include "node/heartbeat.hpp"

#include "node/credential_expiry.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace dive::node {

namespace {
constexpr std::string_view kMagic = "dive-heartbeat ";
constexpr std::string_view kRefusedMagic = "dive-refused ";

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Writes `text` to tmp and renames it over path; returns an error text, empty on success.
std::string write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) return tmp + ": " + std::strerror(errno);
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int write_errno = errno;
  if (std::fclose(f) != 0 || !written) {
    const int e = written ? errno : write_errno;
    std::remove(tmp.c_str());
    return tmp + ": " + std::strerror(e);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    return path + ": rename: " + std::strerror(e);
  }
  return {};
}
}  // namespace

Heartbeat::Heartbeat(std::string path, std::chrono::milliseconds min_interval)
    : path_(std::move(path)), min_interval_(min_interval) {}

bool Heartbeat::beat() {
  if (!enabled()) return false;
  return beat(Clock::now(), wall_clock_ns());
}

bool Heartbeat::beat(Clock::time_point now, std::int64_t wall_ns) {
  if (!enabled() || !heartbeat_due(last_, now, min_interval_)) return false;
  // A failed attempt also waits min_interval: retrying a full disk 50 times a second helps nobody.
  last_ = now;
  const std::string error = write_atomically(path_, format_heartbeat(wall_ns, static_cast<long>(::getpid()), beats_ + 1, security_line_));
  if (!error.empty()) {
    if (++failures_ == 1 || failures_ % 100 == 0)
      spdlog::warn("heartbeat: cannot write {} ({} failures so far): the service will look unhealthy", error,
                   failures_);
    return false;
  }
  ++beats_;
  return true;
}

bool heartbeat_due(std::optional<Heartbeat::Clock::time_point> last, Heartbeat::Clock::time_point now,
                   Heartbeat::Clock::duration min_interval) noexcept {
  // now < *last only if the caller passes an older time: treat as due rather than stall forever.
  return !last || now < *last || now - *last >= min_interval;
}

std::string format_refusal(std::string_view why) {
  std::string line(why);
  for (char& c : line)
    if (c == '\n') c = ' ';  // one line: the checker prints it as it is
  return std::string(kRefusedMagic) + line + '\n';
}

std::string write_refusal(const std::string& path, std::string_view why) { return write_atomically(path, format_refusal(why)); }

std::string format_heartbeat(std::int64_t wall_ns, long pid, std::uint64_t beats, std::string_view security_line) {
  std::ostringstream o;
  o << kMagic << wall_ns << ' ' << pid << ' ' << beats << '\n';
  if (!security_line.empty()) o << security_line << '\n';
  return o.str();
}

std::optional<std::int64_t> parse_heartbeat(std::string_view content) noexcept {
  if (content.substr(0, kMagic.size()) != kMagic) return std::nullopt;
  content.remove_prefix(kMagic.size());
  std::int64_t stamp = 0;
  const auto [end, ec] = std::from_chars(content.data(), content.data() + content.size(), stamp);
  if (ec != std::errc{} || end == content.data() || stamp <= 0) return std::nullopt;
  if (end != content.data() + content.size() && *end != ' ' && *end != '\n') return std::nullopt;
  return stamp;
}

HeartbeatCheck check_heartbeat_content(std::string_view content, double max_age_s, std::int64_t now_wall_ns) {
  if (content.substr(0, kRefusedMagic.size()) == kRefusedMagic) {
    auto why = content.substr(kRefusedMagic.size());
    while (!why.empty() && why.back() == '\n') why.remove_suffix(1);
    return {false, "refused to start: " + std::string(why)};
  }
  const auto stamp = parse_heartbeat(content);
  if (!stamp) return {false, "not a heartbeat file (expected \"dive-heartbeat <wall_ns> ...\")"};
  const double age_s = static_cast<double>(now_wall_ns - *stamp) * 1e-9;
  char buf[128];
  if (age_s < -max_age_s) {
    std::snprintf(buf, sizeof buf, "stamp %.3f s in the future (clock stepped?)", -age_s);
    return {false, buf};
  }
  if (age_s > max_age_s) {
    std::snprintf(buf, sizeof buf, "stale: last beat %.3f s ago (max %.3f s)", age_s, max_age_s);
    return {false, buf};
  }
  std::snprintf(buf, sizeof buf, "fresh: last beat %.3f s ago", age_s < 0 ? 0.0 : age_s);
  HeartbeatCheck r{true, buf};
  if (const auto newline = content.find('\n'); newline != std::string_view::npos) {
    if (const auto id = parse_security_line(content.substr(newline + 1))) {
      const auto expiry = judge_expiry(*id, now_wall_ns / 1'000'000'000);
      r.message += "; " + expiry.text;
      r.healthy = !expiry.expired;
    }
  }
  return r;
}

HeartbeatCheck check_heartbeat_file(const std::string& path, double max_age_s, std::int64_t now_wall_ns) {
  std::ifstream in(path);
  if (!in) return {false, path + ": cannot read (" + std::strerror(errno) + "): no beat yet, or the path is wrong"};
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto r = check_heartbeat_content(content, max_age_s, now_wall_ns);
  r.message = path + ": " + r.message;
  return r;
}

}  // namespace dive::node
