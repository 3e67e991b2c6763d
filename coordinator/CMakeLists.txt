# coordinator: the sweep service (service/), the store (store/: all SQL), the spec
# (spec/), the statistics (stats/), what reads results (analysis/, dashboard/) and the
# commands (commands/, one file each); dpw-coordinator.
add_subdirectory(stats)
add_subdirectory(adaptive)
add_subdirectory(spec)
add_subdirectory(store)
add_subdirectory(service)
add_subdirectory(analysis)
add_subdirectory(dashboard)
# The commands (commands/, one file each) over the service and the results side. (envs only for validating task names and parameters.)
set(DPW_COMMAND_SOURCES
  commands/cli.cc
  commands/commands.cc
  commands/compare_command.cc
  commands/dashboard_command.cc
  commands/delete_command.cc
  commands/export_command.cc
  commands/lifecycle.cc
  commands/list_command.cc
  commands/note_command.cc
  commands/plot_command.cc
  commands/results_command.cc
  commands/resume_command.cc
  commands/run_session.cc
  commands/security_command.cc
  commands/show_command.cc
  commands/status_command.cc
  commands/sweep_command.cc
  commands/tag_command.cc
)
add_library(dpw_coordinator
  ${DPW_COMMAND_SOURCES}
)
dpw_cold_sources(${DPW_COMMAND_SOURCES} main.cc)
target_link_libraries(dpw_coordinator PUBLIC dpw_service dpw_scheduler dpw_coordinator_intake dpw_dashboard dpw_analysis dpw_store dpw_idl dpw_envs dpw_security dpw_common
                                      CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json)

add_executable(dpw-coordinator main.cc)
target_link_libraries(dpw-coordinator PRIVATE dpw_coordinator)
install(TARGETS dpw-coordinator RUNTIME DESTINATION bin)
