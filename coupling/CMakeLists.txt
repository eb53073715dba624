# coupling: the only module that sees both grains and the FE body.
file(GLOB COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/source/*.cc)
add_library(coupling STATIC ${COUPLING_SOURCES})
target_include_directories(coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coupling dem io fem)
demfem_use_deal_ii(coupling)
