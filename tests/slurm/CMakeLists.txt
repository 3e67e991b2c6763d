# scripts/slurm/sweep.sbatch on real Slurm clusters the test starts and stops: one node,
# then two nodes in network namespaces (root, Debian's slurmctld slurmd slurm-client
# munge; skipped otherwise). Label slurm; scripts/test.sh runs it once, not again under
# the sanitizers.
add_test(NAME slurm_sweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR})
set_tests_properties(slurm_sweep PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS slurm)
