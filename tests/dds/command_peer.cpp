// Helper process for failover_test.cpp: a stand-in autopilot that writes hydroplane commands
// with the "command" QoS profile every 20 ms.
//   command_peer <qos.yaml> <domain> <topic> run    write until killed
//   command_peer <qos.yaml> <domain> <topic> hang   write 25 commands (the last with bow_rad = 1),
//                                                   then stay alive without writing (a hung loop)
#include "dds/dive_topics.hpp"
#include "dds/strings.hpp"
#include "dds/writer.hpp"
#include "test_insecure.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

int main(int argc, char** argv) {
  using namespace dive::dds;
  if (argc != 5) {
    std::cerr << "usage: command_peer <qos.yaml> <domain> <topic> run|hang\n";
    return 2;
  }
  const bool hang = std::string(argv[4]) == "hang";
  try {
    const QosProfiles profiles = load_qos_profiles(argv[1]);
    const QosProfile& qos = find_profile(profiles, "command");
    Participant participant(static_cast<dds_domainid_t>(std::stoi(argv[2])), test::kInsecure);
    Topic<dive_HydroplaneCommand> topic(participant, argv[3], qos);
    Writer<dive_HydroplaneCommand> writer(participant, topic, qos);
    if (!writer.wait_for_readers(1, std::chrono::seconds(20))) {
      return 3;
    }
    dive_HydroplaneCommand cmd{};
    set_string(cmd.vehicle_id, "sub-1");
    set_string(cmd.source_id, "peer");
    for (std::uint64_t seq = 1; !hang || seq <= 25; ++seq) {
      cmd.seq = seq;
      cmd.stamp_ns = wall_clock_ns();
      cmd.bow_rad = hang && seq == 25 ? 1.0 : 0.0;
      writer.write(cmd);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // pacing, not synchronisation
    }
    ::pause();  // hung: alive, matched, silent; the test kills it
  } catch (const std::exception& e) {
    std::cerr << "command_peer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
