#pragma once
#include <filesystem>
#include <memory>
#include <vector>

#include "recorder.hpp"

namespace dive::record {

// One recorder per dive topic, each with its CSV file created in `dir` (throws if one cannot be created).
std::vector<std::unique_ptr<TopicRecorder>> make_recorders(const dds::Participant& participant,
                                                           const dds::QosProfiles& qos,
                                                           const std::filesystem::path& dir);

}  // namespace dive::record
