aerobat_add_test_dir(integration LIBS aerobat::app aerobat::middleware aerobat::sim aerobat::planning
  aerobat::control aerobat::estimation aerobat::mapping)
# Tests that run the `aerobat` executable find it here.
if(TARGET aerobat)
  file(GLOB int_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  foreach(src ${int_srcs})
    get_filename_component(stem ${src} NAME_WE)
    target_compile_definitions(integration_${stem} PRIVATE AEROBAT_EXE="$<TARGET_FILE:aerobat>")
    add_dependencies(integration_${stem} aerobat)
  endforeach()
endif()
# aerobat-triage's command line (CLI11): exit codes and --help.
if(TARGET aerobat-triage)
  add_test(NAME AerobatTriage.CommandLine
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/triage_cli.sh $<TARGET_FILE:aerobat-triage>)
endif()
