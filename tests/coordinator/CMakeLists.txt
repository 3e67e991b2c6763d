# tests of coordinator/
dpw_test(scheduler_test scheduler_test.cc LIBS dpw_scheduler)
dpw_test(store_test store_test.cc LIBS dpw_store dpw_envs)
dpw_test(store_concurrency_test store_concurrency_test.cc LIBS dpw_store dpw_envs Threads::Threads)
