cmake_minimum_required(VERSION 3.18)
project(grainflow LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Libraries are shared so that every registered implementation (static registration in its
# own .cc) is linked in.
set(BUILD_SHARED_LIBS ON)
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)
find_package(Threads REQUIRED)
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} /usr/share/cmake/deal.II)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# deal.II as a plain interface target, so fem/ and app/ can use keyword target_link_libraries.
add_library(grainflow_dealii INTERFACE)
target_link_libraries(grainflow_dealii INTERFACE ${DEAL_II_TARGET_RELEASE})
target_include_directories(grainflow_dealii SYSTEM INTERFACE ${DEAL_II_INCLUDE_DIRS})
target_compile_definitions(grainflow_dealii INTERFACE ${DEAL_II_USER_DEFINITIONS} ${DEAL_II_USER_DEFINITIONS_RELEASE})
target_compile_options(grainflow_dealii INTERFACE -Wno-unused-local-typedefs)

include(CTest)
enable_testing()

add_subdirectory(common)
add_subdirectory(constitutive)
add_subdirectory(dem)
add_subdirectory(calibration)
add_subdirectory(fem)
add_subdirectory(app)
add_subdirectory(tests)
add_subdirectory(benchmarks)
