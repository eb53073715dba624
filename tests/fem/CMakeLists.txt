demfem_add_tests(fem USES_DEAL_II fem)

# The same executable on two ranks: 1 rank against 2 ranks (test_mpi.cc).
add_test(NAME fem_mpi_two_ranks
  COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe -np 2
          $<TARGET_FILE:fem_test_mpi>)
set_tests_properties(fem_mpi_two_ranks PROPERTIES
  LABELS fem
  PROCESSORS 2
  ENVIRONMENT OMPI_MCA_rmaps_base_oversubscribe=1
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
