# Benchmarks: built, never run by ctest. Every bench_*.cc is one executable.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
foreach(source ${sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} cases fem)
  demfem_use_deal_ii(${name})
endforeach()
