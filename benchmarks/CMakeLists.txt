# Benchmarks are programs, not tests: they print work-precision tables and ratios against a
# peer measured in the same run. Build: cmake --build build --target benchmarks
add_custom_target(benchmarks)
file(GLOB GF_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src ${GF_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} EXCLUDE_FROM_ALL ${src})
  target_link_libraries(${name} PRIVATE grainflow_app)
  target_link_libraries(${name} PRIVATE grainflow_dealii)
  add_dependencies(benchmarks ${name})
endforeach()
