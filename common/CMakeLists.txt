add_library(grainflow_common parameters.cc io.cc shear_history.cc run_format.cc)
target_include_directories(grainflow_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(grainflow_common PUBLIC nlohmann_json::nlohmann_json)
