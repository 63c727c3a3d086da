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
# A static libspanshade is C++ inside: a C program linking it needs the C++ runtime, and plain
# `pkg-config --libs` must be enough (most build systems never pass --static), so those libraries are in Libs:
# the C++ compiler's implicit link libraries that the C compiler does not link anyway (-lstdc++ -lm with gcc).
# A shared libspanshade records its own dependencies: Libs names the library alone.
set(SPANSHADE_PC_RUNTIME_LIBS "")
if(NOT BUILD_SHARED_LIBS)
  set(_runtime ${CMAKE_CXX_IMPLICIT_LINK_LIBRARIES})
  if(CMAKE_C_COMPILER_LOADED)
    list(REMOVE_ITEM _runtime ${CMAKE_C_IMPLICIT_LINK_LIBRARIES})
  endif()
  list(REMOVE_DUPLICATES _runtime)
  foreach(lib IN LISTS _runtime)
    if(lib MATCHES "^[A-Za-z0-9_+.-]+$")  # names only; full paths are the toolchain's own business
      string(APPEND SPANSHADE_PC_RUNTIME_LIBS " -l${lib}")
    endif()
  endforeach()
endif()
file(RELATIVE_PATH SPANSHADE_PC_TO_PREFIX ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" SPANSHADE_PC_TO_PREFIX "${SPANSHADE_PC_TO_PREFIX}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/spanshade.pc.in ${CMAKE_CURRENT_BINARY_DIR}/spanshade.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/spanshade.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
