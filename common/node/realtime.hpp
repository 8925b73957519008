#pragma once
// Opt-in real-time mode for the services (--realtime / DIVE_REALTIME, issue 12; docs/realtime.md).
//
// enter_realtime is called by a service's main once its DDS entities exist and before its loop starts:
//   1. mlockall(MCL_CURRENT | MCL_FUTURE) and glibc malloc told never to give memory back (no trim, no
//      mmap'd chunks), so a page the loop touches again is never faulted in again;
//   2. the loop thread's stack pre-faulted (prefault_stack_bytes);
//   3. SCHED_FIFO at `priority` for the calling (loop) thread; Cyclone's threads, created with the
//      participant, at dds_threads_priority (0 leaves them SCHED_OTHER). Its receive thread is on the
//      state -> command path: docs/realtime.md measures both, and services.yaml ships 60.
// Any step refused by the kernel (no CAP_SYS_NICE / rtprio ulimit, no CAP_IPC_LOCK / memlock ulimit)
// refuses the whole mode: the service logs why and what to grant, and exits kExitRealtimeRefused. A
// service asked for real time never runs silently without it.
#include <cstdint>
#include <string>
#include <vector>

namespace dive::node {

struct CommonOptions;

// Per service, from services.yaml 'realtime.<service>' (node/service_config.hpp validates the ranges).
struct RealtimeParams {
  std::int64_t priority = 50;               // SCHED_FIFO priority of the loop thread, 1..99
  std::int64_t dds_threads_priority = 60;   // shipped; 0: Cyclone's own threads stay SCHED_OTHER; else their FIFO priority
  bool lock_memory = true;                  // mlockall + no malloc trim
  std::uint64_t prefault_stack_bytes = 262144;  // 256 KiB: far above the loops' deepest frames
};

inline constexpr int kExitRealtimeRefused = 2;  // as for a bad config key: the deployment is wrong

enum class RealtimeStep { LockMemory, LoopScheduler, DdsThreadScheduler };

// The message a refused step logs: what failed (errno text), what the process lacks and how to grant
// it (capability, ulimit, the docker-compose lines). Pure, for the tests.
std::string realtime_refusal_message(const std::string& program, RealtimeStep step, int error_number,
                                     std::int64_t priority);

// The ids of the process's threads other than `self_tid`, from the entries of /proc/self/task (names
// that are not numbers are skipped). Pure.
std::vector<int> other_thread_ids(const std::vector<std::string>& task_entries, int self_tid);

// Minor + major page faults of the process so far (getrusage): flat across a loop's steady state when
// the mode holds (docs/realtime.md: what still allocates).
std::uint64_t page_faults();

// Enters the mode for the calling thread (steps above). 0 when entered, else kExitRealtimeRefused after
// logging realtime_refusal_message. `program` names the service in the log.
int enter_realtime(const RealtimeParams& params, const std::string& program);

// For mains, one line before the loop: does nothing (returns 0) unless o.realtime; otherwise loads
// services.yaml 'realtime.<service>' from o.config_dir and enters the mode:
//   if (const int rc = dive::node::enter_realtime(common, "plant", "dive-plant")) return rc;
int enter_realtime(const CommonOptions& o, const std::string& service, const std::string& program);

}  // namespace dive::node
