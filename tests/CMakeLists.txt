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
# A cross build (cmake/aarch64-linux-gnu.cmake) runs its executables under CMAKE_CROSSCOMPILING_EMULATOR: ctest
# puts it before commands that name a target, and gtest discovery runs through it. Shell commands in
# tests/*.cmake put SPANSHADE_TEST_RUNNER (the emulator as one string) before the binaries they run, and the
# tests' own child processes (dispatch, CLI runs) read it from the SPANSHADE_TEST_LAUNCHER environment variable.
list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " SPANSHADE_TEST_RUNNER)
set(_test_env "")
if(SPANSHADE_TEST_RUNNER)
  set(_test_env ENVIRONMENT "SPANSHADE_TEST_LAUNCHER=${SPANSHADE_TEST_RUNNER}")
endif()
gtest_discover_tests(spanshade_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600 ${_test_env})

file(GLOB SPANSHADE_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f IN LISTS SPANSHADE_TEST_CMAKE)
  include(${f})
endforeach()
