add_executable(dive-sim main.cpp campaign_command.cpp robustness_command.cpp)
target_link_libraries(dive-sim PRIVATE dive_core dive_config dive_paths CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS dive-sim RUNTIME DESTINATION bin)
