# The `orthodyn` command (io/cli/README.md). The target is orthodyn-cli because `orthodyn` is the
# library; the file is bin/orthodyn in the build tree and in an installed copy.
# CLI11 is header-only (Debian: libcli11-dev, 2.1.2, with a CMake config).
find_package(CLI11 2.1 CONFIG REQUIRED)

# Everything but main() is a static library, so that tests/cli can unit-test the parsers.
add_library(orthodyn-cli-objects STATIC
  base_state.cc
  command_dynamics.cc
  command_info.cc
  command_report.cc
  command_simulate.cc
  cpu_time.cc
  exit_status.cc
  json_output.cc
  number_list.cc
  progress_bar.cc
  report_csv.cc
  report_ladder.cc
  report_markdown.cc
  report_plot.cc
  report_run.cc
  robot_setup.cc
  scene_csv.cc
  scene_dynamics.cc
  scene_info.cc
  scene_simulate.cc
  simulate_batch.cc
  step_statistics.cc
  trajectory_csv.cc)
target_include_directories(orthodyn-cli-objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(orthodyn-cli-objects PUBLIC orthodyn::orthodyn CLI11::CLI11)
orthodyn_set_warnings(orthodyn-cli-objects)

add_executable(orthodyn-cli main.cc)
target_link_libraries(orthodyn-cli PRIVATE orthodyn-cli-objects)
target_compile_definitions(orthodyn-cli PRIVATE ORTHODYN_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(orthodyn-cli PROPERTIES
  OUTPUT_NAME orthodyn
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# an installed bin/orthodyn finds the installed lib/liborthodyn.so
orthodyn_set_install_rpath(orthodyn-cli)
orthodyn_set_warnings(orthodyn-cli)

install(TARGETS orthodyn-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
