# apps/: the only place that knows every module. Everything but main() lives in aerobat_app so
# tests can drive the commands in-process.
file(GLOB AEROBAT_APP_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM AEROBAT_APP_SRCS ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
# The default task timing lives in config/tasks.yaml and is compiled in (task_defaults.hpp).
set(AEROBAT_TASKS_YAML_FILE ${PROJECT_SOURCE_DIR}/config/tasks.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${AEROBAT_TASKS_YAML_FILE})
file(READ ${AEROBAT_TASKS_YAML_FILE} AEROBAT_TASKS_YAML)
configure_file(src/task_defaults_yaml.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/task_defaults_yaml.cpp @ONLY)
aerobat_add_module(app
  SOURCES ${AEROBAT_APP_SRCS} ${CMAKE_CURRENT_BINARY_DIR}/task_defaults_yaml.cpp
  PUBLIC_DEPS aerobat::core aerobat::middleware aerobat::dds aerobat::sim aerobat::estimation aerobat::mapping
              aerobat::planning aerobat::control aerobat::mcap aerobat::worlds
  PRIVATE_DEPS aerobat_opencv aerobat_octomap nlohmann_json::nlohmann_json CLI11::CLI11)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
  add_executable(aerobat src/main.cpp)
  target_link_libraries(aerobat PRIVATE aerobat_flags aerobat::app)
endif()

# aerobat-triage RUN_DIR...: the failure class of each run (failure_triage.hpp).
add_executable(aerobat-triage tools/triage_main.cpp)
target_link_libraries(aerobat-triage PRIVATE aerobat_flags aerobat::app CLI11::CLI11)

# Boost.Asio (the Foxglove WebSocket server) uses std::atomic_thread_fence, which GCC's
# ThreadSanitizer does not model and -Wtsan reports: under the tsan preset the server's files
# compile without that warning (TSan may then miss or misreport races inside Asio itself).
if(AEROBAT_SANITIZER STREQUAL "tsan")
  set_source_files_properties(src/foxglove_server.cpp PROPERTIES COMPILE_OPTIONS "-Wno-tsan")
endif()
