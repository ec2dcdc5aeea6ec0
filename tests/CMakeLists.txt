# One GoogleTest executable per module (tests/unit/<module>/*.cc); ctest sees every test.
include(GoogleTest)
foreach(module constitutive dem calibration fem app)
  file(GLOB GF_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${module}/*.cc)
  if(GF_TEST_SOURCES)
    add_executable(test_${module} ${GF_TEST_SOURCES})
    target_link_libraries(test_${module} PRIVATE grainflow_${module} GTest::gtest GTest::gtest_main)
    if(module STREQUAL "fem" OR module STREQUAL "app")
  target_link_libraries(test_${module} PRIVATE grainflow_dealii)
    endif()
    target_compile_definitions(test_${module} PRIVATE
      GRAINFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRAINFLOW_BINARY="$<TARGET_FILE:grainflow>")
    gtest_discover_tests(test_${module} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${module})
  endif()
endforeach()
