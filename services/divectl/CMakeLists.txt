add_executable(divectl main.cpp)
target_link_libraries(divectl PRIVATE dive_node nlohmann_json::nlohmann_json)
install(TARGETS divectl RUNTIME DESTINATION bin)
