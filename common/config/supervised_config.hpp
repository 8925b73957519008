#pragma once
// Config of a batch supervised run (sim/supervised_loop.hpp): the same files the services load.
//   plant.yaml, autopilot.yaml  -> load_sim_config        (dive-plant, dive-autopilot)
//   watchdog.yaml               -> load_watchdog_config   (dive-watchdog)
//   services.yaml               -> the few keys the loop needs, read here with the services' ranges:
//                                  the services' own loader (node::load_service_config) also reads qos.yaml
//                                  and links DDS, which dive-sim does not; it checks the rest of the file.
// And a soak profile (config/profiles/*.yaml) as the scenario a batch run flies.
#include <string>

#include "sim/supervised_loop.hpp"

namespace dive::config {

// Throws ConfigError naming the file and key.
sim::SupervisedSetup load_supervised_setup(const std::string& config_dir);

// The profile's initial depth and depth commands (commands.period_s repeats commands.sequence over
// duration_s, as tools/dive/profile.py expand) and pass.settle_after_s. A profile asking for what the
// batch loop does not fly (faults, gusts, sensor noise, nonlinear terms, config overrides) is refused:
// that is the lockstep campaign's work (tools/dive-soak campaign). The sea scale and seed are the
// campaign's, not the profile's.
sim::SupervisedScenario load_supervised_profile(const std::string& path, double duration_s);

}  // namespace dive::config
