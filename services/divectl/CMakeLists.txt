add_executable(divectl main.cpp depth_command.cpp watch_command.cpp status_command.cpp output.cpp)
target_link_libraries(divectl PRIVATE dive_node nlohmann_json::nlohmann_json)
install(TARGETS divectl RUNTIME DESTINATION bin)
