# What ships: `cmake --install` puts the `bmds` tool, the header-only runtime, bm_add_model()
# and the package config (find_package(bmds)) under a prefix (component bmds), and the Python
# module (component python); `cpack -G DEB` packs them as bmds_<version>_<arch>.deb and
# python3-bmds_<version>_<arch>.deb (docs/packaging.md). Host builds only.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME bmds)

# The package config lives in share/: the runtime is architecture-independent, and a cross
# build (whose library architecture is not the host's) searches share/cmake as well.
set(BMDS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_DATADIR}/cmake/bmds)

set_target_properties(bmds_runtime PROPERTIES EXPORT_NAME runtime)
set_target_properties(bmds_deterministic PROPERTIES EXPORT_NAME deterministic)
install(TARGETS bmds_runtime bmds_deterministic bmds EXPORT bmdsTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/runtime/include/bmds
        DESTINATION ${BMDS_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(EXPORT bmdsTargets NAMESPACE bmds:: DESTINATION ${BMDS_INSTALL_CMAKEDIR})

# The component `model` (find_package(bmds 0.2 CONFIG REQUIRED COMPONENTS model)): the model
# file's reader/writer, validator and packed view, for host programs that load models at run
# time. Built for the host only; a separate export set keeps nlohmann-json out of cross builds.
set_target_properties(bmds_model PROPERTIES EXPORT_NAME model)
install(TARGETS bmds_model EXPORT bmdsModelTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/model/include/bmds
        DESTINATION ${BMDS_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(EXPORT bmdsModelTargets NAMESPACE bmds:: DESTINATION ${BMDS_INSTALL_CMAKEDIR})

configure_package_config_file(bmdsConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/bmdsConfig.cmake
                              INSTALL_DESTINATION ${BMDS_INSTALL_CMAKEDIR})
# 0.x: a minor release may change the model format or the API, so 0.2 accepts 0.2.* only.
# ARCH_INDEPENDENT: a 32-bit Cortex-M build uses the package a 64-bit host installed.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bmdsConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion
                                 ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bmdsConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/bmdsConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/BmdsModel.cmake
        DESTINATION ${BMDS_INSTALL_CMAKEDIR})

# The Python module, where Debian's python3 finds modules under /usr (docs/python.md).
if(TARGET bmds_python)
  set(BMDS_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
      "Where the Python module goes, relative to the prefix")
  install(TARGETS bmds_python LIBRARY DESTINATION ${BMDS_PYTHON_INSTALL_DIR} COMPONENT python)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/python
          DESTINATION ${CMAKE_INSTALL_DATADIR}/bmds/examples COMPONENT python)
endif()

# Starting points for a user's own project: the consumer example and the cross toolchains.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/consumer
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bmds/examples)
install(FILES ${PROJECT_SOURCE_DIR}/toolchains/arm-none-eabi-common.cmake
              ${PROJECT_SOURCE_DIR}/toolchains/arm-none-eabi-cortex-m3.cmake
              ${PROJECT_SOURCE_DIR}/toolchains/arm-none-eabi-cortex-m4f.cmake
              ${PROJECT_SOURCE_DIR}/toolchains/arm-none-eabi-cortex-m7.cmake
              ${PROJECT_SOURCE_DIR}/toolchains/aarch64-linux-gnu.cmake
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bmds/toolchains)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

include(${CMAKE_CURRENT_SOURCE_DIR}/debian_package.cmake)

if(BMDS_BUILD_TESTS AND BMDS_TEST_PACKAGE)
  add_subdirectory(tests)
endif()
