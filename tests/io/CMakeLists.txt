demfem_add_tests(io io)
