# An outside project that uses spanshade the two ways an embedder would (run by tests/consumer/run.sh):
#   -DSPANSHADE_CONSUMER_MODE=package  find_package(spanshade CONFIG REQUIRED) against an installed prefix
#   -DSPANSHADE_CONSUMER_MODE=subdir   add_subdirectory() of the source tree given by SPANSHADE_SOURCE
# Either way it links spanshade::spanshade from a C++ and a C program and nothing else.
cmake_minimum_required(VERSION 3.21)
project(spanshade_consumer LANGUAGES C CXX)

set(SPANSHADE_CONSUMER_MODE package CACHE STRING "package or subdir")
if(SPANSHADE_CONSUMER_MODE STREQUAL "package")
  find_package(spanshade 0.2 CONFIG REQUIRED)
  message(STATUS "spanshade ${spanshade_VERSION} from ${spanshade_DIR}")
elseif(SPANSHADE_CONSUMER_MODE STREQUAL "subdir")
  if(NOT IS_DIRECTORY "${SPANSHADE_SOURCE}")
    message(FATAL_ERROR "set SPANSHADE_SOURCE to the spanshade source tree")
  endif()
  # A parent sets the options before add_subdirectory (CMP0077): only the library is built.
  set(SPANSHADE_BUILD_TESTS OFF)
  set(SPANSHADE_BUILD_BENCH OFF)
  set(SPANSHADE_BUILD_TOOLS OFF)
  add_subdirectory(${SPANSHADE_SOURCE} spanshade)
else()
  message(FATAL_ERROR "SPANSHADE_CONSUMER_MODE must be package or subdir, not '${SPANSHADE_CONSUMER_MODE}'")
endif()

add_executable(consumer_cxx consumer.cpp)
target_compile_features(consumer_cxx PRIVATE cxx_std_17)
target_link_libraries(consumer_cxx PRIVATE spanshade::spanshade)

add_executable(consumer_c consumer.c)
set_target_properties(consumer_c PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(consumer_c PRIVATE spanshade::spanshade)
