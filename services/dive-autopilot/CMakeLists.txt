add_executable(dive-autopilot main.cpp autopilot_node.cpp autopilot_lane.cpp reference_gate.cpp)
target_link_libraries(dive-autopilot PRIVATE dive_node)
install(TARGETS dive-autopilot RUNTIME DESTINATION bin)
