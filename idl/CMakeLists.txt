# IDL types shared by every DDS service: one idlc target, linked as `dive_idl`.
#
# Generated files (in this directory's binary dir): dive.h, dive.c. Types are dive_<Struct>
# with descriptors dive_<Struct>_desc.
#
# NO_TYPE_INFO (idlc -t): the descriptors carry no XTypes type information. Why: with it, a
# foreign endpoint on one of our topics whose type id differs from ours (PyPI cyclonedds 11.x
# builds AutopilotStatus with another id) starts a TypeLookup request/reply exchange; 11.x replies
# in a newer format, and libddsc 0.10.2 logs "ddsi_xt_type_init_impl with invalid type object"
# and crashes on it (SIGSEGV, dq.builtins thread: ddsi_tl_handle_reply -> ddsi_tl_add_types ->
# ddsi_type_add_typeobj). One foreign reader of dive/autopilot_status killed dive-plant and
# dive-autopilot that way (docs/security.md, "Foreign participants and the type-lookup crash").
# Without type information on our side matching is by type name (dive::AutopilotStatus, ...), no
# type object is ever looked up, and the reply parser never runs. The cost: generic tools cannot
# discover our types from the wire (they need the IDL); the project uses none.
if(NOT COMMAND idlc_generate)
  find_package(CycloneDDS REQUIRED)
endif()

idlc_generate(TARGET dive_idl_sources FILES dive.idl NO_TYPE_INFO)

# idlc_generate makes an INTERFACE library whose dive.c would be compiled again inside every
# target that links it (and, transitively, inside every target linking those). Wrap it in one
# static library so the generated C is compiled once. It compiles cleanly under the project's
# -Wall -Wextra -Werror, so no warning is relaxed here.
add_library(dive_idl STATIC)
target_link_libraries(dive_idl PRIVATE dive_idl_sources PUBLIC CycloneDDS::ddsc)
target_include_directories(dive_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
