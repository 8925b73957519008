#include "dds/shutdown.hpp"

#include <semaphore.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <stdexcept>
#include <system_error>

namespace dive::dds {

namespace {
std::atomic<bool> g_installed{false};
std::atomic<bool> g_stopping{false};
std::atomic<int> g_signal{0};
sem_t g_sem;
struct sigaction g_old_int {};
struct sigaction g_old_term {};

static_assert(std::atomic<int>::is_always_lock_free, "signal handler needs a lock-free atomic");

extern "C" void on_signal(int sig) {
  g_signal.store(sig);
  sem_post(&g_sem);  // async-signal-safe, unlike any DDS call
}

void install(int sig, struct sigaction* old) {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // the next signal takes the default action
  if (sigaction(sig, &sa, old) != 0) {
    throw std::system_error(errno, std::generic_category(), "sigaction");
  }
}

// Puts back the previous handlers (harmless for one never replaced) and frees the semaphore.
void restore() noexcept {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  sem_destroy(&g_sem);
  g_installed = false;
}
}  // namespace

ShutdownSignal::ShutdownSignal(WaitSet& waitset) {
  if (g_installed.exchange(true)) {
    throw std::logic_error("dive::dds::ShutdownSignal: only one instance per process");
  }
  if (sem_init(&g_sem, 0, 0) != 0) {
    g_installed = false;
    throw std::system_error(errno, std::generic_category(), "sem_init");
  }
  g_stopping = false;
  g_signal = 0;
  try {
    // A signal arriving before the thread runs just leaves the semaphore posted.
    install(SIGINT, &g_old_int);
    install(SIGTERM, &g_old_term);
    watcher_ = std::thread([&waitset] {
      while (true) {
        while (sem_wait(&g_sem) != 0 && errno == EINTR) {
        }
        if (g_stopping) {
          return;
        }
        try {
          waitset.wake();
        } catch (...) {
          // The waitset is gone or DDS is shutting down: nothing left to wake.
        }
      }
    });
  } catch (...) {
    restore();
    throw;
  }
}

ShutdownSignal::~ShutdownSignal() {
  g_stopping = true;
  sem_post(&g_sem);
  watcher_.join();
  restore();
}

bool ShutdownSignal::requested() const noexcept { return g_signal.load() != 0; }
int ShutdownSignal::signal_number() const noexcept { return g_signal.load(); }

}  // namespace dive::dds
