# Install rules: headers, the library, a relocatable CMake package (spanshade::spanshade) and spanshade.pc.
# Consumers need nothing but the library: xsimd is a private include directory and GLM is not used here,
# so the exported target carries no dependency (and spanshadeConfig.cmake has no find_dependency).
include(CMakePackageConfigHelpers)

set(SPANSHADE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/spanshade CACHE STRING
    "Where spanshadeConfig.cmake is installed, relative to the prefix")

# A static libspanshade is C++ inside. CMake links C++ consumers with the C++ driver; a project that
# enables only C links with the C driver and needs the C++ runtime and libm spelled out.
get_target_property(_spanshade_type spanshade TYPE)
if(_spanshade_type STREQUAL "STATIC_LIBRARY")
  target_link_libraries(spanshade INTERFACE $<INSTALL_INTERFACE:$<$<LINK_LANGUAGE:C>:stdc++$<SEMICOLON>m>>)
endif()

install(TARGETS spanshade EXPORT spanshadeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT spanshadeTargets NAMESPACE spanshade:: DESTINATION ${SPANSHADE_CMAKE_DIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/spanshadeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/spanshadeConfig.cmake INSTALL_DESTINATION ${SPANSHADE_CMAKE_DIR})
# 0.x: a minor version may break the API, so only the same minor version is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/spanshadeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/spanshadeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/spanshadeConfigVersion.cmake
  DESTINATION ${SPANSHADE_CMAKE_DIR})

# pkg-config: prefix is found from the .pc file's own place, so the installed tree can be moved.
# A static libspanshade is C++ inside: C programs linking it need the C++ runtime (Libs.private).
file(RELATIVE_PATH SPANSHADE_PC_TO_PREFIX ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" SPANSHADE_PC_TO_PREFIX "${SPANSHADE_PC_TO_PREFIX}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/spanshade.pc.in ${CMAKE_CURRENT_BINARY_DIR}/spanshade.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/spanshade.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
