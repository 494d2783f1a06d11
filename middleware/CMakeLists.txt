file(GLOB AEROBAT_MIDDLEWARE_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
aerobat_add_module(middleware
  SOURCES ${AEROBAT_MIDDLEWARE_SRCS}
  PUBLIC_DEPS aerobat::core Threads::Threads
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

# aerobat::dds: the IDL types of DESIGN.md §6 and a thin RAII wrapper over the Cyclone DDS C API.
add_subdirectory(dds)

# aerobat::mcap: the MCAP flight-log writer (no threads, no DDS; zstd/lz4/zlib only).
add_subdirectory(mcap)
