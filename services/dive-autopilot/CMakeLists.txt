# The lane (the law, the mission, the wire checks of one vehicle) is a library so the unit tests drive it
# without DDS, as the service does.
add_library(dive_autopilot_lane STATIC autopilot_lane.cpp reference_gate.cpp)
target_include_directories(dive_autopilot_lane PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dive_autopilot_lane PUBLIC dive_node)

add_executable(dive-autopilot main.cpp autopilot_node.cpp)
target_link_libraries(dive-autopilot PRIVATE dive_autopilot_lane)
install(TARGETS dive-autopilot RUNTIME DESTINATION bin)
