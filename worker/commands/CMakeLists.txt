# commands: dpw-worker's commands — serve (the default), run-one, render.
add_library(dpw_worker_commands
  render_command.cc
  run_one_command.cc
  serve_command.cc
)
dpw_cold_sources(render_command.cc run_one_command.cc serve_command.cc)
target_link_libraries(dpw_worker_commands PUBLIC dpw_worker_service dpw_worker CLI11::CLI11
                                          PRIVATE nlohmann_json::nlohmann_json)
