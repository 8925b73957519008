#include "dds/reader.hpp"

#include "dds/error.hpp"

#include <limits>
#include <utility>

namespace dive::dds {

namespace {
dds_entity_t create_reader(const Participant& participant, dds_entity_t topic, const std::string& name,
                           const QosProfile& profile) {
  const QosPtr qos = make_qos(profile);
  set_partitions(qos.get(), profile);
  return check(dds_create_reader(participant.handle(), topic, qos.get(), nullptr),
               "dds_create_reader", name);
}

InstanceState to_instance_state(dds_instance_state_t s) {
  switch (s) {
    case DDS_IST_NOT_ALIVE_DISPOSED:
      return InstanceState::NotAliveDisposed;
    case DDS_IST_NOT_ALIVE_NO_WRITERS:
      return InstanceState::NotAliveNoWriters;
    case DDS_IST_ALIVE:
    default:
      return InstanceState::Alive;
  }
}

// Owns a waitset and a read condition used for one wait; deleted on scope exit.
struct DataWait {
  dds_entity_t waitset = 0;
  dds_entity_t condition = 0;
  ~DataWait() {
    (void)dds_delete(condition);
    (void)dds_delete(waitset);
  }
};
}  // namespace

ReaderBase::ReaderBase(const Participant& participant, dds_entity_t topic, std::string topic_name,
                       const QosProfile& profile)
    : Entity(create_reader(participant, topic, topic_name, profile)), topic_name_(std::move(topic_name)) {}

std::size_t ReaderBase::fetch(bool take, void** samples, std::vector<SampleInfo>& infos,
                              std::size_t max) const {
  const dds_return_t n = try_fetch(take, samples, infos, max);
  check(n, take ? "dds_take" : "dds_read", topic_name_);
  return static_cast<std::size_t>(n);
}

dds_return_t ReaderBase::try_fetch(bool take, void** samples, std::vector<SampleInfo>& infos,
                                   std::size_t max) const {
  infos.clear();
  if (max == 0) {
    return 0;
  }
  if (max > std::numeric_limits<std::uint32_t>::max()) {
    max = std::numeric_limits<std::uint32_t>::max();
  }
  thread_local std::vector<dds_sample_info_t> raw;  // dds_take fills the first n; no need to clear
  if (raw.size() < max) raw.resize(max);
  const auto maxs = static_cast<std::uint32_t>(max);
  const dds_return_t n = take ? dds_take(handle(), samples, raw.data(), max, maxs)
                              : dds_read(handle(), samples, raw.data(), max, maxs);
  if (n < 0) {
    return n;
  }
  infos.reserve(static_cast<std::size_t>(n));
  for (dds_return_t i = 0; i < n; ++i) {
    const dds_sample_info_t& r = raw[static_cast<std::size_t>(i)];
    infos.push_back({r.valid_data, to_instance_state(r.instance_state), r.source_timestamp, r.instance_handle,
                     r.publication_handle});
  }
  return n;
}

DeadlineMissed ReaderBase::requested_deadline_missed() const {
  dds_requested_deadline_missed_status_t s{};
  check(dds_get_requested_deadline_missed_status(handle(), &s), "dds_get_requested_deadline_missed_status");
  return {s.total_count, s.total_count_change, s.last_instance_handle};
}

LivelinessChanged ReaderBase::liveliness_changed() const {
  dds_liveliness_changed_status_t s{};
  check(dds_get_liveliness_changed_status(handle(), &s), "dds_get_liveliness_changed_status");
  return {s.alive_count, s.not_alive_count, s.alive_count_change, s.not_alive_count_change,
          s.last_publication_handle};
}

Matched ReaderBase::subscription_matched() const {
  dds_subscription_matched_status_t s{};
  check(dds_get_subscription_matched_status(handle(), &s), "dds_get_subscription_matched_status");
  return {s.total_count, s.total_count_change, s.current_count, s.current_count_change,
          s.last_publication_handle};
}

IncompatibleQos ReaderBase::requested_incompatible_qos() const {
  dds_requested_incompatible_qos_status_t s{};
  check(dds_get_requested_incompatible_qos_status(handle(), &s), "dds_get_requested_incompatible_qos_status");
  return {s.total_count, s.total_count_change, s.last_policy_id};
}

SampleLost ReaderBase::sample_lost() const {
  dds_sample_lost_status_t s{};
  check(dds_get_sample_lost_status(handle(), &s), "dds_get_sample_lost_status");
  return {s.total_count, s.total_count_change};
}

bool ReaderBase::wait_for_writers(std::size_t count, Duration timeout) const {
  return wait_for_status(Status::SubscriptionMatched, timeout,
                         [&] { return subscription_matched().current_count >= count; });
}

bool ReaderBase::wait_for_data(Duration timeout) const {
  DataWait w;
  w.waitset = check(dds_create_waitset(check(dds_get_participant(handle()), "dds_get_participant")),
                    "dds_create_waitset");
  w.condition = check(dds_create_readcondition(handle(), DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE |
                                                             DDS_ANY_INSTANCE_STATE),
                      "dds_create_readcondition", topic_name_);
  check(dds_waitset_attach(w.waitset, w.condition, 0), "dds_waitset_attach");
  return check(dds_waitset_wait(w.waitset, nullptr, 0, to_dds_duration(timeout)), "dds_waitset_wait") > 0;
}

}  // namespace dive::dds
