# Only fem/ and app/ include deal.II headers.
file(GLOB_RECURSE GF_FEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(GF_FEM_SOURCES)
  add_library(grainflow_fem ${GF_FEM_SOURCES})
  target_link_libraries(grainflow_fem PUBLIC grainflow_constitutive grainflow_common)
  target_link_libraries(grainflow_fem PUBLIC grainflow_dealii)
  # The Newton matrix's band LU (fem/common/banded_lu.h): LAPACK, which deal.II depends on.
  find_package(LAPACK REQUIRED)
  target_link_libraries(grainflow_fem PRIVATE LAPACK::LAPACK)
else()
  add_library(grainflow_fem INTERFACE)
endif()
