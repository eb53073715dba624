demfem_add_tests(fem USES_DEAL_II fem)
