#pragma once
// The DDS set-up dive-autopilot and dive-watchdog share: the QoS profiles of <config>/qos.yaml, one
// participant (node::make_participant: security as check_security resolved it) and the vehicle's
// topics, each under its standard name and profile (dds/dive_topics.hpp). Readers and writers made
// through it get the topic's standard profile unless a role's profile is named (command_backup, ...).
// Declare it before the readers and writers made from it: they are then deleted first.
#include <algorithm>
#include <string>

#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/writer.hpp"
#include "node/cli_options.hpp"

namespace dive::node {

struct VehicleDds {
  explicit VehicleDds(const CommonOptions& common);

  template <dds::FlatSample T>
  [[nodiscard]] dds::Reader<T> reader(const dds::Topic<T>& topic) const {
    return dds::Reader<T>(participant, topic, dds::profile_for<T>(qos));
  }
  template <dds::FlatSample T>
  [[nodiscard]] dds::Writer<T> writer(const dds::Topic<T>& topic) const {
    return dds::Writer<T>(participant, topic, dds::profile_for<T>(qos));
  }
  // A reader as deep as the topic's writer history (writer_depth): it keeps every sample a writer still
  // holds for it. Sequenced lockstep gives the autopilot this state reader, so that one paused and
  // continued catches up on the same states in every run instead of on whichever 16 it happened to hold.
  template <dds::FlatSample T>
  [[nodiscard]] dds::Reader<T> deep_reader(const dds::Topic<T>& topic) const {
    auto profile = dds::profile_for<T>(qos);
    profile.history_depth = std::max(profile.history_depth, profile.writer_history_depth);
    return dds::Reader<T>(participant, topic, profile);
  }
  // A writer with the qos.yaml profile of its role instead of the topic's (e.g. "command_override").
  template <dds::FlatSample T>
  [[nodiscard]] dds::Writer<T> writer(const dds::Topic<T>& topic, const std::string& profile) const {
    return dds::Writer<T>(participant, topic, dds::find_profile(qos, profile));
  }

  dds::QosProfiles qos;
  dds::Participant participant;
  dds::Topic<dive_VehicleState> state;
  dds::Topic<dive_HydroplaneCommand> command;
  dds::Topic<dive_DepthReference> reference;
  dds::Topic<dive_AutopilotStatus> status;
  dds::Topic<dive_SupervisorEvent> event;
};

}  // namespace dive::node
