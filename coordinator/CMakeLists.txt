# coordinator: scheduler (pure), results store (all SQL, in store/), DDS side, queries;
# dpw-coordinator.
add_library(dpw_scheduler scheduler.cc)
target_include_directories(dpw_scheduler PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_scheduler PUBLIC dpw_common)
