# One GoogleTest executable from every tests/test_*.cpp (added by glob, so a new test file touches no
# shared file), discovered by ctest. Extra ctest entries (CLI runs, qemu CPU models, ...) live in
# tests/*.cmake files, included here.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB SPANSHADE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(spanshade_tests ${SPANSHADE_TEST_SOURCES})
target_include_directories(spanshade_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spanshade_tests PRIVATE
  spanshade spanshade_internal spanshade_reference $<TARGET_NAME_IF_EXISTS:spanshade_raster>
  GTest::gtest GTest::gtest_main spanshade_warnings)
target_compile_definitions(spanshade_tests PRIVATE
  SPANSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SPANSHADE_EXTRA_MESH_DIR="${SPANSHADE_EXTRA_MESH_DIR}"
  SPANSHADE_CLI="$<$<TARGET_EXISTS:spanshade_cli>:$<TARGET_FILE:spanshade_cli>>")
gtest_discover_tests(spanshade_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

file(GLOB SPANSHADE_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f IN LISTS SPANSHADE_TEST_CMAKE)
  include(${f})
endforeach()
