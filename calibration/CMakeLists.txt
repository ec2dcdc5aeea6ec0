# calibration/: plain C++17 + Eigen (no deal.II). The parameters.json schema is a leaf library
# of its own (common + nlohmann-json only) because the `table` coefficient law in
# grainflow_constitutive reads it, and calibration itself depends on constitutive.
add_library(grainflow_parameters_file parameters_file.cc)
target_link_libraries(grainflow_parameters_file PUBLIC grainflow_common nlohmann_json::nlohmann_json)
target_link_libraries(grainflow_constitutive PUBLIC grainflow_parameters_file)

file(GLOB_RECURSE GF_CALIBRATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER GF_CALIBRATION_SOURCES EXCLUDE REGEX ".*/parameters_file\\.cc$")
add_library(grainflow_calibration ${GF_CALIBRATION_SOURCES})
target_link_libraries(grainflow_calibration PUBLIC grainflow_constitutive grainflow_parameters_file grainflow_common
                      Eigen3::Eigen Threads::Threads)
option(GRAINFLOW_CALIBRATION_WITH_DEM "embedded DEM sweep in grainflow calibrate" ON)
if(GRAINFLOW_CALIBRATION_WITH_DEM AND TARGET grainflow_dem)
  get_target_property(GF_DEM_TYPE grainflow_dem TYPE)
  if(NOT GF_DEM_TYPE STREQUAL "INTERFACE_LIBRARY" AND EXISTS ${PROJECT_SOURCE_DIR}/dem/api.h)
    target_link_libraries(grainflow_calibration PUBLIC grainflow_dem)
    target_compile_definitions(grainflow_calibration PUBLIC GRAINFLOW_HAVE_DEM_API=1)
  endif()
endif()
