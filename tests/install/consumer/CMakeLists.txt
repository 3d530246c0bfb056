# A downstream project that embeds kerf through find_package(kerf).
cmake_minimum_required(VERSION 3.25)
project(kerf_consumer C)
find_package(kerf 0 REQUIRED)
add_executable(consumer_shared main.c)
target_link_libraries(consumer_shared PRIVATE kerf::kerf)
add_executable(consumer_static main.c)
target_link_libraries(consumer_static PRIVATE kerf::kerf_static)
