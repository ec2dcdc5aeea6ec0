# One GoogleTest executable per module (tests/unit/<module>/*.cc); ctest sees every test.
include(GoogleTest)
# OpenMP where the modules use it: the tests set the thread count (omp_set_num_threads).
find_package(OpenMP COMPONENTS CXX)
foreach(module constitutive dem calibration fem app)
  file(GLOB GF_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${module}/*.cc)
  if(GF_TEST_SOURCES)
    add_executable(test_${module} ${GF_TEST_SOURCES})
    target_link_libraries(test_${module} PRIVATE grainflow_${module} GTest::gtest GTest::gtest_main)
    if(OpenMP_CXX_FOUND)
      target_link_libraries(test_${module} PRIVATE OpenMP::OpenMP_CXX)
    endif()
    if(module STREQUAL "fem" OR module STREQUAL "app")
  target_link_libraries(test_${module} PRIVATE grainflow_dealii)
    endif()
    target_compile_definitions(test_${module} PRIVATE
      GRAINFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRAINFLOW_BINARY="$<TARGET_FILE:grainflow>")
    gtest_discover_tests(test_${module} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${module})
  endif()
endforeach()

# Scene fuzzing (tests/fuzz/fuzz.py, docs/reliability.md): a short fixed-seed run; the long
# run is scripts/fuzz_long.sh.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME fuzz_short
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz.py --binary $<TARGET_FILE:grainflow>
                   --seed 1 --count 24 --timeout 20 --jobs 2)
  set_tests_properties(fuzz_short PROPERTIES LABELS fuzz TIMEOUT 120)
endif()

# kill -9 and rerun (scripts/kill_rerun.sh, docs/reliability.md): one kill per command on the
# small scenes of tests/faults/; the outputs must equal those of an uninterrupted run.
add_test(NAME kill_rerun_short COMMAND ${PROJECT_SOURCE_DIR}/scripts/kill_rerun.sh $<TARGET_FILE:grainflow> 1 1)
set_tests_properties(kill_rerun_short PROPERTIES LABELS faults TIMEOUT 120 ENVIRONMENT KILL_RERUN_SHORT=1)

# The installed tree: find_package(grainflow) from an external project that calls the point
# driver. -DGRAINFLOW_TEST_INSTALL=OFF leaves it out (it configures and builds a project).
option(GRAINFLOW_TEST_INSTALL "test cmake --install and find_package(grainflow)" ON)
if(GRAINFLOW_TEST_INSTALL)
  add_test(NAME install_find_package
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK=${PROJECT_BINARY_DIR}/install_test -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run.cmake)
  set_tests_properties(install_find_package PROPERTIES LABELS install TIMEOUT 300)
endif()
