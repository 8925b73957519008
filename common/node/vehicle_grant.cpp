#include "node/vehicle_grant.hpp"

#include <algorithm>

namespace dive::node {

std::string vehicle_partition(std::string_view vehicle_id) {
  return std::string(kVehiclePartitionPrefix) + std::string(vehicle_id);
}

dds::QosProfile addressed_to(dds::QosProfile profile, std::string_view vehicle_id) {
  profile.partitions = {vehicle_partition(vehicle_id)};
  return profile;
}

dds::QosProfile hearing_every_vehicle(dds::QosProfile profile) {
  profile.partitions = {"", std::string(kVehiclePartitionPrefix) + "*"};
  return profile;
}

bool partitions_admit(const std::vector<std::string>& writer_partitions, std::string_view vehicle_id) {
  if (writer_partitions.empty()) return true;  // the default partition
  const auto own = vehicle_partition(vehicle_id);
  return std::any_of(writer_partitions.begin(), writer_partitions.end(),
                     [&](const std::string& p) { return p.empty() || p == own; });
}

std::optional<std::vector<std::string>> WriterPartitions::read(std::uint64_t publication_handle) const {
  std::optional<std::vector<std::string>> out;
  if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader_, publication_handle)) {
    std::uint32_t n = 0;
    char** names = nullptr;
    std::vector<std::string> partitions;
    if (ep->qos != nullptr && dds_qget_partition(ep->qos, &n, &names)) {
      for (std::uint32_t i = 0; i < n; ++i) {
        partitions.emplace_back(names[i]);
        dds_free(names[i]);
      }
      dds_free(names);
    }
    out = std::move(partitions);  // no partition QoS at all: the default partition
    dds_builtintopic_free_endpoint(ep);
  }
  return out;
}

WriterPartitions::WriterPartitions(dds_entity_t reader) : reader_(reader) {
  listener_ = dds_create_listener(this);
  dds_lset_subscription_matched(listener_, &WriterPartitions::on_subscription_matched);
  (void)dds_set_listener(reader_, listener_);
  // Writers matched before the listener: asked now.
  std::vector<dds_instance_handle_t> handles(64);
  dds_return_t n = dds_get_matched_publications(reader_, handles.data(), handles.size());
  if (n > static_cast<dds_return_t>(handles.size())) {
    handles.resize(static_cast<std::size_t>(n));
    n = dds_get_matched_publications(reader_, handles.data(), handles.size());
  }
  if (n < 0) return;
  handles.resize(std::min(handles.size(), static_cast<std::size_t>(n)));
  const std::lock_guard lock(mutex_);
  for (const auto handle : handles) remember(handle);
}

WriterPartitions::~WriterPartitions() {
  (void)dds_set_listener(reader_, nullptr);  // a reader already deleted has no listener left to run
  dds_delete_listener(listener_);
}

void WriterPartitions::on_subscription_matched(dds_entity_t, dds_subscription_matched_status_t status, void* self) {
  auto* w = static_cast<WriterPartitions*>(self);
  if (status.current_count_change <= 0) return;  // an unmatch: the cached partitions stay for its queued samples
  const std::lock_guard lock(w->mutex_);
  w->remember(status.last_publication_handle);
}

void WriterPartitions::remember(std::uint64_t publication_handle) {
  if (partitions_.count(publication_handle) != 0) return;
  if (auto read_now = read(publication_handle)) {
    if (partitions_.size() >= kMaxCachedWriters) prune();
    partitions_.emplace(publication_handle, std::move(*read_now));
  }
}

void WriterPartitions::prune() {
  std::vector<dds_instance_handle_t> handles(partitions_.size() + 16);
  const dds_return_t n = dds_get_matched_publications(reader_, handles.data(), handles.size());
  if (n < 0) return;
  handles.resize(std::min(handles.size(), static_cast<std::size_t>(n)));
  for (auto it = partitions_.begin(); it != partitions_.end();) {
    if (std::find(handles.begin(), handles.end(), it->first) == handles.end()) it = partitions_.erase(it);
    else ++it;
  }
}

std::string WriterPartitions::refusal(std::uint64_t publication_handle, std::string_view vehicle_id) {
  const std::lock_guard lock(mutex_);
  remember(publication_handle);  // not matched through the listener (a race at construction): ask now
  const auto it = partitions_.find(publication_handle);
  if (it == partitions_.end()) {
    return "its writer's partitions could never be read (gone before it was seen)";
  }
  if (partitions_admit(it->second, vehicle_id)) return {};
  std::string list;
  for (const auto& p : it->second) list += (list.empty() ? "" : ", ") + p;
  return "its writer (partitions " + list + ") is not granted vehicle " + std::string(vehicle_id);
}

}  // namespace dive::node
