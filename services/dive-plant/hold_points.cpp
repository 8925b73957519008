#include "hold_points.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <stdexcept>
#include <system_error>

namespace dive::plant {

HoldPoints::HoldPoints(const std::vector<double>& times_s, double dt_s) {
  for (const double t : times_s) {
    if (!std::isfinite(t) || t < 0.0) throw std::invalid_argument("hold time " + std::to_string(t) + " s");
    steps_.push_back(static_cast<std::uint64_t>(std::llround(t / dt_s)));
  }
  std::sort(steps_.begin(), steps_.end());
  steps_.erase(std::unique(steps_.begin(), steps_.end()), steps_.end());
}

void HoldPoints::release(std::uint64_t step) {
  while (next_ < steps_.size() && steps_[next_] <= step) ++next_;
}

namespace {
std::atomic<std::uint64_t> g_releases{0};
static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "signal handler needs a lock-free atomic");
extern "C" void on_release(int) { g_releases.fetch_add(1); }
}  // namespace

ReleaseSignal::ReleaseSignal() {
  struct sigaction sa {};
  sa.sa_handler = on_release;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  if (sigaction(SIGUSR1, &sa, nullptr) != 0) throw std::system_error(errno, std::generic_category(), "sigaction");
}

std::uint64_t ReleaseSignal::count() const { return g_releases.load(); }

}  // namespace dive::plant
