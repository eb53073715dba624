demfem_add_tests(case USES_DEAL_II cases)

# The parameter reference of doc/parameters.md matches the executable.
add_test(NAME ReadmeParameterReference
  COMMAND ${DEMFEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/update-readme-parameters
          --check ${PROJECT_BINARY_DIR})
set_tests_properties(ReadmeParameterReference PROPERTIES LABELS case)

# The backbone, G/G_max and D plots keep every point of two sweeps in view.
add_test(NAME PlotLimitsKeepEveryPoint
  COMMAND ${DEMFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_limits.py)
set_tests_properties(PlotLimitsKeepEveryPoint PROPERTIES LABELS case)

# The loops drawn from the stress the analysis used (cyclic loading/axial
# stress), a bad run.json refused.
add_test(NAME PlotLoopsFollowTheAxialStress
  COMMAND ${DEMFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_loops.py)
set_tests_properties(PlotLoopsFollowTheAxialStress PROPERTIES LABELS case)

# The specimen picture: labels inside the figure, the FE frame's cells in
# view, a bad frame file refused.
add_test(NAME PlotSpecimenWithTheFrame
  COMMAND ${DEMFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_specimen.py)
set_tests_properties(PlotSpecimenWithTheFrame PROPERTIES LABELS case)

# The pictures of a specimen's runs drawn in one Python process
# (plot_batch.py): the scripts' own pictures, failures named and counted.
add_test(NAME PlotBatchDrawsAsTheScripts
  COMMAND ${DEMFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_batch.py)
set_tests_properties(PlotBatchDrawsAsTheScripts PROPERTIES LABELS case)

# Ensembles (K > 1 specimens): the backbone, G/G_max and D points with the
# error bars of backbone_ensemble.csv's 95 % intervals, the volumetric
# strain where the file has it, K = 1 without bars, bad files refused.
add_test(NAME PlotBackboneEnsembleErrorBars
  COMMAND ${DEMFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_ensemble.py)
set_tests_properties(PlotBackboneEnsembleErrorBars PROPERTIES LABELS case)

# The comparison of ensembles: both sides' error bars, hollow points where
# comparison.csv does not resolve the difference, the loops of specimen_01.
add_test(NAME PlotComparisonEnsembleErrorBars
  COMMAND ${DEMFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_comparison_ensemble.py)
set_tests_properties(PlotComparisonEnsembleErrorBars PROPERTIES LABELS case)

# A sweep on 2 MPI ranks gives the serial sweep's results bitwise.
add_test(NAME MpiSweepMatchesSerial
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep_test.sh $<TARGET_FILE:demfem>
          ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/data/small-sweep.prm
          ${CMAKE_CURRENT_BINARY_DIR}/mpi_sweep)
set_tests_properties(MpiSweepMatchesSerial PROPERTIES LABELS case PROCESSORS 2
  ENVIRONMENT OMPI_MCA_rmaps_base_oversubscribe=1)

# The closing line of a sweep names only the files that were written.
add_test(NAME OutputClosingLineNamesWrittenFiles
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/closing_lines_test.sh $<TARGET_FILE:demfem>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/small-sweep.prm
          ${CMAKE_CURRENT_BINARY_DIR}/closing_lines)
set_tests_properties(OutputClosingLineNamesWrittenFiles PROPERTIES LABELS case)

# What demfem run writes besides the loops: the inertial number of run.json
# recomputed, the loops used, loops.csv's volumetric and lateral columns,
# lateral_profile.csv against history.csv at the peak, the closing line.
add_test(NAME RunOutputsInertialNumberAndLateralProfile
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_outputs_test.sh $<TARGET_FILE:demfem>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/small-sweep.prm
          ${CMAKE_CURRENT_BINARY_DIR}/run_outputs ${DEMFEM_PYTHON})
set_tests_properties(RunOutputsInertialNumberAndLateralProfile PROPERTIES
  LABELS case)

# The ParaView files of an elastic run (frame .pvd and .xdmf, particles
# .xdmf) read by ParaView's own readers through pvpython (Debian paraview
# and python3-paraview, installed by tests/run).
find_program(DEMFEM_PVPYTHON NAMES pvpython pvpython3.11 pvpython3)
add_test(NAME ParaViewReadsTheRunsFiles
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview_readers_test.sh $<TARGET_FILE:demfem>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/restart-elastic.prm
          ${CMAKE_CURRENT_BINARY_DIR}/paraview_readers ${DEMFEM_PVPYTHON})
set_tests_properties(ParaViewReadsTheRunsFiles PROPERTIES LABELS "case;coupling")

# SIGKILL at random moments, restart, bitwise identical results (rigid).
add_test(NAME RestartAfterKillRigid
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.sh $<TARGET_FILE:demfem>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/restart-rigid.prm
          ${CMAKE_CURRENT_BINARY_DIR}/restart_rigid 3)
set_tests_properties(RestartAfterKillRigid PROPERTIES LABELS case)
add_test(NAME RestartAfterStopInEveryStageRigid
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stop_restart_test.sh $<TARGET_FILE:demfem>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/restart-rigid.prm
          ${CMAKE_CURRENT_BINARY_DIR}/stop_restart_rigid)
set_tests_properties(RestartAfterStopInEveryStageRigid PROPERTIES LABELS case)

# The same for the coupled model (DEM grains in the deal.II frame); the kills
# come 3 s or more after the first checkpoint, mostly in the cyclic phase.
add_test(NAME RestartAfterKillElastic
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.sh $<TARGET_FILE:demfem>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/restart-elastic.prm
          ${CMAKE_CURRENT_BINARY_DIR}/restart_elastic 2 3)
set_tests_properties(RestartAfterKillElastic PROPERTIES LABELS "case;coupling")
# Stops in the middle of every stage, the frame's consolidation included.
add_test(NAME RestartAfterStopInEveryStageElastic
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stop_restart_test.sh $<TARGET_FILE:demfem>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/restart-elastic.prm
          ${CMAKE_CURRENT_BINARY_DIR}/stop_restart_elastic)
set_tests_properties(RestartAfterStopInEveryStageElastic PROPERTIES
  LABELS "case;coupling")
# demfem compare: comparison.csv against the two sweeps' own files, the
# sweeps' n_loops, 2 MPI ranks bitwise equal to serial, the plots.
add_test(NAME CompareTableAndRanks
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compare_test.sh $<TARGET_FILE:demfem>
          ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/data/small-compare.prm
          ${CMAKE_CURRENT_BINARY_DIR}/compare ${DEMFEM_PYTHON})
set_tests_properties(CompareTableAndRanks PROPERTIES LABELS "case;coupling"
  PROCESSORS 2 ENVIRONMENT OMPI_MCA_rmaps_base_oversubscribe=1)

# An ensemble of two specimens (doc/design.md §2.11): demfem compare on 1
# and 2 ranks bitwise equal, specimen_02 = the single run with seed + 1, the
# statistics of comparison.csv and backbone_ensemble.csv from the
# specimens' files.
add_test(NAME EnsembleCompareRanksAndSpecimens
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_compare_test.sh $<TARGET_FILE:demfem>
          ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/data/small-ensemble.prm
          ${CMAKE_CURRENT_BINARY_DIR}/ensemble_compare ${DEMFEM_PYTHON})
set_tests_properties(EnsembleCompareRanksAndSpecimens PROPERTIES
  LABELS "case;coupling" PROCESSORS 2
  ENVIRONMENT OMPI_MCA_rmaps_base_oversubscribe=1)
# A rigid sweep of three specimens on 2 ranks bitwise equal to serial,
# model.json with the bootstrap intervals, backbone.csv of the means.
add_test(NAME MpiEnsembleSweepMatchesSerial
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_sweep_test.sh $<TARGET_FILE:demfem>
          ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/data/small-sweep.prm
          ${CMAKE_CURRENT_BINARY_DIR}/ensemble_sweep ${DEMFEM_PYTHON})
set_tests_properties(MpiEnsembleSweepMatchesSerial PROPERTIES LABELS case
  PROCESSORS 2 ENVIRONMENT OMPI_MCA_rmaps_base_oversubscribe=1)
# Bad `specimens` (0, -1, 1.5, 10^9, text) stop with the message, nothing
# written.
add_test(NAME EnsembleBadSpecimensStop
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_bad_input_test.sh $<TARGET_FILE:demfem>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/small-ensemble.prm
          ${CMAKE_CURRENT_BINARY_DIR}/ensemble_bad_input)
set_tests_properties(EnsembleBadSpecimensStop PROPERTIES LABELS case)

# An unknown DEMFEM_KERNELS stops demfem before it reads or writes anything.
add_test(NAME UnknownKernelSetStops
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kernel_set_bad_input_test.sh $<TARGET_FILE:demfem>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/small-ensemble.prm
          ${CMAKE_CURRENT_BINARY_DIR}/kernel_set_bad_input)
set_tests_properties(UnknownKernelSetStops PROPERTIES LABELS case)

# Reproducibility (README.md): no fused multiply-add in the project's code,
# in this build and in the DEM core compiled for AVX-512, and no call of
# libm's elementary functions.
set(fused_check_flags -O3 -std=c++17 -fopenmp ${DEMFEM_EXACT_FLAGS} ${DEMFEM_MATH_FLAGS})
foreach(dir ${PROJECT_SOURCE_DIR}/dem/include)
  list(APPEND fused_check_flags -I${dir})
endforeach()
add_test(NAME NoFusedOperationsNorLibmCalls
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fused_operations_test.sh $<TARGET_FILE:demfem>
          ${CMAKE_CXX_COMPILER} ${CMAKE_CURRENT_BINARY_DIR}/fused_check ${PROJECT_SOURCE_DIR}
          -- ${fused_check_flags})
set_tests_properties(NoFusedOperationsNorLibmCalls PROPERTIES LABELS case)

# The same bits from a build for the generic x86-64 instruction set
# (-DDEMFEM_NATIVE=OFF, built by the test in its own folder) as from this
# one: a shipped rigid case and a short elastic case, with the continuum and
# with the condensed platens, checkpoint, history and loops. It builds with
# every core: it runs alone.
add_test(NAME GenericBuildGivesTheSameBits
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build_identity_test.sh $<TARGET_FILE:demfem>
          ${PROJECT_SOURCE_DIR} ${CMAKE_BUILD_TYPE} ${CMAKE_CURRENT_BINARY_DIR}/build_identity
          ${PROJECT_SOURCE_DIR}/cases/rigid-backbone.prm
          ${CMAKE_CURRENT_SOURCE_DIR}/data/restart-elastic.prm
          ${CMAKE_CURRENT_SOURCE_DIR}/data/restart-condensed.prm)
set_tests_properties(GenericBuildGivesTheSameBits PROPERTIES LABELS case
  RUN_SERIAL TRUE TIMEOUT 1800)

# The sample law of README.md ("Extending"), extracted from the README's code
# block between its markers, so that the walk-through is compiled and tested
# (case_test_sample_law).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/README.md)
file(READ ${PROJECT_SOURCE_DIR}/README.md readme_text)
set(sample_begin "<!-- sample law: begin -->\n```cpp\n")
set(sample_end "```\n<!-- sample law: end -->")
string(FIND "${readme_text}" "${sample_begin}" begin)
string(FIND "${readme_text}" "${sample_end}" end)
if(begin EQUAL -1 OR end EQUAL -1 OR end LESS begin)
  message(FATAL_ERROR "README.md: the sample law's code block between "
    "'<!-- sample law: begin -->' and '<!-- sample law: end -->' is missing")
endif()
string(LENGTH "${sample_begin}" begin_length)
math(EXPR begin "${begin} + ${begin_length}")
math(EXPR length "${end} - ${begin}")
string(SUBSTRING "${readme_text}" ${begin} ${length} sample_law)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/readme/power_normal_law.h
  CONTENT "${sample_law}" @ONLY)
target_include_directories(case_test_sample_law PRIVATE
  ${CMAKE_CURRENT_BINARY_DIR}/readme)

# The summaries of the rate and size studies (cases/studies) on synthetic
# ensemble sweeps.
add_test(NAME StudySummaries
  COMMAND ${DEMFEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_study_summary.py)
set_tests_properties(StudySummaries PROPERTIES LABELS case)
