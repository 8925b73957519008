#include "dds/writer.hpp"

#include "dds/error.hpp"

#include <string>
#include <utility>

namespace dive::dds {

namespace {
dds_entity_t create_writer(const Participant& participant, dds_entity_t topic, const std::string& name,
                           const QosProfile& profile) {
  const QosPtr qos = make_qos(profile);
  set_partitions(qos.get(), profile);
  if (profile.history == History::KeepLast && profile.writer_history_depth > 0) {
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, profile.writer_history_depth);
  }
  return check(dds_create_writer(participant.handle(), topic, qos.get(), nullptr),
               "dds_create_writer", name);
}
}  // namespace

WriterBase::WriterBase(const Participant& participant, dds_entity_t topic, std::string topic_name,
                       const QosProfile& profile)
    : Entity(create_writer(participant, topic, topic_name, profile)), topic_name_(std::move(topic_name)) {}

void WriterBase::write_raw(const void* sample) const {
  check(dds_write(handle(), sample), "dds_write", topic_name_);
}

WriteStatus WriterBase::try_write_raw(const void* sample) const noexcept {
  const dds_return_t rc = dds_write(handle(), sample);
  return WriteStatus{rc};
}

std::string WriteStatus::message(const std::string& topic, const char* call) const {
  return std::string(call) + "(" + topic + "): " + dds_strretcode(rc) + " (" + std::to_string(rc) + ")";
}

void WriterBase::write_dispose_raw(const void* sample) const {
  check(dds_writedispose(handle(), sample), "dds_writedispose", topic_name_);
}

void WriterBase::dispose_raw(const void* sample) const {
  check(dds_dispose(handle(), sample), "dds_dispose", topic_name_);
}

void WriterBase::unregister_raw(const void* sample) const {
  check(dds_unregister_instance(handle(), sample), "dds_unregister_instance", topic_name_);
}

WriteStatus WriterBase::try_unregister_raw(const void* sample) const noexcept {
  return WriteStatus{dds_unregister_instance(handle(), sample)};
}

Matched WriterBase::publication_matched() const {
  dds_publication_matched_status_t s{};
  check(dds_get_publication_matched_status(handle(), &s), "dds_get_publication_matched_status");
  return {s.total_count, s.total_count_change, s.current_count, s.current_count_change,
          s.last_subscription_handle};
}

LivelinessLost WriterBase::liveliness_lost() const {
  dds_liveliness_lost_status_t s{};
  check(dds_get_liveliness_lost_status(handle(), &s), "dds_get_liveliness_lost_status");
  return {s.total_count, s.total_count_change};
}

DeadlineMissed WriterBase::offered_deadline_missed() const {
  dds_offered_deadline_missed_status_t s{};
  check(dds_get_offered_deadline_missed_status(handle(), &s), "dds_get_offered_deadline_missed_status");
  return {s.total_count, s.total_count_change, s.last_instance_handle};
}

IncompatibleQos WriterBase::offered_incompatible_qos() const {
  dds_offered_incompatible_qos_status_t s{};
  check(dds_get_offered_incompatible_qos_status(handle(), &s), "dds_get_offered_incompatible_qos_status");
  return {s.total_count, s.total_count_change, s.last_policy_id};
}

void WriterBase::assert_liveliness() const {
  check(dds_assert_liveliness(handle()), "dds_assert_liveliness", topic_name_);
}

bool WriterBase::wait_for_readers(std::size_t count, Duration timeout) const {
  return wait_for_status(Status::PublicationMatched, timeout,
                         [&] { return publication_matched().current_count >= count; });
}

bool WriterBase::wait_for_acks(Duration timeout) const {
  const dds_return_t rc = dds_wait_for_acks(handle(), to_dds_duration(timeout));
  if (rc == DDS_RETCODE_TIMEOUT) {
    return false;
  }
  check(rc, "dds_wait_for_acks", topic_name_);
  return true;
}

}  // namespace dive::dds
