# One GoogleTest executable per library, each from every test_*.cpp of its directory (added by glob, so a new
# test file touches no shared file), discovered by ctest:
#   tests/kernel -> spanshade_kernel_tests: the kernel (public API, and its internals through spanshade_internal)
#   tests/raster -> spanshade_raster_tests: the rasterizer (raster/include only)
#   tests/tools  -> spanshade_tools_tests:  the tools' support library and the CLI binary
# Each directory may use only its own library and the ones below it (kernel <- raster <- tools), and the
# helpers in tests/support (scripts/check_include_graph.py, ctest include_graph), so a build without the tools
# (SPANSHADE_BUILD_TOOLS=OFF: no rasterizer either) still builds and runs the kernel's tests. Extra ctest
# entries (CLI runs, qemu CPU models, ...) live in tests/*.cmake files, included here.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB _stray_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(_stray_tests)
  string(REPLACE ";" ", " _stray_tests "${_stray_tests}")
  message(FATAL_ERROR "${_stray_tests}: a test file belongs in tests/kernel, tests/raster or tests/tools "
                      "(the directory of the lowest library it needs; see tests/CMakeLists.txt)")
endif()

# A cross build (cmake/aarch64-linux-gnu.cmake) runs its executables under CMAKE_CROSSCOMPILING_EMULATOR: ctest
# puts it before commands that name a target, and gtest discovery runs through it. Shell commands in
# tests/*.cmake put SPANSHADE_TEST_RUNNER (the emulator as one string) before the binaries they run, and the
# tests' own child processes (dispatch, CLI runs) read it from the SPANSHADE_TEST_LAUNCHER environment variable.
list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " SPANSHADE_TEST_RUNNER)
set(_test_env "")
set(SPANSHADE_TEST_RUNNER_ENV "")
if(SPANSHADE_TEST_RUNNER)
  set(SPANSHADE_TEST_RUNNER_ENV "SPANSHADE_TEST_LAUNCHER=${SPANSHADE_TEST_RUNNER}")
  set(_test_env ENVIRONMENT "${SPANSHADE_TEST_RUNNER_ENV}")
endif()
# One ctest entry per test (the default) starts one process per test. A sanitizer build's test binaries are a
# few hundred MB, and starting one costs about a second: SPANSHADE_TEST_SHARDS=N runs each binary as N gtest
# shards instead (GTEST_TOTAL_SHARDS / GTEST_SHARD_INDEX; a failing shard's output names the failing tests).
set(SPANSHADE_TEST_SHARDS 0 CACHE STRING "Run each gtest binary as this many ctest entries (0: one entry per test)")

# The helpers every test directory may use: random spans and setups, the methods' bounds, FP control, small
# mesh files, frame materials (kernel public API, the float64 reference, GoogleTest).
add_library(spanshade_test_support INTERFACE)
target_include_directories(spanshade_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(spanshade_test_support INTERFACE spanshade spanshade_reference GTest::gtest GTest::gtest_main)
target_compile_definitions(spanshade_test_support INTERFACE
  SPANSHADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPANSHADE_EXTRA_MESH_DIR="${SPANSHADE_EXTRA_MESH_DIR}")

# spanshade_add_test_executable(<library> <libraries to link>...): spanshade_<library>_tests from tests/<library>.
function(spanshade_add_test_executable library)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${library}/test_*.cpp)
  set(_target spanshade_${library}_tests)
  add_executable(${_target} ${_sources})
  target_link_libraries(${_target} PRIVATE ${ARGN} spanshade_test_support spanshade_warnings)
  if(SPANSHADE_TEST_SHARDS GREATER 0)
    foreach(_shard RANGE 1 ${SPANSHADE_TEST_SHARDS})
      math(EXPR _index "${_shard} - 1")
      add_test(NAME ${_target}/shard_${_shard}_of_${SPANSHADE_TEST_SHARDS} COMMAND ${_target})
      set_tests_properties(${_target}/shard_${_shard}_of_${SPANSHADE_TEST_SHARDS} PROPERTIES TIMEOUT 1200
        ENVIRONMENT "GTEST_TOTAL_SHARDS=${SPANSHADE_TEST_SHARDS};GTEST_SHARD_INDEX=${_index};${SPANSHADE_TEST_RUNNER_ENV}")
    endforeach()
  else()
    gtest_discover_tests(${_target} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600 ${_test_env})
  endif()
  set_property(GLOBAL APPEND PROPERTY SPANSHADE_TEST_EXECUTABLES ${_target})
endfunction()

spanshade_add_test_executable(kernel spanshade spanshade_internal)
if(TARGET spanshade_raster)
  spanshade_add_test_executable(raster spanshade_raster)
endif()
if(TARGET spanshade_tool_support AND TARGET spanshade_cli)
  spanshade_add_test_executable(tools spanshade_tool_support spanshade_raster)
  # The CLI tests run the binary itself (bad inputs: one-line errors, no output files).
  target_compile_definitions(spanshade_tools_tests PRIVATE SPANSHADE_CLI="$<TARGET_FILE:spanshade_cli>")
  add_dependencies(spanshade_tools_tests spanshade_cli)
endif()
# `--target spanshade_tests`: every test executable of this build.
get_property(_test_executables GLOBAL PROPERTY SPANSHADE_TEST_EXECUTABLES)
add_custom_target(spanshade_tests DEPENDS ${_test_executables})

file(GLOB SPANSHADE_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f IN LISTS SPANSHADE_TEST_CMAKE)
  include(${f})
endforeach()
