# coordinator: scheduler, results store (all SQL), DDS side, queries, plots; dpw-coordinator.
# The sweep service is the subject of its own issue; until it lands this target only
# carries the dependencies the coordinator will build on.
add_library(dpw_coordinator INTERFACE)
target_link_libraries(dpw_coordinator INTERFACE dpw_common dpw_idl SQLite::SQLite3 spdlog::spdlog
                                                nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
