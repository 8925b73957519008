# dive_dds: thin RAII C++ layer over the Cyclone DDS C API, and QoS profiles from YAML.
# Services include "dds/participant.hpp", "dds/reader.hpp", ..., "dds/dive_topics.hpp".
#
# common/ is added before the top level finds CycloneDDS, so find it here too (imported
# targets are directory-scoped; a second find_package at the top level is harmless).
if(NOT TARGET CycloneDDS::ddsc)
  find_package(CycloneDDS REQUIRED)
endif()
find_package(Threads REQUIRED)
# libcrypto checks the DDS Security credentials before Cyclone sees them (dds/security.cpp).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# Cyclone's builtin security plugins (Debian ships them in libddsc0debian, outside the linker's
# path; Cyclone dlopens them by the full path we give in the dds.sec.*.library.path properties).
find_path(DIVE_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}
        /usr/local/lib /usr/lib
  DOC "Directory of libdds_security_{auth,ac,crypto}.so")
if(NOT DIVE_DDS_SECURITY_PLUGIN_DIR)
  message(FATAL_ERROR "Cyclone DDS Security plugins (libdds_security_auth.so) not found: install libddsc0debian "
                      "or set -DDIVE_DDS_SECURITY_PLUGIN_DIR=DIR")
endif()

add_library(dive_dds
  entity.cpp
  error.cpp
  participant.cpp
  qos.cpp
  qos_config.cpp
  reader.cpp
  security.cpp
  security_log.cpp
  shutdown.cpp
  waitset.cpp
  writer.cpp
)
target_include_directories(dive_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# qos_config.cpp reads qos.yaml with dive_config's ParamReader (one validating reader for every file).
target_link_libraries(dive_dds PUBLIC CycloneDDS::ddsc dive_idl PRIVATE dive_config yaml-cpp Threads::Threads OpenSSL::Crypto
                      spdlog::spdlog)
target_compile_definitions(dive_dds PRIVATE DIVE_DDS_SECURITY_PLUGIN_DIR="${DIVE_DDS_SECURITY_PLUGIN_DIR}")
