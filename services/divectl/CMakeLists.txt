# The fleet watch's counting, pure (no DDS calls): a library of its own so tests/unit can link it.
add_library(divectl_fleet_tally STATIC fleet_tally.cpp)
target_include_directories(divectl_fleet_tally PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(divectl_fleet_tally PUBLIC dive_node)

add_executable(divectl main.cpp depth_command.cpp watch_command.cpp status_command.cpp output.cpp
               fleet_watch.cpp fleet_report.cpp)
target_link_libraries(divectl PRIVATE divectl_fleet_tally dive_node nlohmann_json::nlohmann_json)
install(TARGETS divectl RUNTIME DESTINATION bin)
