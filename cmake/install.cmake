# cmake --install: the executable, the libraries, the public headers (include/grainflow/<module>/*.h)
# and a CMake package (find_package(grainflow), docs/reliability.md "Install").
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GF_EXPORTED grainflow_dealii)
foreach(module common constitutive dem calibration fem app)
  if(TARGET grainflow_${module})
    set_target_properties(grainflow_${module} PROPERTIES EXPORT_NAME ${module})
    list(APPEND GF_EXPORTED grainflow_${module})
  endif()
endforeach()
# Libraries split off a module (e.g. a parameters-file reader) go along under their own names.
foreach(extra grainflow_parameters_file)
  if(TARGET ${extra})
    list(APPEND GF_EXPORTED ${extra})
  endif()
endforeach()
set_target_properties(grainflow_dealii PROPERTIES EXPORT_NAME dealii)

install(TARGETS grainflow ${GF_EXPORTED}
        EXPORT grainflowTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/grainflow)
foreach(module common constitutive dem calibration fem app)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/grainflow/${module}
          FILES_MATCHING PATTERN "*.h")
endforeach()

set(GF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/grainflow)
install(EXPORT grainflowTargets NAMESPACE grainflow:: DESTINATION ${GF_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/grainflowConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/grainflowConfig.cmake INSTALL_DESTINATION ${GF_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/grainflowConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/grainflowConfig.cmake ${PROJECT_BINARY_DIR}/grainflowConfigVersion.cmake
        DESTINATION ${GF_CMAKE_DIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/reliability.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR} OPTIONAL)

# A Debian package by one command: cmake --build BUILD --target package (docs/reliability.md).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME grainflow)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Dense granular flow from DEM to continuum (grainflow)")
set(CPACK_PACKAGE_CONTACT "grainflow developers <grainflow@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "nlohmann-json3-dev, libeigen3-dev")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
