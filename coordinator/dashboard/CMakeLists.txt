# dashboard: the web page and JSON API over a results DB (cpp-httplib; Chart.js and the
# page embedded at build time). Reads the store through the analysis library only.
set(DPW_DASHBOARD_ASSETS
  "/=text/html=${CMAKE_CURRENT_SOURCE_DIR}/web/index.html"
  "/static/dashboard.js=text/javascript=${CMAKE_CURRENT_SOURCE_DIR}/web/dashboard.js"
  "/static/dashboard.css=text/css=${CMAKE_CURRENT_SOURCE_DIR}/web/dashboard.css"
  "/static/chart.min.js=text/javascript=${DPW_CHARTJS}"
)
set(asset_files)
foreach(entry IN LISTS DPW_DASHBOARD_ASSETS)
  string(REGEX REPLACE "^.*=" "" f "${entry}")
  list(APPEND asset_files "${f}")
endforeach()
if(NOT EXISTS "${DPW_CHARTJS}")
  message(FATAL_ERROR "Chart.js not found at ${DPW_CHARTJS} (Debian: libjs-chart.js; or -DDPW_CHARTJS=FILE)")
endif()
# Entries joined with "|": a ";" would split the argument of the custom command.
string(REPLACE ";" "|" assets_arg "${DPW_DASHBOARD_ASSETS}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc
  COMMAND ${CMAKE_COMMAND} "-DASSETS=${assets_arg}"
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${asset_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the dashboard's page, script and Chart.js"
  VERBATIM)

add_library(dpw_dashboard
  api.cc
  assets.cc
  reply_cache.cc
  server.cc
  ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cc
)
dpw_cold_sources(api.cc server.cc)
target_include_directories(dpw_dashboard PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_dashboard PUBLIC dpw_analysis dpw_store dpw_common
                      PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
