# io: output and restart files (checkpoints, particle snapshots for ParaView,
# HDF5 time histories) and the one atomic-file layer every writer uses.
# Between dem/ and cases/: it reads dem's types; it never includes deal.II.
file(GLOB IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(io STATIC ${IO_SOURCES})
target_include_directories(io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(io PUBLIC dem PRIVATE ${HDF5_C_LIBRARIES} MPI::MPI_C)
target_include_directories(io PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(io PRIVATE ${HDF5_C_DEFINITIONS})
set_target_properties(io PROPERTIES POSITION_INDEPENDENT_CODE ON)
demfem_module_flags(io)
