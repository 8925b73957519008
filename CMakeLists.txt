cmake_minimum_required(VERSION 3.25)
project(dive_autopilot VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DIVE_BUILD_TESTS "Build the unit and integration tests" ON)
option(DIVE_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(DIVE_BUILD_DDS "Build the DDS layer, IDL types and services" ON)

add_compile_options(-Wall -Wextra -Werror)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)

# --version's git revision, re-read at every build (a commit without a re-configure still shows);
# "unknown" without git unless DIVE_GIT_REVISION names it (a build from a tree without .git, e.g. an image).
# The header is rewritten only when its text changes.
set(DIVE_GIT_REVISION "" CACHE STRING "Git revision for --version when the source tree has no .git (empty: ask git)")
set(DIVE_BUILD_INFO_DIR ${PROJECT_BINARY_DIR}/generated)
add_custom_target(dive_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${DIVE_BUILD_INFO_DIR}/dive_build_info.h
          -DVERSION=${PROJECT_VERSION} -DREVISION=${DIVE_GIT_REVISION} -P ${PROJECT_SOURCE_DIR}/common/node/build_info.cmake
  BYPRODUCTS ${DIVE_BUILD_INFO_DIR}/dive_build_info.h
  COMMENT "git revision for --version" VERBATIM)

add_subdirectory(common)
if(DIVE_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/idl/CMakeLists.txt)
  find_package(CycloneDDS REQUIRED)
  add_subdirectory(idl)
endif()
add_subdirectory(services)
include(tools/envelope-replay/CMakeLists.txt OPTIONAL)  # tooling only: the service image copies no tools/

# cmake --install: the binaries (each service's own install(TARGETS) -> bin), the default config and the
# compose file with the Cyclone XML it mounts (its ../config is then share/dive/config). The installed
# binaries find the config at <exe>/../share/dive/config (node/install_paths.hpp): hence the literal
# bin/ and share/, not GNUInstallDirs, whose DATADIR a distribution may move.
install(DIRECTORY config/ DESTINATION share/dive/config)
install(FILES docker/docker-compose.yml docker/cyclonedds.compose.xml
        DESTINATION share/dive/docker)

if(DIVE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DIVE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
