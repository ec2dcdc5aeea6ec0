# calibration/: plain C++17 + Eigen (no deal.II). It writes the parameters.json of the `table`
# coefficient law, whose schema lives in constitutive/coefficient_laws/table_file.h.
file(GLOB_RECURSE GF_CALIBRATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(grainflow_calibration ${GF_CALIBRATION_SOURCES})
target_link_libraries(grainflow_calibration PUBLIC grainflow_constitutive grainflow_common
                      Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
option(GRAINFLOW_CALIBRATION_WITH_DEM "embedded DEM sweep in grainflow calibrate" ON)
if(GRAINFLOW_CALIBRATION_WITH_DEM AND TARGET grainflow_dem)
  get_target_property(GF_DEM_TYPE grainflow_dem TYPE)
  if(NOT GF_DEM_TYPE STREQUAL "INTERFACE_LIBRARY" AND EXISTS ${PROJECT_SOURCE_DIR}/dem/api.h)
    target_link_libraries(grainflow_calibration PUBLIC grainflow_dem)
    target_compile_definitions(grainflow_calibration PUBLIC GRAINFLOW_HAVE_DEM_API=1)
  endif()
endif()
# NLopt (Debian libnlopt-dev): the global phase of the structure fit (global_search.h); without
# it the fit falls back to quasi-random (Halton) starts.
find_package(NLopt QUIET)
if(TARGET NLopt::nlopt)
  target_link_libraries(grainflow_calibration PRIVATE NLopt::nlopt)
  target_compile_definitions(grainflow_calibration PRIVATE GRAINFLOW_HAVE_NLOPT=1)
  message(STATUS "calibration: NLopt found, the structure fit's global phase is MLSL")
else()
  message(STATUS "calibration: NLopt not found, the structure fit's global phase is quasi-random starts")
endif()
