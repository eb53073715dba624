# demfem: coupled DEM–FEM model of the dynamic triaxial section.
cmake_minimum_required(VERSION 3.16)

# Release unless asked otherwise (deal.II would default to Debug).
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug or Release")
endif()
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
deal_ii_initialize_cached_variables()

project(demfem LANGUAGES C CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

option(DEMFEM_NATIVE "Optimise for the build machine (-march=native)" ON)
set(DEMFEM_MARCH "" CACHE STRING
  "Target instruction set (-march=VALUE, e.g. x86-64-v3 for AVX2 and FMA); overrides DEMFEM_NATIVE")
option(DEMFEM_AVX2_KERNELS
  "In a build for the generic x86-64 (DEMFEM_NATIVE=OFF, no DEMFEM_MARCH), carry the pair kernels once more for AVX2, taken on CPUs that have it (dem/kernel_set.h)" ON)
option(DEMFEM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DEMFEM_BUILD_BENCHMARKS "Build the benchmarks in tests/bench" ON)

foreach(feature MPI TRILINOS HDF5)
  if(NOT DEAL_II_WITH_${feature})
    message(FATAL_ERROR "deal.II must be built with ${feature}")
  endif()
endforeach()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# deal.II links the MPI build of HDF5; every module uses the same one.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "the MPI build of HDF5 is needed (Debian: libhdf5-openmpi-dev, pulled in by libdeal.ii-dev)")
endif()
# The interpreter that runs the plot scripts: Debian's python3 carries
# python3-matplotlib and python3-numpy.
find_program(DEMFEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT DEMFEM_PYTHON)
  find_program(DEMFEM_PYTHON NAMES python3 REQUIRED)
endif()

# Optimisation for every target (deal.II's own flags follow on the targets
# that use it, less their -O2: demfem_use_deal_ii).
set(DEMFEM_WARNINGS -Wall -Wextra -Wpedantic)
set(DEMFEM_ARCH_FLAGS "")
if(DEMFEM_MARCH)
  set(DEMFEM_ARCH_FLAGS -march=${DEMFEM_MARCH})
elseif(DEMFEM_NATIVE)
  set(DEMFEM_ARCH_FLAGS -march=native)
endif()
# The same bits from every build and instruction set (README.md,
# "Reproducibility"; doc/design.md §3):
# - no fused multiply-add: the rounding of a*b + c must not depend on whether
#   the target has FMA or on which copy of an inline function the linker
#   keeps;
# - no basic-block SLP vectorisation: GCC 12 fuses the multiplies and the
#   alternating subtract/add of a 2D rotation into vfmaddsub on FMA targets
#   despite -ffp-contract=off (the loop vectoriser, which does the work, is
#   kept; the test NoFusedOperationsNorLibmCalls checks the binary);
# - Eigen without explicit SIMD: its packet width and FMA intrinsics follow
#   the instruction set and change the order of its sums.
set(DEMFEM_EXACT_FLAGS -ffp-contract=off)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND DEMFEM_EXACT_FLAGS -fno-tree-slp-vectorize)
endif()
# Math functions do not set errno (nothing reads it after them), so loops
# that call std::sqrt vectorise.
set(DEMFEM_MATH_FLAGS -fno-math-errno)
add_compile_options($<$<CONFIG:Release>:-O3> ${DEMFEM_ARCH_FLAGS}
  ${DEMFEM_EXACT_FLAGS} ${DEMFEM_MATH_FLAGS})
add_compile_definitions(EIGEN_DONT_VECTORIZE)
# The project's own flags, as run.json reports them (cases/CMakeLists.txt).
string(JOIN " " DEMFEM_BUILD_FLAGS $<$<CONFIG:Release>:-O3> ${DEMFEM_ARCH_FLAGS}
  ${DEMFEM_EXACT_FLAGS} ${DEMFEM_MATH_FLAGS} -DEIGEN_DONT_VECTORIZE)
if(DEMFEM_SANITIZE)
  add_compile_options(-g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The one place deal.II is attached to a target (9.4 has no imported target;
# from 9.5 on this becomes target_link_libraries(<t> dealii::dealii)).
function(demfem_use_deal_ii target)
  # deal.II's flags carry -g; it only slows the build of deal.II-heavy files.
  string(REPLACE " -g " " " DEAL_II_CXX_FLAGS " ${DEAL_II_CXX_FLAGS} ")
  # Its -O2 (Debian's build flags) would override the -O3 above: at -O2
  # GCC 12 vectorises only loops that need no run-time checks.
  string(REPLACE " -O2 " " " DEAL_II_CXX_FLAGS "${DEAL_II_CXX_FLAGS}")
  string(REPLACE "-O2 " "" DEAL_II_CXX_FLAGS_RELEASE "${DEAL_II_CXX_FLAGS_RELEASE} ")
  deal_ii_setup_target(${target})
  # deal.II 9.4's headers use Boost.Bind's global placeholders, which Boost
  # keeps only with a printed deprecation note unless this is defined.
  target_compile_definitions(${target} PRIVATE BOOST_BIND_GLOBAL_PLACEHOLDERS)
endfunction()

function(demfem_module_flags target)
  target_compile_options(${target} PRIVATE ${DEMFEM_WARNINGS})
endfunction()

enable_testing()

add_subdirectory(dem)
add_subdirectory(io)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(cases)
add_subdirectory(tests)
