cmake_minimum_required(VERSION 3.18)
project(grainflow VERSION 0.1.0 LANGUAGES C CXX)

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
# Installed: bin/grainflow and lib/libgrainflow_*.so find each other wherever the tree is put.
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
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

# Sanitizers for every target: -DGRAINFLOW_SANITIZE=address,undefined (scripts/sanitize.sh).
set(GRAINFLOW_SANITIZE "" CACHE STRING "comma-separated -fsanitize= list for every target (e.g. address,undefined)")
if(GRAINFLOW_SANITIZE)
  add_compile_options(-fsanitize=${GRAINFLOW_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${GRAINFLOW_SANITIZE})
endif()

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

# grainflow --version: the git revision, rewritten at every build (cheap; unchanged text
# rebuilds nothing).
set(GF_VERSION_SOURCE ${PROJECT_BINARY_DIR}/generated/grainflow_version.cc)
execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${GF_VERSION_SOURCE}
                        -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake)
add_custom_target(grainflow_version_source
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${GF_VERSION_SOURCE}
                          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/write_version.cmake
                  BYPRODUCTS ${GF_VERSION_SOURCE}
                  COMMENT "grainflow version source")
target_sources(grainflow PRIVATE ${GF_VERSION_SOURCE})
add_dependencies(grainflow grainflow_version_source)

include(cmake/install.cmake)
