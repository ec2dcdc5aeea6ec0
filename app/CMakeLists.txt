# The grainflow executable: one file per subcommand (cmd_*.cc), registered by name, and the
# orchestration above the modules: app/calibrate/ runs the DEM sweeps and the structure study of
# `grainflow calibrate` through calibration/'s fits and writes their reports.
file(GLOB GF_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/calibrate/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/map/*.cc)
list(FILTER GF_APP_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
add_library(grainflow_app ${GF_APP_SOURCES})
target_link_libraries(grainflow_app PUBLIC grainflow_fem grainflow_calibration grainflow_dem grainflow_constitutive grainflow_common
                      Threads::Threads)
target_link_libraries(grainflow_app PUBLIC grainflow_dealii)
# The embedded DEM sweep of `grainflow calibrate` (app/calibrate/sweep.h) needs the DEM's run API.
option(GRAINFLOW_CALIBRATION_WITH_DEM "embedded DEM sweep in grainflow calibrate" ON)
if(GRAINFLOW_CALIBRATION_WITH_DEM AND TARGET grainflow_dem)
  get_target_property(GF_DEM_TYPE grainflow_dem TYPE)
  if(NOT GF_DEM_TYPE STREQUAL "INTERFACE_LIBRARY" AND EXISTS ${PROJECT_SOURCE_DIR}/dem/api.h)
    target_compile_definitions(grainflow_app PUBLIC GRAINFLOW_HAVE_DEM_API=1)
  endif()
endif()
add_executable(grainflow main.cc)
target_link_libraries(grainflow PRIVATE grainflow_app)
target_link_libraries(grainflow PRIVATE grainflow_dealii)
