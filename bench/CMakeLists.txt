add_executable(dive_bench bench_closed_loop.cpp)
target_link_libraries(dive_bench PRIVATE dive_core benchmark::benchmark)

# state -> command latency of a running dive-autopilot over DDS (tools/bench-dds.sh runs it).
if(TARGET dive_node)
  add_executable(dds_loop_latency dds_loop_latency.cpp)
  target_link_libraries(dds_loop_latency PRIVATE dive_node nlohmann_json::nlohmann_json)
endif()

# Period jitter of a running dive-plant's VehicleState, writer stamps and arrivals (tools/bench-realtime.sh).
if(TARGET dive_node)
  add_executable(dds_state_jitter dds_state_jitter.cpp)
  target_link_libraries(dds_state_jitter PRIVATE dive_node nlohmann_json::nlohmann_json)
endif()
