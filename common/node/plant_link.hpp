#pragma once
// The plant's end of the control loop on DDS: it publishes VehicleState and takes HydroplaneCommand,
// with the QoS profiles from qos.yaml. Shared by dive-plant and the loop-latency bench, which stands
// in for the plant, so both meet the autopilot exactly as the vehicle does.
#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/writer.hpp"

#include <utility>

namespace dive::node {

struct PlantLink {
  PlantLink(dds::Participant p, const dds::QosProfiles& qos)
      : participant(std::move(p)),
        state_topic(dds::make_topic<dive_VehicleState>(participant, qos)),
        command_topic(dds::make_topic<dive_HydroplaneCommand>(participant, qos)),
        state_writer(participant, state_topic, dds::profile_for<dive_VehicleState>(qos)),
        command_reader(participant, command_topic, dds::profile_for<dive_HydroplaneCommand>(qos)),
        watchdog_command_reader(participant, command_topic, dds::find_profile(qos, "command_backup")) {}

  dds::Participant participant;
  dds::Topic<dive_VehicleState> state_topic;
  dds::Topic<dive_HydroplaneCommand> command_topic;
  dds::Writer<dive_VehicleState> state_writer;
  dds::Reader<dive_HydroplaneCommand> command_reader;           // the autopilot's (default partition)
  dds::Reader<dive_HydroplaneCommand> watchdog_command_reader;  // the watchdog's partition: its grant alone writes it
};

}  // namespace dive::node
