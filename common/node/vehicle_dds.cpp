#include "node/vehicle_dds.hpp"

#include "dds/qos_config.hpp"

namespace dive::node {

VehicleDds::VehicleDds(const CommonOptions& common)
    : qos(dds::load_qos_profiles(common.config_dir + "/qos.yaml")),
      participant(make_participant(common)),
      state(dds::make_topic<dive_VehicleState>(participant, qos)),
      command(dds::make_topic<dive_HydroplaneCommand>(participant, qos)),
      reference(dds::make_topic<dive_DepthReference>(participant, qos)),
      status(dds::make_topic<dive_AutopilotStatus>(participant, qos)),
      event(dds::make_topic<dive_SupervisorEvent>(participant, qos)) {}

}  // namespace dive::node
