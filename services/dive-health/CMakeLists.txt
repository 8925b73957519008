# Healthcheck probe for the compose services: is the service loop's heartbeat file fresh?
add_executable(dive-health main.cpp)
target_link_libraries(dive-health PRIVATE dive_node)
install(TARGETS dive-health RUNTIME DESTINATION bin)
