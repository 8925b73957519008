# IDL types shared by every DDS service: one idlc target, linked as `dive_idl`.
#
# Generated files (in this directory's binary dir): dive.h, dive.c. Types are dive_<Struct>
# with descriptors dive_<Struct>_desc. XTypes type information is kept in the descriptors
# (idlc's default; NO_TYPE_INFO would pass -t and drop it), so type discovery works for
# generic tools and for readers created from discovered types.
if(NOT COMMAND idlc_generate)
  find_package(CycloneDDS REQUIRED)
endif()

idlc_generate(TARGET dive_idl_sources FILES dive.idl)

# idlc_generate makes an INTERFACE library whose dive.c would be compiled again inside every
# target that links it (and, transitively, inside every target linking those). Wrap it in one
# static library so the generated C is compiled once. It compiles cleanly under the project's
# -Wall -Wextra -Werror, so no warning is relaxed here.
add_library(dive_idl STATIC)
target_link_libraries(dive_idl PRIVATE dive_idl_sources PUBLIC CycloneDDS::ddsc)
target_include_directories(dive_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
