file(GLOB_RECURSE GF_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
# Run/Engine = lammps (dem/lammps/engine.cc, docs/lammps.md): built only when LAMMPS (Debian
# liblammps-dev) is found; the rest of dem/lammps/ is plain text and always built.
list(FILTER GF_DEM_SOURCES EXCLUDE REGEX "/lammps/engine\\.cc$")
find_package(LAMMPS CONFIG QUIET)
if(LAMMPS_FOUND)
  list(APPEND GF_DEM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/lammps/engine.cc)
  link_libraries(LAMMPS::lammps)
  add_compile_definitions(GRAINFLOW_HAVE_LAMMPS)
else()
  message(STATUS "LAMMPS not found: Run/Engine = lammps is refused")
endif()
# Threads of the engine (dem/threads.h): OpenMP (GCC's libgomp) when available, else serial.
find_package(OpenMP COMPONENTS CXX)
if(GF_DEM_SOURCES)
  add_library(grainflow_dem ${GF_DEM_SOURCES})
  target_link_libraries(grainflow_dem PUBLIC grainflow_common Eigen3::Eigen Threads::Threads)
  # sqrt without errno, so that the pair loop's packets of contacts use packed square roots
  # (dem/contact/force_loop.h); nothing in the engine reads errno.
  target_compile_options(grainflow_dem PRIVATE -fno-math-errno)
  # The pair loop's packets (square roots and divisions) as wide as the machine that builds
  # grainflow has them (AVX2: 4 doubles, AVX-512: 8, against SSE2's 2). -ffp-contract=off keeps
  # every operation what it is on SSE2 (no fused multiply-adds): the same bytes, only faster
  # (docs/dem.md, Performance). Off for a binary that must run on other machines.
  option(GRAINFLOW_NATIVE_DEM "Build the DEM engine for the instruction set of this machine" ON)
  if(GRAINFLOW_NATIVE_DEM)
    include(CheckCXXCompilerFlag)
    check_cxx_compiler_flag("-march=native" GF_HAVE_MARCH_NATIVE)
    if(GF_HAVE_MARCH_NATIVE)
      target_compile_options(grainflow_dem PRIVATE -march=native -ffp-contract=off)
    endif()
  endif()
  if(OpenMP_CXX_FOUND)
    target_link_libraries(grainflow_dem PUBLIC OpenMP::OpenMP_CXX)
  else()
    message(STATUS "OpenMP not found: the DEM engine runs on one thread")
  endif()
else()
  add_library(grainflow_dem INTERFACE)
endif()
