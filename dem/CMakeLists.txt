# dem: the 2D DEM core. Plain C++17 and OpenMP; it never includes deal.II and
# writes no files (io/ does).
file(GLOB DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(dem STATIC ${DEM_SOURCES})
target_include_directories(dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dem PUBLIC OpenMP::OpenMP_CXX)
set_target_properties(dem PROPERTIES POSITION_INDEPENDENT_CODE ON)
demfem_module_flags(dem)
