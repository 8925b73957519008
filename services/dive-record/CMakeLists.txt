add_executable(dive-record main.cpp record_loop.cpp topics.cpp)
target_link_libraries(dive-record PRIVATE dive_node nlohmann_json::nlohmann_json)
install(TARGETS dive-record RUNTIME DESTINATION bin)
