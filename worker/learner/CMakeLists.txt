# learner: DPW Q-learning (pure; depends on common and the header-only env vocabulary).
add_library(dpw_learner widening_schedule.cc)
target_include_directories(dpw_learner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dpw_learner PUBLIC dpw_common)
