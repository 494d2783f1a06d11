# aerobat::dds — the DDS topic types (middleware/idl/aerobat_msg.idl, compiled by idlc_generate
# into C) and a thin C++ wrapper over the Cyclone DDS C API (participant pinned to one network
# interface, typed writers/readers, the QoS of every topic). Only the telemetry task and
# `aerobat monitor` use it (DESIGN.md §6).
enable_language(C)
idlc_generate(TARGET aerobat_dds_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/../idl/aerobat_msg.idl
              DEFAULT_EXTENSIBILITY final)
file(GLOB AEROBAT_DDS_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The generated .c is compiled once, into this library; the generated header (aerobat_msg.h)
# is part of its public interface. (The INTERFACE target idlc_generate also makes is unused.)
aerobat_add_module(dds
  SOURCES ${AEROBAT_DDS_SRCS} ${CMAKE_CURRENT_BINARY_DIR}/aerobat_msg.c
  PUBLIC_DEPS aerobat::core CycloneDDS::ddsc)
target_include_directories(aerobat_dds SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(aerobat_dds aerobat_dds_idl_generate)
# Generated code: not held to the project's warning flags.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/aerobat_msg.c PROPERTIES COMPILE_OPTIONS "-w")
