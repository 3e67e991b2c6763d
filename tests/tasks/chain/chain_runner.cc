// The chain's worker side: RunJobOn instantiated for Chain.
#include "tests/tasks/chain/chain.h"
#include "worker/job/task_runner.h"

DPW_REGISTER_TASK_RUNNER(chain, &::dpw::ChainSchema, ::dpw::Chain, ::dpw::ChainConfig);
