# A project outside the grainflow tree: find_package(grainflow) from an installed prefix and a
# call of the material-point driver (tests/install/run.cmake builds and runs it).
cmake_minimum_required(VERSION 3.18)
project(grainflow_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(grainflow REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE grainflow::constitutive)
