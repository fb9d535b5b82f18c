# `cmake --install` puts the three libraries, their headers and a package
# config under the prefix; the apps are not installed.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

foreach(lib embed quad map)
  target_include_directories(${lib} PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()
install(TARGETS embed quad map EXPORT layout_embeddingTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY libembed/include/ libquad/include/ libmap/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(LE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/layout_embedding)
install(EXPORT layout_embeddingTargets NAMESPACE layout_embedding:: DESTINATION ${LE_CMAKE_DIR})
configure_package_config_file(cmake/layout_embeddingConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/layout_embeddingConfig.cmake
                              INSTALL_DESTINATION ${LE_CMAKE_DIR})
# 0.x: a new minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/layout_embeddingConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/layout_embeddingConfig.cmake
              ${PROJECT_BINARY_DIR}/layout_embeddingConfigVersion.cmake
        DESTINATION ${LE_CMAKE_DIR})
