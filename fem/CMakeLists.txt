# fem: the deal.II elastic frame (platens and membrane). Knows nothing of grains.
# Targets that use deal.II take target_link_libraries without keywords:
# deal_ii_setup_target (9.4) uses that signature.
file(GLOB FEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(fem STATIC ${FEM_SOURCES})
target_include_directories(fem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
demfem_use_deal_ii(fem)
target_link_libraries(fem Eigen3::Eigen OpenMP::OpenMP_CXX)
