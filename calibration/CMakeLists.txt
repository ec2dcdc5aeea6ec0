# calibration/: the fits and their statistics, plain C++17 + Eigen (no deal.II, no DEM): steady
# windows, the age-tail fit, tau_f, the steady inversion, the transient and structure fits, the
# global search, identifiability and prediction bands. It writes the parameters.json of the
# `table` coefficient law, whose schema lives in constitutive/coefficient_laws/table_file.h.
# The orchestration that runs DEM sweeps and studies and writes reports is app/calibrate/.
file(GLOB_RECURSE GF_CALIBRATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(grainflow_calibration ${GF_CALIBRATION_SOURCES})
target_link_libraries(grainflow_calibration PUBLIC grainflow_constitutive grainflow_common
                      Eigen3::Eigen nlohmann_json::nlohmann_json)
# OpenMP (GCC's libgomp), when found: the structure fit integrates its runs on the process's
# threads (OMP_NUM_THREADS); without it, one after the other. The residuals are the same.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(grainflow_calibration PRIVATE OpenMP::OpenMP_CXX)
  # Eigen splits its large products over OpenMP's threads when it sees _OPENMP: the sums of
  # J^T J would then depend on the thread count, and so would every iterate of the fit.
  target_compile_definitions(grainflow_calibration PRIVATE EIGEN_DONT_PARALLELIZE)
endif()
# NLopt (Debian libnlopt-dev): the global phase of the structure fit (global_search.h); without
# it the fit falls back to quasi-random (Halton) starts.
find_package(NLopt QUIET)
if(TARGET NLopt::nlopt)
  target_link_libraries(grainflow_calibration PRIVATE NLopt::nlopt)
  target_compile_definitions(grainflow_calibration PRIVATE GRAINFLOW_HAVE_NLOPT=1)
  message(STATUS "calibration: NLopt found, the structure fit's global phase is MLSL")
else()
  message(STATUS "calibration: NLopt not found, the structure fit's global phase is quasi-random starts")
endif()
