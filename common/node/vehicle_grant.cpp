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

std::string WriterPartitions::refusal(std::uint64_t publication_handle, std::string_view vehicle_id) {
  auto it = partitions_.find(publication_handle);
  if (it == partitions_.end()) {
    auto read_now = read(publication_handle);
    if (!read_now) {
      ++refused_;
      return "its writer's partitions could not be read (the writer is gone)";
    }
    if (partitions_.size() >= kMaxCachedWriters) partitions_.clear();  // re-read on demand: cheap, rare
    it = partitions_.emplace(publication_handle, std::move(*read_now)).first;
  }
  if (partitions_admit(it->second, vehicle_id)) return {};
  ++refused_;
  std::string list;
  for (const auto& p : it->second) list += (list.empty() ? "" : ", ") + p;
  return "its writer (partitions " + list + ") is not granted vehicle " + std::string(vehicle_id);
}

}  // namespace dive::node
