# `cmake --install build [--prefix P]` and `cpack -G DEB` (run from build/):
#   bin/handflow                              the CLI with the built-in nodes
#   lib/libhandflow_core.so                   the engine (plugins link it)
#   lib/handflow/plugins/*.so                 the plugins built here (loaded by default when
#                                             HANDFLOW_PLUGIN_PATH is unset)
#   include/handflow/core/*.hpp               the engine's headers, for plugins
#   lib/cmake/handflow/                       find_package(handflow): handflow::core and
#                                             handflow_add_plugin()
#   share/handflow/graphs/                    the graph files
#   lib/python3.x/dist-packages/handflow/     the Python module (python/CMakeLists.txt)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(HANDFLOW_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/handflow/plugins)
set(HANDFLOW_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/handflow)

set_target_properties(handflow PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS handflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS handflow_core EXPORT handflowTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/handflow)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/handflow/core
        FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/graphs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/handflow/graphs)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/THIRD_PARTY.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

install(EXPORT handflowTargets NAMESPACE handflow:: DESTINATION ${HANDFLOW_INSTALL_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/handflowConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/handflowConfig.cmake
                              INSTALL_DESTINATION ${HANDFLOW_INSTALL_CMAKE_DIR}
                              PATH_VARS HANDFLOW_INSTALL_PLUGIN_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/handflowConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/handflowConfig.cmake ${CMAKE_BINARY_DIR}/handflowConfigVersion.cmake
        DESTINATION ${HANDFLOW_INSTALL_CMAKE_DIR})

# cpack -G DEB: one package with everything above; its dependencies are the Debian 12 runtime
# packages of the libraries handflow links.
set(CPACK_PACKAGE_NAME handflow)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "handflow developers <handflow@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "dataflow engine for real-time hand tracking and hand-registered AR")
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libopencv-core406, libopencv-imgproc406, libopencv-imgcodecs406, libopencv-videoio406, libopencv-highgui406, libopencv-calib3d406, libopencv-contrib406, libtbb12, libyaml-cpp0.7, libspdlog1.10, libfmt9")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libxnnpack0, libfreenect0.5, python3-numpy")
include(CPack)
