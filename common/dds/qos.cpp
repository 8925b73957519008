#include "dds/qos.hpp"

#include <vector>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dive::dds {

namespace {
bool in_range(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

std::string range_error(const char* field, double lo, double hi, double got) {
  std::ostringstream os;
  os << field << " must be in [" << lo << ", " << hi << "] s (got " << got << ")";
  return os.str();
}

dds_duration_t to_ns(double seconds) { return static_cast<dds_duration_t>(std::llround(seconds * 1e9)); }
}  // namespace

bool QosProfile::validate(std::string& error) const {
  if (!in_range(max_blocking_s, 0.0, kMaxBlockingMaxS)) {
    error = range_error("max_blocking_s", 0.0, kMaxBlockingMaxS, max_blocking_s);
    return false;
  }
  if (!in_range(deadline_s, 0.0, kDurationMaxS)) {
    error = range_error("deadline_s", 0.0, kDurationMaxS, deadline_s);
    return false;
  }
  if (!in_range(lease_s, 0.0, kDurationMaxS)) {
    error = range_error("lease_s", 0.0, kDurationMaxS, lease_s);
    return false;
  }
  if (writer_history_depth < 0 || writer_history_depth > kHistoryDepthMax) {
    error = "writer_depth must be in [0, " + std::to_string(kHistoryDepthMax) + "] (got " +
            std::to_string(writer_history_depth) + ")";
    return false;
  }
  if (history == History::KeepLast && (history_depth < 1 || history_depth > kHistoryDepthMax)) {
    error = "history_depth must be in [1, " + std::to_string(kHistoryDepthMax) + "] (got " +
            std::to_string(history_depth) + ")";
    return false;
  }
  if (ownership_strength < 0) {
    error = "ownership_strength must be >= 0 (got " + std::to_string(ownership_strength) + ")";
    return false;
  }
  return true;
}

dds_duration_t seconds_or_infinite(double seconds) {
  return seconds == 0.0 ? DDS_INFINITY : to_ns(seconds);
}

QosPtr make_qos(const QosProfile& p) {
  std::string error;
  if (!p.validate(error)) {
    throw std::invalid_argument("invalid QoS profile: " + error);
  }
  QosPtr qos(dds_create_qos());
  if (!qos) {
    throw std::bad_alloc();
  }
  dds_qset_reliability(qos.get(),
                       p.reliability == Reliability::Reliable ? DDS_RELIABILITY_RELIABLE
                                                              : DDS_RELIABILITY_BEST_EFFORT,
                       to_ns(p.max_blocking_s));
  dds_qset_history(qos.get(), p.history == History::KeepLast ? DDS_HISTORY_KEEP_LAST : DDS_HISTORY_KEEP_ALL,
                   p.history == History::KeepLast ? p.history_depth : DDS_LENGTH_UNLIMITED);
  dds_qset_durability(qos.get(), p.durability == Durability::TransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL
                                                                            : DDS_DURABILITY_VOLATILE);
  dds_qset_deadline(qos.get(), seconds_or_infinite(p.deadline_s));
  dds_liveliness_kind_t kind = DDS_LIVELINESS_AUTOMATIC;
  if (p.liveliness == Liveliness::ManualByParticipant) {
    kind = DDS_LIVELINESS_MANUAL_BY_PARTICIPANT;
  } else if (p.liveliness == Liveliness::ManualByTopic) {
    kind = DDS_LIVELINESS_MANUAL_BY_TOPIC;
  }
  dds_qset_liveliness(qos.get(), kind, seconds_or_infinite(p.lease_s));
  dds_qset_ownership(qos.get(),
                     p.ownership == Ownership::Exclusive ? DDS_OWNERSHIP_EXCLUSIVE : DDS_OWNERSHIP_SHARED);
  dds_qset_ownership_strength(qos.get(), p.ownership_strength);
  return qos;
}

void set_partitions(dds_qos_t* qos, const QosProfile& profile) {
  if (profile.partitions.empty()) return;
  std::vector<const char*> names;
  names.reserve(profile.partitions.size());
  for (const auto& name : profile.partitions) names.push_back(name.c_str());
  dds_qset_partition(qos, static_cast<uint32_t>(names.size()), names.data());
}

}  // namespace dive::dds
