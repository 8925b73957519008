#include "node/realtime.hpp"

#include <alloca.h>
#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "node/cli_options.hpp"
#include "node/service_config.hpp"

namespace dive::node {

std::string realtime_refusal_message(const std::string& program, RealtimeStep step, int error_number,
                                     std::int64_t priority) {
  const std::string reason = std::strerror(error_number);
  switch (step) {
    case RealtimeStep::LockMemory:
      return program + ": realtime mode refused: mlockall failed (" + reason +
             "): locking memory needs CAP_IPC_LOCK or a memlock ulimit covering the whole process "
             "(docker: cap_add IPC_LOCK, ulimits memlock -1; shell: ulimit -l unlimited); or set "
             "services.yaml realtime.<service>.lock_memory: false; or run without --realtime / DIVE_REALTIME";
    case RealtimeStep::LoopScheduler:
      return program + ": realtime mode refused: SCHED_FIFO priority " + std::to_string(priority) + " failed (" +
             reason + "): realtime mode needs CAP_SYS_NICE or an rtprio ulimit >= " + std::to_string(priority) +
             " (docker: cap_add SYS_NICE, ulimits rtprio " + std::to_string(priority) +
             "; shell: ulimit -r); or run without --realtime / DIVE_REALTIME";
    case RealtimeStep::DdsThreadScheduler:
      return program + ": realtime mode refused: SCHED_FIFO priority " + std::to_string(priority) +
             " for a Cyclone DDS thread failed (" + reason +
             "): needs CAP_SYS_NICE or an rtprio ulimit >= " + std::to_string(priority) +
             " (docker: cap_add SYS_NICE); or set services.yaml realtime.<service>.dds_threads_priority: 0";
  }
  return program + ": realtime mode refused (" + reason + ")";
}

std::vector<int> other_thread_ids(const std::vector<std::string>& task_entries, int self_tid) {
  std::vector<int> ids;
  for (const auto& entry : task_entries) {
    int tid = 0;
    const auto [end, ec] = std::from_chars(entry.data(), entry.data() + entry.size(), tid);
    if (ec == std::errc{} && end == entry.data() + entry.size() && tid > 0 && tid != self_tid) ids.push_back(tid);
  }
  return ids;
}

std::uint64_t page_faults() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::uint64_t>(usage.ru_minflt) + static_cast<std::uint64_t>(usage.ru_majflt);
}

namespace {

// Touches every page of `bytes` of stack below this frame, so the loop's deepest calls find them mapped
// (and, after mlockall, locked). noinline: the frame must really be this deep.
[[gnu::noinline]] void prefault_stack(std::uint64_t bytes) {
  auto* region = static_cast<volatile unsigned char*>(alloca(bytes));
  const auto page = static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
  for (std::uint64_t at = 0; at < bytes; at += page) region[at] = 0;
}

std::string thread_name(int tid) {
  std::ifstream comm("/proc/self/task/" + std::to_string(tid) + "/comm");
  std::string name;
  std::getline(comm, name);
  return name.empty() ? std::to_string(tid) : name;
}

std::vector<std::string> task_entries() {
  std::vector<std::string> entries;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task", ec))
    entries.push_back(e.path().filename().string());
  return entries;
}

int refuse(const std::string& program, RealtimeStep step, int error_number, std::int64_t priority) {
  spdlog::error("{}", realtime_refusal_message(program, step, error_number, priority));
  return kExitRealtimeRefused;
}

}  // namespace

int enter_realtime(const RealtimeParams& params, const std::string& program) {
  if (params.lock_memory) {
    // Freed heap stays in the process (and locked): a later allocation of the same size faults nothing.
    if (mallopt(M_TRIM_THRESHOLD, -1) != 1 || mallopt(M_MMAP_MAX, 0) != 1)
      spdlog::warn("{}: realtime: mallopt failed; freed heap may be returned to the kernel", program);
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) return refuse(program, RealtimeStep::LockMemory, errno, 0);
  }
  prefault_stack(params.prefault_stack_bytes);

  sched_param loop{};
  loop.sched_priority = static_cast<int>(params.priority);
  // pthread_setschedparam returns the error number (it does not set errno).
  if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &loop); rc != 0)
    return refuse(program, RealtimeStep::LoopScheduler, rc, params.priority);

  const auto others = other_thread_ids(task_entries(), static_cast<int>(gettid()));
  std::string names;
  for (const int tid : others) names += (names.empty() ? "" : ", ") + thread_name(tid);
  if (params.dds_threads_priority > 0) {
    sched_param dds{};
    dds.sched_priority = static_cast<int>(params.dds_threads_priority);
    for (const int tid : others)
      if (sched_setscheduler(tid, SCHED_FIFO, &dds) != 0 && errno != ESRCH)  // ESRCH: the thread has ended
        return refuse(program, RealtimeStep::DdsThreadScheduler, errno, params.dds_threads_priority);
  }
  spdlog::info("{}: realtime: loop thread SCHED_FIFO {}, memory {}, {} KiB of stack pre-faulted; {} other "
               "threads ({}) {}; {} page faults so far",
               program, params.priority, params.lock_memory ? "locked" : "not locked",
               params.prefault_stack_bytes / 1024, others.size(), names,
               params.dds_threads_priority > 0 ? "SCHED_FIFO " + std::to_string(params.dds_threads_priority)
                                               : std::string("left SCHED_OTHER"),
               page_faults());
  return 0;
}

int enter_realtime(const CommonOptions& o, const std::string& service, const std::string& program) {
  if (!o.realtime) return 0;
  return enter_realtime(load_realtime_params(o.config_dir, service), program);
}

}  // namespace dive::node
