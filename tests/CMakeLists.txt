# Test suite: GoogleTest executables registered with ctest, one folder per module.
find_package(GTest REQUIRED)
include(GoogleTest)

# demfem_add_tests(<label> [USES_DEAL_II] <libraries...>): every test_*.cc in
# the calling folder becomes one executable; its TESTs are registered with
# ctest under <label>.
function(demfem_add_tests label)
  cmake_parse_arguments(arg "USES_DEAL_II" "" "" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    set(target ${label}_${name})
    add_executable(${target} ${source})
    target_link_libraries(${target} ${arg_UNPARSED_ARGUMENTS} GTest::gtest GTest::gtest_main)
    if(arg_USES_DEAL_II)
      demfem_use_deal_ii(${target})
    endif()
    target_compile_definitions(${target} PRIVATE
      DEMFEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      DEMFEM_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${target}
      DISCOVERY_MODE PRE_TEST
      PROPERTIES LABELS ${label}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endforeach()
endfunction()

add_subdirectory(dem)
add_subdirectory(io)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(cases)

# Every document a source or doc file cites exists, with the section it
# cites; the self-test shows that the check fails on made-up bad citations.
add_test(NAME DocumentCitations COMMAND ${DEMFEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/check_citations.py ${PROJECT_SOURCE_DIR})
set_tests_properties(DocumentCitations PROPERTIES LABELS case)
add_test(NAME DocumentCitationsSelfTest COMMAND ${DEMFEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/check_citations.py --self-test)
set_tests_properties(DocumentCitationsSelfTest PROPERTIES LABELS case)

if(DEMFEM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
