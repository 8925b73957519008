#pragma once
// The plant's side of the command protocol, as small pure classes (state in, verdict out, time
// passed in; no DDS, no clock, no logging) so that dive-plant's loop is wiring and each rule is tested:
//  - LockstepGate: in lockstep the plant advances only once the command answering the step it
//    published has arrived (HydroplaneCommand.step == VehicleState.step); older answers do not count.
//  - CommandTimeout: no valid command for timeout_s -> the planes go to the safe angles, until the
//    next valid command. A plant starts timed out: before any command it holds the safe angles.
//  - CommandSourceTracker: who drives the planes (the source_id of the last applied command) and
//    every change of it (failover evidence: PlantStatus and the log).
//  - StepArbiter: sequenced lockstep (docs/determinism.md): the planes of a step are chosen by the
//    watchdog's answer to that step's state, never by which sample arrived first.
#include <cstdint>
#include <optional>
#include <string>

namespace dive::node {

class LockstepGate {
 public:
  // The state of `step` was published: from now on only a command answering it releases the plant.
  void published(std::uint64_t step) {
    awaited_ = step;
    answered_ = false;
  }
  // An applied command answering `command_step`; returns true when it releases the awaited step.
  bool on_command(std::uint64_t command_step) {
    if (command_step == awaited_) answered_ = true;
    return answered_;
  }
  [[nodiscard]] bool answered() const { return answered_; }
  [[nodiscard]] std::uint64_t awaited_step() const { return awaited_; }

 private:
  std::uint64_t awaited_ = 0;
  bool answered_ = false;
};

class CommandTimeout {
 public:
  explicit CommandTimeout(double timeout_s) : timeout_s_(timeout_s) {}

  // A valid command was applied at now_s (monotonic s). Returns true when it ends a timeout
  // (commands resumed, or the first command since start).
  bool on_command(double now_s) {
    last_command_s_ = now_s;
    const bool resumed = timed_out_;
    timed_out_ = false;
    return resumed;
  }
  // Judged at now_s: returns true when the command times out now (once per timeout).
  bool check(double now_s) {
    if (timed_out_ || !(now_s - last_command_s_ > timeout_s_)) return false;
    timed_out_ = true;
    ++timeouts_;
    return true;
  }
  [[nodiscard]] bool timed_out() const { return timed_out_; }
  [[nodiscard]] double age_s(double now_s) const { return now_s - last_command_s_; }
  [[nodiscard]] std::uint64_t timeouts() const { return timeouts_; }

 private:
  double timeout_s_;
  double last_command_s_ = 0.0;
  bool timed_out_ = true;
  std::uint64_t timeouts_ = 0;
};

class CommandSourceTracker {
 public:
  struct Change {
    std::string previous, current;
  };
  // The source of an applied command; the change when it is not the source that drove until now.
  std::optional<Change> observe(const std::string& source) {
    if (source == source_) return std::nullopt;
    Change change{source_, source};
    source_ = source;
    ++changes_;
    return change;
  }
  [[nodiscard]] const std::string& source() const { return source_; }
  [[nodiscard]] std::uint64_t changes() const { return changes_; }

 private:
  std::string source_;  // "" until the first command
  std::uint64_t changes_ = 0;
};

// Who wrote a command: a writer strength in the partition whose grant pins it (config/qos.yaml).
enum class CommandRole { Autopilot, Standby, Override };

// Realtime and plain lockstep: which arriving command drives the planes. Each role is a writer strength
// AND the partition its grant pins (config/qos.yaml): the watchdog's override outranks everything while it
// keeps coming, the autopilot outranks the watchdog's standby backup while its commands keep coming, and
// the standby drives otherwise. "Keeps coming" is within the command writers' liveliness lease, so a
// silent autopilot hands over exactly as its exclusive ownership would, while a writer the plant refuses
// (an identity claiming another's strength) never keeps the autopilot's rank alive: its samples are not
// offered here. Pure: the time is passed in.
class CommandRanking {
 public:
  using Role = CommandRole;
  explicit CommandRanking(double lease_s) : lease_s_(lease_s) {}

  // A valid command of `role` arrived at now_s; true when it drives the planes.
  bool offer(Role role, double now_s) {
    switch (role) {
      case Role::Override:
        override_until_s_ = now_s + lease_s_;
        return true;
      case Role::Standby:
        override_until_s_ = kNever;  // the watchdog's own exclusive ownership: its override was released
        return !(now_s < autopilot_until_s_);
      case Role::Autopilot:
        autopilot_until_s_ = now_s + lease_s_;
        return !(now_s < override_until_s_);
    }
    return false;
  }

 private:
  static constexpr double kNever = -1e300;
  double lease_s_;
  double autopilot_until_s_ = kNever, override_until_s_ = kNever;
};

// Sequenced lockstep: every command writer is matched with shared ownership, so the plant sees the
// answers of all of them, and picks per step by role (the writer's configured strength), not by arrival:
// - the watchdog answers every state: on its override writer when it holds the planes (BACKUP, SAFE),
//   then that answer is the step's command; on its standby writer when it defers (NOMINAL), then the
//   autopilot's answer to the same step is, once it is in;
// - the watchdog answers a state only after the autopilot's status for it (or the status deadline), so
//   its verdict for step k is made from state k and status k, whatever the arrival order.
// Until decided the step waits. A later answer to the same step from the same role replaces the earlier
// one (the plant holds a step for the soak runner while the watchdog rewrites its held command).
template <typename Planes>
class StepArbiter {
 public:
  using Role = CommandRole;
  struct Offer {
    Planes planes;
    std::string source;
  };

  // The state of `step` was published: answers to other steps no longer count.
  void published(std::uint64_t step) {
    step_ = step;
    autopilot_.reset();
    standby_ = false;
    override_.reset();
  }
  // An answer to `step` from `role`; false when it answers another step (not counted for this one).
  bool offer(Role role, std::uint64_t step, const Planes& planes, const std::string& source) {
    if (step != step_) return false;
    switch (role) {
      case Role::Autopilot: autopilot_ = Offer{planes, source}; break;
      case Role::Standby: standby_ = true; break;
      case Role::Override: override_ = Offer{planes, source}; break;
    }
    return true;
  }
  // The step's command once the watchdog's verdict (and, if it defers, the autopilot's answer) is in.
  [[nodiscard]] const Offer* decided() const {
    if (override_) return &*override_;
    if ((standby_ || !watchdog_present_) && autopilot_) return &*autopilot_;
    return nullptr;
  }
  // No watchdog writer matched (one killed, its participant's lease ended): the autopilot's answer alone
  // decides, as it would fly without a watchdog. Changed only while a step is held (the soak runner waits
  // for the plant to report it), so every run makes the same choice at the same step.
  void set_watchdog_present(bool present) { watchdog_present_ = present; }
  [[nodiscard]] bool watchdog_present() const { return watchdog_present_; }
  [[nodiscard]] std::uint64_t step() const { return step_; }

 private:
  std::uint64_t step_ = 0;
  std::optional<Offer> autopilot_, override_;
  bool standby_ = false;
  bool watchdog_present_ = true;
};

}  // namespace dive::node

