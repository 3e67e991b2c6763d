# envs/treasure_hunt: the Treasure Hunt task — its schema and env (treasure_hunt.cc, in
# every program through dpw_env_tasks) and its runner (treasure_hunt_runner.cc, in
# dpw-worker through dpw_worker_tasks).
target_sources(dpw_env_tasks PRIVATE treasure_hunt.cc)
target_sources(dpw_worker_tasks PRIVATE treasure_hunt_runner.cc)
