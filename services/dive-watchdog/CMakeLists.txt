add_executable(dive-watchdog main.cpp watchdog_node.cpp watchdog_lane.cpp)
target_link_libraries(dive-watchdog PRIVATE dive_node)
install(TARGETS dive-watchdog RUNTIME DESTINATION bin)
