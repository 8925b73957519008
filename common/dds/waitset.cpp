#include "dds/waitset.hpp"

#include "dds/error.hpp"

#include <algorithm>

namespace dive::dds {

GuardCondition::GuardCondition(const Participant& participant)
    : Entity(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition")) {}

void GuardCondition::set(bool triggered) const {
  check(dds_set_guardcondition(handle(), triggered), "dds_set_guardcondition");
}

bool GuardCondition::triggered() const {
  bool t = false;
  check(dds_read_guardcondition(handle(), &t), "dds_read_guardcondition");
  return t;
}

ReadCondition::ReadCondition(const ReaderBase& reader, std::uint32_t mask)
    : Entity(check(dds_create_readcondition(reader.handle(), mask),
                   "dds_create_readcondition", reader.topic_name())) {}

bool WaitResult::contains(const Entity& e) const noexcept {
  return std::find(triggered.begin(), triggered.end(), e.handle()) != triggered.end();
}

WaitSet::WaitSet(const Participant& participant)
    : Entity(check(dds_create_waitset(participant.handle()), "dds_create_waitset")), guard_(participant) {
  attach(guard_);
}

void WaitSet::attach(const Entity& entity) {
  check(dds_waitset_attach(handle(), entity.handle(), static_cast<dds_attach_t>(entity.handle())),
        "dds_waitset_attach");
  buffer_.push_back(0);
}

void WaitSet::detach(const Entity& entity) {
  check(dds_waitset_detach(handle(), entity.handle()), "dds_waitset_detach");
  buffer_.pop_back();
}

WaitResult WaitSet::wait(Duration timeout) {
  const dds_return_t n = check(dds_waitset_wait(handle(), buffer_.data(), buffer_.size(), to_dds_duration(timeout)),
                               "dds_waitset_wait");
  WaitResult result;
  const auto count = std::min(static_cast<std::size_t>(n), buffer_.size());
  result.triggered.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    result.triggered.push_back(static_cast<dds_entity_t>(buffer_[i]));
  }
  result.woken = result.contains(guard_);
  return result;
}

void WaitSet::wake() const { guard_.set(true); }
void WaitSet::clear_wake() const { guard_.set(false); }
bool WaitSet::woken() const { return guard_.triggered(); }

}  // namespace dive::dds
