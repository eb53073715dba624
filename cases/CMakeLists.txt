# cases: protocols, analysis, parameter files and the demfem executable.
file(GLOB CASES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
# The git commit of the sources, refreshed at every build (run.json).
set(build_commit_file ${CMAKE_CURRENT_BINARY_DIR}/build_commit.cc)
add_custom_target(demfem_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${build_commit_file} -P ${CMAKE_CURRENT_SOURCE_DIR}/build_commit.cmake
  BYPRODUCTS ${build_commit_file}
  COMMENT "Reading the git commit of the sources")
add_library(cases STATIC ${CASES_SOURCES} ${build_commit_file})
add_dependencies(cases demfem_build_commit)
target_include_directories(cases PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cases dem io coupling Eigen3::Eigen)
target_compile_definitions(cases PRIVATE
  DEMFEM_PYTHON="${DEMFEM_PYTHON}"
  DEMFEM_PLOT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plots")
demfem_use_deal_ii(cases)
# What run.json says of the build: the compiler, the project's flags and
# deal.II's (as demfem_use_deal_ii passes them), the build type.
string(REPLACE " -g " " " deal_ii_flags " ${DEAL_II_CXX_FLAGS} ${DEAL_II_CXX_FLAGS_RELEASE} ")
string(REPLACE " -O2 " " " deal_ii_flags "${deal_ii_flags}")
string(STRIP "${deal_ii_flags}" deal_ii_flags)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/source/build_info.cc
  PROPERTIES COMPILE_DEFINITIONS
  "DEMFEM_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";DEMFEM_FLAGS=\"${DEMFEM_BUILD_FLAGS}\";DEMFEM_DEAL_II_FLAGS=\"${deal_ii_flags}\";DEMFEM_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";DEMFEM_VERSION=\"${PROJECT_VERSION}\"")

add_executable(demfem app/demfem.cc)
target_link_libraries(demfem cases)
demfem_use_deal_ii(demfem)
