demfem_add_tests(coupling USES_DEAL_II coupling cases)
