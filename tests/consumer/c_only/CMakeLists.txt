# A consumer that enables only C (a C rasterizer, say): it links with the C driver, so the installed
# package must bring the C++ runtime of a static libspanshade itself. Used by ../run.sh.
cmake_minimum_required(VERSION 3.21)
project(spanshade_consumer_c_only LANGUAGES C)
find_package(spanshade 0.2 CONFIG REQUIRED)
add_executable(consumer_c ../consumer.c)
set_target_properties(consumer_c PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
target_link_libraries(consumer_c PRIVATE spanshade::spanshade)
