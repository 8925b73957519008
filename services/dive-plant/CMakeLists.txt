add_executable(dive-plant main.cpp plant_node.cpp plant_lane.cpp hold_points.cpp)
target_link_libraries(dive-plant PRIVATE dive_node)
install(TARGETS dive-plant RUNTIME DESTINATION bin)
