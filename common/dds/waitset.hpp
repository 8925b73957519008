// WaitSet with read conditions and a built-in guard condition for clean shutdown, in the
// shape of Cyclone's examples/roundtrip/ping.c.
//
//   dds::WaitSet ws(participant);
//   dds::ReadCondition state_ready(state_reader);
//   ws.attach(state_ready);
//   ws.attach(state_reader);                 // its status mask decides which statuses trigger
//   dds::ShutdownSignal shutdown(ws);        // SIGINT/SIGTERM -> ws.wake()
//   while (true) {
//     const auto r = ws.wait(std::chrono::milliseconds(100));
//     if (r.woken) break;
//     if (r.contains(state_ready)) { ... state_reader.take() ... }
//   }
#pragma once

#include "dds/entity.hpp"
#include "dds/participant.hpp"
#include "dds/reader.hpp"

#include <cstdint>
#include <vector>

namespace dive::dds {

class GuardCondition : public Entity {
 public:
  explicit GuardCondition(const Participant& participant);
  void set(bool triggered) const;  // thread-safe
  [[nodiscard]] bool triggered() const;
};

// Triggers while the reader holds samples matching `mask` (default: not yet read/taken).
class ReadCondition : public Entity {
 public:
  static constexpr std::uint32_t kNotRead = DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ANY_INSTANCE_STATE;
  explicit ReadCondition(const ReaderBase& reader, std::uint32_t mask = kNotRead);
};

struct WaitResult {
  std::vector<dds_entity_t> triggered;  // handles of the attached entities that triggered
  bool woken = false;                   // the wake() guard is set (e.g. SIGINT)

  [[nodiscard]] bool timed_out() const noexcept { return triggered.empty(); }
  [[nodiscard]] bool contains(const Entity& e) const noexcept;
};

class WaitSet : public Entity {
 public:
  explicit WaitSet(const Participant& participant);

  // Attach a read condition, a guard, or a reader/writer (which then triggers on the statuses
  // in its status mask, see Entity::set_status_mask). The entity must outlive its attachment.
  void attach(const Entity& entity);
  void detach(const Entity& entity);

  // Blocks until something attached triggers, wake() is called, or the timeout passes.
  WaitResult wait(Duration timeout);

  // Wakes every wait() now and until clear_wake(); thread-safe.
  void wake() const;
  void clear_wake() const;
  [[nodiscard]] bool woken() const;

 private:
  GuardCondition guard_;
  std::vector<dds_attach_t> buffer_;  // one slot per attached entity
};

}  // namespace dive::dds
