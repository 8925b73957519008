#pragma once
// What every divectl subcommand opens: the QoS profiles, a participant and the vehicle state reader.
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "node/cli_options.hpp"

namespace dive::divectl {

struct Session {
  dds::QosProfiles qos;
  dds::Participant participant;
  dds::Topic<dive_VehicleState> state_topic;
  dds::Reader<dive_VehicleState> state_reader;
  explicit Session(const node::CommonOptions& o)
      : qos(dds::load_qos_profiles(o.config_dir + "/qos.yaml")),
        participant(node::make_participant(o)),
        state_topic(dds::make_topic<dive_VehicleState>(participant, qos)),
        state_reader(participant, state_topic, dds::profile_for<dive_VehicleState>(qos)) {}
};

}  // namespace dive::divectl
