# Fault tests (issues 4 and 9): the C++ ones (*_test.cpp -> test_faults) and the real-binary, real-signal
# cases of fault_tests.sh, one CTest test each (exit 77 = skipped, e.g. no tmpfs mount allowed).
platoon_test_folder(faults)

set(platoon_fault_cases kill9_resume sigint sigterm sigint_in_job sigint_long_samples
    damaged_blocks odd_cache_entries tmp_leftovers stale_job_files failing_job sweep_stdin
    same_name readonly_cache sigterm_figures deep_json unwritable_output full_disk
    readonly_mid_sweep many_jobs_flat_memory
    signals_every_phase sigint_figures huge_platoon out_of_memory mpi_signals_and_errors
    dry_run_huge)
foreach(case ${platoon_fault_cases})
  add_test(NAME faults/${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_tests.sh $<TARGET_FILE:platoon> ${case})
  # RUN_SERIAL: the signal and timing cases must not share the 2 cores with other tests.
  set_tests_properties(faults/${case} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                       LABELS faults)
endforeach()
