file(GLOB_RECURSE GF_CONSTITUTIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(grainflow_constitutive ${GF_CONSTITUTIVE_SOURCES})
target_link_libraries(grainflow_constitutive PUBLIC grainflow_common Eigen3::Eigen SUNDIALS::cvode_shared
                      nlohmann_json::nlohmann_json)
