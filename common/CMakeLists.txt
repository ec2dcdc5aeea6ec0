add_library(grainflow_common parameters.cc io.cc shear_history.cc run_format.cc output_set.cc json_output.cc messages.cc
                             prm_scan.cc budget.cc csv_table.cc)
target_include_directories(grainflow_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/grainflow>)
target_link_libraries(grainflow_common PUBLIC nlohmann_json::nlohmann_json)
