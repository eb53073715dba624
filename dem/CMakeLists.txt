# dem: the 2D DEM core. Plain C++17 and OpenMP; it never includes deal.II and
# writes no files (io/ does).
file(GLOB DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(dem STATIC ${DEM_SOURCES})
target_include_directories(dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dem PUBLIC OpenMP::OpenMP_CXX)
set_target_properties(dem PROPERTIES POSITION_INDEPENDENT_CODE ON)
demfem_module_flags(dem)
# A build for the generic x86-64 carries the pair kernels once more for AVX2
# (pair_forces.cc, dem/kernel_set.h); a build for a chosen instruction set has
# its own kernels only.
if(DEMFEM_AVX2_KERNELS AND NOT DEMFEM_ARCH_FLAGS AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  target_compile_definitions(dem PRIVATE DEM_AVX2_KERNELS)
endif()
