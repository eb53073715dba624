# cases: protocols, analysis, parameter files and the demfem executable.
file(GLOB CASES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(cases STATIC ${CASES_SOURCES})
target_include_directories(cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cases dem Eigen3::Eigen)
if(TARGET coupling)
  target_link_libraries(cases coupling)
  target_compile_definitions(cases PUBLIC DEMFEM_WITH_COUPLING)
endif()
target_compile_definitions(cases PRIVATE
  DEMFEM_PYTHON="${DEMFEM_PYTHON}"
  DEMFEM_PLOT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")
demfem_use_deal_ii(cases)

add_executable(demfem app/demfem.cc)
target_link_libraries(demfem cases)
demfem_use_deal_ii(demfem)
