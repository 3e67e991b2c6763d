# tests of coordinator/
dpw_test(scheduler_test scheduler_test.cc LIBS dpw_scheduler)
dpw_test(store_test store_test.cc LIBS dpw_store dpw_envs)
dpw_test(store_edges_test store_edges_test.cc LIBS dpw_store dpw_envs)
dpw_test(status_test status_test.cc LIBS dpw_coordinator)
dpw_test(store_concurrency_test store_concurrency_test.cc LIBS dpw_store dpw_envs Threads::Threads)
dpw_test(stats_test stats_test.cc LIBS dpw_coordinator)
dpw_test(compare_test compare_test.cc LIBS dpw_coordinator nlohmann_json::nlohmann_json)
dpw_test(plot_test plot_test.cc LIBS dpw_coordinator)
