# dive_dds: thin RAII C++ layer over the Cyclone DDS C API, and QoS profiles from YAML.
# Services include "dds/participant.hpp", "dds/reader.hpp", ..., "dds/dive_topics.hpp".
#
# common/ is added before the top level finds CycloneDDS, so find it here too (imported
# targets are directory-scoped; a second find_package at the top level is harmless).
if(NOT TARGET CycloneDDS::ddsc)
  find_package(CycloneDDS REQUIRED)
endif()
find_package(Threads REQUIRED)

add_library(dive_dds
  entity.cpp
  error.cpp
  participant.cpp
  qos.cpp
  qos_config.cpp
  reader.cpp
  shutdown.cpp
  waitset.cpp
  writer.cpp
)
target_include_directories(dive_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dive_dds PUBLIC CycloneDDS::ddsc dive_idl PRIVATE yaml-cpp Threads::Threads)
