# tests of coordinator/
dpw_test(scheduler_test scheduler_test.cc LIBS dpw_scheduler)
