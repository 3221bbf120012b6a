# The distributed sweep (issue 5): unit tests of chunks, launcher detection and shard merging
# (always built), and scripts that run real sweeps through `platoon` under mpirun (only with MPI)
# and as shards merged back (always).
platoon_test_folder(mpi)

find_program(PLATOON_BASH bash)
add_test(NAME mpi/shards_then_merge
         COMMAND ${PLATOON_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep_test.sh shards $<TARGET_FILE:platoon>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(mpi/shards_then_merge PROPERTIES TIMEOUT 300)

if(PLATOON_HAVE_MPI)
  find_program(PLATOON_MPIEXEC NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
  add_test(NAME mpi/precision_progress
           COMMAND ${PLATOON_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_progress_test.sh $<TARGET_FILE:platoon>
                   ${PROJECT_SOURCE_DIR} ${PLATOON_MPIEXEC})
  set_tests_properties(mpi/precision_progress PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
  add_test(NAME mpi/ranks_1_2_3
           COMMAND ${PLATOON_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep_test.sh ranks $<TARGET_FILE:platoon>
                   ${PROJECT_SOURCE_DIR} ${PLATOON_MPIEXEC})
  add_test(NAME mpi/interrupt_and_resume
           COMMAND ${PLATOON_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep_test.sh interrupt $<TARGET_FILE:platoon>
                   ${PROJECT_SOURCE_DIR} ${PLATOON_MPIEXEC})
  add_test(NAME mpi/importance_sampling
           COMMAND ${PLATOON_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep_test.sh importance $<TARGET_FILE:platoon>
                   ${PROJECT_SOURCE_DIR} ${PLATOON_MPIEXEC})
  # several ranks on 2 cores: not beside other tests
  set_tests_properties(mpi/ranks_1_2_3 mpi/interrupt_and_resume mpi/importance_sampling
                       PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endif()
