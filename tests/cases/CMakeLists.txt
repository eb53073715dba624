demfem_add_tests(case USES_DEAL_II cases)

# The parameter reference of README.md matches the executable.
add_test(NAME ReadmeParameterReference
  COMMAND ${DEMFEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/update-readme-parameters
          --check ${PROJECT_BINARY_DIR})
set_tests_properties(ReadmeParameterReference PROPERTIES LABELS case)
