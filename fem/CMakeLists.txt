# fem: the deal.II elastic frame (platens and membrane). Knows nothing of grains.
# Targets that use deal.II take target_link_libraries without keywords:
# deal_ii_setup_target (9.4) uses that signature.
file(GLOB FEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
if(FEM_SOURCES)
  add_library(fem STATIC ${FEM_SOURCES})
  target_include_directories(fem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  demfem_use_deal_ii(fem)
  target_link_libraries(fem Eigen3::Eigen)
  # GCC before 12.3 reports '__Y may be used uninitialized' inside
  # avx512fintrin.h wherever Eigen's AVX-512 products are inlined (the
  # intrinsics' deliberately undefined operands; GCC bug 105593). Only the
  # file with Eigen's dense factorisations (the point springs) is affected.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND
     CMAKE_CXX_COMPILER_VERSION VERSION_LESS 12.3)
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/source/elastic_body.cc
      PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
  endif()
endif()
