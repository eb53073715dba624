demfem_add_tests(case USES_DEAL_II cases)
