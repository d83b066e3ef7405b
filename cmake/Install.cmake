# Installation (issue #14): `cmake --install build/release --prefix P` gives
#   P/bin/wbmo                              the command-line tool
#   P/lib/libwbmo_<module>.a, P/include/wbmo/<module>/*.h
#   P/lib/cmake/wbmo                        find_package(wbmo) -> target wbmo::wbmo
#   P/share/wbmo                            configs/, models/, data/ (the shipped
#                                           demonstrations), scripts/plot/ and
#                                           scripts/report/
# Nothing installed refers to the source tree: the programs find P/share/wbmo relative to
# themselves (src/wbmo/common/data_dir.h). The build tree finds the source tree through the
# file <build>/wbmo-data-dir, written here and not installed.
# `cpack --config build/release/CPackConfig.cmake` packs the same into a .deb (prefix /usr).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Installing (and cpack) never rebuilds: build first. Otherwise cpack's "preinstall" builds
# `all`, and the install test, which runs cpack, would relink the binaries that the tests
# running beside it are executing (seen: "wbmo: Permission denied" mid-link under ASan).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY TRUE)

file(WRITE "${PROJECT_BINARY_DIR}/wbmo-data-dir" "${PROJECT_SOURCE_DIR}\n")

# wbmo::wbmo: every module (a consumer links this one target).
add_library(wbmo_all INTERFACE)
target_link_libraries(wbmo_all INTERFACE ${WBMO_ALL_MODULES})
set_target_properties(wbmo_all PROPERTIES EXPORT_NAME wbmo)
add_library(wbmo::wbmo ALIAS wbmo_all)

install(TARGETS wbmo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${WBMO_ALL_MODULES} wbmo_warnings wbmo_all EXPORT wbmoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/wbmo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(EXPORT wbmoTargets NAMESPACE wbmo:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wbmo)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/wbmoConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/wbmoConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wbmo)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/wbmoConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/wbmoConfig.cmake ${PROJECT_BINARY_DIR}/wbmoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wbmo)

set(WBMO_SHARE ${CMAKE_INSTALL_DATADIR}/wbmo)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs ${PROJECT_SOURCE_DIR}/models DESTINATION ${WBMO_SHARE})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/cmu ${PROJECT_SOURCE_DIR}/data/demos
        DESTINATION ${WBMO_SHARE}/data)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/plot ${PROJECT_SOURCE_DIR}/scripts/report DESTINATION ${WBMO_SHARE}/scripts
        PATTERN "__pycache__" EXCLUDE)

# The .deb: runtime dependencies from dpkg-shlibdeps, the plot scripts' Python packages by name.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME wbmo)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "wbmo developers <wbmo@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Whole-body movement optimization for humanoids from retargeted human motions")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-numpy, python3-matplotlib")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)

if(WBMO_BUILD_TESTS)
  set(sanitized "")
  if(WBMO_SANITIZE)
    set(sanitized "--sanitized")
  endif()
  add_test(NAME install.relocated
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/relocated_test.sh
                   ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${sanitized})
  set_tests_properties(install.relocated PROPERTIES TIMEOUT 600)
endif()
