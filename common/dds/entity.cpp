#include "dds/entity.hpp"

#include "dds/error.hpp"

#include <utility>

namespace dive::dds {

dds_duration_t to_dds_duration(Duration d) noexcept {
  if (d == kInfinite || d.count() >= DDS_INFINITY) {
    return DDS_INFINITY;
  }
  return d.count() < 0 ? 0 : static_cast<dds_duration_t>(d.count());
}

Entity::Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

Entity::~Entity() { reset(); }

void Entity::reset() noexcept {
  if (handle_ > 0) {
    // Ignored on purpose: deleting a parent (e.g. the participant) deletes its children,
    // so a child outliving its parent gets DDS_RETCODE_ALREADY_DELETED here, which is harmless.
    (void)dds_delete(handle_);
    handle_ = 0;
  }
}

std::uint64_t Entity::instance_handle() const {
  dds_instance_handle_t ih = 0;
  check(dds_get_instance_handle(handle_, &ih), "dds_get_instance_handle");
  return ih;
}

void Entity::set_status_mask(Status mask) {
  check(dds_set_status_mask(handle_, static_cast<std::uint32_t>(mask)), "dds_set_status_mask");
}

Status Entity::status_mask() const {
  std::uint32_t mask = 0;
  check(dds_get_status_mask(handle_, &mask), "dds_get_status_mask");
  return static_cast<Status>(mask);
}

namespace {
// A waitset with this entity attached and its status mask narrowed; undone on scope exit.
class StatusWait {
 public:
  StatusWait(dds_entity_t entity, Status statuses) : entity_(entity) {
    check(dds_get_status_mask(entity_, &saved_mask_), "dds_get_status_mask");
    waitset_ = check(dds_create_waitset(check(dds_get_participant(entity_), "dds_get_participant")),
                     "dds_create_waitset");
    try {
      check(dds_set_status_mask(entity_, static_cast<std::uint32_t>(statuses)), "dds_set_status_mask");
      check(dds_waitset_attach(waitset_, entity_, 0), "dds_waitset_attach");
    } catch (...) {
      undo();
      throw;
    }
  }
  ~StatusWait() { undo(); }
  StatusWait(const StatusWait&) = delete;
  StatusWait& operator=(const StatusWait&) = delete;

  void wait(dds_duration_t timeout) const {
    check(dds_waitset_wait(waitset_, nullptr, 0, timeout), "dds_waitset_wait");
  }

 private:
  void undo() noexcept {
    (void)dds_delete(waitset_);
    (void)dds_set_status_mask(entity_, saved_mask_);
  }
  dds_entity_t entity_;
  dds_entity_t waitset_ = 0;
  std::uint32_t saved_mask_ = 0;
};
}  // namespace

bool Entity::wait_for_status(Status statuses, Duration timeout,
                             const std::function<bool()>& done) const {
  if (done()) {
    return true;
  }
  using Clock = std::chrono::steady_clock;
  // Anything beyond a year is treated as forever (and keeps now() + timeout from overflowing).
  const bool forever = timeout >= std::chrono::hours(24 * 365);
  const auto deadline = forever ? Clock::time_point::max() : Clock::now() + timeout;
  StatusWait waiter(handle_, statuses);
  while (true) {
    // A status that changed after done() read it stays raised, so this returns at once.
    if (forever) {
      waiter.wait(DDS_INFINITY);
    } else {
      const auto left = deadline - Clock::now();
      if (left <= Duration::zero()) {
        return done();
      }
      waiter.wait(to_dds_duration(std::chrono::duration_cast<Duration>(left)));
    }
    if (done()) {
      return true;
    }
  }
}

}  // namespace dive::dds
