# Pure core: model, control, supervision, sim (no DDS, no clock, no logging). Config loading is the edge.
add_library(dive_core
  model/dive_plane_model.cpp
  model/disturbance.cpp
  model/environment.cpp
  model/world.cpp
  control/lyapunov.cpp
  control/command_generator.cpp
  control/landing_reference.cpp
  control/l1_autopilot.cpp
  control/backup_controller.cpp
  control/depth_autopilot.cpp
  control/vehicle_estimator.cpp
  control/state_estimator.cpp
  supervision/supervisor.cpp
  sim/closed_loop.cpp
  sim/metrics.cpp
  sim/reproduction.cpp
  sim/batch_watchdog.cpp
  sim/supervised_loop.cpp
  sim/robustness.cpp
  sim/robustness_report.cpp
)
target_include_directories(dive_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dive_core PUBLIC Eigen3::Eigen)
# The batch step at -O3 (issue 12): 290 -> 259 ns CPU per closed-loop step on this 2 vCPU VM, bit-identical
# results (GCC's -O3 adds unrolling, inlining and vectorisation, never reassociation or contraction beyond
# -O2's; checked: dive-sim run --json/--csv equal on 9 cases, reproduce tables equal). Optimised builds only:
# the asan preset keeps its -O1.
target_compile_options(dive_core PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)

add_library(dive_config
  config/param_reader.cpp
  config/config_loader.cpp
  config/watchdog_config.cpp
  config/environment_config.cpp
  config/supervised_config.cpp
)
target_include_directories(dive_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dive_config PUBLIC dive_core yaml-cpp)

# Default config lookup (node/install_paths.hpp), no DDS: dive-sim uses it as the services do. The source
# tree's config/ is baked in for binaries run from the build tree.
add_library(dive_paths node/install_paths.cpp)
target_include_directories(dive_paths PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(dive_paths PRIVATE DIVE_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

if(DIVE_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds/CMakeLists.txt)
  add_subdirectory(dds)
endif()

# Service edge: wire adapters and service settings (needs the generated IDL types).
if(TARGET dive_dds)
  add_library(dive_node node/wire.cpp node/service_config.cpp node/cli_options.cpp node/heartbeat.cpp
    node/version.cpp node/vehicle_dds.cpp node/fleet.cpp node/realtime.cpp node/recorder_wait.cpp
    node/credential_expiry.cpp node/vehicle_grant.cpp)
  target_include_directories(dive_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  # --version (node/version.cpp): the header with the git revision, rewritten at every build when it changes.
  target_include_directories(dive_node PRIVATE ${DIVE_BUILD_INFO_DIR})
  add_dependencies(dive_node dive_build_info)
  target_link_libraries(dive_node PUBLIC dive_core dive_config dive_paths dive_dds spdlog::spdlog CLI11::CLI11)
endif()

