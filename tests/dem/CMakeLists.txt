demfem_add_tests(dem dem)
