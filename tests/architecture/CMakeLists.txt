# The layering of DESIGN.md §1, checked on the configured link graph and on the sources'
# includes: scripts/check_layers.sh (architecture.layers).
include(${PROJECT_SOURCE_DIR}/cmake/AerobatLayers.cmake)
set(AEROBAT_MODULE_GRAPH ${CMAKE_BINARY_DIR}/aerobat_module_graph.txt)
aerobat_write_module_graph(${AEROBAT_MODULE_GRAPH}
  core model middleware dds sim estimation mapping planning control worlds app)
add_test(NAME architecture.layers
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh ${AEROBAT_MODULE_GRAPH} ${PROJECT_SOURCE_DIR})
