# dem: the 2D DEM core. Plain C++17; it never includes deal.II.
file(GLOB DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/source/laws/*.cc)
add_library(dem STATIC ${DEM_SOURCES})
target_include_directories(dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dem PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen
  PRIVATE ${HDF5_C_LIBRARIES} MPI::MPI_C)
target_include_directories(dem PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(dem PRIVATE ${HDF5_C_DEFINITIONS})
set_target_properties(dem PROPERTIES POSITION_INDEPENDENT_CODE ON)
demfem_module_flags(dem)
