# The watchdog's reference-model envelope and the L1 reference chain, replayed by the Python tooling
# (tools/dive/envelope.py) with the real classes, so the tooling holds no second copy of them.
# Included (not add_subdirectory) by the top-level CMakeLists.txt, OPTIONAL: the service image's build
# copies no tools/, so paths here are relative to this file.
add_executable(envelope-replay ${CMAKE_CURRENT_LIST_DIR}/main.cpp)
target_link_libraries(envelope-replay PRIVATE dive_core)
# <build>/tools/envelope-replay/envelope-replay, where tools/dive/envelope.py looks next to <build>/services.
set_target_properties(envelope-replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools/envelope-replay)
