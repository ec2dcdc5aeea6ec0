# The grainflow executable: one file per subcommand (cmd_*.cc), registered by name.
file(GLOB GF_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER GF_APP_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
add_library(grainflow_app ${GF_APP_SOURCES})
target_link_libraries(grainflow_app PUBLIC grainflow_fem grainflow_calibration grainflow_dem grainflow_constitutive grainflow_common)
target_link_libraries(grainflow_app PUBLIC grainflow_dealii)
add_executable(grainflow main.cc)
target_link_libraries(grainflow PRIVATE grainflow_app)
target_link_libraries(grainflow PRIVATE grainflow_dealii)
