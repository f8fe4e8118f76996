# scripts/slurm/ against a real single-node Slurm started from the Debian packages (slurm-wlm, munge);
# ctest label `slurm`, about 20 s. Skipped (exit 77), saying why, without root or those packages.
add_test(NAME slurm_job_array COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:teleassist>)
set_tests_properties(slurm_job_array PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 300)
